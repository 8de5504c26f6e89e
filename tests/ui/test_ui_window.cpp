// ctest-labels: ui gl window
// The desktop window with the panels, under a private Xvfb when DISPLAY is unset: the
// extension in runDesktop shows its panels over the scene (the `vvrt` command line's window is
// tests/app/test_app_window).
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include "vvrt/engine/desktop/desktop_app.h"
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

class UiWindow : public test::DisplayTest {};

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

}  // namespace
}  // namespace vvrt::ui
