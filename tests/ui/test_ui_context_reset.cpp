// ctest-labels: ui gl window hostile
// A lost GL context with the UI's panels attached: the window loop makes a new window and
// attaches the extension again (a new ImGui layer on the new context), and the panels are drawn
// in it as in a window that never lost its context. The reset is simulated where the loop asks
// for it (gl::simulateContextResetForTesting; llvmpipe never resets).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "vvrt/engine/desktop/desktop_app.h"
#include "vvrt/engine/gl/gl_check.h"
#include "vvrt/raycast/image.h"
#include "vvrt/raycast/procedural.h"
#include "vvrt/tests/support/display_test.h"
#include "vvrt/tests/support/lsan_mesa.h"
#include "vvrt/tests/support/test_output.h"
#include "vvrt/ui/desktop_ui_extension.h"

namespace vvrt::ui {
namespace {

namespace fs = std::filesystem;

class ResetAt final : public engine::DesktopExtension {
 public:
  explicit ResetAt(int frame) : frame_(frame) {}
  void endFrame(engine::DesktopContext& ctx) override {
    if (ctx.frame == frame_) gl::simulateContextResetForTesting(gl::ContextReset::Innocent);
  }

 private:
  int frame_;
};

struct WindowRun {
  engine::DesktopResult result;
  std::vector<std::uint8_t> rgb;
  std::string uiError;
};

WindowRun runWindow(int frames, int resetAt) {
  Scene scene;
  scene.volume.source = "builtin:sphere";
  scene.volume.builtinDims = glm::ivec3(24);
  scene.transferFunction = TransferFunction::preset("sphere");
  auto volume = std::make_shared<const Volume>(makeBuiltinVolume("sphere", glm::ivec3(24)));
  DesktopUiExtension ui;
  ResetAt reset(resetAt);
  engine::DesktopOptions options;
  options.frames = frames;
  options.windowSize = glm::ivec2(900, 600);
  options.animate = false;
  const fs::path png = test::outputDir("ui") / (resetAt < 0 ? "context_fresh.png" : "context_reset.png");
  options.screenshot = png.string();
  WindowRun r;
  r.result = engine::runDesktop(scene, volume, options, {&ui, &reset});
  r.uiError = ui.error();
  int w = 0, h = 0;
  if (fs::exists(png)) r.rgb = readPngRgb8(png.string(), w, h);
  return r;
}

class UiContextReset : public test::DisplayTest {};

TEST_F(UiContextReset, ThePanelsComeBackInTheNewWindow) {
  // Three frames in a fresh window, and three frames in the window made after a reset.
  const WindowRun fresh = runWindow(3, -1);
  const WindowRun reset = runWindow(6, 2);
  ASSERT_TRUE(fresh.result.opened) << fresh.result.error;
  ASSERT_TRUE(reset.result.opened) << reset.result.error;
  EXPECT_EQ(reset.result.contextResets, 1);
  EXPECT_EQ(reset.result.framesRendered, 6);
  EXPECT_TRUE(reset.uiError.empty()) << reset.uiError;
  ASSERT_EQ(fresh.rgb.size(), reset.rgb.size());
  ASSERT_FALSE(fresh.rgb.empty());
  std::size_t differ = 0;
  for (std::size_t i = 0; i + 2 < fresh.rgb.size(); i += 3) {
    bool d = false;
    for (std::size_t c = 0; c < 3; ++c) d = d || std::abs(int(fresh.rgb[i + c]) - int(reset.rgb[i + c])) > 2;
    differ += d ? 1u : 0u;
  }
  EXPECT_LT(differ, fresh.rgb.size() / 3 / 200) << differ << " pixels differ from a window without a reset";
}

}  // namespace
}  // namespace vvrt::ui
