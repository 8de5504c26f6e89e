// ctest-labels: unit hostile
// The NRRD and NIfTI variants people have in hand (docs/formats.md): bzip2, gzip behind a line
// skip, every scalar type both formats define (and NIfTI's codes that are no scalar volume),
// compressed data that holds more or less than the header says, NIfTI-2, 4-D files read one
// volume at a time, and the orientation the headers give. Every file is made by the test, and
// left in build/<preset>/test_output/raycast/volume_io_formats/<test>/ to look at.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <bzlib.h>

#include "vvrt/raycast/error.h"
#include "vvrt/raycast/scene.h"
#include "vvrt/raycast/volume_io.h"
#include "vvrt/tests/fuzz/volume_io_test_files.h"
#include "vvrt/tests/raycast/volume_load_error.h"
#include "vvrt/tests/support/test_output.h"

namespace vvrt {
namespace {

namespace fs = std::filesystem;
using namespace testfiles;

class VolumeIoFormats : public ::testing::Test {
 public:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = test::outputDir("raycast") / "volume_io_formats" / info->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }
  std::string write(const std::string& name, std::string_view bytes) const {
    writeFile(dir_ / name, bytes);
    return file(name);
  }
  fs::path dir_;
};

std::string bzipped(std::string_view data) {
  std::vector<char> out(data.size() + data.size() / 100 + 601);
  auto length = static_cast<unsigned>(out.size());
  const int ret =
      BZ2_bzBuffToBuffCompress(out.data(), &length, const_cast<char*>(data.data()), unsigned(data.size()), 1, 0, 0);
  if (ret != BZ_OK) throw std::runtime_error("BZ2_bzBuffToBuffCompress failed");
  return std::string(out.data(), length);
}

template <class T>
void expectVoxels(const Volume& v, const std::vector<T>& expected) {
  ASSERT_EQ(v.voxelCount(), expected.size());
  ASSERT_EQ(v.bytes(), expected.size() * sizeof(T));
  EXPECT_EQ(std::memcmp(v.data(), expected.data(), v.bytes()), 0);
}

VolumeLoadOptions frameOption(int frame) {
  VolumeLoadOptions o;
  o.hints.frame = frame;
  return o;
}

constexpr glm::ivec3 kDims(5, 4, 3);
constexpr std::size_t kCount = 5 * 4 * 3;

std::string nrrd(const std::string& type, const std::string& encoding, bool bigEndian, const std::string& extra = "",
                 const std::string& sizes = "5 4 3") {
  const int dimension = sizes == "5 4 3" ? 3 : 4;
  return "NRRD0005\ntype: " + type + "\ndimension: " + std::to_string(dimension) + "\nsizes: " + sizes +
         "\nendian: " + (bigEndian ? "big" : "little") + "\nencoding: " + encoding + "\n" + extra;
}

// ---------------------------------------------------------------------------------------------
// NRRD encodings

TEST_F(VolumeIoFormats, NrrdBzip2AttachedAndDetachedInBothByteOrders) {
  for (bool be : {false, true}) {
    SCOPED_TRACE(be ? "big" : "little");
    const auto values = pattern<std::uint16_t>(kCount);
    const std::string data = bytesOf(values, be);
    const std::string tag = be ? "be" : "le";
    const std::string attached = write(tag + ".nrrd", nrrd("ushort", "bzip2", be) + "\n" + bzipped(data));
    write(tag + ".raw.bz2", bzipped(data));
    const std::string detached = write(tag + ".nhdr", nrrd("ushort", "bz2", be, "data file: " + tag + ".raw.bz2\n"));
    for (const std::string& path : {attached, detached}) {
      SCOPED_TRACE(path);
      const Volume v = loadVolume(path);
      EXPECT_EQ(v.dims(), kDims);
      EXPECT_EQ(v.dtype(), DType::UInt16);
      expectVoxels(v, values);
    }
  }
  // Concatenated streams (pbzip2's output) are one stream of data.
  const auto values = pattern<std::uint8_t>(kCount);
  const std::string data = bytesOf(values, false);
  const std::string parts = bzipped(data.substr(0, 17)) + bzipped(data.substr(17));
  expectVoxels(loadVolume(write("parts.nrrd", nrrd("uchar", "bzip2", false) + "\n" + parts)), values);
}

TEST_F(VolumeIoFormats, NrrdBzip2DamageIsNamed) {
  const std::string data = bytesOf(pattern<std::uint16_t>(kCount), false);
  const std::string header = nrrd("ushort", "bzip2", false) + "\n";
  const std::string bz = bzipped(data);
  loadError(write("cut.nrrd", header + bz.substr(0, bz.size() / 2)), {"truncated"});
  std::string corrupt = bz;
  for (std::size_t i = 10; i < corrupt.size() - 4; i += 3) corrupt[i] = static_cast<char>(corrupt[i] ^ 0x5a);
  loadError(write("corrupt.nrrd", header + corrupt), {"bzip2"});
  loadError(write("gzip_as_bzip2.nrrd", header + gzipped(data)), {"bzip2", "BZh"});
  loadError(write("short.nrrd", header + bzipped(data.substr(0, 50))), {"truncated", "50", "120"});
  loadError(write("skip_end.nrrd", nrrd("ushort", "bzip2", false, "byte skip: -1\n") + "\n" + bz), {"byte skip"});
}

TEST_F(VolumeIoFormats, LineSkipCountsFileLinesBeforeDecompressionAndByteSkipAfter) {
  // teem: "line skip" skips lines of the data file as it is; "byte skip" skips bytes of the
  // decompressed data. A detached data file with two text lines in front of a gzip stream used
  // to be inflated from its first byte ("incorrect header check").
  const auto values = pattern<std::int16_t>(kCount);
  const std::string data = bytesOf(values, true);
  write("lines.raw.gz", "# two lines of text\n# before the stream\n" + gzipped("XYZ" + data));
  const std::string gz =
      write("gz.nhdr", nrrd("short", "gzip", true, "line skip: 2\nbyte skip: 3\ndata file: lines.raw.gz\n"));
  expectVoxels(loadVolume(gz), values);
  write("lines.raw.bz2", "one line\n" + bzipped(data));
  const std::string bz = write("bz.nhdr", nrrd("short", "bzip2", true, "line skip: 1\ndata file: lines.raw.bz2\n"));
  expectVoxels(loadVolume(bz), values);
  // Attached: the lines follow the header's empty line.
  const std::string attached =
      write("attached.nrrd", nrrd("short", "gzip", true, "line skip: 1\n") + "\nsome comment\n" + gzipped(data));
  expectVoxels(loadVolume(attached), values);
  // More lines than the file has.
  write("two_lines.gz", "a\nb\n");
  const std::string past = write("past.nhdr", nrrd("short", "gzip", true, "line skip: 9\ndata file: two_lines.gz\n"));
  loadError(past, {"line skip 9", "past the end"});
}

TEST_F(VolumeIoFormats, CompressedDataMustHoldWhatTheHeaderSays) {
  // The issue's case: a .nhdr in front of a .nii.gz without "byte skip": the stream holds a
  // 352-byte NIfTI header more than the sizes say. Refused, naming both sizes, rather than
  // rendered from misaligned bytes.
  const auto values = pattern<std::uint8_t>(kCount);
  NiftiSpec spec;
  spec.dim = {3, 5, 4, 3, 1, 1, 1, 1};
  const std::string nii = niftiHeader(spec) + bytesOf(values, false);
  write("brain.nii.gz", gzipped(nii));
  const std::string wrong = write("wrong.nhdr", nrrd("uchar", "gzip", false, "data file: brain.nii.gz\n"));
  loadError(wrong, {"412", "60", "byte skip"});
  const std::string right =
      write("right.nhdr", nrrd("uchar", "gzip", false, "byte skip: 352\ndata file: brain.nii.gz\n"));
  expectVoxels(loadVolume(right), values);
  // The same with bzip2, and a byte skip that is too small.
  write("brain.nii.bz2", bzipped(nii));
  loadError(write("wrong_bz.nhdr", nrrd("uchar", "bzip2", false, "data file: brain.nii.bz2\n")),
            {"bzip2", "412", "60"});
  loadError(write("short_skip.nhdr", nrrd("uchar", "gzip", false, "byte skip: 348\ndata file: brain.nii.gz\n")),
            {"412", "408", "byte skip 348"});
  // A small stream that expands far beyond the header's claim costs bounded time: counted to a
  // bound and reported as "at least".
  const std::string bomb =
      write("bomb.nrrd", nrrd("uchar", "gzip", false) + "\n" + gzipped(std::string(16 << 20, 'x')));
  loadError(bomb, {"at least", "60"});
  // Raw data may run on past the voxels (teem allows it); only compressed streams are measured.
  expectVoxels(loadVolume(write("trail.nrrd", nrrd("uchar", "raw", false) + "\n" + bytesOf(values, false) + "\n")),
               values);
}

// ---------------------------------------------------------------------------------------------
// Scalar types

// Loads `values` of type T from a NRRD and a NIfTI file and checks the stored voxels and the
// density of RENDERING.md §1 (uint8, uint16: v/max; the others by their value range).
template <class T>
void everyFormatLoads(VolumeIoFormats& test, const char* nrrdType, std::int16_t niftiType) {
  SCOPED_TRACE(nrrdType);
  const auto values = pattern<T>(kCount);
  for (bool be : {false, true}) {
    const std::string data = bytesOf(values, be);
    const std::string tag = std::string(nrrdType) + (be ? "_be" : "_le");
    const std::string a = test.write(tag + ".nrrd", nrrd(nrrdType, "gzip", be) + "\n" + gzipped(data));
    NiftiSpec spec;
    spec.dim = {3, 5, 4, 3, 1, 1, 1, 1};
    spec.datatype = niftiType;
    spec.bitpix = std::int16_t(8 * sizeof(T));
    spec.bigEndian = be;
    const std::string b = test.write(tag + ".nii", niftiHeader(spec) + data);
    for (const std::string& path : {a, b}) {
      SCOPED_TRACE(path);
      const Volume v = loadVolume(path);
      EXPECT_EQ(v.dims(), kDims);
      if constexpr (std::is_same_v<T, std::uint8_t>) {
        EXPECT_EQ(v.dtype(), DType::UInt8);
        expectVoxels(v, values);
        EXPECT_FLOAT_EQ(v.density(4, 3, 2), 1.0f);  // 255/255
      } else if constexpr (std::is_same_v<T, std::uint16_t>) {
        EXPECT_EQ(v.dtype(), DType::UInt16);
        expectVoxels(v, values);
        EXPECT_FLOAT_EQ(v.density(4, 3, 2), 1.0f);  // 65535/65535
      } else if constexpr (std::is_same_v<T, std::int16_t>) {
        EXPECT_EQ(v.dtype(), DType::Int16);
        expectVoxels(v, values);
      } else {
        EXPECT_EQ(v.dtype(), DType::Float32);
        std::vector<float> expected;
        for (T x : values) expected.push_back(static_cast<float>(static_cast<double>(x)));
        expectVoxels(v, expected);
      }
      if constexpr (!std::is_same_v<T, std::uint8_t> && !std::is_same_v<T, std::uint16_t>) {
        // By the value range: the smallest value is density 0, the largest 1.
        const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
        EXPECT_EQ(v.valueRange(), glm::vec2(float(double(*lo)), float(double(*hi))));
        auto at = [&](auto it) {
          const int i = int(it - values.begin());
          return v.density(i % 5, (i / 5) % 4, i / 20);
        };
        EXPECT_FLOAT_EQ(at(lo), 0.0f);
        EXPECT_FLOAT_EQ(at(hi), 1.0f);
      }
    }
  }
}

TEST_F(VolumeIoFormats, EveryScalarTypeOfBothFormatsLoads) {
  everyFormatLoads<std::int8_t>(*this, "signed char", 256);
  everyFormatLoads<std::uint8_t>(*this, "uint8", 2);
  everyFormatLoads<std::int16_t>(*this, "short", 4);
  everyFormatLoads<std::uint16_t>(*this, "uint16_t", 512);
  everyFormatLoads<std::int32_t>(*this, "int", 8);
  everyFormatLoads<std::uint32_t>(*this, "unsigned int", 768);
  everyFormatLoads<std::int64_t>(*this, "longlong", 1024);
  everyFormatLoads<std::uint64_t>(*this, "unsigned long long int", 1280);
  everyFormatLoads<float>(*this, "float", 16);
  everyFormatLoads<double>(*this, "double", 64);
}

TEST_F(VolumeIoFormats, NrrdTypeAliasesOfTheWiderTypes) {
  const std::vector<std::int32_t> values = {-7, 0, 1 << 20, 9, 3, 2, 1, 0};
  for (const char* type : {"signed int", "int32", "int32_t"}) {
    SCOPED_TRACE(type);
    const std::string path = write("alias.nrrd", "NRRD0004\ntype: " + std::string(type) +
                                                     "\ndimension: 3\nsizes: 2 2 2\nendian: little\nencoding: raw\n\n" +
                                                     bytesOf(values, false));
    expectVoxels(loadVolume(path), std::vector<float>{-7, 0, 1 << 20, 9, 3, 2, 1, 0});
  }
  for (const char* type : {"uint", "uint32_t", "ulonglong", "uint64_t", "int64_t", "long long", "int8_t", "int8"}) {
    SCOPED_TRACE(type);
    const std::string path = write("alias.nrrd", "NRRD0004\ntype: " + std::string(type) +
                                                     "\ndimension: 3\nsizes: 1 1 1\nendian: little\nencoding: raw\n\n" +
                                                     std::string(8, '\0'));
    EXPECT_EQ(loadVolume(path).dtype(), DType::Float32);
  }
  loadError(write("block.nrrd",
                  "NRRD0004\ntype: block\ndimension: 3\nsizes: 1 1 1\nencoding: raw\n\n" + std::string(8, '\0')),
            {":2:", "block", "no scalar"});
  loadError(write("long.nrrd", "NRRD0004\ntype: long double\ndimension: 3\nsizes: 1 1 1\nencoding: raw\n\n"),
            {":2:", "long double", "not a NRRD type"});
}

TEST_F(VolumeIoFormats, NiftiCodesThatAreNoScalarVolumeAreNamed) {
  NiftiSpec spec;
  spec.dim = {3, 2, 2, 2, 1, 1, 1, 1};
  struct Case {
    std::int16_t code;
    std::string says;
  };
  const std::vector<Case> cases = {
      {1, "1-bit"},   {32, "complex"},   {1792, "complex"},  {2048, "complex"},           {128, "RGB"},
      {2304, "RGBA"}, {1536, "128-bit"}, {0, "not a NIfTI"}, {7, "not a NIfTI datatype"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.code);
    spec.datatype = c.code;
    loadError(write("dt" + std::to_string(c.code) + ".nii", niftiHeader(spec) + std::string(256, '\0')),
              {"datatype " + std::to_string(c.code), c.says});
  }
}

// ---------------------------------------------------------------------------------------------
// NIfTI-2

struct Nifti2Spec {
  std::array<std::int64_t, 8> dim{3, 1, 1, 1, 1, 1, 1, 1};
  std::int16_t datatype = 2;
  std::int16_t bitpix = 8;
  std::array<double, 8> pixdim{1, 1, 1, 1, 1, 1, 1, 1};
  std::int64_t voxOffset = 544;
  double slope = 0.0, inter = 0.0;
  std::int32_t qformCode = 0, sformCode = 0;
  std::array<double, 6> quatern{0, 0, 0, 0, 0, 0};  // b, c, d, qoffset x, y, z
  std::array<double, 12> srow{};                    // srow_x, srow_y, srow_z
  bool bigEndian = false;
  std::string magic = std::string("n+2\0\r\n\032\n", 8);
};

// The 540-byte NIfTI-2 header (nifti2.h) and the 4 extension bytes.
std::string nifti2Header(const Nifti2Spec& s) {
  std::string h;
  const bool be = s.bigEndian;
  append(h, std::int32_t(540), be);  // 0 sizeof_hdr
  std::string magic = s.magic;       // 4 magic[8]
  magic.resize(8, '\0');
  h += magic;
  append(h, s.datatype, be);                       // 12
  append(h, s.bitpix, be);                         // 14
  for (std::int64_t d : s.dim) append(h, d, be);   // 16 dim[8]
  for (int i = 0; i < 3; ++i) append(h, 0.0, be);  // 80 intent_p1..3
  for (double p : s.pixdim) append(h, p, be);      // 104 pixdim[8]
  append(h, s.voxOffset, be);                      // 168
  append(h, s.slope, be);                          // 176
  append(h, s.inter, be);                          // 184
  for (int i = 0; i < 4; ++i) append(h, 0.0, be);  // 192 cal_max, cal_min, slice_duration, toffset
  append(h, std::int64_t(0), be);                  // 224 slice_start
  append(h, std::int64_t(0), be);                  // 232 slice_end
  h.append(80 + 24, '\0');                         // 240 descrip, 320 aux_file
  append(h, s.qformCode, be);                      // 344
  append(h, s.sformCode, be);                      // 348
  for (double q : s.quatern) append(h, q, be);     // 352 quatern_b..qoffset_z
  for (double r : s.srow) append(h, r, be);        // 400 srow_x, srow_y, srow_z
  append(h, std::int32_t(0), be);                  // 496 slice_code
  append(h, std::int32_t(0), be);                  // 500 xyzt_units
  append(h, std::int32_t(0), be);                  // 504 intent_code
  h.append(16 + 1 + 15, '\0');                     // 508 intent_name, 524 dim_info, 525 unused
  if (h.size() != 540) throw std::logic_error("NIfTI-2 header size");
  h.append(4, '\0');  // extension flag
  return h;
}

TEST_F(VolumeIoFormats, Nifti2LoadsInBothByteOrdersAndCompressed) {
  for (bool be : {false, true}) {
    for (bool gz : {false, true}) {
      SCOPED_TRACE(std::string(be ? "big" : "little") + (gz ? " gzip" : ""));
      const auto values = pattern<std::int16_t>(kCount);
      Nifti2Spec spec;
      spec.dim = {3, 5, 4, 3, 1, 1, 1, 1};
      spec.datatype = 4;
      spec.bitpix = 16;
      spec.pixdim = {1, 0.5, 1.5, 2.5, 1, 1, 1, 1};
      spec.bigEndian = be;
      const std::string bytes = nifti2Header(spec) + bytesOf(values, be);
      const std::string path =
          write(std::string("n2") + (be ? "_be" : "_le") + (gz ? ".nii.gz" : ".nii"), gz ? gzipped(bytes) : bytes);
      const Volume v = loadVolume(path);
      EXPECT_EQ(v.dims(), kDims);
      EXPECT_EQ(v.dtype(), DType::Int16);
      EXPECT_EQ(v.spacing(), glm::vec3(0.5f, 1.5f, 2.5f));
      expectVoxels(v, values);
    }
  }
  // float64 with scaling, as NIfTI-2 writers often store it.
  Nifti2Spec spec;
  spec.dim = {3, 2, 1, 1, 1, 1, 1, 1};
  spec.datatype = 64;
  spec.bitpix = 64;
  spec.slope = 2.0;
  spec.inter = 1.0;
  const Volume v = loadVolume(write("f64.nii", nifti2Header(spec) + bytesOf(std::vector<double>{1.5, -4.0}, false)));
  expectVoxels(v, std::vector<float>{4.0f, -7.0f});
}

TEST_F(VolumeIoFormats, Nifti2BadHeadersAreNamed) {
  Nifti2Spec base;
  base.dim = {3, 2, 2, 2, 1, 1, 1, 1};
  const std::string data(8, '\x01');
  Nifti2Spec s = base;
  s.magic = "n+1";
  loadError(write("magic.nii", nifti2Header(s) + data), {"NIfTI-2", "magic"});
  s.magic = std::string("ni2\0", 4);
  loadError(write("pair.nii", nifti2Header(s) + data), {"ni2", "pair"});
  s = base;
  s.dim = {3, 2, 2, std::int64_t(1) << 40, 1, 1, 1, 1};
  loadError(write("huge.nii", nifti2Header(s) + data), {"dim[3]", "2147483647"});
  s = base;
  s.voxOffset = 100;
  loadError(write("offset.nii", nifti2Header(s) + data), {"vox_offset 100"});
  s = base;
  s.datatype = 2304;
  loadError(write("rgba.nii", nifti2Header(s) + data), {"datatype 2304", "RGBA"});
  loadError(write("cut.nii", nifti2Header(base).substr(0, 400)), {"too short", "NIfTI-2", "400", "540"});
  loadError(write("trunc.nii", nifti2Header(base) + data.substr(0, 7)), {"truncated"});
}

// ---------------------------------------------------------------------------------------------
// 4-D

TEST_F(VolumeIoFormats, FourDNiftiLoadsOneVolumeAtATime) {
  const std::size_t n = 2 * 2 * 2;
  std::vector<std::uint8_t> all;
  for (std::uint8_t f = 0; f < 4; ++f)
    for (std::size_t i = 0; i < n; ++i) all.push_back(std::uint8_t(f * 50 + i));
  NiftiSpec spec;
  spec.dim = {4, 2, 2, 2, 4, 1, 1, 1};
  const std::string bytes = niftiHeader(spec) + bytesOf(all, false);
  for (const std::string& path : {write("fmri.nii", bytes), write("fmri.nii.gz", gzipped(bytes))}) {
    SCOPED_TRACE(path);
    const Volume first = loadVolume(path);
    EXPECT_EQ(first.dims(), glm::ivec3(2));
    EXPECT_EQ(first.frameCount, 4);
    EXPECT_EQ(first.frame, 0);
    expectVoxels(first, std::vector<std::uint8_t>(all.begin(), all.begin() + n));
    const Volume third = loadVolume(path, frameOption(2));
    EXPECT_EQ(third.frame, 2);
    expectVoxels(third, std::vector<std::uint8_t>(all.begin() + 2 * n, all.begin() + 3 * n));
    loadError(path, {"volume 4 is out of range", "4 volumes", "0 to 3"}, frameOption(4));
    loadError(path, {"volume -1 is out of range"}, frameOption(-1));
  }
  // A file cut inside its last volume is truncated, even when the first is whole.
  loadError(write("cut.nii", bytes.substr(0, bytes.size() - 1)), {"truncated", "4 volumes"});
  // A 3-D file has only volume 0.
  spec.dim = {3, 2, 2, 2, 1, 1, 1, 1};
  const std::string flat = write("flat.nii", niftiHeader(spec) + bytesOf(all, false).substr(0, n));
  EXPECT_EQ(loadVolume(flat, frameOption(0)).frameCount, 1);
  loadError(flat, {"volume 1 is out of range", "only volume 0"}, frameOption(1));
  // Several values per voxel (dim[5]) are no series of volumes.
  spec.dim = {5, 2, 2, 2, 1, 3, 1, 1};
  loadError(write("vector.nii", niftiHeader(spec) + bytesOf(all, false)), {"dim[5] = 3", "scalar"});
  // NIfTI-2 too.
  Nifti2Spec s2;
  s2.dim = {4, 2, 2, 2, 4, 1, 1, 1};
  const Volume v2 = loadVolume(write("fmri2.nii", nifti2Header(s2) + bytesOf(all, false)), frameOption(3));
  expectVoxels(v2, std::vector<std::uint8_t>(all.begin() + 3 * n, all.end()));
}

void expectOrientation(const Volume& v, const std::string& space, const glm::mat3& axes, glm::vec3 origin);

TEST_F(VolumeIoFormats, FourDNrrdWithTheSeriesAxisLast) {
  const auto all = pattern<std::uint16_t>(kCount * 3);
  const std::string data = bytesOf(all, false);
  const std::string extra = "kinds: domain domain domain time\nspace directions: (1,0,0) (0,1,0) (0,0,1) none\n";
  const std::string raw = write("t.nrrd", nrrd("ushort", "raw", false, extra, "5 4 3 3") + "\n" + data);
  const std::string gz = write("t_gz.nrrd", nrrd("ushort", "gzip", false, extra, "5 4 3 3") + "\n" + gzipped(data));
  const std::string plain = write("t_plain.nrrd", nrrd("ushort", "raw", false, "", "5 4 3 3") + "\n" + data);
  for (const std::string& path : {raw, gz, plain}) {
    SCOPED_TRACE(path);
    const Volume v = loadVolume(path);
    EXPECT_EQ(v.dims(), kDims);
    EXPECT_EQ(v.frameCount, 3);
    expectVoxels(v, std::vector<std::uint16_t>(all.begin(), all.begin() + kCount));
    expectVoxels(loadVolume(path, frameOption(1)),
                 std::vector<std::uint16_t>(all.begin() + kCount, all.begin() + 2 * kCount));
    loadError(path, {"volume 3 is out of range", "3 volumes"}, frameOption(3));
  }
  // A -time space: the series axis may have a direction along time only.
  const std::string rast =
      write("rast.nrrd", nrrd("ushort", "raw", false,
                              "space: RAST\nspace directions: (2,0,0,0) (0,2,0,0) (0,0,2,0) (0,0,0,1.5)\n"
                              "space origin: (1,2,3,0)\n",
                              "5 4 3 3") +
                             "\n" + data);
  const Volume t = loadVolume(rast, frameOption(2));
  EXPECT_EQ(t.frameCount, 3);
  EXPECT_EQ(t.spacing(), glm::vec3(2.0f));
  expectOrientation(t, "RAS", glm::mat3(1.0f), glm::vec3(1, 2, 3));
  expectVoxels(t, std::vector<std::uint16_t>(all.begin() + 2 * kCount, all.end()));
  loadError(write("spatial.nrrd",
                  nrrd("ushort", "raw", false,
                       "space: RAST\nspace directions: (2,0,0,0) (0,2,0,0) (0,0,2,0) (1,0,0,1)\n", "5 4 3 3") +
                      "\n" + data),
            {":8:", "fourth axis points in space"});
  // A vector or colour per voxel (the non-spatial axis first) is not a series of volumes.
  loadError(write("rgb.nrrd",
                  nrrd("ushort", "raw", false, "kinds: RGB-color domain domain domain\n", "3 5 4 3") + "\n" + data),
            {":7:", "axis 0", "RGB-color", "not spatial"});
  loadError(
      write("vec.nrrd",
            nrrd("ushort", "raw", false, "space directions: none (1,0,0) (0,1,0) (0,0,1)\n", "3 5 4 3") + "\n" + data),
      {":7:", "axis 0", "none"});
  loadError(write("kinds.nrrd", nrrd("ushort", "raw", false, "kinds: domain domain domain\n", "5 4 3 3") + "\n" + data),
            {":7:", "kinds", "3 kinds for dimension 4"});
  loadError(write("five.nrrd", "NRRD0004\ntype: uchar\ndimension: 5\nsizes: 1 1 1 1 1\nencoding: raw\n\n\n"),
            {":3:", "dimension 5"});
}

// ---------------------------------------------------------------------------------------------
// Orientation

void expectOrientation(const Volume& v, const std::string& space, const glm::mat3& axes, glm::vec3 origin) {
  const VolumeOrientation& o = v.orientation;
  ASSERT_TRUE(o.known);
  EXPECT_EQ(o.space, space);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(o.axes[i][j], axes[i][j], 1e-6f) << "axis " << i << " component " << j;
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(o.origin[j], origin[j], 1e-4f) << "origin component " << j;
}

// NIfTI-1's qform/sform fields, written into a header made by niftiHeader().
void setXforms(std::string& header, std::int16_t qformCode, std::int16_t sformCode, std::array<float, 6> quatern,
               std::array<float, 12> srow) {
  auto put = [&](std::size_t at, auto v) {
    std::string b;
    append(b, v, false);
    header.replace(at, b.size(), b);
  };
  put(252, qformCode);
  put(254, sformCode);
  for (std::size_t i = 0; i < 6; ++i) put(256 + 4 * i, quatern[i]);
  for (std::size_t i = 0; i < 12; ++i) put(280 + 4 * i, srow[i]);
}

TEST_F(VolumeIoFormats, NiftiOrientationFromSformElseQform) {
  NiftiSpec spec;
  spec.dim = {3, 2, 2, 2, 1, 1, 1, 1};
  spec.pixdim = {1, 2, 3, 4, 1, 1, 1, 1};
  const std::string data(8, '\x05');
  // sform (code 1, scanner): i → -x (a left-right flip, as radiological data), j → +z, k → +y,
  // with the spacing in the columns; origin (10, -20, 30).
  std::string h = niftiHeader(spec);
  setXforms(h, 0, 1, {}, {-2, 0, 0, 10, 0, 0, 4, -20, 0, 3, 0, 30});
  glm::mat3 axes(0.0f);
  axes[0] = glm::vec3(-1, 0, 0);
  axes[1] = glm::vec3(0, 0, 1);
  axes[2] = glm::vec3(0, 1, 0);
  const Volume s = loadVolume(write("sform.nii", h + data));
  expectOrientation(s, "RAS", axes, glm::vec3(10, -20, 30));
  EXPECT_NE(s.orientation.source.find("sform (scanner)"), std::string::npos) << s.orientation.source;
  // qform only (code 2): a quaternion of 90° about z (b = c = 0, d = sin 45°): i → +y, j → -x.
  std::string q = niftiHeader(spec);
  const float d = std::sqrt(0.5f);
  setXforms(q, 2, 0, {0, 0, d, 1, 2, 3}, {});
  glm::mat3 rot(0.0f);
  rot[0] = glm::vec3(0, 1, 0);
  rot[1] = glm::vec3(-1, 0, 0);
  rot[2] = glm::vec3(0, 0, 1);
  const Volume qv = loadVolume(write("qform.nii", q + data));
  expectOrientation(qv, "RAS", rot, glm::vec3(1, 2, 3));
  EXPECT_NE(qv.orientation.source.find("qform (aligned)"), std::string::npos) << qv.orientation.source;
  // Both: the sform wins. Neither: unknown. A zero sform column: the qform.
  std::string both = niftiHeader(spec);
  setXforms(both, 2, 4, {0, 0, d, 1, 2, 3}, {-2, 0, 0, 10, 0, 0, 4, -20, 0, 3, 0, 30});
  expectOrientation(loadVolume(write("both.nii", both + data)), "RAS", axes, glm::vec3(10, -20, 30));
  EXPECT_FALSE(loadVolume(write("none.nii", niftiHeader(spec) + data)).orientation.known);
  std::string broken = niftiHeader(spec);
  setXforms(broken, 2, 1, {0, 0, d, 1, 2, 3}, {0, 0, 0, 10, 0, 0, 4, -20, 0, 3, 0, 30});
  expectOrientation(loadVolume(write("broken.nii", broken + data)), "RAS", rot, glm::vec3(1, 2, 3));
  // NIfTI-2's sform.
  Nifti2Spec s2;
  s2.dim = {3, 2, 2, 2, 1, 1, 1, 1};
  s2.sformCode = 4;
  s2.srow = {-2, 0, 0, 10, 0, 0, 4, -20, 0, 3, 0, 30};
  const Volume v2 = loadVolume(write("sform2.nii", nifti2Header(s2) + data));
  expectOrientation(v2, "RAS", axes, glm::vec3(10, -20, 30));
  EXPECT_NE(v2.orientation.source.find("NIfTI-2 sform (mni152)"), std::string::npos) << v2.orientation.source;
}

TEST_F(VolumeIoFormats, NrrdOrientationInRas) {
  const std::string data(kCount, '\x10');
  // LPS (ITK's and Slicer's files): x and y flip into RAS.
  const std::string lps =
      write("lps.nrrd", nrrd("uchar", "raw", false,
                             "space: left-posterior-superior\nspace directions: (0,0,3) (0,4,0) (1.5,2,0)\n"
                             "space origin: (1,2,3)\n") +
                            "\n" + data);
  glm::mat3 axes(0.0f);
  axes[0] = glm::vec3(0, 0, 1);
  axes[1] = glm::vec3(0, -1, 0);
  axes[2] = glm::vec3(-0.6f, -0.8f, 0);
  const Volume v = loadVolume(lps);
  expectOrientation(v, "RAS", axes, glm::vec3(-1, -2, 3));
  EXPECT_EQ(v.spacing(), glm::vec3(3.0f, 4.0f, 2.5f));
  EXPECT_NE(v.orientation.source.find("left-posterior-superior"), std::string::npos);
  // RAS, abbreviated: as it is.
  const std::string ras = write(
      "ras.nrrd",
      nrrd("uchar", "raw", false, "space: RAS\nspace directions: (2,0,0) (0,2,0) (0,0,2)\nspace origin: (5,6,7)\n") +
          "\n" + data);
  expectOrientation(loadVolume(ras), "RAS", glm::mat3(1.0f), glm::vec3(5, 6, 7));
  // A non-anatomical space keeps its name and its axes.
  const std::string scanner = write(
      "scanner.nrrd",
      nrrd("uchar", "raw", false, "space: scanner-xyz\nspace directions: (0,1,0) (1,0,0) (0,0,1)\n") + "\n" + data);
  glm::mat3 swapped(0.0f);
  swapped[0] = glm::vec3(0, 1, 0);
  swapped[1] = glm::vec3(1, 0, 0);
  swapped[2] = glm::vec3(0, 0, 1);
  expectOrientation(loadVolume(scanner), "scanner-xyz", swapped, glm::vec3(0));
  // No space: no orientation; an unknown space or a bad origin is an error naming the line.
  EXPECT_FALSE(loadVolume(write("plain.nrrd", nrrd("uchar", "raw", false, "spacings: 1 1 1\n") + "\n" + data))
                   .orientation.known);
  loadError(write("mars.nrrd", nrrd("uchar", "raw", false, "space: mars-north-up\n") + "\n" + data),
            {":7:", "unknown space"});
  loadError(write("origin.nrrd", nrrd("uchar", "raw", false, "space: RAS\nspace origin: (1,2)\n") + "\n" + data),
            {":8:", "space origin", "2 components"});
}

// ---------------------------------------------------------------------------------------------
// The scene's frame field

TEST_F(VolumeIoFormats, SceneFrameFieldIsStrictAndRoundTrips) {
  const Scene s = sceneFromJson(R"({"volume": {"source": "a.nii", "frame": 2}})", "s.json", "/data");
  ASSERT_TRUE(s.volume.hints.frame.has_value());
  EXPECT_EQ(*s.volume.hints.frame, 2);
  const Scene again = sceneFromJson(sceneToJson(s), "again.json", "/");
  EXPECT_EQ(again.volume.hints.frame, 2);
  EXPECT_FALSE(sceneFromJson(R"({"volume": {"source": "a.nii"}})", "s.json", "/").volume.hints.frame.has_value());
  for (const char* bad :
       {R"({"volume": {"source": "a.nii", "frame": -1}})", R"({"volume": {"source": "a.nii", "frame": 1.5}})",
        R"({"volume": {"source": "a.nii", "frame": "2"}})",
        R"({"volume": {"source": "a.nii", "frame": 4294967296}})"}) {
    SCOPED_TRACE(bad);
    try {
      (void)sceneFromJson(bad, "s.json", "/");
      ADD_FAILURE() << "accepted";
    } catch (const SceneError& e) {
      EXPECT_NE(std::string(e.what()).find("volume.frame"), std::string::npos) << e.what();
    }
  }
  // A builtin has only volume 0.
  VolumeSource builtin;
  builtin.source = "builtin:sphere";
  builtin.hints.frame = 1;
  EXPECT_THROW((void)loadSceneVolume(builtin), VolumeError);
  builtin.hints.frame = 0;
  EXPECT_EQ(loadSceneVolume(builtin).frameCount, 1);
  // The frame reaches the loader through the scene.
  const std::size_t n = 8;
  std::vector<std::uint8_t> all;
  for (std::size_t i = 0; i < 3 * n; ++i) all.push_back(std::uint8_t(i));
  NiftiSpec spec;
  spec.dim = {4, 2, 2, 2, 3, 1, 1, 1};
  write("series.nii", niftiHeader(spec) + bytesOf(all, false));
  const std::string scenePath = write("scene.json", R"({"volume": {"source": "series.nii", "frame": 1}})");
  const Volume v = loadSceneVolume(loadScene(scenePath).volume);
  expectVoxels(v, std::vector<std::uint8_t>(all.begin() + n, all.begin() + 2 * n));
}

}  // namespace
}  // namespace vvrt
