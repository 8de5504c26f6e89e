// ctest-labels: unit
// `--frame N` on the command line (docs/cli.md): a 4-D file shows volume 0 with a note on
// stderr, `--frame` picks another and is checked against the file, and `vvrt render --stats`
// reports the frame, the count and the orientation the header gives.
#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "vvrt/tests/app/cli_capture.h"
#include "vvrt/tests/fuzz/volume_io_test_files.h"
#include "vvrt/tests/support/test_volumes.h"

namespace vvrt {
namespace {

using nlohmann::json;
using test::CliResult;
using test::runCli;

// Three 4x4x4 uint8 volumes: 10, 128 and 250 everywhere, with an LPS-like sform of 2 mm voxels.
std::string writeSeries(const test::ScratchDir& dir) {
  testfiles::NiftiSpec spec;
  spec.dim = {4, 4, 4, 4, 3, 1, 1, 1};
  spec.pixdim = {1, 2, 2, 2, 1, 1, 1, 1};
  std::string header = testfiles::niftiHeader(spec);
  // sform_code 1 (scanner), srow: x = -2i + 90, y = 2j - 126, z = 2k - 72.
  const float srow[12] = {-2, 0, 0, 90, 0, 2, 0, -126, 0, 0, 2, -72};
  std::string b;
  testfiles::append(b, std::int16_t(1), false);
  header.replace(254, 2, b);
  for (std::size_t i = 0; i < 12; ++i) {
    std::string f;
    testfiles::append(f, srow[i], false);
    header.replace(280 + 4 * i, 4, f);
  }
  std::string data;
  for (char v : {char(10), char(128), char(250)}) data += std::string(64, v);
  const std::string path = dir.file("series.nii");
  testfiles::writeFile(path, header + data);
  return path;
}

json readJson(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  return json::parse(in);
}

TEST(CliVolumeFrames, FourDFileShowsVolumeZeroWithANoteAndFramePicksAnother) {
  test::ScratchDir dir;
  const std::string series = writeSeries(dir);
  const std::string png = dir.file("x.png"), stats = dir.file("s.json");
  const CliResult first =
      runCli({"render", "--volume", series, "--size", "8x8", "--out", png, "--stats", stats, "--tf", "preset:grey"});
  ASSERT_EQ(first.code, 0) << first.err;
  EXPECT_NE(first.err.find("holds 3 volumes (4-D); showing volume 0"), std::string::npos) << first.err;
  json s = readJson(stats);
  EXPECT_EQ(s["volume"]["frame"], 0);
  EXPECT_EQ(s["volume"]["frame_count"], 3);
  EXPECT_EQ(s["volume"]["dims"], json::array({4, 4, 4}));
  // The orientation, in RAS: i runs to the left (-x), j anterior, k superior; origin from srow.
  const json& o = s["volume"]["orientation"];
  ASSERT_TRUE(o.is_object()) << s.dump(2);
  EXPECT_EQ(o["space"], "RAS");
  EXPECT_EQ(o["axes"], json::parse("[[-1,0,0],[0,1,0],[0,0,1]]"));
  EXPECT_EQ(o["origin"], json::array({90, -126, -72}));
  EXPECT_NE(o["source"].get<std::string>().find("sform (scanner)"), std::string::npos);

  const CliResult third = runCli({"render", "--volume", series, "--frame", "2", "--size", "8x8", "--out", png,
                                  "--stats", stats, "--tf", "preset:grey"});
  ASSERT_EQ(third.code, 0) << third.err;
  EXPECT_EQ(third.err.find("showing volume 0"), std::string::npos) << "no note when --frame is given: " << third.err;
  s = readJson(stats);
  EXPECT_EQ(s["volume"]["frame"], 2);
  EXPECT_EQ(s["volume"]["frame_count"], 3);
}

TEST(CliVolumeFrames, FrameOutOfRangeIsAnErrorNamingTheCount) {
  test::ScratchDir dir;
  const std::string series = writeSeries(dir);
  const std::string png = dir.file("x.png");
  const CliResult past = runCli({"render", "--volume", series, "--frame", "3", "--size", "8x8", "--out", png});
  EXPECT_EQ(past.code, 1);
  EXPECT_NE(past.err.find("volume 3 is out of range: the file holds 3 volumes, 0 to 2"), std::string::npos) << past.err;
  const CliResult negative = runCli({"render", "--volume", series, "--frame", "-1", "--size", "8x8", "--out", png});
  EXPECT_EQ(negative.code, 2);
  EXPECT_NE(negative.err.find("--frame"), std::string::npos) << negative.err;
  const CliResult builtin = runCli({"render", "--volume", "builtin:sphere", "--frame", "1", "--out", png});
  EXPECT_EQ(builtin.code, 2);
  EXPECT_NE(builtin.err.find("--frame"), std::string::npos) << builtin.err;
  // trace takes it too.
  const CliResult trace = runCli({"trace", "--volume", series, "--frame", "9", "--out", dir.file("t.json")});
  EXPECT_EQ(trace.code, 1);
  EXPECT_NE(trace.err.find("volume 9 is out of range"), std::string::npos) << trace.err;
}

}  // namespace
}  // namespace vvrt
