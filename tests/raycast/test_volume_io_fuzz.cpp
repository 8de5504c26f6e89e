// ctest-labels: unit fuzz
// Seeded mutation testing of the volume loaders: valid raw+sidecar, NRRD (attached raw and gzip,
// detached) and NIfTI (.nii, .nii.gz) files are damaged (bit flips, truncation, insertions,
// header line and field edits) and every load must either succeed with a sane volume or throw
// VolumeError / InputError: no other exception, no crash, no hang. A fixed seed keeps it
// deterministic; VVRT_FUZZ_ITERATIONS scales it up locally. The regression corpus in
// tests/data/corpus/ (inputs that once broke a loader, and the seeds) is loaded every run, and
// so are the scene and transfer-function corpora (the libFuzzer targets' seeds and reproducers,
// tests/fuzz/), through their parsers.
//
// A crash leaves the input that caused it in the folder printed at the start (mutant.*): copy
// it into tests/data/corpus/<format>/ when the bug is fixed.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <typeinfo>
#include <utility>
#include <vector>

#include "vvrt/raycast/error.h"
#include "vvrt/raycast/scene.h"
#include "vvrt/raycast/transfer_function.h"
#include "vvrt/raycast/volume_io.h"
#include "vvrt/tests/fuzz/volume_io_test_files.h"
#include "vvrt/tests/support/time_limit.h"

