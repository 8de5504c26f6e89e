// ctest-labels: unit
// The volume loaders (volume_io.h): every format, type and byte order round-trips exact voxel
// values; layouts come from hints, sidecars and file names in that order; every bad input is
// a VolumeError naming the file (and the field or line), never a crash; the shared Bucky and
// MNI volumes load with their known dims and spacing.
#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <string>
#include <vector>

#include "vvrt/raycast/error.h"
#include "vvrt/raycast/volume_io.h"
#include "vvrt/tests/fuzz/volume_io_test_files.h"
#include "vvrt/tests/raycast/volume_load_error.h"
#include "vvrt/tests/support/time_limit.h"

namespace vvrt {
namespace {

namespace fs = std::filesystem;
using namespace testfiles;

// Each test writes its files into a fresh folder of its own, removed afterwards.
class VolumeIo : public ::testing::Test {
 public:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("vvrt_volume_io_" + std::to_string(::getpid()) + "_" + info->test_suite_name() + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }
  std::string write(const std::string& name, std::string_view bytes) const {
    writeFile(dir_ / name, bytes);
    return file(name);
  }

  fs::path dir_;
};

VolumeLoadOptions hinted(glm::ivec3 dims, DType type, bool bigEndian) {
  VolumeLoadOptions o;
  o.hints.dims = dims;
  o.hints.dtype = type;
  o.hints.bigEndian = bigEndian;
  return o;
}

template <class T>
void expectVoxels(const Volume& v, const std::vector<T>& expected) {
  ASSERT_EQ(v.voxelCount(), expected.size());
  ASSERT_EQ(v.bytes(), expected.size() * sizeof(T));
  // Bitwise, so that float values are compared exactly too.
  EXPECT_EQ(std::memcmp(v.data(), expected.data(), v.bytes()), 0);
}

template <class T>
constexpr DType dtypeOf() {
  if constexpr (std::is_same_v<T, std::uint8_t>) return DType::UInt8;
  else if constexpr (std::is_same_v<T, std::uint16_t>) return DType::UInt16;
  else if constexpr (std::is_same_v<T, std::int16_t>) return DType::Int16;
  else return DType::Float32;
}

template <class T>
std::int16_t niftiTypeOf() {
  if constexpr (std::is_same_v<T, std::uint8_t>) return 2;
  else if constexpr (std::is_same_v<T, std::uint16_t>) return 512;
  else if constexpr (std::is_same_v<T, std::int16_t>) return 4;
  else return 16;
}

template <class T>
const char* nrrdTypeOf() {
  if constexpr (std::is_same_v<T, std::uint8_t>) return "uchar";
  else if constexpr (std::is_same_v<T, std::uint16_t>) return "unsigned short";
  else if constexpr (std::is_same_v<T, std::int16_t>) return "int16";
  else return "float";
}

constexpr glm::ivec3 kDims(5, 4, 3);
constexpr std::size_t kCount = 5 * 4 * 3;

// ---------------------------------------------------------------------------------------------
// File names

TEST(VolumeIoFileName, ReadsDimsAndType) {
  glm::ivec3 d;
  std::optional<DType> t;
  ASSERT_TRUE(layoutFromFileName("data/engine_256x256x128_uint8.raw", d, t));
  EXPECT_EQ(d, glm::ivec3(256, 256, 128));
  EXPECT_EQ(t, DType::UInt8);
  ASSERT_TRUE(layoutFromFileName("bucky32x32x32.raw", d, t));
  EXPECT_EQ(d, glm::ivec3(32));
  EXPECT_FALSE(t.has_value());
  // Only the file name counts, not the folders.
  ASSERT_TRUE(layoutFromFileName("/a/scan_9x9x9/ct_10X20x30_int16.raw", d, t));
  EXPECT_EQ(d, glm::ivec3(10, 20, 30));
  EXPECT_EQ(t, DType::Int16);
  ASSERT_TRUE(layoutFromFileName("head-64x64x32-float32.raw", d, t));
  EXPECT_EQ(t, DType::Float32);
  ASSERT_TRUE(layoutFromFileName("torso_512x512x189_ushort.raw", d, t));
  EXPECT_EQ(t, DType::UInt16);
  EXPECT_FALSE(layoutFromFileName("/a/scan_9x9x9/nodims.raw", d, t));
  EXPECT_FALSE(layoutFromFileName("flat_256x256.raw", d, t));
  EXPECT_FALSE(layoutFromFileName("zero_0x5x5.raw", d, t));
  EXPECT_FALSE(layoutFromFileName("big_99999999999x1x1.raw", d, t));
  EXPECT_FALSE(layoutFromFileName("time_4x4x4x10.raw", d, t));
}

// ---------------------------------------------------------------------------------------------
// Headerless raw

template <class T>
void rawRoundTrip(VolumeIo& test, const std::string& name, bool bigEndian) {
  const auto values = pattern<T>(kCount);
  const std::string path = test.write(name, bytesOf(values, bigEndian));
  const Volume v = loadVolume(path, hinted(kDims, dtypeOf<T>(), bigEndian));
  EXPECT_EQ(v.dims(), kDims);
  EXPECT_EQ(v.dtype(), dtypeOf<T>());
  EXPECT_EQ(v.name, path);
  EXPECT_EQ(v.histogram().size(), 256u);
  expectVoxels(v, values);
}

TEST_F(VolumeIo, RawRoundTripsEveryTypeAndByteOrder) {
  for (bool be : {false, true}) {
    SCOPED_TRACE(be ? "big endian" : "little endian");
    const std::string suffix = be ? "_be.raw" : "_le.raw";
    rawRoundTrip<std::uint8_t>(*this, "u8" + suffix, be);
    rawRoundTrip<std::uint16_t>(*this, "u16" + suffix, be);
    rawRoundTrip<std::int16_t>(*this, "i16" + suffix, be);
    rawRoundTrip<float>(*this, "f32" + suffix, be);
  }
}

TEST_F(VolumeIo, RawLayoutFromFileName) {
  const auto u16 = pattern<std::uint16_t>(kCount);
  const Volume a = loadVolume(write("t_5x4x3_uint16.raw", bytesOf(u16, false)));
  EXPECT_EQ(a.dims(), kDims);
  EXPECT_EQ(a.dtype(), DType::UInt16);
  expectVoxels(a, u16);

  const auto u8 = pattern<std::uint8_t>(kCount);
  const Volume b = loadVolume(write("b5x4x3.raw", bytesOf(u8, false)));  // no type: uint8
  EXPECT_EQ(b.dtype(), DType::UInt8);
  EXPECT_EQ(b.spacing(), glm::vec3(1.0f));
  expectVoxels(b, u8);
}

TEST_F(VolumeIo, RawSidecarGivesLayout) {
  const auto values = pattern<std::int16_t>(kCount);
  const std::string path = write("scan.raw", bytesOf(values, true));
  write("scan.raw.json",
        R"({"dims": [5, 4, 3], "dtype": "int16", "endian": "big", "spacing": [0.5, 1, 2], "range": [-100, 900]})");
  const Volume v = loadVolume(path);
  EXPECT_EQ(v.dims(), kDims);
  EXPECT_EQ(v.dtype(), DType::Int16);
  EXPECT_EQ(v.spacing(), glm::vec3(0.5f, 1.0f, 2.0f));
  EXPECT_EQ(v.valueRange(), glm::vec2(-100.0f, 900.0f));
  expectVoxels(v, values);
}

TEST_F(VolumeIo, RawLayoutPrecedenceIsHintsThenSidecarThenName) {
  // The name says 2x2x2 uint8 (8 bytes); the file holds 4x2x1 uint16 (16 bytes) as the sidecar says.
  const auto values = pattern<std::uint16_t>(8);
  const std::string path = write("p_2x2x2_uint8.raw", bytesOf(values, false));
  write("p_2x2x2_uint8.raw.json", R"({"dims": [4, 2, 1], "dtype": "uint16", "spacing": [1, 2, 3]})");
  const Volume sidecar = loadVolume(path);
  EXPECT_EQ(sidecar.dims(), glm::ivec3(4, 2, 1));
  EXPECT_EQ(sidecar.dtype(), DType::UInt16);
  expectVoxels(sidecar, values);

  // Hints beat the sidecar, field by field: dims from the hints, dtype still from the sidecar.
  VolumeLoadOptions o;
  o.hints.dims = glm::ivec3(2, 4, 1);
  o.hints.spacing = glm::vec3(3.0f, 2.0f, 1.0f);
  const Volume hinted = loadVolume(path, o);
  EXPECT_EQ(hinted.dims(), glm::ivec3(2, 4, 1));
  EXPECT_EQ(hinted.dtype(), DType::UInt16);
  EXPECT_EQ(hinted.spacing(), glm::vec3(3.0f, 2.0f, 1.0f));

  // The sidecar's type with the name's dims: 2x2x2 uint16 is 16 bytes too.
  write("p_2x2x2_uint8.raw.json", R"({"dtype": "uint16"})");
  const Volume mixed = loadVolume(path);
  EXPECT_EQ(mixed.dims(), glm::ivec3(2, 2, 2));
  EXPECT_EQ(mixed.dtype(), DType::UInt16);
}

TEST_F(VolumeIo, RawSidecarErrorsNameTheFieldAndTheSidecar) {
  const std::string path = write("s_2x2x2.raw", std::string(8, '\0'));
  const std::string sidecar = path + ".json";
  struct Case {
    const char* json;
    const char* expected;
  };
  const Case cases[] = {
      {R"({"dimz": [2, 2, 2]})", "dimz"},
      {R"({"dims": "2x2x2"})", "dims"},
      {R"({"dims": [2, 2]})", "dims"},
      {R"({"dims": [2, 2, 2.5]})", "dims"},
      {R"({"dims": [2, 0, 2]})", "dims"},
      {R"({"dims": [2, 2, 99999999999]})", "dims"},
      {R"({"dtype": 8})", "dtype"},
      {R"({"dtype": "double"})", "dtype"},
      {R"({"endian": "middle"})", "endian"},
      {R"({"endian": true})", "endian"},
      {R"({"spacing": [1, 1]})", "spacing"},
      {R"({"spacing": [1, -1, 1]})", "spacing"},
      {R"({"spacing": [1, "1", 1]})", "spacing"},
      {R"({"range": [5, 1]})", "range"},
      {R"({"range": 5})", "range"},
      {R"({"dims": [2, 2, 2],})", "not valid JSON"},
      {R"([2, 2, 2])", "JSON object"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.json);
    writeFile(sidecar, c.json);
    const std::string message = loadError(path, {sidecar, c.expected});
  }
}

TEST_F(VolumeIo, RawSizeMismatchNamesBothSizes) {
  const std::string shortFile = write("short_4x4x4_uint16.raw", std::string(100, '\0'));
  loadError(shortFile, {"100", "128", "too short"});
  const std::string longFile = write("long_4x4x4_uint8.raw", std::string(65, '\0'));
  loadError(longFile, {"65", "64", "too long"});
  const std::string empty = write("empty_4x4x4.raw", "");
  loadError(empty, {"0", "64"});
}

TEST_F(VolumeIo, RawWithoutLayoutIsAnError) {
  const std::string path = write("mystery.raw", std::string(64, '\0'));
  loadError(path, {"layout", "mystery.raw.json"});
  VolumeLoadOptions o;
  o.hints.dims = glm::ivec3(4, 0, 4);
  loadError(path, {"4x0x4"}, o);
  o.hints.dims = glm::ivec3(4, 4, 4);
  o.hints.spacing = glm::vec3(1.0f, std::nanf(""), 1.0f);
  loadError(path, {"spacing"}, o);
  o.hints.spacing.reset();
  o.hints.valueRange = glm::vec2(2.0f, 1.0f);
  o.hints.dtype = DType::UInt8;
  loadError(path, {"range"}, o);
}

TEST_F(VolumeIo, HugeDimensionsFailFastOnTheFileSize) {
  const std::string path = write("tiny.raw", std::string(64, '\0'));
  const auto start = test::ProcessCpuClock::now();
  loadError(path, {"64", "1000000000000000"}, hinted(glm::ivec3(100000), DType::UInt8, false));
  // A product that overflows 64 bits.
  loadError(path, {"overflow"}, hinted(glm::ivec3(std::numeric_limits<int>::max()), DType::Float32, false));
  const std::string nrrd =
      write("huge.nrrd", "NRRD0004\ntype: float\ndimension: 3\nsizes: 100000 100000 100000\nencoding: raw\n\n" +
                             std::string(64, '\0'));
  loadError(nrrd, {"truncated"});
  const std::string gz =
      write("huge_gz.nrrd", "NRRD0004\ntype: float\ndimension: 3\nsizes: 100000 100000 100000\nencoding: gzip\n\n" +
                                gzipped(std::string(64, '\0')));
  loadError(gz, {"gzip"});
  NiftiSpec spec;
  spec.dim = {3, 32767, 32767, 32767, 1, 1, 1, 1};
  spec.datatype = 16;
  const std::string nii = write("huge.nii", niftiHeader(spec) + std::string(64, '\0'));
  loadError(nii, {"truncated"});
  const std::string niiGz = write("huge.nii.gz", gzipped(niftiHeader(spec) + std::string(64, '\0')));
  loadError(niiGz, {"gzip"});
  // Nothing was allocated or read: all of this takes far less than a second; a loader that
  // tried to read the claimed sizes would take minutes (a hang guard in CPU time, scaled under
  // sanitizers).
  EXPECT_LT(test::ProcessCpuClock::now() - start, test::scaledTimeLimit(std::chrono::seconds(2)));
}

TEST_F(VolumeIo, MissingFileSaysNoSuchFile) {
  for (const char* name : {"absent.raw", "absent.nrrd", "absent.nii.gz", "absent.dat"}) {
    loadError(file(name), {"no such file"});
  }
  fs::create_directories(dir_ / "folder.nrrd");
  loadError(file("folder.nrrd"), {"directory"});
  const std::string header = write(
      "detached.nhdr", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\ndata file: missing.raw\n");
  loadError(header, {"missing.raw", "no such file"});
}

TEST_F(VolumeIo, Float32NonFiniteVoxelsAreCountedAndGetDensityZero) {
  std::vector<float> values = {
      1.0f, std::nanf(""), 3.0f, std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(),
      5.0f, 2.0f,          4.0f};
  const std::string path = write("nan_2x2x2_float32.raw", bytesOf(values, false));
  const Volume v = loadVolume(path);
  EXPECT_EQ(v.sanitizedVoxels, 3u);
  EXPECT_EQ(v.valueRange(), glm::vec2(1.0f, 5.0f));  // NaN and ±Inf left out
  EXPECT_EQ(v.density(1, 0, 0), 0.0f);
  EXPECT_EQ(v.density(1, 1, 0), 0.0f);
  EXPECT_EQ(v.density(1, 0, 1), 1.0f);

  // With a given range the replaced voxels take its low end, density 0 too.
  VolumeLoadOptions o;
  o.hints.valueRange = glm::vec2(0.0f, 10.0f);
  const Volume r = loadVolume(path, o);
  EXPECT_EQ(r.sanitizedVoxels, 3u);
  EXPECT_EQ(r.density(1, 0, 0), 0.0f);
  EXPECT_FLOAT_EQ(r.density(0, 0, 0), 0.1f);
}

TEST_F(VolumeIo, ValueRangeIsComputedUnlessGiven) {
  const std::vector<std::int16_t> values = {-300, 10, 20, 1200, 0, 0, 0, 0};
  const std::string path = write("r_2x2x2_int16.raw", bytesOf(values, false));
  EXPECT_EQ(loadVolume(path).valueRange(), glm::vec2(-300.0f, 1200.0f));
  VolumeLoadOptions o;
  o.hints.valueRange = glm::vec2(-1000.0f, 3000.0f);
  EXPECT_EQ(loadVolume(path, o).valueRange(), glm::vec2(-1000.0f, 3000.0f));
}

TEST_F(VolumeIo, ProgressReachesOneAndCancelStops) {
  // 2.5 MiB of uint8: several chunks.
  const glm::ivec3 dims(256, 256, 40);
  const std::string path = write("big_256x256x40.raw", std::string(256 * 256 * 40, '\x07'));
  std::vector<float> seen;
  VolumeLoadOptions o;
  o.progress = [&](float f) { seen.push_back(f); };
  const Volume v = loadVolume(path, o);
  EXPECT_EQ(v.dims(), dims);
  ASSERT_GE(seen.size(), 2u);
  for (std::size_t i = 1; i < seen.size(); ++i) EXPECT_GE(seen[i], seen[i - 1]);
  EXPECT_EQ(seen.back(), 1.0f);

  std::atomic<bool> cancel{false};
  VolumeLoadOptions c;
  c.cancel = &cancel;
  c.progress = [&](float) { cancel = true; };  // cancel after the first chunk
  loadError(path, {"cancelled"}, c);
}

// ---------------------------------------------------------------------------------------------
// NRRD

std::string nrrdHeader(const std::string& type, const std::string& encoding, bool bigEndian,
                       const std::string& extra = "") {
  return "NRRD0004\n# written by the test\ntype: " + type +
         "\ndimension: 3\nsizes: 5 4 3\nendian: " + (bigEndian ? "big" : "little") + "\nencoding: " + encoding + "\n" +
         extra;
}

template <class T>
void nrrdRoundTrips(VolumeIo& test) {
  for (bool be : {false, true}) {
    SCOPED_TRACE(std::string(nrrdTypeOf<T>()) + (be ? " big" : " little"));
    const auto values = pattern<T>(kCount);
    const std::string data = bytesOf(values, be);
    const std::string tag =
        std::string(dtypeOf<T>() == DType::UInt8 ? "u8" : toString(dtypeOf<T>())) + (be ? "be" : "le");
    const std::string raw = test.write(tag + ".nrrd", nrrdHeader(nrrdTypeOf<T>(), "raw", be) + "\n" + data);
    const std::string gz = test.write(tag + "_gz.nrrd", nrrdHeader(nrrdTypeOf<T>(), "gzip", be) + "\n" + gzipped(data));
    test.write(tag + ".data", data);
    const std::string nhdr =
        test.write(tag + ".nhdr", nrrdHeader(nrrdTypeOf<T>(), "raw", be, "data file: " + tag + ".data\n"));
    test.write(tag + ".data.gz", gzipped(data));
    const std::string nhdrGz =
        test.write(tag + "_gz.nhdr", nrrdHeader(nrrdTypeOf<T>(), "gz", be, "data file: " + tag + ".data.gz\n"));
    for (const std::string& path : {raw, gz, nhdr, nhdrGz}) {
      SCOPED_TRACE(path);
      const Volume v = loadVolume(path);
      EXPECT_EQ(v.dims(), kDims);
      EXPECT_EQ(v.dtype(), dtypeOf<T>());
      EXPECT_EQ(v.name, path);
      expectVoxels(v, values);
    }
  }
}

TEST_F(VolumeIo, NrrdRoundTripsEveryTypeByteOrderAndEncoding) {
  nrrdRoundTrips<std::uint8_t>(*this);
  nrrdRoundTrips<std::uint16_t>(*this);
  nrrdRoundTrips<std::int16_t>(*this);
  nrrdRoundTrips<float>(*this);
}

TEST_F(VolumeIo, NrrdTypeAliasesAndCrlf) {
  const std::vector<std::int16_t> values = pattern<std::int16_t>(8);
  for (const char* type : {"short", "short int", "signed short", "signed  short int", "int16_t"}) {
    SCOPED_TRACE(type);
    const std::string path = write(
        "alias.nrrd", "NRRD0005\r\nType: " + std::string(type) +
                          "\r\ndimension: 3\r\nsizes: 2 2 2\r\nendian: little\r\nencoding: raw\r\nkey:=value\r\n\r\n" +
                          bytesOf(values, false));
    expectVoxels(loadVolume(path), values);
  }
}

TEST_F(VolumeIo, NrrdSpacingFromSpacingsAndSpaceDirections) {
  const std::string data(kCount, '\x10');
  const std::string a =
      write("spacings.nrrd", nrrdHeader("uchar", "raw", false, "spacings: 0.5 nan -2\n") + "\n" + data);
  EXPECT_EQ(loadVolume(a).spacing(), glm::vec3(0.5f, 1.0f, 2.0f));
  const std::string b = write(
      "directions.nrrd",
      nrrdHeader(
          "uchar", "raw", false,
          "space: left-posterior-superior\nspace directions: (0,0,3) (0, 4 ,0) (1.5,2,0)\nspace origin: (1,2,3)\n") +
          "\n" + data);
  EXPECT_EQ(loadVolume(b).spacing(), glm::vec3(3.0f, 4.0f, 2.5f));
  const std::string c =
      write("none.nrrd", nrrdHeader("uchar", "raw", false, "space directions: none (0,2,0) none\n") + "\n" + data);
  EXPECT_EQ(loadVolume(c).spacing(), glm::vec3(1.0f, 2.0f, 1.0f));
  // The user's spacing wins over the header's.
  VolumeLoadOptions o;
  o.hints.spacing = glm::vec3(7.0f, 8.0f, 9.0f);
  EXPECT_EQ(loadVolume(b, o).spacing(), glm::vec3(7.0f, 8.0f, 9.0f));
}

TEST_F(VolumeIo, NrrdByteSkipAndLineSkip) {
  const auto values = pattern<std::uint16_t>(kCount);
  const std::string data = bytesOf(values, true);
  write("skip.data", "two lines\nof text\nXYZ" + data);
  const std::string a =
      write("skip.nhdr", nrrdHeader("ushort", "raw", true, "line skip: 2\nbyte skip: 3\ndata file: skip.data\n"));
  expectVoxels(loadVolume(a), values);
  write("end.data", std::string(17, 'j') + data);
  const std::string b = write("end.nhdr", nrrdHeader("ushort", "raw", true, "byte skip: -1\ndata file: ./end.data\n"));
  expectVoxels(loadVolume(b), values);
  const std::string c =
      write("skip_gz.nrrd", nrrdHeader("ushort", "gzip", true, "byte skip: 5\n") + "\n" + gzipped("12345" + data));
  expectVoxels(loadVolume(c), values);
  // Data given as an absolute path.
  const std::string d =
      write("abs.nhdr", nrrdHeader("ushort", "raw", true, "byte skip: -1\ndata file: " + file("end.data") + "\n"));
  expectVoxels(loadVolume(d), values);
}

TEST_F(VolumeIo, NrrdBadHeadersNameTheFileAndTheLine) {
  const std::string data(kCount * 4, '\0');
  struct Case {
    std::string header;
    std::vector<std::string> expected;
  };
  const std::vector<Case> cases = {
      {"NRRX0004\ntype: uchar\n", {":1:", "magic"}},
      {"\x89PNG\r\n\x1a\n", {":1:", "magic"}},
      {"NRRD0004\ntype: uchar\nthis is not a field\n", {":3:", "field"}},
      {"NRRD0004\ntype: quad\ndimension: 3\nsizes: 5 4 3\nencoding: raw\n", {":2:", "quad", "type"}},
      {"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 5 4 3\nencoding: hex\n", {":5:", "hex", "encoding"}},
      {"NRRD0004\ntype: uchar\ndimension: 2\nsizes: 5 4\nencoding: raw\n", {":3:", "dimension 2"}},
      {"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 5 4\nencoding: raw\n", {":4:", "sizes"}},
      {"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 5 -4 3\nencoding: raw\n", {":4:", "sizes", "-4"}},
      {"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 5 4 x\nencoding: raw\n", {":4:", "sizes"}},
      {"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 5 4 3\nendian: middle\nencoding: raw\n", {":5:", "endian"}},
      {"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 5 4 3\nspacings: 1 0 1\nencoding: raw\n", {":5:", "spacings"}},
      {"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 5 4 3\nspace directions: (1,0,0) (0,0,0) (0,0,1)\nencoding: raw\n",
       {":5:", "space directions"}},
      {"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 5 4 3\nspace directions: (1,0,0) (0,1 none\nencoding: raw\n",
       {":5:", "space directions"}},
      {"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 5 4 3\n", {"encoding"}},
      {"NRRD0004\ntype: uchar\ndimension: 3\nencoding: raw\n", {"sizes"}},
      {"NRRD0004\ndimension: 3\nsizes: 5 4 3\nencoding: raw\n", {"type"}},
      {"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 5 4 3\nencoding: gzip\nbyte skip: -1\n", {"byte skip"}},
      {"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 5 4 3\nencoding: raw\nbyte skip: -7\n", {":6:", "byte skip"}},
      {"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 5 4 3\nencoding: raw\ndata file: LIST\n", {":6:", "data file"}},
  };
  int i = 0;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.header);
    const std::string path = write("bad" + std::to_string(i++) + ".nrrd", c.header + "\n" + data);
    std::vector<std::string> parts = c.expected;
    std::string message;
    try {
      (void)loadVolume(path);
      ADD_FAILURE() << "no error";
    } catch (const VolumeError& e) {
      message = e.what();
    }
    EXPECT_NE(message.find(path), std::string::npos) << message;
    for (const auto& p : parts) EXPECT_NE(message.find(p), std::string::npos) << "lacks '" << p << "': " << message;
  }
  // A header with no empty line and no data file: binary data runs into it.
  const std::string noBlank = write(
      "noblank.nrrd", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 5 4 3\nencoding: raw\n" + std::string(10, '\x01'));
  loadError(noBlank, {"binary"});
  const std::string noData = write("nodata.nrrd", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 5 4 3\nencoding: raw\n");
  loadError(noData, {"data"});
}

TEST_F(VolumeIo, NrrdCorruptAndTruncatedData) {
  const auto values = pattern<std::uint16_t>(kCount);
  const std::string data = bytesOf(values, false);
  const std::string header = nrrdHeader("ushort", "raw", false) + "\n";
  loadError(write("trunc.nrrd", header + data.substr(0, data.size() - 1)), {"truncated", "120", "119"});
  // Trailing bytes after the voxels are allowed, as teem allows them.
  expectVoxels(loadVolume(write("trail.nrrd", header + data + "\n")), values);

  const std::string gzHeader = nrrdHeader("ushort", "gzip", false) + "\n";
  std::string gz = gzipped(data);
  loadError(write("gztrunc.nrrd", gzHeader + gz.substr(0, gz.size() / 2)), {"truncated"});
  std::string corrupt = gz;
  for (std::size_t i = 12; i < corrupt.size() - 8; i += 3) corrupt[i] = static_cast<char>(corrupt[i] ^ 0x5a);
  loadError(write("gzcorrupt.nrrd", gzHeader + corrupt), {"gzip"});
  loadError(write("gznot.nrrd", gzHeader + data), {"gzip"});
  // Short gzip data of a stream that holds fewer voxels than the header says.
  loadError(write("gzshort.nrrd", gzHeader + gzipped(data.substr(0, 50))), {"truncated", "50"});
}

// ---------------------------------------------------------------------------------------------
// NIfTI-1

template <class T>
void niftiRoundTrips(VolumeIo& test) {
  for (bool be : {false, true}) {
    for (bool gz : {false, true}) {
      SCOPED_TRACE(std::string(toString(dtypeOf<T>())) + (be ? " big" : " little") + (gz ? " gzip" : ""));
      const auto values = pattern<T>(kCount);
      NiftiSpec spec;
      spec.dim = {3, 5, 4, 3, 1, 1, 1, 1};
      spec.datatype = niftiTypeOf<T>();
      spec.bitpix = std::int16_t(8 * sizeof(T));
      spec.pixdim = {1, 0.75f, 1.25f, 2.0f, 1, 1, 1, 1};
      spec.bigEndian = be;
      const std::string bytes = niftiHeader(spec) + bytesOf(values, be);
      const std::string name = std::string(toString(dtypeOf<T>())) + (be ? "_be" : "_le") + (gz ? ".nii.gz" : ".nii");
      const std::string path = test.write(name, gz ? gzipped(bytes) : bytes);
      const Volume v = loadVolume(path);
      EXPECT_EQ(v.dims(), kDims);
      EXPECT_EQ(v.dtype(), dtypeOf<T>());
      EXPECT_EQ(v.spacing(), glm::vec3(0.75f, 1.25f, 2.0f));
      EXPECT_EQ(v.name, path);
      expectVoxels(v, values);
    }
  }
}

TEST_F(VolumeIo, NiftiRoundTripsEveryTypeByteOrderAndCompression) {
  niftiRoundTrips<std::uint8_t>(*this);
  niftiRoundTrips<std::uint16_t>(*this);
  niftiRoundTrips<std::int16_t>(*this);
  niftiRoundTrips<float>(*this);
}

TEST_F(VolumeIo, NiftiConvertsOtherTypesToFloat) {
  NiftiSpec spec;
  spec.dim = {3, 2, 2, 1, 1, 1, 1, 1};
  spec.bigEndian = true;
  {
    spec.datatype = 256;  // int8
    spec.bitpix = 8;
    const std::vector<std::int8_t> v = {-128, -1, 0, 127};
    const Volume vol = loadVolume(write("i8.nii", niftiHeader(spec) + bytesOf(v, true)));
    EXPECT_EQ(vol.dtype(), DType::Float32);
    expectVoxels(vol, std::vector<float>{-128, -1, 0, 127});
  }
  {
    spec.datatype = 8;  // int32
    spec.bitpix = 32;
    const std::vector<std::int32_t> v = {-100000, 7, 1 << 20, 0};
    expectVoxels(loadVolume(write("i32.nii", niftiHeader(spec) + bytesOf(v, true))),
                 std::vector<float>{-100000, 7, 1 << 20, 0});
  }
  {
    spec.datatype = 64;  // float64; 1e300 does not fit a float: it becomes Inf, then sanitised
    spec.bitpix = 64;
    const std::vector<double> v = {0.25, -3.5, 1e300, 8.0};
    const Volume vol = loadVolume(write("f64.nii", niftiHeader(spec) + bytesOf(v, true)));
    EXPECT_EQ(vol.sanitizedVoxels, 1u);
    expectVoxels(vol, std::vector<float>{0.25f, -3.5f, -3.5f, 8.0f});
  }
}

TEST_F(VolumeIo, NiftiSpacingFromPixdim) {
  NiftiSpec spec;
  spec.dim = {3, 2, 2, 2, 1, 1, 1, 1};
  spec.pixdim = {-1, -0.5f, 0.0f, 3.0f, 1, 1, 1, 1};  // negative: |.|, zero: unknown → 1
  const Volume v = loadVolume(write("pix.nii", niftiHeader(spec) + std::string(8, '\x01')));
  EXPECT_EQ(v.spacing(), glm::vec3(0.5f, 1.0f, 3.0f));
  spec.pixdim[2] = std::numeric_limits<float>::infinity();
  loadError(write("pixinf.nii", niftiHeader(spec) + std::string(8, '\x01')), {"pixdim[2]"});
  // dim[0] = 4 with dim[4] = 1 is still a 3-D volume.
  spec.pixdim[2] = 1.0f;
  spec.dim = {4, 2, 2, 2, 1, 1, 1, 1};
  EXPECT_EQ(loadVolume(write("dim4.nii", niftiHeader(spec) + std::string(8, '\x01'))).dims(), glm::ivec3(2));
}

TEST_F(VolumeIo, NiftiScaling) {
  NiftiSpec spec;
  spec.dim = {3, 2, 2, 1, 1, 1, 1, 1};
  spec.slope = 2.0f;
  spec.inter = -1.0f;
  {  // float32: scaled at load
    spec.datatype = 16;
    spec.bitpix = 32;
    const Volume v = loadVolume(write("f.nii", niftiHeader(spec) + bytesOf(std::vector<float>{0, 1, 2, 3}, false)));
    expectVoxels(v, std::vector<float>{-1, 1, 3, 5});
    EXPECT_EQ(v.valueRange(), glm::vec2(-1.0f, 5.0f));
  }
  {  // int16, positive slope: stored values and densities kept; a given range is physical
    spec.datatype = 4;
    spec.bitpix = 16;
    const std::vector<std::int16_t> raw = {0, 10, 20, 30};
    const std::string path = write("s.nii", niftiHeader(spec) + bytesOf(raw, false));
    const Volume v = loadVolume(path);
    EXPECT_EQ(v.dtype(), DType::Int16);
    expectVoxels(v, raw);
    EXPECT_FLOAT_EQ(v.density(1, 0, 0), 1.0f / 3.0f);
    VolumeLoadOptions o;
    o.hints.valueRange = glm::vec2(-1.0f, 79.0f);  // physical: stored 0 .. 40
    EXPECT_FLOAT_EQ(loadVolume(path, o).density(1, 1, 0), 0.75f);
    // negative slope: loads as float32 physical values
    spec.slope = -1.0f;
    spec.inter = 0.0f;
    const Volume n = loadVolume(write("n.nii", niftiHeader(spec) + bytesOf(raw, false)));
    EXPECT_EQ(n.dtype(), DType::Float32);
    expectVoxels(n, std::vector<float>{0.0f, -10, -20, -30});
  }
  {  // uint8: density v/255 whatever the scaling
    spec.datatype = 2;
    spec.bitpix = 8;
    spec.slope = 3.0f;
    const Volume v = loadVolume(write("u.nii", niftiHeader(spec) + std::string("\x00\x33\x66\xff", 4)));
    EXPECT_FLOAT_EQ(v.density(1, 0, 0), 0.2f);
  }
}

TEST_F(VolumeIo, NiftiBadHeadersNameTheFileAndTheField) {
  const std::string data(64, '\0');
  auto with = [&](const std::string& name, NiftiSpec s, std::initializer_list<std::string> parts, bool gz = false) {
    SCOPED_TRACE(name);
    const std::string bytes = niftiHeader(s) + data;
    loadError(write(name, gz ? gzipped(bytes) : bytes), parts);
  };
  NiftiSpec base;
  base.dim = {3, 4, 4, 4, 1, 1, 1, 1};
  NiftiSpec s = base;
  s.dim = {5, 4, 4, 4, 1, 3, 1, 1};
  with("vector.nii", s, {"dim[5] = 3", "scalar"});
  with("vector.nii.gz", s, {"dim[5] = 3"}, true);
  s = base;
  s.dim = {2, 4, 4, 1, 1, 1, 1, 1};
  with("flat.nii", s, {"dim[0] = 2"});
  s.dim = {9, 4, 4, 4, 1, 1, 1, 1};
  with("dim9.nii", s, {"dim[0] = 9"});
  s.dim = {3, 4, 0, 4, 1, 1, 1, 1};
  with("dim0.nii", s, {"dim[2] = 0"});
  s = base;
  s.datatype = 128;  // RGB24
  with("rgb.nii", s, {"datatype 128", "RGB"});
  s.datatype = 1792;  // complex128
  with("complex.nii", s, {"datatype 1792"});
  s = base;
  s.magic = "abc";
  with("magic.nii", s, {"magic"});
  s.magic = std::string("ni1\0", 4);
  with("pair.nii", s, {"ni1"});
  s = base;
  s.sizeofHdr = 540;
  with("nifti2.nii", s, {"NIfTI-2"});
  s.sizeofHdr = 123;
  with("sizeof.nii", s, {"sizeof_hdr", "123"});
  s = base;
  s.voxOffset = std::nanf("");
  with("voxnan.nii", s, {"vox_offset"});
  s.voxOffset = 100.0f;
  with("voxsmall.nii", s, {"vox_offset"});
  s.voxOffset = 1e20f;
  with("voxhuge.nii", s, {"vox_offset"});
  s.voxOffset = 1000.0f;
  with("voxpast.nii", s, {"truncated"});
  // Truncated data, short files, corrupt gzip, gzip in a .nii.
  const std::string header = niftiHeader(base);
  loadError(write("trunc.nii", header + std::string(63, '\0')), {"truncated", "63", "64"});
  loadError(write("trunc.nii.gz", gzipped(header + std::string(63, '\0'))), {"truncated"});
  loadError(write("short.nii", header.substr(0, 200)), {"too short", "200"});
  loadError(write("empty.nii", ""), {"too short"});
  std::string gz = gzipped(header + data);
  loadError(write("gzcut.nii.gz", gz.substr(0, 30)), {});
  for (std::size_t i = 10; i < gz.size() - 8; ++i) gz[i] = static_cast<char>(gz[i] ^ 0x33);
  loadError(write("gzbad.nii.gz", gz), {"gzip"});
  loadError(write("named.nii", gzipped(header + data)), {".nii.gz"});
}

// ---------------------------------------------------------------------------------------------
// The shared volumes

std::string sharedFile(const std::string& name) {
  const fs::path p = fs::path(VVRT_SHARED_DATA) / name;
  return fs::exists(p) ? p.string() : std::string();
}

TEST(VolumeIoSharedData, BuckyLoads) {
  const std::string path = sharedFile("bucky32x32x32.raw");
  if (path.empty())
    GTEST_SKIP() << "bucky32x32x32.raw is not in " << VVRT_SHARED_DATA << " (see the shared data README)";
  const Volume v = loadVolume(path);
  EXPECT_EQ(v.dims(), glm::ivec3(32));
  EXPECT_EQ(v.dtype(), DType::UInt8);
  EXPECT_EQ(v.spacing(), glm::vec3(1.0f));
  EXPECT_EQ(v.bytes(), 32u * 32u * 32u);
  std::uint64_t total = 0;
  for (auto n : v.histogram()) total += n;
  EXPECT_EQ(total, v.voxelCount());
  EXPECT_LT(v.histogram()[0], v.voxelCount());  // not empty
}

TEST(VolumeIoSharedData, MniT1Loads) {
  const std::string path = sharedFile("mni152_t1_197x233x189_uint8.nii.gz");
  if (path.empty()) GTEST_SKIP() << "mni152_t1_197x233x189_uint8.nii.gz is not in " << VVRT_SHARED_DATA;
  const Volume v = loadVolume(path);
  EXPECT_EQ(v.dims(), glm::ivec3(197, 233, 189));
  EXPECT_EQ(v.dtype(), DType::UInt8);
  EXPECT_EQ(v.spacing(), glm::vec3(1.0f));
  EXPECT_EQ(v.sanitizedVoxels, 0u);
  EXPECT_LT(v.histogram()[0], v.voxelCount());
}

}  // namespace
}  // namespace vvrt
