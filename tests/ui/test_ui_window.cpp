// ctest-labels: ui gl window
// The desktop window with the panels, under a private Xvfb when DISPLAY is unset: `vvrt
// --frames 5 --screenshot` runs, exits cleanly and the screenshot shows the panels; and the
// extension in runDesktop shows its panels over the scene.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include "commands/cli.h"
#include "desktop/desktop_app.h"
#include "engine/lsan_mesa.h"
#include "support/display_test.h"
#include "ui/desktop_ui_extension.h"
#include "vvrt/raycast/image.h"
#include "vvrt/raycast/procedural.h"

namespace vvrt::ui {
namespace {

namespace fs = std::filesystem;

fs::path outputDir() {
  const fs::path dir = fs::path(VVRT_BINARY_DIR) / "test_output" / "ui";
  fs::create_directories(dir);
  return dir;
}

// Pixels that differ between two frames of the same size.
std::size_t differingPixels(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  std::size_t n = 0;
  for (std::size_t i = 0; i + 2 < std::min(a.size(), b.size()); i += 3) {
    n += a[i] != b[i] || a[i + 1] != b[i + 1] || a[i + 2] != b[i + 2] ? 1u : 0u;
  }
  return n;
}

class UiWindow : public test::DisplayTest {};

TEST_F(UiWindow, VvrtWithTheUiRunsFiveFramesAndExitsCleanly) {
  const fs::path png = outputDir() / "window_ui.png";
  fs::remove(png);
  const int code = cli::run({"--volume", "builtin:sphere", "--dims", "24,24,24", "--tf", "preset:sphere",
                             "--frames", "5", "--window", "1280x800", "--screenshot", png.string()});
  ASSERT_EQ(code, 0);
  ASSERT_TRUE(fs::exists(png));
  int w = 0, h = 0;
  const std::vector<std::uint8_t> rgb = readPngRgb8(png.string(), w, h);
  EXPECT_EQ(w, 1280);
  EXPECT_EQ(h, 800);

  // --no-ui: the bare scene; the panels cover a good part of the window.
  const fs::path bare = outputDir() / "window_no_ui.png";
  ASSERT_EQ(cli::run({"--volume", "builtin:sphere", "--dims", "24,24,24", "--tf", "preset:sphere", "--frames", "5",
                      "--window", "1280x800", "--no-ui", "--screenshot", bare.string()}),
            0);
  int w2 = 0, h2 = 0;
  const std::vector<std::uint8_t> plain = readPngRgb8(bare.string(), w2, h2);
  ASSERT_EQ(plain.size(), rgb.size());
  EXPECT_GT(differingPixels(rgb, plain), std::size_t(w * h) / 3) << png << " vs " << bare;
}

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