namespace vvrt {
namespace {

namespace fs = std::filesystem;
using namespace testfiles;

enum class Kind { Raw, NrrdText, NiftiBinary };

// One valid input: the file, and a companion (raw: the sidecar; .nhdr: the data file).
struct Seed {
  Seed(std::string fileName, std::string fileBytes, Kind seedKind, bool gzipFile = false,
       std::string companionFileName = "", std::string companionBytes = "")
      : name(std::move(fileName)), bytes(std::move(fileBytes)), kind(seedKind), gzip(gzipFile),
        companionName(std::move(companionFileName)), companion(std::move(companionBytes)) {}
  std::string name;  // file name; its extension picks the loader
  std::string bytes;
  Kind kind;
  bool gzip;                  // .nii.gz: `bytes` are the uncompressed file
  std::string companionName;  // "" when none
  std::string companion;
};

std::vector<Seed> seeds() {
  std::vector<Seed> s;
  {
    const std::string data = bytesOf(pattern<std::uint16_t>(6 * 5 * 4), true);
    s.push_back(
        {"seed_6x5x4_uint16.raw", data, Kind::Raw, false, "seed_6x5x4_uint16.raw.json",
         R"({"dims": [6, 5, 4], "dtype": "uint16", "endian": "big", "spacing": [1, 2, 3], "range": [0, 1000]})"});
    std::vector<float> f = pattern<float>(4 * 4 * 4);
    f[3] = std::nanf("");
    f[9] = -std::numeric_limits<float>::infinity();
    s.push_back({"seed_4x4x4_float32.raw", bytesOf(f, false), Kind::Raw, false, "seed_4x4x4_float32.raw.json",
                 R"({"endian": "little"})"});
  }
  {
    const std::string header =
        "NRRD0004\n# seed\ntype: short\ndimension: 3\nsizes: 6 5 4\nendian: big\nencoding: raw\n"
        "space: right-anterior-superior\nspace directions: (1,0,0) (0,2,0) (0,0,0.5)\nspace origin: (0,0,0)\nkinds: "
        "domain domain domain\n\n";
    s.push_back({"seed_attached.nrrd", header + bytesOf(pattern<std::int16_t>(6 * 5 * 4), true), Kind::NrrdText});
    const std::string gzHeader =
        "NRRD0005\ntype: float\ndimension: 3\nsizes: 4 4 4\nendian: little\nencoding: gzip\nspacings: 1 1 2\n\n";
    s.push_back({"seed_gzip.nrrd", gzHeader + gzipped(bytesOf(pattern<float>(64), false)), Kind::NrrdText});
    s.push_back({"seed_detached.nhdr",
                 "NRRD0004\ntype: ushort\ndimension: 3\nsizes: 4 3 2\nendian: little\nencoding: raw\nbyte skip: "
                 "2\ndata file: seed_detached.data\n",
                 Kind::NrrdText, false, "seed_detached.data", "xx" + bytesOf(pattern<std::uint16_t>(24), false)});
  }
  {
    NiftiSpec n;
    n.dim = {3, 6, 5, 4, 1, 1, 1, 1};
    n.datatype = 4;
    n.bitpix = 16;
    n.pixdim = {1, 0.5f, 1, 2, 1, 1, 1, 1};
    n.slope = 2.0f;
    n.inter = -3.0f;
    n.bigEndian = true;
    s.push_back({"seed_int16_be.nii", niftiHeader(n) + bytesOf(pattern<std::int16_t>(120), true), Kind::NiftiBinary});
    NiftiSpec f;
    f.dim = {4, 4, 4, 4, 1, 1, 1, 1};
    f.datatype = 16;
    f.bitpix = 32;
    s.push_back({"seed_float.nii.gz", niftiHeader(f) + bytesOf(pattern<float>(64), false), Kind::NiftiBinary, true});
    NiftiSpec u;
    u.dim = {3, 8, 8, 2, 1, 1, 1, 1};
    s.push_back({"seed_uint8.nii", niftiHeader(u) + bytesOf(pattern<std::uint8_t>(128), false), Kind::NiftiBinary});
    NiftiSpec d;
    d.dim = {3, 3, 3, 3, 1, 1, 1, 1};
    d.datatype = 64;
    d.bitpix = 64;
    s.push_back({"seed_float64.nii", niftiHeader(d) + bytesOf(pattern<double>(27), false), Kind::NiftiBinary});
  }
  return s;
}

// Header lines that probe the NRRD parser's edges.
const char* const kNrrdLines[] = {
    "sizes: 100000 100000 100000",
    "sizes: 0 1 1",
    "sizes: -1 2 3",
    "sizes: 99999999999999999999 1 1",
    "sizes: 2147483647 2147483647 2147483647",
    "sizes: 1 1",
    "sizes: 1 1 1 1",
    "sizes:",
    "dimension: 4",
    "dimension: 0",
    "dimension: 3",
    "dimension: -2",
    "type: double",
    "type: uchar",
    "type: float",
    "type: int",
    "encoding: bzip2",
    "encoding: raw",
    "encoding: gzip",
    "encoding: ascii",
    "endian: middle",
    "endian: big",
    "spacings: -1 inf nan",
    "spacings: 1e39 1 1",
    "spacings: 0 0 0",
    "spacings: nan nan nan",
    "spacings: 1e-45 1 1",
    "space directions: (0,0,0) none (nan,1,1)",
    "space directions: (1,0,0) (0,1,0)",
    "space directions: ((1,0,0)",
    "space directions: (1e300,1e300,1e300) (1,0,0) (0,1,0)",
    "space directions: none none none",
    "byte skip: -1",
    "byte skip: 99999999999",
    "byte skip: 1",
    "line skip: 3",
    "line skip: 1000000",
    "data file: /nonexistent/x.raw",
    "data file: .",
    "data file: ..",
    "data file: LIST",
    "data file: x%03d.raw 1 10 1",
    "data file: seed_detached.data",
    "key:=value",
    "#",
    ":",
    ": value",
    "field:",
    "NRRD0004",
    "",
    "\x01\x02\x03",
    "type: unsigned short int",
    "content: \xff\xfe",
    "sizes: 4 4 4",
};

const char* const kJsonValues[] = {
    "\"x\"",
    "-1",
    "0",
    "1e400",
    "[1,2,3]",
    "[[1]]",
    "null",
    "true",
    "{}",
    "[0,0,0]",
    "[1e9,1e9,1e9]",
    "[2147483648,1,1]",
    "[2147483647,2147483647,2147483647]",
    "[6,5,4]",
    "[4,4,4]",
    "\"uint8\"",
    "\"float32\"",
    "\"big\"",
    "[1,2]",
    "[5,1]",
    "[-1e38,1e38]",
    "[1,1,1e-40]",
    "\"\\u0000\"",
    "[1, \"2\", 3]",
    "99999999999999999999999",
};

// Interesting binary values for NIfTI header fields.
const std::int16_t kShorts[] = {0, 1, -1, 2, 3, 4, 7, 8, 16, 64, 128, 256, 512, 768, 1024, 32767, -32768, 255};
const float kFloats[] = {0.0f,
                         -0.0f,
                         1.0f,
                         -1.0f,
                         348.0f,
                         352.0f,
                         351.0f,
                         1e20f,
                         -1e20f,
                         2147483648.0f,
                         1e-40f,
                         3e38f,
                         std::numeric_limits<float>::infinity(),
                         std::nanf(""),
                         0.5f,
                         1e9f};

class Mutator {
 public:
  explicit Mutator(std::uint32_t seed) : rng_(seed) {}

