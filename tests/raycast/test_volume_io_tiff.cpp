// ctest-labels: unit hostile
// TIFF stacks (docs/formats.md): multi-page files and folders of numbered files, written by the
// test with libtiff from values it knows (8/16-bit, signed, float, compressed, tiled), read
// back voxel-exact; spacing from the sidecar; and the stacks that must be refused by name.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "vvrt/raycast/error.h"
#include "vvrt/raycast/volume_io.h"
#include "vvrt/tests/raycast/volume_load_error.h"
#include "vvrt/tests/support/dicom_writer.h"
#include "vvrt/tests/support/test_volumes.h"

namespace vvrt {
namespace {

namespace fs = std::filesystem;
using testfiles::loadError;

constexpr int kW = 7, kH = 5, kD = 3;

template <class T>
std::vector<std::vector<T>> pages(double scale, double offset) {
  std::vector<std::vector<T>> out(kD);
  for (int z = 0; z < kD; ++z)
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) out[std::size_t(z)].push_back(T(offset + scale * (x + 10 * y + 60 * z)));
  return out;
}

template <class T>
void expectVoxels(const Volume& v, const std::vector<std::vector<T>>& expected) {
  ASSERT_EQ(v.dims(), glm::ivec3(kW, kH, kD));
  for (int z = 0; z < kD; ++z) {
    ASSERT_EQ(std::memcmp(v.data() + std::size_t(z) * kW * kH * sizeof(T), expected[std::size_t(z)].data(),
                          kW * kH * sizeof(T)),
              0)
        << "slice " << z;
  }
}

TEST(VolumeIoTiff, MultiPageFilesOfEveryStoredTypeReadBackExactly) {
  test::ScratchDir dir;
  const auto u8 = pages<std::uint8_t>(1, 3);
  test::writeTiff(dir.file("u8.tif"), kW, kH, u8, SAMPLEFORMAT_UINT);
  Volume v = loadVolume(dir.file("u8.tif"));
  EXPECT_EQ(v.dtype(), DType::UInt8);
  expectVoxels(v, u8);

  const auto u16 = pages<std::uint16_t>(300, 7);
  test::writeTiff(dir.file("u16.tiff"), kW, kH, u16, SAMPLEFORMAT_UINT, COMPRESSION_LZW);
  v = loadVolume(dir.file("u16.tiff"));
  EXPECT_EQ(v.dtype(), DType::UInt16);
  expectVoxels(v, u16);

  const auto i16 = pages<std::int16_t>(-20, 100);
  test::writeTiff(dir.file("i16.tif"), kW, kH, i16, SAMPLEFORMAT_INT, COMPRESSION_ADOBE_DEFLATE);
  v = loadVolume(dir.file("i16.tif"));
  EXPECT_EQ(v.dtype(), DType::Int16);
  expectVoxels(v, i16);

  const auto f32 = pages<float>(0.125, -2.5);
  test::writeTiff(dir.file("f32.tif"), kW, kH, f32, SAMPLEFORMAT_IEEEFP, COMPRESSION_NONE, 16);  // tiled
  v = loadVolume(dir.file("f32.tif"));
  EXPECT_EQ(v.dtype(), DType::Float32);
  expectVoxels(v, f32);
  EXPECT_EQ(v.valueRange(), glm::vec2(-2.5f, -2.5f + 0.125f * float(6 + 40 + 120)));

  // 32-bit integers become float32 (exact below 2^24).
  const auto u32 = pages<std::uint32_t>(1000, 1);
  test::writeTiff(dir.file("u32.tif"), kW, kH, u32, SAMPLEFORMAT_UINT);
  v = loadVolume(dir.file("u32.tif"));
  ASSERT_EQ(v.dtype(), DType::Float32);
  EXPECT_EQ(v.as<float>()[v.index(6, 4, 2)], float(1 + 1000 * (6 + 40 + 120)));
}

TEST(VolumeIoTiff, ANumberedFolderIsOrderedByNumberWithTheSidecarsSpacing) {
  test::ScratchDir dir;
  const fs::path stack = dir.path() / "stack";
  fs::create_directories(stack);
  const auto u16 = pages<std::uint16_t>(11, 0);
  // Numbers without padding: name order (1, 10, 2...) is not number order.
  const int numbers[kD] = {9, 10, 11};
  for (int z = 0; z < kD; ++z)
    test::writeTiff((stack / ("slice_" + std::to_string(numbers[z]) + ".tif")).string(), kW, kH,
                    std::vector<std::vector<std::uint16_t>>{u16[std::size_t(z)]}, SAMPLEFORMAT_UINT);
  std::ofstream(stack.string() + ".json") << R"({"spacing": [0.5, 0.5, 2]})";
  const Volume v = loadVolume(stack.string());
  EXPECT_EQ(v.dtype(), DType::UInt16);
  expectVoxels(v, u16);
  EXPECT_EQ(v.spacing(), glm::vec3(0.5f, 0.5f, 2.0f));
  VolumeLoadOptions flag;
  flag.hints.spacing = glm::vec3(1, 1, 3);  // --spacing wins over the sidecar
  EXPECT_EQ(loadVolume(stack.string(), flag).spacing(), glm::vec3(1, 1, 3));

  const VolumeFileInfo info = inspectVolume(stack.string());
  EXPECT_EQ(info.format, "TIFF");
  EXPECT_EQ(info.dims, glm::ivec3(kW, kH, kD));
  EXPECT_EQ(info.type, "uint16");
  EXPECT_EQ(info.spacing, glm::vec3(0.5f, 0.5f, 2.0f));
  EXPECT_EQ(info.description, "vvrt test stack");
}

TEST(VolumeIoTiff, BadStacksAreRefusedByName) {
  test::ScratchDir dir;
  const auto u8 = pages<std::uint8_t>(1, 0);
  {
    const fs::path stack = dir.path() / "gap";
    fs::create_directories(stack);
    for (int n : {1, 2, 4})
      test::writeTiff((stack / ("s" + std::to_string(n) + ".tif")).string(), kW, kH,
                      std::vector<std::vector<std::uint8_t>>{u8[0]}, SAMPLEFORMAT_UINT);
    loadError(stack.string(), {"missing slice 3", "s2.tif is followed by s4.tif"});
    test::writeTiff((stack / "s03.tif").string(), kW, kH, std::vector<std::vector<std::uint8_t>>{u8[0]},
                    SAMPLEFORMAT_UINT);
    test::writeTiff((stack / "s3.tif").string(), kW, kH, std::vector<std::vector<std::uint8_t>>{u8[0]},
                    SAMPLEFORMAT_UINT);
    loadError(stack.string(), {"two TIFF files have the number 3"});
  }
  {
    const fs::path stack = dir.path() / "sizes";
    fs::create_directories(stack);
    test::writeTiff((stack / "a1.tif").string(), kW, kH, std::vector<std::vector<std::uint8_t>>{u8[0]},
                    SAMPLEFORMAT_UINT);
    test::writeTiff((stack / "a2.tif").string(), 3, 2, std::vector<std::vector<std::uint8_t>>{{1, 2, 3, 4, 5, 6}},
                    SAMPLEFORMAT_UINT);
    loadError(stack.string(), {"a2.tif", "3x2 uint8", "7x5 uint8", "one size and type"});
  }
  test::writeTiff(dir.file("rgb.tif"), kW, kH, u8, SAMPLEFORMAT_UINT, COMPRESSION_NONE, 0, 3);
  loadError(dir.file("rgb.tif"), {"colour pixels", "3 samples"});
  std::ofstream(dir.file("junk.tif")) << "II*\0 not really a tiff at all";
  loadError(dir.file("junk.tif"), {"libtiff cannot open it"});
  std::ofstream(dir.file("bad.tif.json")) << R"({"spacing": [1, 0, 1]})";
  test::writeTiff(dir.file("bad.tif"), kW, kH, u8, SAMPLEFORMAT_UINT);
  loadError(dir.file("bad.tif"), {"bad.tif.json", "positive finite"});
  std::ofstream(dir.file("bad.tif.json")) << R"({"dims": [1, 1, 1]})";
  loadError(dir.file("bad.tif"), {"bad.tif.json", "unknown field 'dims'"});
  // Truncated: the strips the directory points at are cut off.
  test::writeTiff(dir.file("cut.tif"), kW, kH, pages<std::uint16_t>(1, 0), SAMPLEFORMAT_UINT);
  fs::resize_file(dir.file("cut.tif"), 40);
  EXPECT_THROW((void)loadVolume(dir.file("cut.tif")), VolumeError);
}

// A 130-byte file whose header claims 65536x65536 16-bit pixels: refused before 8 GiB is asked for.
TEST(VolumeIoTiff, AHugeClaimInASmallFileIsRefusedBeforeAllocating) {
  const std::string path = std::string(VVRT_TEST_DATA "/corpus/tiff/claims_65536x65536_uint16.tif");
  loadError(path, {"65536x65536x1 uint16", "cannot come from", "bytes of TIFF"});
}

TEST(VolumeIoTiff, FromMemoryAsFromDisk) {
  test::ScratchDir dir;
  const auto i16 = pages<std::int16_t>(-3, 50);
  test::writeTiff(dir.file("m.tif"), kW, kH, i16, SAMPLEFORMAT_INT, COMPRESSION_LZW);
  std::ifstream in(dir.file("m.tif"), std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const MemoryFiles files{{"/mem/m.tif", bytes}};
  expectVoxels(loadVolumeFromMemory("/mem/m.tif", files), i16);
}

}  // namespace
}  // namespace vvrt
