// ctest-labels: unit
// The `vvrt` command line run in-process (vvrt::cli::run): `render` writes the PNG and the stats,
// `trace` writes the virtual screen's rays, and bad flags or files fail with a message that names
// them (docs/cli.md) instead of crashing. Output files go to a scratch folder.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "vvrt/app/commands/cli.h"
#include "vvrt/raycast/image.h"
#include "vvrt/raycast/mesh_asset.h"
#include "vvrt/tests/app/cli_capture.h"
#include "vvrt/tests/support/gltf_files.h"
#include "vvrt/tests/support/gltf_validator.h"
#include "vvrt/tests/support/lsan_mesa.h"
#include "vvrt/tests/support/test_volumes.h"

namespace vvrt {
namespace {

using nlohmann::json;

using test::CliResult;
using test::runCli;

std::string describe(const std::vector<std::string>& args, const CliResult& r) {
  std::string line = "vvrt";
  for (const std::string& a : args) line += " " + a;
  return line + "\n  exit " + std::to_string(r.code) + "\n  stdout: " + r.out + "\n  stderr: " + r.err;
}

json readJson(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  return json::parse(in);
}

TEST(Cli, RenderWritesThePngAndTheStats) {
  test::ScratchDir dir;
  const std::string png = dir.file("X.png"), stats = dir.file("S.json");
  // A red background (the default scene's is not this test's business) marks the empty corner.
  const std::vector<std::string> args = {"render",  "--volume", "builtin:sphere", "--size", "32x32", "--out", png,
                                         "--stats", stats,      "--background",   "1,0,0"};
  const CliResult r = runCli(args);
  ASSERT_EQ(r.code, 0) << describe(args, r);
  int w = 0, h = 0;
  const std::vector<std::uint8_t> rgb = readPngRgb8(png, w, h);
  EXPECT_EQ(w, 32);
  EXPECT_EQ(h, 32);
  ASSERT_EQ(rgb.size(), std::size_t(32 * 32 * 3));
  // The sphere is in the middle of the default view; the corner shows the background.
  const std::size_t centre = std::size_t(3 * (16 * 32 + 16)), corner = 0;
  EXPECT_FALSE(rgb[centre] == 255 && rgb[centre + 1] == 0 && rgb[centre + 2] == 0)
      << "the sphere should cover the centre";
  EXPECT_EQ(rgb[corner], 255);
  EXPECT_EQ(rgb[corner + 1], 0);
  EXPECT_EQ(rgb[corner + 2], 0);

  const json s = readJson(stats);
  for (const char* key : {"render_ms", "rays", "samples", "samples_per_second", "threads", "bytes"}) {
    ASSERT_TRUE(s.contains(key)) << key << " missing from " << s.dump();
    EXPECT_TRUE(s[key].is_number()) << key;
  }
  EXPECT_GE(s["render_ms"].get<double>(), 0.0);
  EXPECT_EQ(s["rays"].get<std::uint64_t>(), 32u * 32u);
  const auto samples = s["samples"].get<std::uint64_t>();
  EXPECT_GT(samples, 32u * 32u);  // most rays cross the 64-voxel box: many samples each
  EXPECT_GE(s["threads"].get<int>(), 1);
  // The volume (64³ uint8 by default) and the image are part of what the render touched.
  EXPECT_GE(s["bytes"].get<std::uint64_t>(), std::uint64_t(64 * 64 * 64) + 32u * 32u * 3u);
  const double ms = s["render_ms"].get<double>(), sps = s["samples_per_second"].get<double>();
  if (ms > 0) {
    EXPECT_NEAR(sps, double(samples) / (ms / 1000.0), 1e-6 * sps);
  }
  EXPECT_GT(sps, 0.0);
}
// --warmup N --frames M: N untimed frames, then M timed ones, each with its wall and CPU time;
// render_ms is their median, and the image is the one a single render gives.
TEST(Cli, RenderWarmupAndFramesTimeWarmFrames) {
  test::ScratchDir dir;
  const std::string cold = dir.file("cold.png"), warm = dir.file("warm.png"), stats = dir.file("warm.json");
  const std::vector<std::string> scene = {"render", "--volume", "builtin:sphere", "--size", "24x24"};
  std::vector<std::string> once = scene, timed = scene;
  once.insert(once.end(), {"--out", cold});
  timed.insert(timed.end(), {"--out", warm, "--stats", stats, "--warmup", "1", "--frames", "3"});
  for (const auto& args : {once, timed}) {
    const CliResult r = runCli(args);
    ASSERT_EQ(r.code, 0) << describe(args, r);
  }
  int w = 0, h = 0, w2 = 0, h2 = 0;
  EXPECT_EQ(readPngRgb8(cold, w, h), readPngRgb8(warm, w2, h2));
  const json s = readJson(stats);
  ASSERT_TRUE(s["frames_ms"].is_array()) << s.dump();
  ASSERT_TRUE(s["frames_cpu_ms"].is_array()) << s.dump();
  ASSERT_EQ(s["frames_ms"].size(), 3u) << "the warm-up frame is not timed";
  ASSERT_EQ(s["frames_cpu_ms"].size(), 3u);
  std::vector<double> frames = s["frames_ms"].get<std::vector<double>>();
  std::sort(frames.begin(), frames.end());
  EXPECT_EQ(s["render_ms"].get<double>(), frames[1]);
  for (double cpu : s["frames_cpu_ms"].get<std::vector<double>>()) EXPECT_GE(cpu, 0.0);
  EXPECT_GE(s["render_cpu_ms"].get<double>(), 0.0);
  EXPECT_GE(s["prepare_ms"].get<double>(), 0.0);

  for (const std::vector<std::string>& extra :
       {std::vector<std::string>{"--warmup", "-1"}, std::vector<std::string>{"--warmup", "1", "--backend", "gl"}}) {
    std::vector<std::string> args = scene;
    args.insert(args.end(), {"--out", dir.file("refused.png")});
    args.insert(args.end(), extra.begin(), extra.end());
    const CliResult r = runCli(args);
    EXPECT_EQ(r.code, 2) << describe(args, r);
    EXPECT_NE(r.err.find("--warmup"), std::string::npos) << describe(args, r);
    EXPECT_FALSE(std::filesystem::exists(dir.file("refused.png"))) << describe(args, r);
  }
}

// The teaching scene without GL (`--view scene --backend cpu`, cpu_scene_view.h): an observer's
// view with the box, the virtual camera, its screen and rays drawn (geometry pixels), its stats,
// more shapes for a larger virtual screen, and stereo refused (one view).
TEST(Cli, RenderTheSceneViewOnTheCpu) {
  test::ScratchDir dir;
  std::size_t shapes[2] = {0, 0};
  for (int screen = 2; screen <= 3; ++screen) {
    const std::string png = dir.file("scene" + std::to_string(screen) + ".png"),
                      stats = dir.file("scene" + std::to_string(screen) + ".json");
    // The virtual screen's size comes from a scene file (render has no flag for it).
    const std::string sceneFile = dir.file("scene" + std::to_string(screen) + "_in.json");
    const std::string n = std::to_string(screen);
    std::ofstream(sceneFile) << R"({"version": 1, "volume": {"source": "builtin:sphere", "dims": [24, 24, 24]},)"
                             << R"( "virtual_screen": {"width": )" << n << R"(, "height": )" << n << "}}";
    const std::vector<std::string> args = {"render", "--scene", sceneFile, "--view", "scene",   "--backend", "cpu",
                                           "--size", "48x40",   "--out",   png,      "--stats", stats};
    const CliResult r = runCli(args);
    ASSERT_EQ(r.code, 0) << describe(args, r);
    EXPECT_NE(r.out.find("scene view, cpu"), std::string::npos) << r.out;
    int w = 0, h = 0;
    const std::vector<std::uint8_t> rgb = readPngRgb8(png, w, h);
    EXPECT_EQ(w, 48);
    EXPECT_EQ(h, 40);
    std::size_t unlikeCorner = 0;
    for (std::size_t i = 0; i < rgb.size(); i += 3)
      unlikeCorner += (rgb[i] != rgb[0] || rgb[i + 1] != rgb[1] || rgb[i + 2] != rgb[2]) ? 1 : 0;
    EXPECT_GT(unlikeCorner, std::size_t(48 * 40 / 20)) << "the scene should cover part of the image";
    const json s = readJson(stats);
    EXPECT_EQ(s["backend"], "cpu");
    EXPECT_EQ(s["view"], "scene");
    for (const char* key : {"render_ms", "shapes", "bvh_ms", "geometry_pixels"}) {
      ASSERT_TRUE(s.contains(key) && s[key].is_number()) << key << " missing from " << s.dump();
    }
    EXPECT_GT(s["geometry_pixels"].get<std::uint64_t>(), 0u);
    EXPECT_LE(s["geometry_pixels"].get<std::uint64_t>(), 48u * 40u);
    shapes[screen - 2] = s["shapes"].get<std::size_t>();
  }
  EXPECT_GT(shapes[1], shapes[0]) << "a 3x3 screen has more pixels and rays than a 2x2";
  const std::vector<std::string> stereo = {
      "render", "--view", "scene", "--backend",           "cpu", "--stereo", "sbs", "--volume", "builtin:sphere",
      "--size", "16x16",  "--out", dir.file("stereo.png")};
  const CliResult r = runCli(stereo);
  EXPECT_EQ(r.code, 2) << describe(stereo, r);
  EXPECT_NE(r.err.find("--stereo"), std::string::npos) << r.err;
}

// The sweep on both backends: one row per configuration, the GL rows timed and measured against
// the same CPU reference (an 8-bit image of the same model: a small error, like the CPU's).
TEST(Cli, BenchSweepsOnTheCpuAndOnGl) {
  test::ScratchDir dir;
  for (const std::string backend : {"cpu", "gl"}) {
    const std::string csv = dir.file(backend + ".csv");
    const std::vector<std::string> args = {
        "bench", "--volume",  "builtin:sphere", "--sizes", "16x16", "--steps",
        "1,2",   "--cutoffs", "0.99",           "--runs",  "1",     "--warmup",
        "0",     "--backend", backend,          "--csv",   csv,     "--reference-step",
        "0.25"};
    const CliResult r = runCli(args);
    ASSERT_EQ(r.code, 0) << describe(args, r);
    std::ifstream in(csv);
    std::string line;
    std::vector<std::string> lines;
    while (std::getline(in, line)) lines.push_back(line);
    ASSERT_EQ(lines.size(), 4u) << backend << ": a header and three rows (steps 1 and 2, the cutoff)";
    EXPECT_EQ(lines[0].rfind("size,step,ert,cutoff,median_ms,min_ms,", 0), 0u);
    for (std::size_t i = 1; i < lines.size(); ++i) {
      std::vector<std::string> cells;
      std::stringstream ss(lines[i]);
      std::string cell;
      while (std::getline(ss, cell, ',')) cells.push_back(cell);
      ASSERT_EQ(cells.size(), 13u) << lines[i];
      EXPECT_EQ(cells[0], "16x16");
      EXPECT_GT(std::stod(cells[4]), 0.0) << "median_ms: " << lines[i];
      EXPECT_LE(std::stod(cells[5]), std::stod(cells[4])) << "min_ms <= median_ms: " << lines[i];
      const double rmse = std::stod(cells[8]);
      EXPECT_GE(rmse, 0.0);
      EXPECT_LT(rmse, 0.05) << backend << ": " << lines[i];
      // The tracer counts its samples; the GL path counts none.
      if (backend == "cpu") {
        EXPECT_GT(std::stoull(cells[6]), 0u) << lines[i];
      } else {
        EXPECT_EQ(cells[6], "0") << lines[i];
      }
    }
  }
}

TEST(Cli, RenderSaveSceneReproducesTheImage) {
  // docs/scene-format.md: the scene `--save-scene` writes renders the same image.
  test::ScratchDir dir;
  const std::vector<std::string> first = {"render",
                                          "--volume",
                                          "builtin:sphere",
                                          "--dims",
                                          "16,16,16",
                                          "--size",
                                          "12x9",
                                          "--compositing",
                                          "maximum",
                                          "--step",
                                          "0.6",
                                          "--eye",
                                          "0.3,1.2,1.7",
                                          "--out",
                                          dir.file("a.png"),
                                          "--save-scene",
                                          dir.file("scene.json")};
  const CliResult a = runCli(first);
  ASSERT_EQ(a.code, 0) << describe(first, a);
  const std::vector<std::string> second = {"render", "--scene", dir.file("scene.json"), "--out", dir.file("b.png")};
  const CliResult b = runCli(second);
  ASSERT_EQ(b.code, 0) << describe(second, b);
  int w1 = 0, h1 = 0, w2 = 0, h2 = 0;
  EXPECT_EQ(readPngRgb8(dir.file("a.png"), w1, h1), readPngRgb8(dir.file("b.png"), w2, h2));
  EXPECT_EQ(w1, 12);
  EXPECT_EQ(h2, 9);
}

TEST(Cli, BadFlagsAndFilesFailWithAMessageNamingThem) {
  test::ScratchDir dir;
  const std::string png = dir.file("never.png");
  const std::string missingVolume = dir.file("no_such_volume_8x8x8.raw");
  const std::string missingScene = dir.file("no_such_scene.json");
  struct Case {
    std::vector<std::string> flags;
    std::string mentions;
  };
  const std::vector<Case> cases = {
      {{"--compositing", "foo"}, "--compositing"},
      {{"--step", "-1"}, "--step"},
      {{"--step", "0"}, "--step"},
      {{"--step", "abc"}, "--step"},
      {{"--size", "0x5"}, "--size"},
      {{"--size", "32"}, "--size"},
      {{"--eye", "1,2"}, "--eye"},
      {{"--eye", "1,2,x"}, "--eye"},
      {{"--ert", "maybe"}, "--ert"},
      {{"--cutoff", "1.5"}, "--cutoff"},
      {{"--iso", "-0.5"}, "--iso"},
      {{"--fov", "0"}, "--fov"},
      {{"--background", "1,1"}, "--background"},
      {{"--dims", "0,8,8"}, "--dims"},
      {{"--tf", "preset:nope"}, "nope"},
      {{"--tf", dir.file("missing_tf.json")}, "missing_tf.json"},
      {{"--threads", "-2"}, "--threads"},
      {{"--bogus", "1"}, "--bogus"},
      {{"--volume", missingVolume}, missingVolume},
      {{"--scene", missingScene}, missingScene},
  };
  for (const Case& c : cases) {
    // The base command, less any flag the case gives itself (CLI11 rejects a repeated flag).
    std::vector<std::string> args = {"render"};
    const std::vector<std::pair<std::string, std::string>> base = {
        {"--volume", "builtin:sphere"}, {"--dims", "8,8,8"}, {"--size", "4x4"}, {"--out", png}};
    for (const auto& [flag, value] : base) {
      if (std::find(c.flags.begin(), c.flags.end(), flag) != c.flags.end()) continue;
      args.push_back(flag);
      args.push_back(value);
    }
    args.insert(args.end(), c.flags.begin(), c.flags.end());
    const CliResult r = runCli(args);
    EXPECT_NE(r.code, 0) << describe(args, r);
    EXPECT_NE(r.err.find(c.mentions), std::string::npos) << "the message should name " << c.mentions << "\n"
                                                         << describe(args, r);
    EXPECT_FALSE(std::filesystem::exists(png)) << describe(args, r);
    std::filesystem::remove(png);
  }
}

TEST(Cli, ExitCodesFollowTheDocs) {
  // docs/cli.md: 1 for bad input (a file or value), 2 for bad usage.
  test::ScratchDir dir;
  const std::vector<std::string> missing = {"render", "--volume", dir.file("none.raw"), "--out", dir.file("x.png")};
  const CliResult bad = runCli(missing);
  EXPECT_EQ(bad.code, 1) << describe(missing, bad);
  const std::vector<std::string> unknownFlag = {"render", "--bogus", "--out", dir.file("x.png")};
  const CliResult usage = runCli(unknownFlag);
  EXPECT_EQ(usage.code, 2) << describe(unknownFlag, usage);
  // (`vvrt` alone opens the desktop window: docs/cli.md.) An unknown subcommand is bad usage.
  const std::vector<std::string> unknownCommand = {"bogus-command"};
  const CliResult noCommand = runCli(unknownCommand);
  EXPECT_EQ(noCommand.code, 2) << describe(unknownCommand, noCommand);
}

TEST(Cli, FrameBudgetFlagsOutOfRangeAreUsageErrors) {
  // Checked before the window opens (so this runs without a display), and nothing is written.
  test::ScratchDir dir;
  const std::string stats = dir.file("frames.json");
  const std::vector<std::vector<std::string>> cases = {
      {"--orbit", "nan"},
      {"--orbit", "200"},
      {"--frame-budget", "-1"},
      {"--frame-budget", "inf"},
      {"--frame-budget", "abc"},
      {"--stats", dir.file("no_such_dir/x.json")},
      {"--stats", stats, "--screenshot", stats},
  };
  for (const std::vector<std::string>& c : cases) {
    std::vector<std::string> args = {"--volume", "builtin:sphere", "--dims", "8,8,8", "--frames", "1"};
    args.insert(args.end(), c.begin(), c.end());
    const CliResult r = runCli(args);
    EXPECT_EQ(r.code, c[0] == "--stats" && c.size() == 2 ? 1 : 2) << describe(args, r);
    EXPECT_NE(r.err.find(c[0] == "--stats" && c.size() > 2 ? "--screenshot" : c[0]), std::string::npos)
        << describe(args, r);
    EXPECT_FALSE(std::filesystem::exists(stats)) << describe(args, r);
  }
}

TEST(Cli, TraceWritesOnePixelsRay) {
  test::ScratchDir dir;
  const std::string out = dir.file("T.json");
  const std::vector<std::string> args = {
      "trace", "--volume", "builtin:sphere", "--virtual-screen", "3x2", "--pixel", "1,1", "--out", out};
  const CliResult r = runCli(args);
  ASSERT_EQ(r.code, 0) << describe(args, r);
  const json j = readJson(out);
  EXPECT_EQ(j["screen"]["width"], 3);
  EXPECT_EQ(j["screen"]["height"], 2);
  ASSERT_TRUE(j["rays"].is_array());
  ASSERT_EQ(j["rays"].size(), 1u);
  const json& ray = j["rays"][0];
  EXPECT_EQ(ray["pixel"], json::array({1, 1}));
  EXPECT_TRUE(ray["hit"].get<bool>());
  ASSERT_TRUE(ray["samples"].is_array());
  ASSERT_FALSE(ray["samples"].empty());
  EXPECT_EQ(int(ray["samples"].size()), ray["segments"].get<int>());
  double previousT = -1;
  for (const json& s : ray["samples"]) {
    for (const char* key : {"k", "t", "position", "voxel", "length", "density", "tf", "shaded", "alpha", "C", "A"}) {
      ASSERT_TRUE(s.contains(key)) << key;
    }
    EXPECT_GT(s["t"].get<double>(), previousT);
    previousT = s["t"].get<double>();
  }
  // The table ends in the ray's colour, and rgb8 is its 8-bit form.
  EXPECT_EQ(ray["samples"].back()["A"], ray["A"]);
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(ray["rgb8"][c].get<int>(), int(toByte(ray["color"][c].get<float>())));
  }
}

TEST(Cli, TraceWritesTheWholeScreenInRowOrder) {
  test::ScratchDir dir;
  const std::vector<std::string> args = {"trace",  "--volume", "builtin:sphere",
                                         "--dims", "12,12,12", "--virtual-screen",
                                         "3x2",    "--out",    dir.file("all.json")};
  const CliResult r = runCli(args);
  ASSERT_EQ(r.code, 0) << describe(args, r);
  const json j = readJson(dir.file("all.json"));
  ASSERT_EQ(j["rays"].size(), 6u);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(j["rays"][std::size_t(i)]["pixel"], json::array({i % 3, i / 3})) << i;
  }
  // Standard output when --out is '-'.
  const std::vector<std::string> toStdout = {
      "trace", "--volume", "builtin:sphere", "--dims", "12,12,12", "--virtual-screen", "2x1", "--out", "-"};
  const CliResult s = runCli(toStdout);
  ASSERT_EQ(s.code, 0) << describe(toStdout, s);
  EXPECT_EQ(json::parse(s.out)["rays"].size(), 2u);
}