  std::size_t below(std::size_t n) { return n == 0 ? 0 : std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_); }
  bool chance(int percent) { return below(100) < static_cast<std::size_t>(percent); }

  // Generic byte damage.
  void bytes(std::string& b) {
    const int ops = 1 + int(below(3));
    for (int k = 0; k < ops; ++k) {
      switch (below(6)) {
        case 0:  // bit flips
          for (std::size_t i = 0, n = 1 + below(8); i < n && !b.empty(); ++i) {
            char& c = b[below(b.size())];
            c = static_cast<char>(c ^ (1 << below(8)));
          }
          break;
        case 1:  // truncation
          b.resize(below(b.size() + 1));
          break;
        case 2: {  // insertion of random bytes
          std::string ins(1 + below(16), '\0');
          for (char& c : ins) c = static_cast<char>(below(256));
          b.insert(below(b.size() + 1), ins);
          break;
        }
        case 3:  // deletion of a range
          if (!b.empty()) {
            const std::size_t at = below(b.size());
            b.erase(at, 1 + below(std::min<std::size_t>(32, b.size() - at)));
          }
          break;
        case 4:  // a chunk duplicated
          if (!b.empty()) {
            const std::size_t at = below(b.size());
            b.insert(below(b.size() + 1), b.substr(at, 1 + below(64)));
          }
          break;
        default:  // 4 bytes of an extreme value
          if (b.size() >= 4) {
            const std::uint32_t values[] = {0,           0xffffffffu, 0x7fffffffu, 0x80000000u,
                                            0x7f800000u, 0x7fc00000u, 348,         0x5c010000u};
            const std::uint32_t v = values[below(std::size(values))];
            std::memcpy(b.data() + below(b.size() - 3), &v, 4);
          }
          break;
      }
    }
  }

  // Line edits of a text header (the part before the first empty line; the data after it kept).
  void headerLines(std::string& file) {
    const std::size_t end = file.find("\n\n");
    const std::string header = end == std::string::npos ? file : file.substr(0, end + 1);
    const std::string rest = end == std::string::npos ? "" : file.substr(end + 1);
    std::vector<std::string> lines;
    for (std::size_t pos = 0; pos < header.size();) {
      const std::size_t eol = header.find('\n', pos);
      lines.push_back(header.substr(pos, eol == std::string::npos ? std::string::npos : eol - pos));
      pos = eol == std::string::npos ? header.size() : eol + 1;
    }
    const int ops = 1 + int(below(3));
    for (int k = 0; k < ops && !lines.empty(); ++k) {
      const std::size_t i = below(lines.size());
      switch (below(6)) {
        case 0: lines.erase(lines.begin() + std::ptrdiff_t(i)); break;
        case 1: lines.insert(lines.begin() + std::ptrdiff_t(i), lines[i]); break;
        case 2: std::swap(lines[i], lines[below(lines.size())]); break;
        case 3: lines[i] = kNrrdLines[below(std::size(kNrrdLines))]; break;
        case 4: lines.insert(lines.begin() + std::ptrdiff_t(i), kNrrdLines[below(std::size(kNrrdLines))]); break;
        default: {  // a number in the line replaced
          std::string& l = lines[i];
          const std::size_t d = l.find_first_of("0123456789");
          if (d != std::string::npos) {
            const char* numbers[] = {"0",     "-1",  "2147483647", "2147483648", "99999999999999999999",
                                     "1e309", "nan", "4294967296", "3"};
            l.replace(d, l.find_first_not_of("0123456789.", d) - d, numbers[below(std::size(numbers))]);
          }
          break;
        }
      }
    }
    std::string out;
    for (const auto& l : lines) out += l + "\n";
    file = out + rest;
    if (chance(20)) bytes(file);
  }

