// ctest-labels: gl window
// The desktop app end to end: engine::runDesktop opens a real GLFW window (under a private Xvfb
// when DISPLAY is unset), renders N frames of the teaching scene, writes the screenshot and
// returns; with a display that does not exist it says so (opened = false, "display" in the
// message) instead of crashing. And the `vvrt` command line with no display at all falls back to
// an offscreen render into the --no-display-out PNG.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vvrt/engine/desktop/desktop_app.h"
#include "vvrt/engine/session/live_scene.h"
#include "vvrt/raycast/image.h"
#include "vvrt/raycast/procedural.h"
#include "vvrt/raycast/scene.h"
#include "vvrt/tests/support/background_pixels.h"
#include "vvrt/tests/support/display_test.h"
#include "vvrt/tests/support/key_tap.h"
#include "vvrt/tests/support/lsan_mesa.h"

namespace vvrt::engine {
namespace {

using test::ScopedEnv;

std::filesystem::path tempPath(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("vvrt-desktop-" + std::to_string(getpid()) + "-" + name);
}

using test::nonBackgroundPixels;

Scene smallSphereScene() {
  Scene scene;
  scene.volume.source = "builtin:sphere";
  scene.volume.builtinDims = glm::ivec3(32);
  scene.transferFunction = TransferFunction::preset("sphere");
  return scene;
}

class DesktopWindow : public test::DisplayTest {};

TEST_F(DesktopWindow, RendersFiveFramesWritesTheScreenshotAndExits) {
  const Scene scene = smallSphereScene();
  auto volume = std::make_shared<const Volume>(makeBuiltinVolume("sphere", glm::ivec3(32)));
  const std::filesystem::path png = tempPath("window.png");
  std::filesystem::remove(png);
  DesktopOptions options;
  options.frames = 5;
  options.screenshot = png.string();
  options.windowSize = glm::ivec2(320, 240);
  options.animate = false;
  const DesktopResult r = runDesktop(scene, volume, options);
  ASSERT_TRUE(r.opened) << r.error;
  EXPECT_EQ(r.framesRendered, 5);
  EXPECT_GT(r.medianFrameMs, 0.0);
  std::cout << r.framesRendered << " frames, median " << r.medianFrameMs << " ms\n";
  ASSERT_TRUE(std::filesystem::exists(png)) << "no screenshot at " << png;
  int w = 0, h = 0;
  const std::vector<std::uint8_t> rgb = readPngRgb8(png.string(), w, h);
  EXPECT_EQ(w, 320);
  EXPECT_EQ(h, 240);
  const std::size_t drawn = nonBackgroundPixels(rgb);
  std::cout << "screenshot " << w << "x" << h << ": " << drawn << " pixels not background\n";
  EXPECT_GT(drawn, std::size_t(w * h) / 50) << "the screenshot is (nearly) all background";
  std::filesystem::remove(png);
}

// Taps a key during a frame (support/key_tap.h) and keeps the compositing each frame left.
class TapDuringAFrame final : public test::TapDuringAFrame {
 public:
  using test::TapDuringAFrame::TapDuringAFrame;
  void endFrame(DesktopContext& ctx) override { compositing = ctx.scene.session.scene().render.compositing; }
  Compositing compositing = Compositing::Accumulate;
};

TEST_F(DesktopWindow, AKeyTapShorterThanAFrameActs) {
  if (!std::filesystem::exists("/usr/bin/xdotool")) GTEST_SKIP() << "xdotool is not installed";
  const Scene scene = smallSphereScene();
  ASSERT_EQ(scene.render.compositing, Compositing::Accumulate);
  auto volume = std::make_shared<const Volume>(makeBuiltinVolume("sphere", glm::ivec3(32)));
  DesktopOptions options;
  options.frames = 8;
  options.windowSize = glm::ivec2(320, 240);
  options.animate = false;
  // Without a window manager the keyboard follows the pointer: into the window, then "3"
  // (compositing: maximum) down and up at once.
  TapDuringAFrame tap("/usr/bin/xdotool mousemove 40 40 sleep 0.05 key 3");
  const DesktopResult r = runDesktop(scene, volume, options, {&tap});
  ASSERT_TRUE(r.opened) << r.error;
  ASSERT_EQ(tap.tapExit, 0) << "xdotool failed";
  EXPECT_EQ(tap.compositing, Compositing::Maximum) << "the tap of '3' was lost";
}

TEST(DesktopNoDisplay, ANonexistentDisplayIsAnErrorValueNotACrash) {
  ScopedEnv env("DISPLAY", ":987");  // no server there (the private Xvfb numbers are 100–499)
  ASSERT_FALSE(std::filesystem::exists("/tmp/.X11-unix/X987")) << "an X server runs on :987";
  const Scene scene = smallSphereScene();
  auto volume = std::make_shared<const Volume>(makeBuiltinVolume("sphere", glm::ivec3(32)));
  DesktopOptions options;
  options.frames = 5;
  options.windowSize = glm::ivec2(320, 240);
  options.animate = false;
  const DesktopResult r = runDesktop(scene, volume, options);
  EXPECT_FALSE(r.opened);
  EXPECT_EQ(r.framesRendered, 0);
  EXPECT_NE(r.error.find("display"), std::string::npos) << r.error;
  std::cout << "DISPLAY=:987: " << r.error << "\n";
}

}  // namespace
}  // namespace vvrt::engine