TEST(Cli, TraceRejectsPixelsOffTheScreen) {
  test::ScratchDir dir;
  const std::string out = dir.file("T.json");
  for (const std::vector<std::string>& extra :
       {std::vector<std::string>{"--pixel", "5,5"}, std::vector<std::string>{"--pixel", "3,0"},
        std::vector<std::string>{"--pixel", "-1,0"}, std::vector<std::string>{"--pixel", "1"},
        std::vector<std::string>{"--pixel", "1,1,1"}}) {
    std::vector<std::string> args = {
        "trace", "--volume", "builtin:sphere", "--dims", "8,8,8", "--virtual-screen", "3x2", "--out", out};
    args.insert(args.end(), extra.begin(), extra.end());
    const CliResult r = runCli(args);
    EXPECT_NE(r.code, 0) << describe(args, r);
    EXPECT_NE(r.err.find("--pixel"), std::string::npos) << describe(args, r);
    EXPECT_FALSE(std::filesystem::exists(out)) << describe(args, r);
  }
  for (const char* screen : {"0x2", "65x1", "3"}) {
    const std::vector<std::string> args = {
        "trace", "--volume", "builtin:sphere", "--dims", "8,8,8", "--virtual-screen", screen, "--out", out};
    const CliResult r = runCli(args);
    EXPECT_NE(r.code, 0) << describe(args, r);
    EXPECT_FALSE(r.err.empty()) << describe(args, r);
    EXPECT_FALSE(std::filesystem::exists(out)) << describe(args, r);
  }
}