  // A sidecar value replaced, a key added or the JSON broken.
  void json(std::string& text) {
    switch (below(4)) {
      case 0: {
        const std::size_t colon = text.find(':', below(text.size()));
        if (colon == std::string::npos) break;
        std::size_t end = colon + 1;
        int depth = 0;
        while (end < text.size() && (depth > 0 || (text[end] != ',' && text[end] != '}'))) {
          if (text[end] == '[') ++depth;
          if (text[end] == ']') --depth;
          ++end;
        }
        text.replace(colon + 1, end - colon - 1, std::string(" ") + kJsonValues[below(std::size(kJsonValues))]);
        break;
      }
      case 1: {
        const char* keys[] = {"\"dims\"", "\"dtype\"", "\"endian\"", "\"spacing\"", "\"range\"", "\"extra\"", "\"\""};
        const std::size_t brace = text.find('{');
        if (brace != std::string::npos) {
          text.insert(brace + 1, std::string(keys[below(std::size(keys))]) + ": " +
                                     kJsonValues[below(std::size(kJsonValues))] + ", ");
        }
        break;
      }
      case 2: text = std::string(1 + below(2000), '['); break;  // deep nesting
      default: bytes(text); break;
    }
  }

  // A NIfTI header field set to an extreme value, in the header's byte order (or the other).
  void niftiField(std::string& file, bool bigEndian) {
    if (file.size() < 348) return;
    const bool be = chance(85) ? bigEndian : !bigEndian;
    std::string v;
    switch (below(6)) {
      case 0:
        append(v, kShorts[below(std::size(kShorts))], be);
        std::memcpy(file.data() + 40 + 2 * below(8), v.data(), 2);
        break;  // dim[i]
      case 1:
        append(v, kShorts[below(std::size(kShorts))], be);
        std::memcpy(file.data() + 70 + 2 * below(2), v.data(), 2);
        break;  // datatype, bitpix
      case 2:
        append(v, kFloats[below(std::size(kFloats))], be);
        std::memcpy(file.data() + 76 + 4 * below(8), v.data(), 4);
        break;  // pixdim
      case 3:
        append(v, kFloats[below(std::size(kFloats))], be);
        std::memcpy(file.data() + 108 + 4 * below(3), v.data(), 4);
        break;  // vox_offset, slope, inter
      case 4:
        append(v, std::int32_t(chance(50) ? 540 : int(below(1000))), be);
        std::memcpy(file.data(), v.data(), 4);
        break;    // sizeof_hdr
      default: {  // the extension flag and a bogus extension
        file[348] = 1;
        std::string ext;
        append(ext, std::int32_t(kShorts[below(std::size(kShorts))]) * 16, be);
        append(ext, std::int32_t(0), be);
        file.insert(352, ext);
        break;
      }
    }
  }

 private:
  std::mt19937 rng_;
};

// What a successfully loaded volume must satisfy whatever its input.
void expectSane(const Volume& v, const std::string& path) {
  const glm::ivec3 d = v.dims();
  ASSERT_TRUE(d.x >= 1 && d.y >= 1 && d.z >= 1) << path;
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(v.spacing()[i] > 0.0f && std::isfinite(v.spacing()[i])) << path;
  ASSERT_TRUE(std::isfinite(v.valueRange().x) && std::isfinite(v.valueRange().y)) << path;
  std::uint64_t total = 0;
  for (auto n : v.histogram()) total += n;
  ASSERT_EQ(total, v.voxelCount()) << path;
  const float corner = v.density(d.x - 1, d.y - 1, d.z - 1);
  ASSERT_TRUE(corner >= 0.0f && corner <= 1.0f) << path;
  ASSERT_EQ(v.name, path);
}

// Loads one file; returns false (with a test failure) for anything but success or InputError.
bool loadsOrThrowsInputError(const std::string& path, bool* loaded = nullptr) {
  const auto start = test::ProcessCpuClock::now();  // CPU time: a hang guard other load cannot trip
  try {
    const Volume v = loadVolume(path);
    expectSane(v, path);
    if (loaded != nullptr) *loaded = true;
  } catch (const VolumeError&) {
  } catch (const InputError&) {
  } catch (const std::exception& e) {
    ADD_FAILURE() << path << ": unexpected exception " << typeid(e).name() << ": " << e.what();
    return false;
  } catch (...) {
    ADD_FAILURE() << path << ": unexpected non-std exception";
    return false;
  }
  const auto elapsed = test::ProcessCpuClock::now() - start;
  EXPECT_LT(elapsed, test::scaledTimeLimit(std::chrono::seconds(3))) << path << " took too long: a near-hang";
  return true;
}

class VolumeIoFuzz : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("vvrt_volume_io_fuzz_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) {
      std::error_code ec;
      fs::remove_all(dir_, ec);
    }
  }
  fs::path dir_;
};

