// ctest-labels: ui gl window
// The `vvrt` command line's window, run in-process as a user runs it: with the panels under a
// private Xvfb when DISPLAY is unset (`--frames 5 --screenshot` runs, exits cleanly and the
// screenshot shows the panels), and without any display (the fallback PNG).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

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

// --orbit and --stats (docs/cli.md): a record per frame; while orbiting with a budget nothing can
// meet the frames are reduced, and without motion they are all full quality.
TEST_F(UiWindow, OrbitAndStatsRecordEveryFrameAndTheFrameBudgetReducesWhileMoving) {
  const fs::path moving = outputDir() / "frames_orbit.json", still = outputDir() / "frames_still.json";
  fs::remove(moving);
  fs::remove(still);
  const std::vector<std::string> base = {"--volume",      "builtin:sphere", "--dims",  "24,24,24", "--tf",
                                         "preset:sphere", "--window",       "320x240", "--no-ui"};
  auto with = [&](std::vector<std::string> more) {
    std::vector<std::string> args = base;
    args.insert(args.end(), more.begin(), more.end());
    return args;
  };
  ASSERT_EQ(run(with({"--frames", "12", "--orbit", "3", "--frame-budget", "0.5", "--stats", moving.string()})), 0);
  ASSERT_EQ(run(with({"--frames", "6", "--stats", still.string()})), 0);
  const nlohmann::json m = nlohmann::json::parse(std::ifstream(moving)),
                       s = nlohmann::json::parse(std::ifstream(still));
  ASSERT_EQ(m["frames"].size(), 12u);
  ASSERT_EQ(s["frames"].size(), 6u);
  EXPECT_EQ(m["frame_budget_ms"], 0.5);
  int reduced = 0, timed = 0;
  for (const nlohmann::json& f : m["frames"]) {
    EXPECT_GT(f["wall_ms"].get<double>(), 0.0);
    EXPECT_GE(f["wall_ms"].get<double>(), f["work_ms"].get<double>());
    if (f["frame"].get<int>() > 0) {
      EXPECT_TRUE(f["moved"].get<bool>()) << f.dump();
    }
    reduced += f["render_scale"].get<double>() < 1.0 || f["step_factor"].get<double>() > 1.0 ? 1 : 0;
    if (!f["gpu_ms"].is_null()) {
      ++timed;
      EXPECT_GT(f["gpu_ms"]["volume"].get<double>(), 0.0) << f.dump();
      EXPECT_GT(f["gpu_ms"]["total"].get<double>(), 0.0) << f.dump();
    }
  }
  EXPECT_GT(reduced, 6) << m.dump(1);
  if (m["gpu_timer"].get<bool>()) {
    EXPECT_GT(timed, 6) << "GPU times came back for few frames";
  }
  for (const nlohmann::json& f : s["frames"]) {
    EXPECT_EQ(f["quality"], "full") << f.dump();
    EXPECT_EQ(f["render_scale"], 1.0);
    EXPECT_EQ(f["step_factor"], 1.0);
  }
}

// --near in the live window as on the command line (docs/cli.md): the contract's near cut at N
// along the view axis in place of the view's near plane. From 1.5 in front of the sphere's
// centre, --near 1.5 cuts its front half away (the window shows the section); --near 0 starts the
// rays at the eye, which from outside the box is the picture the near plane gives.
TEST_F(UiWindow, NearCutsTheLiveViewAsOnTheCommandLine) {
  auto shot = [&](const std::string& name, std::vector<std::string> more) {
    const fs::path png = outputDir() / name;
    fs::remove(png);
    std::vector<std::string> args = {"--volume", "builtin:sphere", "--dims",    "24,24,24", "--tf",  "preset:sphere",
                                     "--window", "160x120",        "--no-ui",   "--frames", "3",     "--frame-budget",
                                     "0",        "--eye",          "0,0,1.5",   "--target", "0,0,0", "--up",
                                     "0,1,0",    "--screenshot",   png.string()};
    args.insert(args.end(), more.begin(), more.end());
    EXPECT_EQ(run(args), 0);
    int w = 0, h = 0;
    return readPngRgb8(png.string(), w, h);
  };
  const std::vector<std::uint8_t> plain = shot("window_near_none.png", {}),
                                  cut = shot("window_near_1.5.png", {"--near", "1.5"}),
                                  atEye = shot("window_near_0.png", {"--near", "0"});
  ASSERT_EQ(plain.size(), std::size_t(160 * 120 * 3));
  ASSERT_EQ(cut.size(), plain.size());
  ASSERT_EQ(atEye.size(), plain.size());
  EXPECT_GT(differingPixels(plain, cut), std::size_t(160 * 120 / 50)) << "the near cut changed too little";
  EXPECT_EQ(differingPixels(plain, atEye), 0u);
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