// Clipping and the near cut on the command line (docs/cli.md): `--clip-plane` (repeatable),
// `--clip-box` and `--near` change the image on both backends, are saved by `--save-scene`, and
// the saved scene renders the same image; `vvrt trace` shows the clipped interval.
TEST(Cli, ClipFlagsCutTheImageAndAreSaved) {
  test::ScratchDir dir;
  const std::vector<std::string> base = {"render",   "--volume", "builtin:sphere", "--dims",
                                         "16,16,16", "--size",   "16x16"};
  const auto run = [&](std::vector<std::string> extra, const std::string& png) {
    std::vector<std::string> args = base;
    args.insert(args.end(), extra.begin(), extra.end());
    args.insert(args.end(), {"--out", dir.file(png)});
    const CliResult r = runCli(args);
    EXPECT_EQ(r.code, 0) << describe(args, r);
    int w = 0, h = 0;
    return readPngRgb8(dir.file(png), w, h);
  };
  const auto plain = run({}, "plain.png");
  const std::vector<std::string> clip = {"--clip-plane", "1,0,0,0",    "--clip-plane",
                                         "0,1,0.5,0.1",  "--clip-box", "-0.4,-0.4,-0.4,0.4,0.4,0.3"};
  std::vector<std::string> saving = clip;
  saving.insert(saving.end(), {"--save-scene", dir.file("clipped.json")});
  const auto clipped = run(saving, "clipped.png");
  EXPECT_NE(plain, clipped);
  const json scene = readJson(dir.file("clipped.json"));
  ASSERT_TRUE(scene.contains("clip")) << scene.dump();
  EXPECT_EQ(scene["clip"]["planes"].size(), 2u);
  EXPECT_EQ(scene["clip"]["box"]["max"], json::array({0.4f, 0.4f, 0.3f}));
  const std::vector<std::string> again = {"render", "--scene", dir.file("clipped.json"), "--out",
                                          dir.file("again.png")};
  ASSERT_EQ(runCli(again).code, 0);
  int w = 0, h = 0;
  EXPECT_EQ(readPngRgb8(dir.file("again.png"), w, h), clipped);
  // 'none' removes the scene's clipping again.
  const std::vector<std::string> removed = {"render",       "--scene", dir.file("clipped.json"),
                                            "--clip-plane", "none",    "--clip-box",
                                            "none",         "--out",   dir.file("removed.png")};
  ASSERT_EQ(runCli(removed).code, 0);
  EXPECT_EQ(readPngRgb8(dir.file("removed.png"), w, h), plain);
  // The GL backend takes the same flags (its agreement is the golden tests').
  std::vector<std::string> gl = clip;
  gl.insert(gl.end(), {"--backend", "gl"});
  EXPECT_NE(run(gl, "gl.png"), run({"--backend", "gl"}, "gl-plain.png"));
  // A near cut from inside the sphere changes the image too.
  EXPECT_NE(run({"--eye", "0.05,0.02,0.2", "--target", "0,0,-1", "--near", "0.2"}, "near.png"),
            run({"--eye", "0.05,0.02,0.2", "--target", "0,0,-1"}, "inside.png"));
}

