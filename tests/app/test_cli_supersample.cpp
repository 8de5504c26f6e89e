// ctest-labels: unit
// `--supersample K` on the command line (docs/cli.md): `vvrt trace` writes K² rays per pixel, each
// naming its sub-ray and the image point it passes, and each pixel's colour as their mean; `vvrt
// render` averages K×K rays per pixel; K = 1 changes nothing; K out of range, or a screen of more
// than 4096 rays, is a usage error (exit 2) naming the flag. Run in-process (vvrt::cli::run).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "vvrt/raycast/image.h"
#include "vvrt/tests/app/cli_capture.h"
#include "vvrt/tests/support/lsan_mesa.h"
#include "vvrt/tests/support/test_volumes.h"

namespace vvrt {
namespace {

using nlohmann::json;

json readJson(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  return json::parse(in);
}

std::string fileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(CliSupersample, TraceWritesEveryPixelsRaysAndTheirMean) {
  test::ScratchDir dir;
  const std::vector<std::string> args = {
      "trace",         "--volume", "builtin:sphere", "--dims",          "16,16,16", "--virtual-screen", "3x2",
      "--supersample", "2",        "--out",          dir.file("t.json")};
  const test::CliResult r = test::runCli(args);
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = readJson(dir.file("t.json"));
  EXPECT_EQ(j["supersample"], 2);
  ASSERT_EQ(j["rays"].size(), 24u);
  ASSERT_EQ(j["pixels"].size(), 6u);
  for (std::size_t p = 0; p < 6; ++p) {
    const int px = int(p % 3), py = int(p / 3);
    EXPECT_EQ(j["pixels"][p]["pixel"], json::array({px, py}));
    double mean[3] = {0, 0, 0};
    for (int sub = 0; sub < 4; ++sub) {
      const json& ray = j["rays"][p * 4 + std::size_t(sub)];
      EXPECT_EQ(ray["pixel"], json::array({px, py}));
      EXPECT_EQ(ray["sub"], sub);
      EXPECT_FLOAT_EQ(ray["through"][0].get<float>(), float(px) + (float(sub % 2) + 0.5f) / 2.0f);
      EXPECT_FLOAT_EQ(ray["through"][1].get<float>(), float(py) + (float(sub / 2) + 0.5f) / 2.0f);
      for (int c = 0; c < 3; ++c) mean[c] += ray["color"][c].get<double>() / 4.0;
    }
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(j["pixels"][p]["color"][c].get<double>(), mean[c], 1e-6) << p;
  }
}

TEST(CliSupersample, OneRayPerPixelWritesWhatItAlwaysDid) {
  test::ScratchDir dir;
  for (const bool flag : {false, true}) {
    std::vector<std::string> args = {"trace",  "--volume", "builtin:sphere",
                                     "--dims", "12,12,12", "--virtual-screen",
                                     "2x2",    "--out",    dir.file(flag ? "one.json" : "none.json")};
    if (flag) args.insert(args.end(), {"--supersample", "1"});
    ASSERT_EQ(test::runCli(args).code, 0);
  }
  EXPECT_EQ(fileBytes(dir.file("one.json")), fileBytes(dir.file("none.json")));
  EXPECT_FALSE(readJson(dir.file("one.json")).contains("pixels"));
  for (const bool flag : {false, true}) {
    std::vector<std::string> args = {
        "render", "--volume", "builtin:sphere", "--size", "24x16", "--out", dir.file(flag ? "one.png" : "none.png")};
    if (flag) args.insert(args.end(), {"--supersample", "1"});
    ASSERT_EQ(test::runCli(args).code, 0);
  }
  EXPECT_EQ(fileBytes(dir.file("one.png")), fileBytes(dir.file("none.png")));
}

TEST(CliSupersample, RenderAveragesKByKRaysPerPixel) {
  test::ScratchDir dir;
  const std::vector<std::string> base = {"render", "--volume", "builtin:sphere", "--dims", "24,24,24", "--size"};
  std::vector<std::string> fine = base, coarse = base;
  fine.insert(fine.end(), {"64x64", "--out", dir.file("fine.png")});
  coarse.insert(coarse.end(),
                {"32x32", "--supersample", "2", "--out", dir.file("ss.png"), "--stats", dir.file("s.json")});
  ASSERT_EQ(test::runCli(fine).code, 0);
  ASSERT_EQ(test::runCli(coarse).code, 0);
  EXPECT_EQ(readJson(dir.file("s.json"))["rays"], 32 * 32 * 4);
  // The 2×2 rays of each 32×32 pixel are the centre rays of a 64×64 image's 2×2 block: the
  // super-sampled pixel is their mean, up to the 8-bit rounding of the fine image.
  int w = 0, h = 0, fw = 0, fh = 0;
  const std::vector<std::uint8_t> ss = readPngRgb8(dir.file("ss.png"), w, h);
  const std::vector<std::uint8_t> f = readPngRgb8(dir.file("fine.png"), fw, fh);
  ASSERT_EQ(w, 32);
  ASSERT_EQ(fw, 64);
  // Where a fine pixel clamps (the lit sphere's highlight goes past 1) the mean of clamped values
  // is not the clamped mean (§3 averages before clamping): those channels are left out.
  int worst = 0, compared = 0;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x)
      for (int c = 0; c < 3; ++c) {
        double sum = 0;
        bool clamped = false;
        for (int dy = 0; dy < 2; ++dy)
          for (int dx = 0; dx < 2; ++dx) {
            const int v = f[std::size_t(3 * ((2 * y + dy) * 64 + 2 * x + dx) + c)];
            sum += v;
            clamped = clamped || v == 255;
          }
        if (clamped) continue;
        ++compared;
        worst = std::max(worst, int(std::lround(std::abs(sum / 4.0 - ss[std::size_t(3 * (y * 32 + x) + c)]))));
      }
  EXPECT_GT(compared, 32 * 32 * 3 * 9 / 10);
  EXPECT_LE(worst, 1);
}

TEST(CliSupersample, OutOfRangeIsAUsageErrorNamingTheFlag) {
  test::ScratchDir dir;
  for (const std::vector<std::string>& extra : {std::vector<std::string>{"--supersample", "0"},
                                                {"--supersample", "4"},
                                                {"--supersample", "x"},
                                                {"--virtual-screen", "40x40", "--supersample", "2"}}) {
    std::vector<std::string> args = {"trace", "--volume", "builtin:sphere", "--out", dir.file("x.json")};
    args.insert(args.end(), extra.begin(), extra.end());
    const test::CliResult r = test::runCli(args);
    EXPECT_EQ(r.code, 2) << extra[1] << ": " << r.err;
    EXPECT_TRUE(r.err.find("supersample") != std::string::npos || r.err.find("--virtual-screen") != std::string::npos)
        << r.err;
  }
}

}  // namespace
}  // namespace vvrt
