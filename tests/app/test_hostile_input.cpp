// ctest-labels: unit hostile
// Issue 10 at the command line: each hostile input of the report, run through `vvrt` in-process
// (cli::run). Every case checks the exit code (2 for a bad command line, 1 for bad input,
// docs/cli.md), that the message names the file, flag or field, and that nothing was written or
// damaged: no PNG, no stray *.tmp-* file, a FIFO, device, symlink or 0600 file left as it was.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "vvrt/app/commands/cli.h"
#include "vvrt/tests/app/cli_capture.h"
#include "vvrt/tests/support/dicom_writer.h"
#include "vvrt/tests/support/test_volumes.h"

namespace vvrt {
namespace {

namespace fs = std::filesystem;

using test::CliResult;
using test::runCli;

void writeText(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

std::string contentsOf(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A scratch folder and the checks every hostile case shares.
class Hostile : public ::testing::Test {
 protected:
  test::ScratchDir dir;
  std::string png = dir.file("out.png");

  // Runs `args` (a render to `png` unless they name their own output) and checks the exit code,
  // that stderr names every one of `named`, that no output appeared and no temp file is left.
  CliResult fails(std::vector<std::string> args, int code, const std::vector<std::string>& named) {
    const CliResult r = runCli(args);
    std::string line = "vvrt";
    for (const auto& a : args) line += " " + a;
    EXPECT_EQ(r.code, code) << line << "\n" << r.err;
    for (const auto& n : named)
      EXPECT_NE(r.err.find(n), std::string::npos) << line << ": '" << n << "' not in: " << r.err;
    EXPECT_FALSE(fs::exists(png)) << line << ": wrote " << png;
    EXPECT_EQ(temporaryFiles(), 0u) << line;
    return r;
  }
  CliResult render(std::vector<std::string> extra, int code, const std::vector<std::string>& named) {
    const auto given = [&](const std::string& flag) {
      return std::find(extra.begin(), extra.end(), flag) != extra.end();
    };
    std::vector<std::string> args = {"render", "--size", "8x8"};
    if (!given("--out")) args.insert(args.end(), {"--out", png});
    if (!given("--volume") && !given("--scene")) args.insert(args.end(), {"--volume", "builtin:sphere"});
    args.insert(args.end(), extra.begin(), extra.end());
    return fails(args, code, named);
  }
  std::string scene(const std::string& name, const std::string& json) {
    const std::string path = dir.file(name);
    writeText(path, json);
    return path;
  }
  std::size_t temporaryFiles() const {
    std::size_t n = 0;
    for (const auto& e : fs::recursive_directory_iterator(dir.path()))
      n += e.path().filename().string().find(".tmp-") != std::string::npos;
    return n;
  }
};

std::string nested(int depth) { return std::string(std::size_t(depth), '[') + std::string(std::size_t(depth), ']'); }

// ---- Crashes ----

TEST_F(Hostile, DeepNestingInASceneOrSidecarIsRefusedNotACrash) {
  const std::string s = scene("deep.json", "{\"transfer_function\": {\"points\": " + nested(100000) + "}}");
  render({"--scene", s}, 1, {s, "nested deeper than 32"});
  const std::string any = scene("deep_any.json", "{\"model\": {\"scale\": " + nested(100000) + "}}");
  render({"--scene", any}, 1, {any, "nested deeper"});
  const std::string raw = dir.file("v.raw");
  writeText(raw, std::string(8, '\0'));
  writeText(raw + ".json", "{\"dims\": " + nested(100000) + "}");
  render({"--volume", raw}, 1, {raw + ".json", "nested deeper"});
}

// ---- Hangs and unbounded memory ----

TEST_F(Hostile, MaxSegmentsIsBounded) {
  const std::string s = scene(
      "ms.json", R"({"volume": {"source": "builtin:sphere"}, "render": {"max_segments": 2147483647, "step": 1e-7}})");
  render({"--scene", s}, 1, {s, "render.max_segments", "262144"});
}

TEST_F(Hostile, AnEndlessTfFileIsReadOnlyToTheLimit) {
  render({"--tf", "/dev/zero"}, 1, {"/dev/zero", "larger than 1048576 bytes"});
}

TEST_F(Hostile, AHugeTraceIsRefusedBeforeAnythingIsWritten) {
  png = dir.file("trace.json");
  fails({"trace", "--volume", "builtin:sphere", "--virtual-screen", "64x64", "--step", "1e-6", "--out", png}, 1,
        {"1000000 samples", "--pixel", "--step"});
}

// ---- Damage to files and the system ----

TEST_F(Hostile, AFifoOrDeviceAtOutIsLeftAlone) {
  const std::string fifo = dir.file("fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  render({"--out", fifo}, 1, {"--out", fifo, "is a FIFO"});
  EXPECT_TRUE(fs::is_fifo(fifo));
  render({"--out", "/dev/null"}, 1, {"--out", "/dev/null", "character device"});
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
}

TEST_F(Hostile, ASymlinkAtOutIsRefusedAndKept) {
  const std::string target = dir.file("precious.txt"), link = dir.file("link.png");
  writeText(target, "precious");
  fs::create_symlink(target, link);
  render({"--out", link}, 1, {"--out", link, "symbolic link"});
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(contentsOf(target), "precious");
}

TEST_F(Hostile, OverwritingKeepsTheMode) {
  writeText(png, "old");
  ASSERT_EQ(::chmod(png.c_str(), 0600), 0);
  const CliResult r = runCli({"render", "--volume", "builtin:sphere", "--size", "8x8", "--out", png});
  ASSERT_EQ(r.code, 0) << r.err;
  struct stat st {};
  ASSERT_EQ(::stat(png.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0600u);
  EXPECT_NE(contentsOf(png), "old");
  EXPECT_EQ(temporaryFiles(), 0u);
}

TEST_F(Hostile, OneFileForTwoOutputsIsAUsageError) {
  render({"--stats", dir.file("./out.png")}, 2, {"--out", "--stats", "same file"});
  render({"--stats", dir.file("s.json"), "--save-scene", dir.file("s.json")}, 2, {"--stats", "--save-scene"});
  EXPECT_FALSE(fs::exists(dir.file("s.json")));
}

TEST_F(Hostile, EveryOutputPathIsCheckedBeforeTheWork) {
  // Before, the PNG was written and only then the bad --stats path was found.
  render({"--stats", "/nonexistent-folder/s.json"}, 1, {"--stats", "/nonexistent-folder", "No such file or directory"});
  render({"--save-scene", dir.path().string()}, 1, {"--save-scene", "is a directory"});
  const CliResult r = render({"--stats", "/nonexistent-folder/s.json"}, 1, {});
  EXPECT_EQ(r.err.find("Success"), std::string::npos) << "errno lost: " << r.err;
}

// ---- Wrong results accepted silently ----

TEST_F(Hostile, SceneIntegersBeyond32BitsAreRefused) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"({"image": {"width": 4294967360}})", "image.width"},
      {R"({"version": 4294967297})", "version"},
      {R"({"volume": {"source": "builtin:sphere", "dims": [4294967360, 8, 8]}})", "volume.dims[0]"},
      {R"({"render": {"max_segments": 4294967297}})", "render.max_segments"},
      {R"({"virtual_screen": {"width": 4294967360}})", "virtual_screen.width"},
  };
  for (const auto& [json, field] : cases) {
    const std::string s = scene("int.json", json);
    render({"--scene", s}, 1, {s, "'" + field + "'"});
  }
}

TEST_F(Hostile, HugeLightingCoefficientsAreRefusedRatherThanNaNPixels) {
  for (const std::string field : {"ambient", "diffuse", "specular"}) {
    const std::string s =
        scene("light.json", R"({"volume": {"source": "builtin:sphere"}, "render": {")" + field + R"(": 3e38}})");
    render({"--scene", s}, 1, {s, "render." + field, "100"});
  }
}

TEST_F(Hostile, AFlatFloatVolumeSaysWhyTheImageIsBlank) {
  for (const float second : {1.0f, 1e-40f}) {
    const std::string raw = dir.file("flat_2x2x2_float32.raw");
    std::vector<float> v(8, 0.0f);
    v[7] = second == 1.0f ? 0.0f : second;  // constant, or a range of 1e-40
    std::ofstream(raw, std::ios::binary).write(reinterpret_cast<const char*>(v.data()), 32);
    const CliResult r = runCli({"render", "--volume", raw, "--size", "8x8", "--out", png});
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find(raw), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("every density is 0"), std::string::npos) << r.err;
    fs::remove(png);
  }
}

TEST_F(Hostile, LayoutFlagsDoNotOverrideAHeader) {
  const std::string nrrd = dir.file("h.nrrd");
  writeText(nrrd, "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n\n" + std::string(8, '\1'));
  render({"--volume", nrrd, "--dims", "1,2,4"}, 1, {nrrd, "1x2x4", "2x2x2"});
  render({"--volume", nrrd, "--dtype", "uint16"}, 1, {nrrd, "uint16"});
}

TEST_F(Hostile, ADetachedHeaderCannotShowFilesOutsideItsFolder) {
  fs::create_directories(dir.path() / "in");
  writeText(dir.file("secret.raw"), std::string(8, '\7'));
  const std::string nhdr = dir.file("in/h.nhdr");
  writeText(nhdr, "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\ndata file: ../secret.raw\n");
  render({"--volume", nhdr}, 1, {nhdr, "leaves the header's folder", "--allow-data-outside"});
  writeText(
      nhdr,
      "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\ndata file: ../../../../../../etc/passwd\n");
  render({"--volume", nhdr}, 1, {nhdr, "leaves the header's folder"});
  writeText(nhdr, "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\ndata file: h.nhdr\n");
  render({"--volume", nhdr}, 1, {nhdr, "the header itself"});
  writeText(nhdr, "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\ndata file: ../secret.raw\n");
  const CliResult allowed = runCli({"render", "--volume", nhdr, "--allow-data-outside", "--size", "8x8", "--out", png});
  EXPECT_EQ(allowed.code, 0) << allowed.err;
}

TEST_F(Hostile, SpaceDirectionsWithTooFewComponentsAreRefused) {
  const std::string nrrd = dir.file("d.nrrd");
  writeText(
      nrrd,
      "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nspace directions: (1,0) (0,1,0) (0,0,1)\nencoding: raw\n\n" +
          std::string(8, '\1'));
  render({"--volume", nrrd}, 1, {nrrd + ":5", "space directions", "2 components"});
}

// A DICOM series of `positions` along z, each slice 4x3 pixels, in `folder` under dir.
std::string dicomSeries(const fs::path& folder, const std::vector<double>& positions,
                        const std::string& uid = "1.2.826.0.1.3680043.10.99.1", double drift = 0.0) {
  fs::create_directories(folder);
  for (std::size_t i = 0; i < positions.size(); ++i) {
    test::DicomSlice s;
    s.seriesUid = uid;
    s.rows = 3;
    s.columns = 4;
    s.bitsStored = 12;
    s.pixels = std::vector<std::uint8_t>(24, std::uint8_t(10 * i));
    s.position = glm::dvec3(0.0, drift * double(i), positions[i]);
    s.instance = int(i) + 1;
    std::string name(1, uid.back());  // (GCC 12 warns falsely, -Wrestrict, on substr() + "_")
    name += '_';
    name += std::to_string(i);
    name += ".dcm";
    test::writeDicomSlice((folder / name).string(), s);
  }
  return folder.string();
}

TEST_F(Hostile, DicomSeriesThatWouldRenderDistortedAreRefusedByName) {
  const std::string gap = dicomSeries(dir.path() / "gap", {0, 1, 2, 4, 5});
  render({"--volume", gap}, 1, {gap, "missing slices", "1_2.dcm", "1_3.dcm"});
  const std::string tilt = dicomSeries(dir.path() / "tilt", {0, 1, 2, 3}, "1.2.826.0.1.3680043.10.99.1", 0.5);
  render({"--volume", tilt}, 1, {tilt, "gantry tilt"});
  const std::string two = dicomSeries(dir.path() / "two", {0, 1, 2});
  dicomSeries(dir.path() / "two", {0, 1}, "1.2.826.0.1.3680043.10.99.2");
  render({"--volume", two}, 1, {two, "2 DICOM series", "--series", "1.2.826.0.1.3680043.10.99.2"});
  render({"--volume", two, "--series", "1.2.3"}, 1, {two, "no DICOM series '1.2.3'"});
  render({"--volume", "builtin:sphere", "--series", "1.2.3"}, 2, {"--series", "builtin"});
  const CliResult picked =
      runCli({"render", "--volume", two, "--series", "1.2.826.0.1.3680043.10.99.2", "--size", "8x8", "--out", png});
  EXPECT_EQ(picked.code, 0) << picked.err;
  EXPECT_TRUE(fs::exists(png));
  fs::remove(png);
  // A TIFF folder with a hole in its numbering.
  fs::create_directories(dir.path() / "tif");
  for (const char* name : {"z0.tif", "z1.tif", "z3.tif"})
    test::writeTiff((dir.path() / "tif" / name).string(), 2, 2, std::vector<std::vector<std::uint8_t>>{{1, 2, 3, 4}},
                    SAMPLEFORMAT_UINT);
  render({"--volume", (dir.path() / "tif").string()}, 1, {"missing slice 2"});
}

// ---- Unclear messages ----

TEST_F(Hostile, NumbersBeyondDoubleNameTheFile) {
  const std::string tf = scene("tf.json", R"({"points": [[0, 0, 0, 0, 1e400]]})");
  render({"--tf", tf}, 1, {tf, "out of range"});
  const std::string s = scene("s.json", R"({"render": {"step": 1e400}})");
  render({"--scene", s}, 1, {s, "out of range"});
}

TEST_F(Hostile, ADirectoryIsNamedAsOne) {
  render({"--tf", dir.path().string()}, 1, {"is a directory"});
  render({"--scene", dir.path().string()}, 1, {"is a directory"});
}

TEST_F(Hostile, FlagNumbersOutOfFloatRangeSaySo) {
  render({"--eye", "1e30,0,0"}, 2, {"--eye", "1e6"});
  const CliResult tiny = render({"--eye", "1e-50,0,3"}, 2, {"--eye", "1e-50", "too small"});
  EXPECT_EQ(tiny.err.find("not a list of numbers"), std::string::npos) << tiny.err;
}

TEST_F(Hostile, RawLayoutMistakesAreNamed) {
  const std::string zero = dir.file("scan_0x4x4.raw");
  writeText(zero, std::string(16, '\0'));
  render({"--volume", zero}, 1, {zero, "'0x4x4'", "at least 1"});
  const std::string raw = dir.file("plain.raw");
  writeText(raw, std::string(8, '\0'));
  writeText(raw + ".json", R"({"dtype": "uint8"})");
  render({"--volume", raw}, 1, {raw + ".json", "no \"dims\" field"});
}

TEST_F(Hostile, SceneMistakesNameTheField) {
  const std::string two = scene("two.json", R"({"transfer_function": {"preset": "grey", "file": "missing.json"}})");
  const CliResult r = render({"--scene", two}, 1, {two, "exactly one of"});
  EXPECT_EQ(r.err.find("missing.json"), std::string::npos) << r.err;
  const std::string zero = scene("zero.json", R"({"render": {"max_segments": 0}})");
  const CliResult m = render({"--scene", zero}, 1, {zero, "render.max_segments"});
  EXPECT_EQ(m.err.find("maxSegments"), std::string::npos) << "internal name: " << m.err;
  const std::string null = scene("null.json", R"({"render": null})");
  render({"--scene", null}, 1, {null, "'render'", "must be an object"});
}

TEST_F(Hostile, EmptyFlagValuesAreUsageErrors) {
  render({"--volume", ""}, 2, {"--volume"});
  render({"--tf", ""}, 2, {"--tf"});
  fails({"render", "--volume", "builtin:sphere", "--out", ""}, 2, {"--out"});
}

TEST_F(Hostile, ControlCharactersInNamesAreEscaped) {
  const std::string evil = dir.file("a\x1b]0;owned\x07\x1b[2Jb.raw");
  const CliResult r = render({"--volume", evil}, 1, {"\\x1b[2J", "no such file"});
  EXPECT_EQ(r.err.find('\x1b'), std::string::npos) << "a raw escape reached the terminal";
  EXPECT_EQ(r.err.find('\x07'), std::string::npos);
  // Non-ASCII letters stay readable.
  const CliResult u = render({"--volume", dir.file("Gehirn_\xc3\xbc.raw")}, 1, {"Gehirn_\xc3\xbc.raw"});
  (void)u;
}

TEST_F(Hostile, BadFlagValuesExitTwoWhateverTheirKind) {
  render({"--step", "abc"}, 2, {"--step"});
  render({"--dims", "a,b,c"}, 2, {"--dims"});
  render({"--size", "0x8"}, 2, {"--size"});
  render({"--threads", "-1"}, 2, {"--threads"});
  render({"--backend", "vulkan"}, 2, {"--backend"});
  // A bad flag is reported before any engine starts, so the GL backend prints nothing first.
  const CliResult gl = render({"--backend", "gl", "--gl-filter", "bogus"}, 2, {"--gl-filter"});
  EXPECT_EQ(gl.out, "");
  fails({"trace", "--volume", "builtin:sphere", "--virtual-screen", "65x65", "--out", png}, 2, {"--virtual-screen"});
}

TEST_F(Hostile, BadWindowFlagsExitTwoBeforeAWindowOpens) {
  fails({"--frames", "-1"}, 2, {"--frames"});
  fails({"--render-scale", "2"}, 2, {"--render-scale"});
  fails({"--stereo", "3d"}, 2, {"--stereo", "3d"});
  fails({"--xr", "--xr-mirror", "right"}, 2, {"--xr-mirror", "right"});
  fails({"--xr", "--xr-retry", "-1"}, 2, {"--xr-retry"});
}

// ---- Clipping and the near cut ----

TEST_F(Hostile, BadClipFlagsAreUsageErrors) {
  render({"--clip-plane", "0,0,0,1"}, 2, {"--clip-plane", "zero"});
  render({"--clip-plane", "nan,0,1,0"}, 2, {"--clip-plane", "not a number"});
  render({"--clip-plane", "1,0,0"}, 2, {"--clip-plane", "NX,NY,NZ,C"});
  render({"--clip-plane", "1,0,0,1e30"}, 2, {"--clip-plane", "1e6"});
  std::vector<std::string> seven;
  for (int i = 0; i < 7; ++i) seven.insert(seven.end(), {"--clip-plane", "1,0,0,0"});
  render(seven, 2, {"--clip-plane", "at most 6"});
  render({"--clip-box", "0.5,0,0,0,1,1"}, 2, {"--clip-box", "below its MAX"});
  render({"--clip-box", "0,0,0,0,1,1"}, 2, {"--clip-box", "below its MAX"});
  render({"--clip-box", "0,0,0,1,1"}, 2, {"--clip-box", "MINX"});
  render({"--clip-box", "inf,0,0,1,1,1"}, 2, {"--clip-box"});
  render({"--near", "-1"}, 2, {"--near"});
  render({"--near", "nan"}, 2, {"--near"});
  fails({"trace", "--volume", "builtin:sphere", "--clip-plane", "0,0,0,0", "--out", png}, 2, {"--clip-plane"});
}

TEST_F(Hostile, BadClipFieldsInASceneNameTheField) {
  const std::string zero = scene("zero.json", R"({"clip": {"planes": [[0, 0, 0, 1]]}})");
  render({"--scene", zero}, 1, {zero, "clip.planes[0]", "zero normal"});
  const std::string inverted = scene("inv.json", R"({"clip": {"box": {"min": [1, 0, 0], "max": [0, 1, 1]}}})");
  render({"--scene", inverted}, 1, {inverted, "clip.box.max"});
  const std::string many = scene(
      "many.json", R"({"clip": {"planes": [[1,0,0,0],[1,0,0,0],[1,0,0,0],[1,0,0,0],[1,0,0,0],[1,0,0,0],[1,0,0,0]]}})");
  render({"--scene", many}, 1, {many, "at most 6"});
}

}  // namespace
}  // namespace vvrt