// `--mesh FILE` (repeatable, docs/cli.md): the mesh shows on both backends (their agreement is
// tests/engine/test_golden_mesh.cpp's), --stats counts it, --save-scene keeps it, and a bad file
// is an error naming it (exit 1).
TEST(Cli, MeshFlagsDrawTheMeshOnBothBackendsAndAreSaved) {
  test::ScratchDir dir;
  test::GltfFile file;
  test::GltfPrimitive box = test::flatBox(glm::vec3(-0.2f, -0.2f, 0.3f), glm::vec3(0.2f, 0.2f, 0.5f));
  box.baseColour = glm::vec4(0.9f, 0.2f, 0.1f, 1.0f);
  file.meshes.push_back({box});
  file.nodes.push_back(test::GltfNode{0, {}, {}, {}, {}, {}});
  const std::string glb = dir.file("box.glb");
  file.writeGlb(glb);
  const std::vector<std::string> base = {"render", "--volume", "builtin:sphere", "--dims", "16,16,16",
                                         "--size", "32x32",    "--eye",          "0,0,2",  "--fov",
                                         "40",     "--target", "0,0,0",          "--up",   "0,1,0"};
  const auto run = [&](std::vector<std::string> extra, const std::string& png) {
    std::vector<std::string> args = base;
    args.insert(args.end(), extra.begin(), extra.end());
    args.insert(args.end(), {"--out", dir.file(png)});
    const CliResult r = runCli(args);
    EXPECT_EQ(r.code, 0) << describe(args, r);
    int w = 0, h = 0;
    return readPngRgb8(dir.file(png), w, h);
  };
  const auto plain = run({}, "plain.png");
  const auto cpu = run({"--mesh", glb, "--stats", dir.file("s.json"), "--save-scene", dir.file("m.json")}, "cpu.png");
  const auto gl = run({"--mesh", glb, "--backend", "gl"}, "gl.png");
  ASSERT_EQ(cpu.size(), plain.size());
  ASSERT_EQ(gl.size(), cpu.size());
  // The box covers the middle of the image: red there on both backends.
  const std::size_t middle = (16 * 32 + 16) * 3;
  EXPECT_GT(int(cpu[middle]), 2 * int(cpu[middle + 1])) << "the box is red";
  EXPECT_NE(cpu, plain);
  std::size_t close = 0;
  for (std::size_t i = 0; i < cpu.size(); ++i) close += std::abs(int(cpu[i]) - int(gl[i])) <= 2 ? 1 : 0;
  EXPECT_GE(double(close) / double(cpu.size()), 0.98);
  const json stats = readJson(dir.file("s.json"));
  ASSERT_TRUE(stats.contains("meshes")) << stats.dump();
  EXPECT_EQ(stats["meshes"]["triangles"], 12);
  EXPECT_GT(stats["meshes"]["pixels_hit"].get<int>(), 50);
  const json scene = readJson(dir.file("m.json"));
  ASSERT_EQ(scene["meshes"].size(), 1u) << scene.dump();
  ASSERT_EQ(runCli({"render", "--scene", dir.file("m.json"), "--out", dir.file("again.png")}).code, 0);
  int w = 0, h = 0;
  EXPECT_EQ(readPngRgb8(dir.file("again.png"), w, h), cpu);
  // Bad files: exit 1 and the file named.
  std::ofstream(dir.file("bad.gltf")) << "{\"asset\": {\"version\": \"2.0\"}}";
  for (const std::string& bad : {dir.file("bad.gltf"), dir.file("missing.glb")}) {
    std::vector<std::string> args = base;
    args.insert(args.end(), {"--mesh", bad, "--out", dir.file("bad.png")});
    const CliResult r = runCli(args);
    EXPECT_EQ(r.code, 1) << describe(args, r);
    EXPECT_NE(r.err.find(bad), std::string::npos) << r.err;
  }
}