int iterationsPerSeed() {
  if (const char* env = std::getenv("VVRT_FUZZ_ITERATIONS")) return std::max(1, std::atoi(env));
  return 1200;
}

std::uint32_t fuzzSeed() {
  if (const char* env = std::getenv("VVRT_FUZZ_SEED"))
    return static_cast<std::uint32_t>(std::strtoul(env, nullptr, 10));
  return 20240611u;
}

TEST_F(VolumeIoFuzz, MutatedInputsLoadOrThrowInputError) {
  std::cout << "mutants are written to " << dir_.string() << " (a crash leaves its input there)\n";
  const int iterations = iterationsPerSeed();
  Mutator m(fuzzSeed());
  int loaded = 0, succeeded = 0, failures = 0;
  for (const Seed& seed : seeds()) {
    for (int it = 0; it < iterations && failures < 5; ++it) {
      // Every mutant uses the seed's own names, so that the sidecar / data file is found.
      std::string bytes = seed.bytes;
      std::string companion = seed.companion;
      const bool mutateCompanion = !seed.companionName.empty() && m.chance(40);
      if (mutateCompanion) {
        if (seed.kind == Kind::Raw) m.json(companion);
        else m.bytes(companion);
      } else {
        switch (seed.kind) {
          case Kind::Raw: m.bytes(bytes); break;
          case Kind::NrrdText:
            if (m.chance(60)) m.headerLines(bytes);
            else m.bytes(bytes);
            break;
          case Kind::NiftiBinary:
            if (m.chance(50)) m.niftiField(bytes, seed.name.find("_be") != std::string::npos);
            else m.bytes(bytes);
            break;
        }
      }
      std::string onDisk = seed.gzip ? gzipped(bytes) : bytes;
      if (seed.gzip && m.chance(25)) m.bytes(onDisk);  // damage the compressed stream itself
      writeFile(dir_ / seed.name, onDisk);
      if (!seed.companionName.empty()) writeFile(dir_ / seed.companionName, companion);
      bool ok = false;
      if (!loadsOrThrowsInputError((dir_ / seed.name).string(), &ok)) ++failures;
      ++loaded;
      if (ok) ++succeeded;
    }
  }
  std::cout << loaded << " mutants, " << succeeded << " loaded, the rest rejected\n";
  EXPECT_EQ(failures, 0);
  // Mutations that leave nothing loadable would test only the first check of each parser.
  EXPECT_GT(succeeded, loaded / 20);
}

// The seeds themselves load. With VVRT_FUZZ_WRITE_SEEDS=folder they are also written there (for
// the corpus or a libFuzzer run).
TEST_F(VolumeIoFuzz, SeedsLoad) {
  const char* out = std::getenv("VVRT_FUZZ_WRITE_SEEDS");
  for (const Seed& seed : seeds()) {
    if (out != nullptr) {
      fs::create_directories(out);
      writeFile(fs::path(out) / seed.name, seed.gzip ? gzipped(seed.bytes) : seed.bytes);
      if (!seed.companionName.empty()) writeFile(fs::path(out) / seed.companionName, seed.companion);
    }
    writeFile(dir_ / seed.name, seed.gzip ? gzipped(seed.bytes) : seed.bytes);
    if (!seed.companionName.empty()) writeFile(dir_ / seed.companionName, seed.companion);
    EXPECT_NO_THROW(expectSane(loadVolume((dir_ / seed.name).string()), (dir_ / seed.name).string())) << seed.name;
  }
}

// Inputs that once broke a loader (and the seeds): each must load or throw InputError.
TEST(VolumeIoCorpus, EveryCorpusFileLoadsOrThrowsInputError) {
  const fs::path corpus = fs::path(VVRT_TEST_DATA) / "corpus";
  ASSERT_TRUE(fs::is_directory(corpus)) << corpus << " is missing";
  int files = 0;
  for (const char* format : {"nrrd", "nifti", "raw"}) {
    ASSERT_TRUE(fs::is_directory(corpus / format)) << (corpus / format) << " is missing";
    for (const auto& entry : fs::directory_iterator(corpus / format)) {
      const std::string path = entry.path().string();
      if (!entry.is_regular_file() || entry.path().extension() == ".json" || entry.path().filename() == "README.md")
        continue;
      SCOPED_TRACE(path);
      loadsOrThrowsInputError(path);
      ++files;
    }
  }
  EXPECT_GT(files, 10);
}

