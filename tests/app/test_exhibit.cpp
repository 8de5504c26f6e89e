// ctest-labels: exhibit gl window
// `vvrt exhibit` run in-process under a private Xvfb as the technician runs it, with the clock
// driven by the frames (--seconds-per-frame): a broken or missing dataset in the config is logged
// and the others are shown, a config with none left is an error, a broken config names its field,
// and a visitor's session ends by the idle timeout and resets to attract mode on the accelerated
// clock. The screenshots are written to the test output folder for looking at.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "vvrt/raycast/image.h"
#include "vvrt/tests/app/cli_capture.h"
#include "vvrt/tests/support/display_test.h"
#include "vvrt/tests/support/lsan_mesa.h"
#include "vvrt/tests/support/test_output.h"

namespace vvrt::cli {
namespace {

namespace fs = std::filesystem;

fs::path outputDir() { return test::outputDir("app_exhibit"); }

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

// A folder with a small scene that loads, and a config naming it, a scene file that is not there
// and a scene whose volume file is broken.
fs::path makeExhibit(const nlohmann::json& timeouts = {
                         {"idle_seconds", 6}, {"fade_seconds", 1}, {"countdown_seconds", 3}}) {
  const fs::path dir = outputDir() / "exhibit";
  fs::create_directories(dir);
  write(dir / "sphere.json", R"({"version": 1, "volume": {"source": "builtin:sphere", "dims": [24, 24, 24]},
    "transfer_function": {"preset": "sphere"}, "camera": {"eye": [1.5, 1, 1.8], "target": [0, 0, 0], "up": [0, 1, 0]}})");
  write(dir / "broken.raw", "not a volume");
  write(dir / "broken_volume.json", R"({"version": 1, "volume": {"source": "broken.raw"}})");
  const nlohmann::json config = {
      {"strings", std::string(VVRT_SOURCE_DIR) + "/assets/exhibit/strings"},
      {"languages", {"en", "de"}},
      {"timeouts", timeouts},
      {"operator", {{"pin", "2718"}}},
      {"datasets",
       {{{"id", "missing"}, {"scene", "nowhere.json"}, {"title", "brain.title"}},
        {{"id", "sphere"},
         {"scene", "sphere.json"},
         {"title", "bucky.title"},
         {"tour", {{{"seconds", 2}, {"caption", "bucky.tour.look"}}, {{"seconds", 2}, {"cut", "front"}}}}},
        {{"id", "broken"}, {"scene", "broken_volume.json"}, {"title", "gm.title"}}}}};
  write(dir / "exhibit.json", config.dump(1));
  return dir / "exhibit.json";
}

nlohmann::json readJson(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

class ExhibitWindow : public test::DisplayTest {};

TEST_F(ExhibitWindow, ABrokenDatasetIsLoggedAndTheOthersAreShown) {
  const fs::path config = makeExhibit();
  const fs::path png = outputDir() / "exhibit_attract.png", stats = outputDir() / "exhibit_attract.json";
  fs::remove(png);
  const test::CliResult r = test::runCli({"exhibit", config.string(), "--window", "480x270", "--frames", "3",
                                          "--screenshot", png.string(), "--stats", stats.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("dataset 'missing' is left out"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("nowhere.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("dataset 'broken' is left out"), std::string::npos) << r.err;
  const nlohmann::json s = readJson(stats);
  EXPECT_EQ(s["datasets_shown"], 1);
  EXPECT_EQ(s["datasets_left_out"].size(), 2u);
  EXPECT_EQ(s["frames_rendered"], 3);
  EXPECT_EQ(s["mode"], "attract");
  int w = 0, h = 0;
  const std::vector<std::uint8_t> rgb = readPngRgb8(png.string(), w, h);
  EXPECT_EQ(w, 480);
  EXPECT_EQ(h, 270);
  // The caption's white text is on the picture.
  std::size_t white = 0;
  for (std::size_t i = 0; i + 2 < rgb.size(); i += 3) white += rgb[i] > 230 && rgb[i + 1] > 230 && rgb[i + 2] > 230;
  EXPECT_GT(white, 100u) << png;
}

TEST_F(ExhibitWindow, AVisitorsSessionEndsByTheIdleTimeoutOnTheAcceleratedClockAndAttractModeReturns) {
  const fs::path config = makeExhibit();
  const fs::path png = outputDir() / "exhibit_visitor.png", stats = outputDir() / "exhibit_timeout.json";
  // In visitor mode after 2 frames of 1 s: still there.
  test::CliResult r =
      test::runCli({"exhibit", config.string(), "--window", "640x360", "--frames", "2", "--seconds-per-frame", "1",
                    "--start", "visitor", "--screenshot", png.string(), "--stats", stats.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  nlohmann::json s = readJson(stats);
  EXPECT_EQ(s["mode"], "visitor");
  EXPECT_EQ(s["sessions"], 1);
  EXPECT_EQ(s["idle_timeouts"], 0);
  // 6 s idle and 1 s of fade later: back in attract mode, one session of about 7 s counted.
  r = test::runCli({"exhibit", config.string(), "--window", "320x180", "--frames", "9", "--seconds-per-frame", "1",
                    "--start", "visitor", "--stats", stats.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  s = readJson(stats);
  EXPECT_EQ(s["mode"], "attract");
  EXPECT_EQ(s["idle_timeouts"], 1);
  EXPECT_NEAR(s["visitor_seconds"].get<double>(), 7.0, 1.01);
  EXPECT_NE(r.err.find("attract: session ended (idle)"), std::string::npos) << r.err;
}

TEST_F(ExhibitWindow, AConfigWithNoDatasetLeftOrABrokenFieldIsAnErrorAtStart) {
  const fs::path dir = outputDir() / "exhibit_none";
  fs::create_directories(dir);
  write(dir / "none.json",
        R"({"strings": ")" + std::string(VVRT_SOURCE_DIR) +
            R"(/assets/exhibit/strings", "datasets": [{"id": "a", "scene": "gone.json", "title": "t"}]})");
  test::CliResult r = test::runCli({"exhibit", (dir / "none.json").string(), "--window", "320x180", "--frames", "1"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("none of its 1 datasets could be loaded"), std::string::npos) << r.err;
  write(dir / "typo.json", R"({"datasets": [{"id": "a", "scene": "a.json", "title": "t", "captoin": "c"}]})");
  r = test::runCli({"exhibit", (dir / "typo.json").string(), "--frames", "1"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("field 'datasets[0].captoin' is not a known field"), std::string::npos) << r.err;
  r = test::runCli({"exhibit", (dir / "typo.json").string(), "--start", "sleep"});
  EXPECT_EQ(r.code, 2);
}

}  // namespace
}  // namespace vvrt::cli