// `vvrt export --gltf`: the teaching scene with a mesh as a .glb the Khronos validator passes
// (no errors, no warnings), instanced and baked; both read back through our loader to the same
// triangles, the mesh's among them; bad flags exit 2 naming the flag.
TEST(Cli, ExportWritesAValidGltfOfTheTeachingScene) {
  test::ScratchDir dir;
  test::GltfFile file;
  test::GltfPrimitive box = test::flatBox(glm::vec3(-0.2f, -0.2f, 0.3f), glm::vec3(0.2f, 0.2f, 0.5f));
  box.baseColour = glm::vec4(0.9f, 0.2f, 0.1f, 1.0f);
  file.meshes.push_back({box});
  file.nodes.push_back(test::GltfNode{0, {}, {}, {}, {}, {}});
  const std::string mesh = dir.file("box.glb");
  file.writeGlb(mesh);
  const std::vector<std::string> base = {"export",           "--volume", "builtin:sphere", "--dims", "16,16,16",
                                         "--virtual-screen", "3x3",      "--mesh",         mesh};
  std::size_t triangles[2] = {0, 0};
  for (const bool instancing : {true, false}) {
    const std::string out = dir.file(instancing ? "scene.glb" : "baked.glb");
    std::vector<std::string> args = base;
    args.insert(args.end(), {"--gltf", out, "--instancing", instancing ? "on" : "off"});
    const CliResult r = runCli(args);
    ASSERT_EQ(r.code, 0) << describe(args, r);
    EXPECT_NE(r.out.find("wrote " + out), std::string::npos) << r.out;
    const MeshAsset back = loadMeshAsset(out);
    triangles[instancing ? 0 : 1] = back.triangleCount();
    bool red = false;  // the mesh's own factor, as its file had it
    for (const MeshPart& p : back.parts) red = red || p.baseColour == box.baseColour;
    EXPECT_TRUE(red) << "the mesh is in the export";
    const test::GltfValidation v = test::validateGltf(out);
    if (!v.ran) {
      std::cout << "[  SKIPPED ] the glTF-Validator part: " << v.report << "\n";
      continue;
    }
    EXPECT_EQ(v.exitCode, 0) << v.report;
    EXPECT_NE(v.report.find(" 0 errors, 0 warnings"), std::string::npos) << v.report;
  }
  EXPECT_GT(triangles[0], 1000u);
  EXPECT_EQ(triangles[0], triangles[1]) << "instanced and baked hold the same triangles";
  for (const std::vector<std::string>& bad : {std::vector<std::string>{"export", "--volume", "builtin:sphere", "--gltf",
                                                                       dir.file("x.glb"), "--instancing", "maybe"},
                                              std::vector<std::string>{"export", "--volume", "builtin:sphere"},
                                              std::vector<std::string>{"export", "--volume", "builtin:sphere", "--gltf",
                                                                       dir.file("x.glb"), "--virtual-screen", "0x3"}}) {
    const CliResult r = runCli(bad);
    EXPECT_EQ(r.code, 2) << describe(bad, r);
    EXPECT_FALSE(std::filesystem::exists(dir.file("x.glb")));
  }
}

TEST(Cli, TraceShowsTheClippedInterval) {
  test::ScratchDir dir;
  const std::string out = dir.file("T.json");
  const std::vector<std::string> args = {
      "trace", "--volume", "builtin:sphere", "--virtual-screen", "1x1",       "--eye", "0,0,2", "--target",
      "0,0,0", "--up",     "0,1,0",          "--clip-plane",     "0,0,1,0.1", "--out", out};
  const CliResult r = runCli(args);
  ASSERT_EQ(r.code, 0) << describe(args, r);
  const json ray = readJson(out)["rays"][0];
  EXPECT_TRUE(ray["clipped"].get<bool>());
  // The box face is at z = 0.5 (t = 1.5); the plane z <= 0.1 starts the march at t = 1.9.
  EXPECT_NEAR(ray["t0"].get<double>(), 1.9, 1e-5);
  EXPECT_NEAR(ray["entry"][2].get<double>(), 0.1, 1e-5);
  ASSERT_FALSE(ray["samples"].empty());
  EXPECT_GT(ray["samples"][0]["t"].get<double>(), 1.9);
}

}  // namespace
}  // namespace vvrt
