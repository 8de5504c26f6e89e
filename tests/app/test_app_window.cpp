// ctest-labels: ui gl window
// The `vvrt` command line's window, run in-process as a user runs it: with the panels under a
// private Xvfb when DISPLAY is unset (`--frames 5 --screenshot` runs, exits cleanly and the
// screenshot shows the panels), and without any display (the fallback PNG).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "vvrt/app/commands/cli.h"
#include "vvrt/raycast/image.h"
#include "vvrt/tests/support/background_pixels.h"
#include "vvrt/tests/support/display_test.h"
#include "vvrt/tests/support/lsan_mesa.h"
#include "vvrt/tests/support/scoped_env.h"
#include "vvrt/tests/support/test_output.h"

namespace vvrt::cli {
namespace {

namespace fs = std::filesystem;
using test::ScopedEnv;

fs::path outputDir() { return test::outputDir("app"); }

// Pixels that differ between two frames of the same size.
std::size_t differingPixels(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  std::size_t n = 0;
  for (std::size_t i = 0; i + 2 < std::min(a.size(), b.size()); i += 3) {
    n += a[i] != b[i] || a[i + 1] != b[i + 1] || a[i + 2] != b[i + 2] ? 1u : 0u;
  }
  return n;
}

using test::nonBackgroundPixels;

class UiWindow : public test::DisplayTest {};

TEST_F(UiWindow, VvrtWithTheUiRunsFiveFramesAndExitsCleanly) {
  const fs::path png = outputDir() / "window_ui.png";
  fs::remove(png);
  const int code = run({"--volume", "builtin:sphere", "--dims", "24,24,24", "--tf", "preset:sphere", "--frames", "5",
                        "--window", "1280x800", "--screenshot", png.string()});
  ASSERT_EQ(code, 0);
  ASSERT_TRUE(fs::exists(png));
  int w = 0, h = 0;
  const std::vector<std::uint8_t> rgb = readPngRgb8(png.string(), w, h);
  EXPECT_EQ(w, 1280);
  EXPECT_EQ(h, 800);

  // --no-ui: the bare scene; the panels cover a good part of the window.
  const fs::path bare = outputDir() / "window_no_ui.png";
  ASSERT_EQ(run({"--volume", "builtin:sphere", "--dims", "24,24,24", "--tf", "preset:sphere", "--frames", "5",
                 "--window", "1280x800", "--no-ui", "--screenshot", bare.string()}),
            0);
  int w2 = 0, h2 = 0;
  const std::vector<std::uint8_t> plain = readPngRgb8(bare.string(), w2, h2);
  ASSERT_EQ(plain.size(), rgb.size());
  EXPECT_GT(differingPixels(rgb, plain), std::size_t(w * h) / 3) << png << " vs " << bare;
}

// No fixture: this one wants no display at all, not a private one.
TEST(DesktopCli, WithoutADisplayTheCommandLineWritesTheFallbackPng) {
  ScopedEnv noDisplay("DISPLAY", nullptr);
  ScopedEnv noWayland("WAYLAND_DISPLAY", nullptr);
  const fs::path png = outputDir() / "cli_no_display.png";
  fs::remove(png);
  const int code =
      run({"--frames", "3", "--window", "200x150", "--volume", "builtin:sphere", "--no-display-out", png.string()});
  EXPECT_EQ(code, 0);
  ASSERT_TRUE(fs::exists(png)) << "no PNG at " << png;
  int w = 0, h = 0;
  const std::vector<std::uint8_t> rgb = readPngRgb8(png.string(), w, h);
  EXPECT_EQ(w, 200);
  EXPECT_EQ(h, 150);
  EXPECT_GT(nonBackgroundPixels(rgb), std::size_t(w * h) / 50);
  fs::remove(png);
}

}  // namespace
}  // namespace vvrt::cli
