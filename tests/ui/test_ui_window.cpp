// ctest-labels: ui gl window
// ctest-slow: UiWindow.AGizmoArrowDraggedWithTheMouseMovesTheVolumeAndCtrlZPutsItBack
// ctest-slow: UiWindowFullHd.TheFirstClickOnASuperSampledPreviewPicksThePixelUnderThePointer
// The desktop window with the panels, under a private Xvfb when DISPLAY is unset: the
// extension in runDesktop shows its panels over the scene (the `vvrt` command line's window is
// tests/app/test_app_window); the gizmo's arrow dragged with the X server's mouse (xdotool) moves
// the volume, and Ctrl+Z puts it back; at 1920x1080 the first click on a super-sampled screen's
// render preview selects the pixel under the pointer.
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string>
#include <thread>

#include "vvrt/engine/desktop/desktop_app.h"
#include "vvrt/engine/session/live_scene.h"
#include "vvrt/raycast/image.h"
#include "vvrt/raycast/procedural.h"
#include "vvrt/tests/support/display_test.h"
#include "vvrt/tests/support/lsan_mesa.h"
#include "vvrt/tests/support/test_output.h"
#include "vvrt/ui/desktop_ui_extension.h"

namespace vvrt::ui {
namespace {

namespace fs = std::filesystem;

fs::path outputDir() { return test::outputDir("ui"); }

class UiWindow : public test::DisplayTest {
 protected:
  void SetUp() override {
    xvfb_.screen = "1280x800x24";  // the window whole, and the pointer's reach with it
    useDisplay();
  }
};

TEST_F(UiWindow, TheExtensionDrawsOverRunDesktop) {
  Scene scene;
  scene.volume.source = "builtin:sphere";
  scene.volume.builtinDims = glm::ivec3(24);
  scene.transferFunction = TransferFunction::preset("sphere");
  auto volume = std::make_shared<const Volume>(makeBuiltinVolume("sphere", glm::ivec3(24)));
  DesktopUiExtension extension;
  engine::DesktopOptions options;
  options.frames = 4;
  options.windowSize = glm::ivec2(900, 600);
  options.animate = false;
  options.screenshot = (outputDir() / "window_extension.png").string();
  const engine::DesktopResult r = engine::runDesktop(scene, volume, options, {&extension});
  ASSERT_TRUE(r.opened) << r.error;
  EXPECT_EQ(r.framesRendered, 4);
  EXPECT_TRUE(extension.error().empty()) << extension.error();
}

// Runs xdotool at chosen frames (synchronously, inside the frame, so what it sends is polled by
// the next one) to drag the gizmo's X arrow: finds where the arrow is drawn in the window from the
// gizmo's own frame and the observer's view, presses there, moves the mouse along the arrow in
// steps over several frames, lets go, then presses Ctrl+Z. Listed after the panels' extension.
class GizmoDragger final : public engine::DesktopExtension {
 public:
  explicit GizmoDragger(DesktopUiExtension& ui) : ui_(ui) {}
  void beginFrame(engine::DesktopContext& ctx) override {
    const engine::LiveScene& live = ctx.scene;
    if (ctx.frame == 2) run("mousemove 640 420 key g");  // into the window (no window manager), gizmo: move
    if (ctx.frame == 5 && ui_.ui() && !ctx.views.empty()) {
      const std::optional<engine::GizmoFrame> f = ui_.ui()->gizmo().frame(live, ctx.views[0]);
      if (!f) return;
      modeWasMove = ui_.ui()->gizmo().mode() == engine::GizmoMode::Move;
      from_ = toWindow(ctx, f->origin + 0.6f * f->size * f->axes[0]);
      const glm::vec2 tip = toWindow(ctx, f->origin + f->size * f->axes[0]);
      step_ = 20.0f * glm::normalize(tip - from_);
      run(move(from_));
    }
    if (ctx.frame == 7) {
      hovered = ui_.ui() && ui_.ui()->gizmo().hovered().valid();
      run("mousedown 1");
    }
    for (int k = 1; k <= 3; ++k) {
      if (ctx.frame == 7 + 2 * k) run(move(from_ + float(k) * step_));
    }
    if (ctx.frame == 15) run("mouseup 1");
    if (ctx.frame == 17) {
      afterDrag = live.session.scene().model;
      drags = ui_.ui() ? ui_.ui()->gizmo().dragsDone() : 0;
      run("key ctrl+z");
    }
    if (ctx.frame == 19) afterUndo = live.session.scene().model;
  }
  int failures = 0;
  bool modeWasMove = false, hovered = false;
  std::uint64_t drags = 0;
  std::optional<ModelTransform> afterDrag, afterUndo;