// fuzz_dicom's and fuzz_tiff's inputs are one file alone in its folder (tests/fuzz/): each is
// loaded that way, from memory, so that the other files of the corpus folder are no part of its
// series.
TEST(VolumeIoCorpus, EveryDicomAndTiffCorpusFileLoadsOrThrowsInputError) {
  int files = 0, loaded = 0;
  for (const auto& [format, name] : {std::pair<const char*, const char*>{"dicom", "/fuzz/in.dcm"},
                                     std::pair<const char*, const char*>{"tiff", "/fuzz/in.tif"}}) {
    const fs::path folder = fs::path(VVRT_TEST_DATA) / "corpus" / format;
    ASSERT_TRUE(fs::is_directory(folder)) << folder << " is missing";
    for (const auto& entry : fs::directory_iterator(folder)) {
      if (!entry.is_regular_file() || entry.path().filename() == "README.md") continue;
      SCOPED_TRACE(entry.path().string());
      std::ifstream in(entry.path(), std::ios::binary);
      const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      const MemoryFiles memory{{name, bytes}};
      try {
        const Volume v = loadVolumeFromMemory(name, memory);
        EXPECT_GE(v.voxelCount(), 1u);
        ++loaded;
      } catch (const InputError&) {
      }
      ++files;
    }
  }
  EXPECT_GT(files, 10);
  EXPECT_GE(loaded, 7);  // the seeds
}

// fuzz_raw's inputs are sidecars alone (tests/fuzz/fuzz_raw.cpp): a raw/NAME.raw.json with no
// NAME.raw beside it is loaded the way that target loads it, with a fixed 256-byte data file.
TEST_F(VolumeIoFuzz, EverySidecarOnlyCorpusFileLoadsOrThrowsInputError) {
  const fs::path raw = fs::path(VVRT_TEST_DATA) / "corpus" / "raw";
  const std::string data(256, '\x3c');
  int files = 0;
  for (const auto& entry : fs::directory_iterator(raw)) {
    const std::string name = entry.path().filename().string();
    if (!name.ends_with(".raw.json") || fs::exists(raw / name.substr(0, name.size() - 5))) continue;
    SCOPED_TRACE(entry.path().string());
    writeFile(dir_ / "in.raw.json", readFile(entry.path()));
    writeFile(dir_ / "in.raw", data);
    loadsOrThrowsInputError((dir_ / "in.raw").string());
    ++files;
  }
  EXPECT_GT(files, 0) << "the fuzz_raw corpus is missing from " << raw;
}

// Runs parse on every file of tests/data/corpus/<format>/: each must parse or throw InputError,
// and what parses must parse again from what the writer makes of it (the libFuzzer targets'
// property). Returns how many files it read.
template <class Parse, class Resave>
int replayJsonCorpus(const char* format, Parse parse, Resave resave) {
  const fs::path folder = fs::path(VVRT_TEST_DATA) / "corpus" / format;
  EXPECT_TRUE(fs::is_directory(folder)) << folder << " is missing";
  int files = 0;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (!entry.is_regular_file()) continue;
    const std::string path = entry.path().string();
    SCOPED_TRACE(path);
    const std::string text = readFile(entry.path());
    ++files;
    try {
      const auto parsed = parse(text, path);
      EXPECT_NO_THROW(parse(resave(parsed), path + " (saved again)"));
    } catch (const InputError&) {
    } catch (const std::exception& e) {
      ADD_FAILURE() << "unexpected exception " << typeid(e).name() << ": " << e.what();
    }
  }
  return files;
}

TEST(SceneCorpus, EveryCorpusFileParsesOrThrowsInputError) {
  const int files = replayJsonCorpus(
      "scene", [](const std::string& text, const std::string& where) { return sceneFromJson(text, where); },
      [](const Scene& s) { return sceneToJson(s); });
  EXPECT_GE(files, 3);
}

TEST(TransferFunctionCorpus, EveryCorpusFileParsesOrThrowsInputError) {
  const int files = replayJsonCorpus(
      "tf", [](const std::string& text, const std::string& where) { return TransferFunction::fromJson(text, where); },
      [](const TransferFunction& tf) { return tf.toJson(); });
  EXPECT_GE(files, 3);
}

}  // namespace
}  // namespace vvrt
