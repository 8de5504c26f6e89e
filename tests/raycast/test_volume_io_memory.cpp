// ctest-labels: unit fuzz
// loadVolumeFromMemory, the loaders' in-memory entry point (what the libFuzzer targets parse
// through): for each format it gives the volume loadVolume gives for the same bytes on disk,
// follows a raw sidecar and a detached NRRD data file among the memory files only, and never
// reads the disk (a data file that exists on disk but not in memory is "no such file").
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "vvrt/raycast/error.h"
#include "vvrt/raycast/volume_io.h"
#include "vvrt/tests/fuzz/volume_io_test_files.h"
#include "vvrt/tests/support/test_volumes.h"

namespace vvrt {
namespace {

using namespace testfiles;

// Loads `name` (with its companion files) from disk and from memory; both must agree exactly.
void expectSameAsOnDisk(const std::vector<std::pair<std::string, std::string>>& files) {
  test::ScratchDir dir;
  MemoryFiles memory;
  for (const auto& [name, bytes] : files) {
    writeFile(dir.file(name), bytes);
    memory.emplace(dir.file(name), bytes);
  }
  const std::string path = dir.file(files.front().first);
  const Volume disk = loadVolume(path);
  // The disk copies go, so a load that read the disk after all would fail.
  std::filesystem::remove_all(dir.path());
  const Volume fromMemory = loadVolumeFromMemory(path, memory);
  EXPECT_EQ(fromMemory.dims(), disk.dims()) << path;
  EXPECT_EQ(fromMemory.dtype(), disk.dtype()) << path;
  EXPECT_EQ(fromMemory.spacing(), disk.spacing()) << path;
  ASSERT_EQ(fromMemory.bytes(), disk.bytes()) << path;
  EXPECT_EQ(std::memcmp(fromMemory.data(), disk.data(), disk.bytes()), 0) << path;
  EXPECT_EQ(fromMemory.valueRange(), disk.valueRange()) << path;
}

TEST(VolumeFromMemory, RawWithASidecarMatchesTheDisk) {
  expectSameAsOnDisk({{"v.raw", bytesOf(pattern<std::uint16_t>(6 * 5 * 4), true)},
                      {"v.raw.json", R"({"dims": [6, 5, 4], "dtype": "uint16", "endian": "big"})"}});
}

TEST(VolumeFromMemory, NrrdAttachedGzipAndDetachedMatchTheDisk) {
  const std::string data = bytesOf(pattern<std::int16_t>(4 * 3 * 2), false);
  expectSameAsOnDisk(
      {{"a.nrrd", "NRRD0004\ntype: short\ndimension: 3\nsizes: 4 3 2\nendian: little\nencoding: raw\n\n" + data}});
  expectSameAsOnDisk(
      {{"g.nrrd",
        "NRRD0004\ntype: short\ndimension: 3\nsizes: 4 3 2\nendian: little\nencoding: gzip\n\n" + gzipped(data)}});
  expectSameAsOnDisk(
      {{"d.nhdr",
        "NRRD0004\ntype: short\ndimension: 3\nsizes: 4 3 2\nendian: little\nencoding: raw\ndata file: d.raw\n"},
       {"d.raw", data}});
}

TEST(VolumeFromMemory, NiftiPlainAndGzipMatchTheDisk) {
  NiftiSpec spec;
  spec.dim = {3, 4, 3, 2, 1, 1, 1, 1};
  spec.datatype = 4;  // DT_INT16
  spec.bitpix = 16;
  spec.pixdim = {1, 1.5f, 2, 0.5f, 1, 1, 1, 1};
  spec.bigEndian = true;
  const std::string file = niftiHeader(spec) + bytesOf(pattern<std::int16_t>(4 * 3 * 2), true);
  expectSameAsOnDisk({{"n.nii", file}});
  expectSameAsOnDisk({{"n.nii.gz", gzipped(file)}});
}

TEST(VolumeFromMemory, NeverReadsTheDisk) {
  test::ScratchDir dir;
  const std::string onDisk = dir.file("d.raw");
  writeFile(onDisk, std::string(24, '\x01'));
  const std::string header = dir.file("d.nhdr");
  const std::string text = "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 4 3 2\nencoding: raw\ndata file: d.raw\n";
  try {
    (void)loadVolumeFromMemory(header, {{header, text}});
    FAIL() << "the data file was read from the disk";
  } catch (const VolumeError& e) {
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos) << e.what();
  }
  try {
    (void)loadVolumeFromMemory(onDisk, {});
    FAIL() << "a file missing from memory was read from the disk";
  } catch (const VolumeError& e) {
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vvrt