 private:
  void run(const std::string& args) {
    if (std::system(("/usr/bin/xdotool " + args).c_str()) != 0) ++failures;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  static std::string move(glm::vec2 p) {
    std::ostringstream s;
    s << "mousemove " << int(p.x + 0.5f) << " " << int(p.y + 0.5f);
    return s.str();
  }
  // World point → window pixels from the top left (the framebuffer is the window's size here).
  static glm::vec2 toWindow(const engine::DesktopContext& ctx, glm::vec3 p) {
    const engine::View& v = ctx.views[0];
    const glm::vec4 clip = v.projection * v.view * glm::vec4(p, 1.0f);
    const glm::vec2 ndc = glm::vec2(clip) / clip.w;
    const float x = float(v.viewport.x) + 0.5f * (ndc.x + 1.0f) * float(v.viewport.z);
    const float y = float(v.viewport.y) + 0.5f * (ndc.y + 1.0f) * float(v.viewport.w);
    return {x, float(ctx.framebufferSize.y) - y};
  }
  DesktopUiExtension& ui_;
  glm::vec2 from_{0.0f}, step_{0.0f};
};

TEST_F(UiWindow, AGizmoArrowDraggedWithTheMouseMovesTheVolumeAndCtrlZPutsItBack) {
  if (!std::filesystem::exists("/usr/bin/xdotool")) GTEST_SKIP() << "xdotool is not installed";
  Scene scene;
  scene.volume.source = "builtin:sphere";
  scene.volume.builtinDims = glm::ivec3(24);
  scene.transferFunction = TransferFunction::preset("sphere");
  auto volume = std::make_shared<const Volume>(makeBuiltinVolume("sphere", glm::ivec3(24)));
  UiOptions ui;
  ui.frameAtStart = true;  // the volume in the middle of the view the panels leave
  ui.showTutorial = false;
  DesktopUiExtension extension(ui);
  GizmoDragger dragger(extension);
  engine::DesktopOptions options;
  options.frames = 20;
  options.windowSize = glm::ivec2(1280, 800);
  options.animate = false;
  options.adaptiveQuality = false;
  options.screenshot = (outputDir() / "window_gizmo_drag.png").string();
  const engine::DesktopResult r = engine::runDesktop(scene, volume, options, {&extension, &dragger});
  ASSERT_TRUE(r.opened) << r.error;
  ASSERT_EQ(dragger.failures, 0) << "xdotool failed";
  EXPECT_TRUE(dragger.modeWasMove) << "G did not put the gizmo in move mode";
  EXPECT_TRUE(dragger.hovered) << "the arrow under the pointer was not highlighted";
  EXPECT_EQ(dragger.drags, 1u);
  ASSERT_TRUE(dragger.afterDrag.has_value());
  const ModelTransform& moved = *dragger.afterDrag;
  std::cout << "the drag moved the volume to (" << moved.translation.x << ", " << moved.translation.y << ", "
            << moved.translation.z << ")\n";
  EXPECT_GT(moved.translation.x, 0.05f) << "the volume did not follow the arrow";
  EXPECT_NEAR(moved.translation.y, 0.0f, 1e-5f) << "it left the arrow's axis";
  EXPECT_NEAR(moved.translation.z, 0.0f, 1e-5f) << "it left the arrow's axis";
  ASSERT_TRUE(dragger.afterUndo.has_value());
  EXPECT_EQ(dragger.afterUndo->translation, glm::vec3(0.0f)) << "Ctrl+Z did not put it back";
}

class UiWindowFullHd : public test::DisplayTest {
 protected:
  void SetUp() override {
    xvfb_.screen = "1920x1080x24";
    useDisplay();
  }
};

// Moves the X server's pointer onto the preview's pixel 1,1 and clicks at once (one xdotool
// call, inside one frame: the press and the move reach the window in the same poll), in the
// first frame after the panels were laid out; keeps the selection each frame left.
class PreviewClicker final : public engine::DesktopExtension {
 public:
  explicit PreviewClicker(DesktopUiExtension& ui) : ui_(ui) {}
  void beginFrame(engine::DesktopContext& ctx) override {
    if (clicked || !ui_.ui()) return;
    const std::optional<ItemRect> r = ui_.ui()->item("Preview/pixel 1,1");
    if (!r) return;
    aimed = r->centre();
    std::ostringstream command;
    command << "/usr/bin/xdotool mousemove " << int(aimed.x) << " " << int(aimed.y) << " click 1";
    exitCode = std::system(command.str().c_str());
    clicked = true;
    clickFrame = ctx.frame;
  }
  void endFrame(engine::DesktopContext& ctx) override { selected = ctx.scene.sceneOptions.selectedPixel; }
  bool clicked = false;
  int exitCode = -1, clickFrame = -1;
  glm::vec2 aimed{0.0f};
  std::optional<glm::ivec2> selected;

 private:
  DesktopUiExtension& ui_;
};

TEST_F(UiWindowFullHd, TheFirstClickOnASuperSampledPreviewPicksThePixelUnderThePointer) {
  // scripts/screenshots.sh once clicked twice here, its first click said to land on 2,0.
  if (!std::filesystem::exists("/usr/bin/xdotool")) GTEST_SKIP() << "xdotool is not installed";
  Scene scene;
  scene.volume.source = "builtin:sphere";
  scene.volume.builtinDims = glm::ivec3(24);
  scene.transferFunction = TransferFunction::preset("sphere");
  scene.virtualScreen.supersample = 2;
  auto volume = std::make_shared<const Volume>(makeBuiltinVolume("sphere", glm::ivec3(24)));
  DesktopUiExtension extension;
  PreviewClicker clicker(extension);
  engine::DesktopOptions options;
  options.frames = 6;
  options.windowSize = glm::ivec2(1920, 1080);
  options.animate = false;
  const engine::DesktopResult r = engine::runDesktop(scene, volume, options, {&extension, &clicker});
  ASSERT_TRUE(r.opened) << r.error;
  ASSERT_TRUE(clicker.clicked) << "the preview was never laid out";
  ASSERT_EQ(clicker.exitCode, 0) << "xdotool failed";
  std::cout << "clicked (" << clicker.aimed.x << ", " << clicker.aimed.y << ") in frame " << clicker.clickFrame << "\n";
  ASSERT_TRUE(clicker.selected.has_value()) << "the click selected nothing";
  EXPECT_EQ(*clicker.selected, glm::ivec2(1, 1));
}

}  // namespace
}  // namespace vvrt::ui
