// ctest-labels: unit hostile
// DICOM series (docs/formats.md): every series is written by the test through GDCM's writer from
// values it knows, in file-name orders that are not the slice order, and read back voxel-exact;
// ordering along the normal, spacing from the positions, rescale, orientation, several series
// and --series, compressed pixels (RLE, JPEG, JPEG-LS, JPEG 2000), multi-frame files; and the series that must be
// refused with a message (missing slices, gantry tilt, duplicates, mixed images, broken and hostile headers).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <gdcmTransferSyntax.h>

#include "vvrt/raycast/error.h"
#include "vvrt/raycast/scene.h"
#include "vvrt/raycast/volume_io.h"
#include "vvrt/tests/raycast/volume_load_error.h"
#include "vvrt/tests/support/dicom_writer.h"
#include "vvrt/tests/support/test_volumes.h"

namespace vvrt {
namespace {

namespace fs = std::filesystem;
using test::DicomSlice;
using testfiles::loadError;

constexpr int kCols = 6, kRows = 5, kSlices = 4;

// The stored value of voxel (x, y) of slice z: distinct everywhere, so any misplaced voxel shows.
std::uint16_t storedValue(int x, int y, int z) { return std::uint16_t(100 + x + 10 * y + 100 * z); }

std::vector<std::uint8_t> slicePixels(int z, int bits = 16, std::uint16_t highGarbage = 0) {
  std::vector<std::uint8_t> bytes;
  for (int y = 0; y < kRows; ++y) {
    for (int x = 0; x < kCols; ++x) {
      const std::uint16_t v = std::uint16_t(storedValue(x, y, z) | highGarbage);
      if (bits == 8) {
        bytes.push_back(std::uint8_t(v & 0xff));
      } else {
        bytes.push_back(std::uint8_t(v & 0xff));
        bytes.push_back(std::uint8_t(v >> 8));
      }
    }
  }
  return bytes;
}

DicomSlice baseSlice(int z) {
  DicomSlice s;
  s.rows = kRows;
  s.columns = kCols;
  s.pixels = slicePixels(z);
  s.bitsStored = 12;  // as CT and MR scanners write them
  s.position = glm::dvec3(-10.0, 20.0, 30.0 + 2.5 * z);
  s.pixelSpacing = glm::dvec2(0.5, 0.75);
  s.thickness = 3.0;         // deliberately not the spacing: positions decide
  s.instance = kSlices - z;  // instance numbers run against the positions
  return s;
}

// Writes slices into `folder` under names whose order is not the slice order.
void writeSeries(const fs::path& folder, const std::vector<DicomSlice>& slices, const std::string& prefix = "im") {
  fs::create_directories(folder);
  const int order[] = {2, 0, 3, 1, 5, 4, 7, 6};
  for (std::size_t i = 0; i < slices.size(); ++i) {
    const int name = i < 8 ? order[i] : int(i);
    test::writeDicomSlice((folder / (prefix + std::to_string(name) + ".dcm")).string(), slices[i]);
  }
}

std::vector<DicomSlice> ctSeries() {
  std::vector<DicomSlice> slices;
  for (int z = 0; z < kSlices; ++z) {
    DicomSlice s = baseSlice(z);
    s.slope = 1.0;
    s.intercept = -1024.0;
    slices.push_back(s);
  }
  return slices;
}

TEST(VolumeIoDicom, ACtSeriesReadsBackVoxelExactInHounsfieldUnits) {
  test::ScratchDir dir;
  writeSeries(dir.path() / "ct", ctSeries());
  const Volume v = loadVolume((dir.path() / "ct").string());
  ASSERT_EQ(v.dims(), glm::ivec3(kCols, kRows, kSlices));
  EXPECT_EQ(v.dtype(), DType::Int16);
  EXPECT_FLOAT_EQ(v.spacing().x, 0.5f);
  EXPECT_FLOAT_EQ(v.spacing().y, 0.75f);
  EXPECT_FLOAT_EQ(v.spacing().z, 2.5f);  // from the positions, not the 3 mm slice thickness
  const auto* voxels = v.as<std::int16_t>();
  for (int z = 0; z < kSlices; ++z)
    for (int y = 0; y < kRows; ++y)
      for (int x = 0; x < kCols; ++x)
        ASSERT_EQ(voxels[v.index(x, y, z)], int(storedValue(x, y, z)) - 1024) << x << "," << y << "," << z;
  // DICOM's LPS becomes RAS: x and y flip.
  EXPECT_TRUE(v.orientation.known);
  EXPECT_EQ(v.orientation.space, "RAS");
  EXPECT_EQ(v.orientation.axes[0], glm::vec3(-1, 0, 0));
  EXPECT_EQ(v.orientation.axes[1], glm::vec3(0, -1, 0));
  EXPECT_EQ(v.orientation.axes[2], glm::vec3(0, 0, 1));
  EXPECT_EQ(v.orientation.origin, glm::vec3(10, -20, 30));
  EXPECT_EQ(v.valueRange(), glm::vec2(float(storedValue(0, 0, 0)) - 1024.0f, float(storedValue(5, 4, 3)) - 1024.0f));
}

TEST(VolumeIoDicom, SlicesAreOrderedAlongTheNormalOfAnObliqueSeries) {
  test::ScratchDir dir;
  // Sagittal: rows run anterior-posterior (+y), columns inferior (-z); the normal is -x... and
  // the positions step along it in an order the file names do not follow.
  const std::array<double, 6> sagittal{0, 1, 0, 0, 0, -1};
  const glm::dvec3 normal = glm::cross(glm::dvec3(0, 1, 0), glm::dvec3(0, 0, -1));
  std::vector<DicomSlice> slices;
  for (int z = 0; z < kSlices; ++z) {
    DicomSlice s = baseSlice(z);
    s.orientation = sagittal;
    s.position = glm::dvec3(5, 6, 7) + 1.25 * double(z) * normal;
    slices.push_back(s);
  }
  std::swap(slices[0], slices[3]);  // written out of order
  writeSeries(dir.path() / "sag", slices);
  const Volume v = loadVolume((dir.path() / "sag").string());
  ASSERT_EQ(v.dims(), glm::ivec3(kCols, kRows, kSlices));
  EXPECT_EQ(v.dtype(), DType::Int16);  // 12 bits stored, no rescale: the values fit int16
  EXPECT_NEAR(v.spacing().z, 1.25f, 1e-5f);
  for (int z = 0; z < kSlices; ++z)
    ASSERT_EQ(v.as<std::int16_t>()[v.index(1, 2, z)], int(storedValue(1, 2, z))) << "slice " << z;
  EXPECT_NEAR(glm::length(v.orientation.axes[2] - glm::vec3(glm::dvec3(-1, -1, 1) * normal)), 0.0f, 1e-6f);
}

TEST(VolumeIoDicom, AFractionalRescaleLoadsAsFloat) {
  test::ScratchDir dir;
  std::vector<DicomSlice> slices;
  for (int z = 0; z < 2; ++z) {
    DicomSlice s = baseSlice(z);
    s.slope = 0.5;
    s.intercept = z == 0 ? 0.25 : -3.0;  // per slice, as PET writes it
    slices.push_back(s);
  }
  writeSeries(dir.path() / "pet", slices);
  const Volume v = loadVolume((dir.path() / "pet").string());
  ASSERT_EQ(v.dtype(), DType::Float32);
  EXPECT_EQ(v.as<float>()[v.index(3, 1, 0)], 0.5f * float(storedValue(3, 1, 0)) + 0.25f);
  EXPECT_EQ(v.as<float>()[v.index(3, 1, 1)], 0.5f * float(storedValue(3, 1, 1)) - 3.0f);
}

TEST(VolumeIoDicom, EightBitAndMaskedTwelveBitPixels) {
  test::ScratchDir dir;
  {
    std::vector<DicomSlice> slices;
    for (int z = 0; z < 2; ++z) {
      DicomSlice s = baseSlice(z);
      s.bitsAllocated = s.bitsStored = 8;
      s.pixels = slicePixels(z, 8);
      slices.push_back(s);
    }
    writeSeries(dir.path() / "u8", slices);
    const Volume v = loadVolume((dir.path() / "u8").string());
    ASSERT_EQ(v.dtype(), DType::UInt8);
    EXPECT_EQ(v.as<std::uint8_t>()[v.index(5, 4, 1)], std::uint8_t(storedValue(5, 4, 1) & 0xff));
  }
  {
    // 12 bits stored, signed, with overlay bits set above them: the loader keeps the low 12
    // bits and extends their sign.
    std::vector<DicomSlice> slices;
    for (int z = 0; z < 2; ++z) {
      DicomSlice s = baseSlice(z);
      s.bitsStored = 12;
      s.pixelRepresentation = 1;
      s.pixels = slicePixels(z, 16, 0xf000);
      // Voxel (0,0) holds -5 in 12 bits (0xffb), with garbage above.
      s.pixels[0] = 0xfb;
      s.pixels[1] = 0x5f;
      slices.push_back(s);
    }
    writeSeries(dir.path() / "s12", slices);
    const Volume v = loadVolume((dir.path() / "s12").string());
    ASSERT_EQ(v.dtype(), DType::Int16);
    EXPECT_EQ(v.as<std::int16_t>()[v.index(0, 0, 1)], -5);
    EXPECT_EQ(v.as<std::int16_t>()[v.index(2, 3, 1)], int(storedValue(2, 3, 1)));
  }
}

TEST(VolumeIoDicom, RleCompressedSlicesDecodeToTheSameVoxels) {
  test::ScratchDir dir;
  std::vector<DicomSlice> slices = ctSeries();
  writeSeries(dir.path() / "plain", slices);
  for (auto& s : slices) s.rle = true;
  writeSeries(dir.path() / "rle", slices);
  const Volume plain = loadVolume((dir.path() / "plain").string());
  const Volume rle = loadVolume((dir.path() / "rle").string());
  ASSERT_EQ(plain.bytes(), rle.bytes());
  EXPECT_EQ(std::memcmp(plain.data(), rle.data(), plain.bytes()), 0);
}

// The compressed transfer syntaxes GDCM's codecs encode here: the same 12-bit CT series (and an
// 8-bit one for baseline JPEG, which holds 8 bits only) written through each, read back. The
// lossless ones voxel-exact; the lossy ones within a bound.
struct Compression {
  gdcm::TransferSyntax::TSType syntax;
  const char* name;
  int bits;                                 // stored bits of the series written
  int maxError;                             // 0: lossless
  std::optional<int> lossy = std::nullopt;  // DicomSlice::lossy
};

class VolumeIoDicomCompressed : public ::testing::TestWithParam<Compression> {};

TEST_P(VolumeIoDicomCompressed, DecodesToTheVoxelsWritten) {
  const Compression c = GetParam();
  test::ScratchDir dir;
  // 32x24 smooth slices (GDCM's JPEG 2000 encoder writes past its buffer on images of a few
  // pixels, whose codestream is larger than their raw bytes).
  std::vector<DicomSlice> slices = ctSeries();
  for (int z = 0; z < kSlices; ++z) {
    DicomSlice& s = slices[std::size_t(z)];
    s.columns = 32;
    s.rows = 24;
    s.bitsAllocated = c.bits == 8 ? 8 : 16;
    s.bitsStored = c.bits;
    std::vector<std::uint16_t> values;
    for (int y = 0; y < s.rows; ++y)
      for (int x = 0; x < s.columns; ++x)
        values.push_back(std::uint16_t((c.bits == 8 ? 20 + 3 * x + 2 * y + 40 * z : 100 + 5 * x + 40 * y + 900 * z) +
                                       ((x * 7 + y * 13 + z) % 5) * 3));  // some texture for the lossy codecs
    s.pixels.clear();
    for (const std::uint16_t v : values) {
      s.pixels.push_back(std::uint8_t(v & 0xff));
      if (c.bits != 8) s.pixels.push_back(std::uint8_t(v >> 8));
    }
  }
  writeSeries(dir.path() / "plain", slices);
  for (auto& s : slices) {
    s.syntax = c.syntax;
    s.lossy = c.lossy;
  }
  writeSeries(dir.path() / "compressed", slices);
  {
    // The files are what the name says (GDCM's writer did not fall back to raw).
    std::ifstream in(dir.path() / "compressed" / "im0.dcm", std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ASSERT_NE(bytes.find(gdcm::TransferSyntax::GetTSString(c.syntax)), std::string::npos) << c.name;
  }
  const Volume plain = loadVolume((dir.path() / "plain").string());
  const Volume packed = loadVolume((dir.path() / "compressed").string());
  ASSERT_EQ(plain.dims(), packed.dims());
  ASSERT_EQ(plain.dtype(), packed.dtype());
  int worst = 0;
  for (std::size_t i = 0; i < plain.voxelCount(); ++i) {
    const int a = c.bits == 8 ? int(plain.as<std::uint8_t>()[i]) : int(plain.as<std::int16_t>()[i]);
    const int b = c.bits == 8 ? int(packed.as<std::uint8_t>()[i]) : int(packed.as<std::int16_t>()[i]);
    worst = std::max(worst, std::abs(a - b));
  }
  EXPECT_LE(worst, c.maxError) << c.name;
  if (c.lossy) {
    EXPECT_GT(worst, 0) << c.name << " was meant to lose something";
  }
  if (c.maxError == 0) {
    EXPECT_EQ(std::memcmp(plain.data(), packed.data(), plain.bytes()), 0) << c.name;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Syntaxes, VolumeIoDicomCompressed,
    ::testing::Values(Compression{gdcm::TransferSyntax::RLELossless, "RLE", 12, 0},
                      Compression{gdcm::TransferSyntax::JPEGLosslessProcess14_1, "JpegLosslessSV1", 12, 0},
                      Compression{gdcm::TransferSyntax::JPEGLosslessProcess14, "JpegLossless", 12, 0},
                      Compression{gdcm::TransferSyntax::JPEGLSLossless, "JpegLs", 12, 0},
                      Compression{gdcm::TransferSyntax::JPEG2000Lossless, "Jpeg2000Lossless", 12, 0},
                      // Lossy syntaxes at GDCM's default settings (JPEG quality 100: at most 1 grey
                      // level off here; JPEG-LS and JPEG 2000 stay exact), and really lossy: JPEG at
                      // quality 50 (worst measured 9 and 10 grey levels on these slices; the bound
                      // leaves room for other libjpeg builds), JPEG-LS with NEAR = 3 (the standard
                      // bounds each error by NEAR).
                      Compression{gdcm::TransferSyntax::JPEGBaselineProcess1, "JpegBaseline8", 8, 2},
                      Compression{gdcm::TransferSyntax::JPEGExtendedProcess2_4, "JpegExtended12", 12, 2},
                      Compression{gdcm::TransferSyntax::JPEGLSNearLossless, "JpegLsNear", 12, 0},
                      Compression{gdcm::TransferSyntax::JPEG2000, "Jpeg2000", 12, 0},
                      Compression{gdcm::TransferSyntax::JPEGBaselineProcess1, "JpegBaseline8Quality50", 8, 16, 50},
                      Compression{gdcm::TransferSyntax::JPEGExtendedProcess2_4, "JpegExtended12Quality50", 12, 16, 50},
                      Compression{gdcm::TransferSyntax::JPEGLSNearLossless, "JpegLsNear3", 12, 3, 3}),
    [](const ::testing::TestParamInfo<Compression>& p) { return std::string(p.param.name); });

// Multi-frame files: one file holding the whole stack.
std::vector<std::uint8_t> allFrames(const std::vector<int>& order) {
  std::vector<std::uint8_t> bytes;
  for (int z : order) {
    const auto frame = slicePixels(z);
    bytes.insert(bytes.end(), frame.begin(), frame.end());
  }
  return bytes;
}

// An enhanced CT: per-frame positions (in an order that is not the slice order), the orientation,
// pixel spacing and rescale in the shared functional groups.
DicomSlice enhancedCt(const std::vector<int>& order) {
  DicomSlice s = baseSlice(0);
  s.frames = int(order.size());
  s.pixels = allFrames(order);
  s.slope = 1.0;
  s.intercept = -1024.0;
  for (int z : order) s.framePositions.push_back(glm::dvec3(-10.0, 20.0, 30.0 + 2.5 * z));
  return s;
}

TEST(VolumeIoDicom, AnEnhancedMultiFrameFileLoadsAsTheSeriesWouldVoxelExact) {
  test::ScratchDir dir;
  writeSeries(dir.path() / "series", ctSeries());
  const Volume series = loadVolume((dir.path() / "series").string());
  for (const bool compressed : {false, true}) {
    DicomSlice s = enhancedCt({2, 0, 3, 1});
    if (compressed) s.syntax = gdcm::TransferSyntax::JPEGLSLossless;
    const fs::path folder = dir.path() / (compressed ? "enhanced_jls" : "enhanced");
    fs::create_directories(folder);
    test::writeDicomSlice((folder / "ct.dcm").string(), s);
    const Volume v = loadVolume((folder / "ct.dcm").string());
    ASSERT_EQ(v.dims(), glm::ivec3(kCols, kRows, kSlices));
    EXPECT_EQ(v.dtype(), DType::Int16);
    EXPECT_FLOAT_EQ(v.spacing().x, 0.5f);
    EXPECT_FLOAT_EQ(v.spacing().y, 0.75f);
    EXPECT_FLOAT_EQ(v.spacing().z, 2.5f);
    ASSERT_EQ(v.bytes(), series.bytes());
    EXPECT_EQ(std::memcmp(v.data(), series.data(), v.bytes()), 0) << (compressed ? "JPEG-LS" : "raw");
    EXPECT_TRUE(v.orientation.known);
    EXPECT_EQ(v.orientation.origin, glm::vec3(10, -20, 30));
    EXPECT_EQ(v.orientation.axes[2], glm::vec3(0, 0, 1));
  }
  // Two frames at one position (echoes, phases): refused naming the frames.
  DicomSlice twice = enhancedCt({0, 1, 1, 2});
  fs::create_directories(dir.path() / "twice");
  test::writeDicomSlice((dir.path() / "twice" / "mr.dcm").string(), twice);
  loadError((dir.path() / "twice").string(), {"mr.dcm frame 2 and mr.dcm frame 3", "same position"});
  // A per-frame sequence that does not hold one item per frame.
  DicomSlice short3 = enhancedCt({0, 1, 2});
  short3.frames = 2;
  short3.pixels.resize(short3.pixels.size() * 2 / 3);
  fs::create_directories(dir.path() / "short");
  test::writeDicomSlice((dir.path() / "short" / "x.dcm").string(), short3);
  loadError((dir.path() / "short").string(), {"x.dcm", "Per-frame Functional Groups", "3 items for 2 frames"});
}

TEST(VolumeIoDicom, APlainMultiFrameFileIsStackedBySpacingBetweenSlices) {
  test::ScratchDir dir;
  DicomSlice s = baseSlice(0);
  s.modality = "NM";
  s.frames = kSlices;
  s.pixels = allFrames({0, 1, 2, 3});
  s.spacingBetweenSlices = 2.0;
  fs::create_directories(dir.path() / "nm");
  test::writeDicomSlice((dir.path() / "nm" / "nm.dcm").string(), s);
  const Volume v = loadVolume((dir.path() / "nm").string());
  ASSERT_EQ(v.dims(), glm::ivec3(kCols, kRows, kSlices));
  EXPECT_FLOAT_EQ(v.spacing().z, 2.0f);
  for (int z = 0; z < kSlices; ++z)
    ASSERT_EQ(v.as<std::int16_t>()[v.index(4, 3, z)], int(storedValue(4, 3, z))) << "frame " << z;
  EXPECT_EQ(v.orientation.origin, glm::vec3(10, -20, 30));
  // Without a spacing (nor per-frame positions), the frames cannot be placed.
  s.spacingBetweenSlices.reset();
  fs::create_directories(dir.path() / "nospacing");
  test::writeDicomSlice((dir.path() / "nospacing" / "nm.dcm").string(), s);
  loadError((dir.path() / "nospacing").string(), {"nm.dcm", "multi-frame", "Spacing Between Slices"});
}

TEST(VolumeIoDicom, AFileOfTheSeriesLoadsTheSeries) {
  test::ScratchDir dir;
  writeSeries(dir.path() / "ct", ctSeries());
  const Volume v = loadVolume((dir.path() / "ct" / "im0.dcm").string());
  EXPECT_EQ(v.dims(), glm::ivec3(kCols, kRows, kSlices));
}

TEST(VolumeIoDicom, SeveralSeriesAreListedAndOneIsPicked) {
  test::ScratchDir dir;
  const fs::path folder = dir.path() / "study";
  writeSeries(folder, ctSeries(), "a");
  std::vector<DicomSlice> other;
  for (int z = 0; z < 2; ++z) {
    DicomSlice s = baseSlice(z);
    s.seriesUid = "1.2.826.0.1.3680043.10.1234.2";
    s.description = "scout";
    other.push_back(s);
  }
  writeSeries(folder, other, "b");
  const std::string message =
      loadError(folder.string(), {"2 DICOM series", "--series", "1.2.826.0.1.3680043.10.1234.1",
                                  "1.2.826.0.1.3680043.10.1234.2", "\"scout\"", "4 slices of 6x5"});
  VolumeLoadOptions pick;
  pick.hints.series = "1.2.826.0.1.3680043.10.1234.2";
  EXPECT_EQ(loadVolume(folder.string(), pick).dims(), glm::ivec3(kCols, kRows, 2));
  // A file picks its own series.
  EXPECT_EQ(loadVolume((folder / "b0.dcm").string()).dims(), glm::ivec3(kCols, kRows, 2));
  EXPECT_EQ(loadVolume((folder / "a0.dcm").string()).dims(), glm::ivec3(kCols, kRows, kSlices));
  pick.hints.series = "9.9";
  loadError(folder.string(), {"no DICOM series '9.9'", "1.2.826.0.1.3680043.10.1234.1"}, pick);

  const VolumeFileInfo info = inspectVolume(folder.string());
  EXPECT_EQ(info.format, "DICOM");
  ASSERT_EQ(info.series.size(), 2u);
  EXPECT_EQ(info.chosenSeries, -1);
  EXPECT_EQ(info.dims, glm::ivec3(0));
  const VolumeFileInfo one = inspectVolume((folder / "a2.dcm").string());
  EXPECT_EQ(one.dims, glm::ivec3(kCols, kRows, kSlices));
  EXPECT_EQ(one.series[std::size_t(one.chosenSeries)].uid, "1.2.826.0.1.3680043.10.1234.1");
  EXPECT_EQ(one.description, "CT \"test series\"");
  EXPECT_FLOAT_EQ(one.spacing.z, 2.5f);
  EXPECT_TRUE(one.orientation.known);
  EXPECT_NE(one.type.find("uint16"), std::string::npos) << one.type;
  EXPECT_NE(one.type.find("int16"), std::string::npos) << one.type;
}

TEST(VolumeIoDicom, AScenePicksASeriesAndSavesIt) {
  const Scene s =
      sceneFromJson(R"({"volume": {"source": "study", "series": "1.2.826.0.1.3680043.10.1234.2"}})", "s.json", "/data");
  EXPECT_EQ(s.volume.hints.series, std::optional<std::string>("1.2.826.0.1.3680043.10.1234.2"));
  EXPECT_EQ(sceneFromJson(sceneToJson(s), "again.json").volume.hints.series, s.volume.hints.series);
  EXPECT_THROW((void)sceneFromJson(R"({"volume": {"source": "study", "series": ""}})", "e.json"), SceneError);
  EXPECT_THROW((void)sceneFromJson(R"({"volume": {"source": "study", "series": 7}})", "n.json"), SceneError);
}

TEST(VolumeIoDicom, MissingSlicesAreAMessage) {
  test::ScratchDir dir;
  std::vector<DicomSlice> slices;
  for (int z : {0, 1, 2, 4, 5}) slices.push_back(baseSlice(z));
  writeSeries(dir.path() / "gap", slices);
  loadError((dir.path() / "gap").string(), {"missing slices", "5 mm", "2.5 mm", "about 1 missing"});
}

TEST(VolumeIoDicom, IrregularSpacingIsAMessage) {
  test::ScratchDir dir;
  std::vector<DicomSlice> slices;
  for (int z = 0; z < 4; ++z) slices.push_back(baseSlice(z));
  slices[2].position->z += 0.4;
  writeSeries(dir.path() / "odd", slices);
  loadError((dir.path() / "odd").string(), {"irregular slice spacing"});
}

TEST(VolumeIoDicom, GantryTiltIsAMessage) {
  test::ScratchDir dir;
  std::vector<DicomSlice> slices;
  for (int z = 0; z < 4; ++z) {
    DicomSlice s = baseSlice(z);
    s.position->y += 0.6 * z;  // the slices shift along y as they advance along z: sheared
    s.tilt = 13.5;
    slices.push_back(s);
  }
  writeSeries(dir.path() / "tilt", slices);
  loadError((dir.path() / "tilt").string(), {"gantry tilt", "sideways", "degrees", "Gantry/Detector Tilt 13.5"});
}

TEST(VolumeIoDicom, TwoSlicesAtOnePositionAreAMessage) {
  test::ScratchDir dir;
  std::vector<DicomSlice> slices;
  for (int z = 0; z < 3; ++z) slices.push_back(baseSlice(z));
  DicomSlice echo = baseSlice(1);
  echo.instance = 9;
  slices.push_back(echo);
  writeSeries(dir.path() / "dup", slices);
  loadError((dir.path() / "dup").string(), {"same position", "keep one set"});
}

TEST(VolumeIoDicom, MixedImagesInOneSeriesAreAMessage) {
  test::ScratchDir dir;
  std::vector<DicomSlice> slices;
  for (int z = 0; z < 3; ++z) slices.push_back(baseSlice(z));
  slices[1].orientation = std::array<double, 6>{1, 0, 0, 0, 0, -1};  // a coronal localizer
  writeSeries(dir.path() / "mixed", slices);
  loadError((dir.path() / "mixed").string(), {"mixes images", "another orientation"});
}

TEST(VolumeIoDicom, HostileAndBrokenFilesAreRefusedByName) {
  test::ScratchDir dir;
  const auto one = [&](const std::string& name, DicomSlice s) {
    const fs::path folder = dir.path() / name;
    fs::create_directories(folder);
    test::writeDicomSlice((folder / "x.dcm").string(), s);
    return folder.string();
  };
  DicomSlice s = baseSlice(0);
  s.pixels.resize(10);
  loadError(one("truncated", s), {"x.dcm", "truncated", "Pixel Data holds 10 bytes", "need 60"});
  s = baseSlice(0);
  s.rows = 60000;
  s.columns = 60000;  // a claim of 7 GB behind 60 bytes
  loadError(one("huge", s), {"x.dcm", "60000x60000", "outside 1 to 16384"});
  s = baseSlice(0);
  s.samples = 3;
  s.photometric = "RGB";
  loadError(one("rgb", s), {"x.dcm", "RGB", "one grey value"});
  s = baseSlice(0);
  s.frames = 40;  // the pixels of one
  loadError(one("multi", s), {"x.dcm", "truncated", "40 frames of 6x5", "need 2400"});
  s = baseSlice(0);
  s.bitsAllocated = 12;
  loadError(one("bits", s), {"x.dcm", "Bits Allocated", "12"});
  s = baseSlice(0);
  s.slope = 0.0;
  loadError(one("slope", s), {"x.dcm", "Rescale Slope", "is 0"});
  s = baseSlice(0);
  s.orientation = std::array<double, 6>{1, 0, 0, 1, 0, 0};
  loadError(one("iop", s), {"x.dcm", "Image Orientation", "perpendicular"});
  {
    // Positions missing on a multi-slice series: no order can be made up.
    const fs::path folder = dir.path() / "nopos";
    std::vector<DicomSlice> slices{baseSlice(0), baseSlice(1)};
    slices[1].position.reset();
    writeSeries(folder, slices);
    loadError(folder.string(), {"no Image Position", "cannot be placed in order"});
  }
  // Files that are no DICOM at all, an empty folder, a .dcm that is text.
  const fs::path junk = dir.path() / "junk";
  fs::create_directories(junk);
  std::ofstream(junk / "readme.txt") << "not an image\n";
  loadError(junk.string(), {"holds no readable DICOM image", "1 files", "readme.txt"});
  fs::create_directories(dir.path() / "empty");
  loadError((dir.path() / "empty").string(), {"holds no readable DICOM image", "0 files"});
  std::ofstream(junk / "fake.dcm") << std::string(300, 'A');
  loadError((junk / "fake.dcm").string(), {"is no DICOM image"});
  {
    // A slice cut right after its meta header, or after its preamble: GDCM asserts (aborts) on
    // both, so the loader refuses them first (fuzz_dicom's finds).
    const std::string written = one("whole", baseSlice(0)) + "/x.dcm";
    std::ifstream in(written, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ASSERT_GT(bytes.size(), 144u);
    ASSERT_EQ(bytes.substr(128, 4), "DICM");
    const std::size_t groupLength =
        std::size_t(static_cast<unsigned char>(bytes[140])) | std::size_t(static_cast<unsigned char>(bytes[141])) << 8;
    for (const auto& [name, size, where] :
         {std::tuple<std::string, std::size_t, std::string>{"metaonly", 144 + groupLength, "meta header"},
          {"preambleonly", 132, "preamble"}}) {
      fs::create_directories(dir.path() / name);
      std::ofstream(dir.path() / name / "x.dcm", std::ios::binary) << bytes.substr(0, size);
      loadError((dir.path() / name).string(), {"x.dcm", "holds no data set", where});
    }
  }
  VolumeLoadOptions frame;
  frame.hints.frame = 2;
  writeSeries(dir.path() / "ct", ctSeries());
  loadError((dir.path() / "ct").string(), {"volume 2 is out of range", "only volume 0"}, frame);
}

// A header that claims a huge element in a small file costs no more memory than the file.
TEST(VolumeIoDicom, AHugeElementLengthInASmallFileIsRefused) {
  test::ScratchDir dir;
  writeSeries(dir.path() / "ct", {baseSlice(0)});
  std::string bytes;
  {
    std::ifstream in(dir.path() / "ct" / "im2.dcm", std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    bytes = ss.str();
  }
  // The series description's length field (explicit VR: tag, "LO", 2-byte length) made huge is
  // impossible for LO; the pixel data's 4-byte length is set to 0xFFFFFFF0 instead.
  const std::string pixelTag("\xe0\x7f\x10\x00", 4);
  const std::size_t at = bytes.rfind(pixelTag);
  ASSERT_NE(at, std::string::npos);
  const std::size_t length = at + 8;  // tag, VR "OW", 2 reserved bytes
  bytes[length] = '\xf0';
  bytes[length + 1] = bytes[length + 2] = bytes[length + 3] = '\xff';
  std::ofstream(dir.path() / "ct" / "im2.dcm", std::ios::binary) << bytes;
  loadError((dir.path() / "ct").string(), {"im2.dcm", "(7FE0,0010) claims 4294967280 bytes"});
}

TEST(VolumeIoDicom, FromMemoryAsFromDisk) {
  test::ScratchDir dir;
  writeSeries(dir.path() / "ct", ctSeries());
  std::vector<std::string> contents;
  MemoryFiles files;
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir.path() / "ct")) names.push_back(e.path().filename().string());
  contents.reserve(names.size());
  for (const auto& n : names) {
    std::ifstream in(dir.path() / "ct" / n, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    contents.push_back(ss.str());
    files.emplace("/mem/ct/" + n, contents.back());
  }
  const Volume disk = loadVolume((dir.path() / "ct").string());
  const Volume memory = loadVolumeFromMemory("/mem/ct", files);
  ASSERT_EQ(disk.bytes(), memory.bytes());
  EXPECT_EQ(std::memcmp(disk.data(), memory.data(), disk.bytes()), 0);
}

}  // namespace
}  // namespace vvrt
