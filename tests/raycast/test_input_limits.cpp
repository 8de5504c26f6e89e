// ctest-labels: unit hostile
// The raycast side of hostile files: every JSON input is bounded in size and nesting
// before it is parsed, every scene integer is range-checked on its 64-bit value, a compressed
// volume's claim is measured before anything is allocated, layout hints never reinterpret a
// header, and a detached NRRD header cannot point outside its folder. Each failure must name the
// file and the field (docs/limits.md).
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "vvrt/raycast/error.h"
#include "vvrt/raycast/scene.h"
#include "vvrt/raycast/transfer_function.h"
#include "vvrt/raycast/volume_io.h"
#include "vvrt/tests/fuzz/volume_io_test_files.h"
#include "vvrt/tests/support/test_volumes.h"

namespace vvrt {
namespace {

using testfiles::gzipped;
using testfiles::writeFile;

// The message of the InputError `f` throws (a failure when it throws nothing).
template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError";
  return "";
}

void expectSays(const std::string& message, const std::vector<std::string>& parts) {
  for (const auto& p : parts) EXPECT_NE(message.find(p), std::string::npos) << "'" << p << "' not in: " << message;
}

std::string nested(int depth) { return std::string(std::size_t(depth), '[') + std::string(std::size_t(depth), ']'); }

TEST(InputLimits, DeepNestingIsRefusedBeforeParsing) {
  test::ScratchDir dir;
  // 100,000 levels overflowed the stack when the value was serialised again.
  const std::string scene = dir.file("deep.json");
  writeFile(scene, "{\"transfer_function\": {\"points\": " + nested(100000) + "}}");
  expectSays(errorOf([&] { (void)loadScene(scene); }), {scene, "nested deeper than 32"});
  writeFile(scene, "{\"camera\": {\"eye\": " + nested(100000) + "}}");
  expectSays(errorOf([&] { (void)loadScene(scene); }), {scene, "nested deeper"});
  const std::string tf = dir.file("deep_tf.json");
  writeFile(tf, "{\"points\": " + nested(5000) + "}");
  expectSays(errorOf([&] { (void)TransferFunction::fromFile(tf); }), {tf, "nested deeper"});
  const std::string raw = dir.file("v.raw");
  writeFile(raw, std::string(8, '\0'));
  writeFile(raw + ".json", "{\"dims\": " + nested(100000) + "}");
  expectSays(errorOf([&] { (void)loadVolume(raw); }), {raw + ".json", "nested deeper"});
  // 32 levels are still read (and then rejected for their shape, not their depth).
  writeFile(scene, "{\"camera\": {\"eye\": " + nested(30) + "}}");
  expectSays(errorOf([&] { (void)loadScene(scene); }), {"camera.eye", "array of 3 numbers"});
}

TEST(InputLimits, JsonFilesAreReadOnlyUpToTheSizeLimit) {
  test::ScratchDir dir;
  // /dev/zero never ends: the reader stops at the limit instead of growing to gigabytes.
  expectSays(errorOf([] { (void)TransferFunction::fromFile("/dev/zero"); }),
             {"/dev/zero", "larger than 1048576 bytes"});
  expectSays(errorOf([] { (void)loadScene("/dev/zero"); }), {"/dev/zero", "larger than", "scene file"});
  const std::string big = dir.file("big.json");
  writeFile(big, "{\"version\": 1" + std::string(2 << 20, ' ') + "}");
  expectSays(errorOf([&] { (void)loadScene(big); }), {big, "larger than"});
  // A directory is named as such, not as "not valid JSON".
  expectSays(errorOf([&] { (void)loadScene(dir.path().string()); }), {dir.path().string(), "is a directory"});
  expectSays(errorOf([&] { (void)TransferFunction::fromFile(dir.path().string()); }), {"is a directory"});
}

TEST(InputLimits, NumbersBeyondDoubleNameTheFile) {
  expectSays(errorOf([] { (void)sceneFromJson("{\"render\": {\"step\": 1e400}}", "s.json"); }),
             {"s.json", "out of range", "1e400"});
  expectSays(errorOf([] { (void)TransferFunction::fromJson("{\"points\": [[1e400, 0, 0, 0, 0]]}", "t.json"); }),
             {"t.json", "out of range"});
}

TEST(InputLimits, SceneIntegersAreRangeCheckedWithoutWrapping) {
  struct Case {
    std::string text, field;
  };
  // 4294967360 wrapped to 64 before: each must be refused, naming the field and its range.
  const std::vector<Case> cases = {
      {R"({"image": {"width": 4294967360}})", "image.width"},
      {R"({"image": {"height": -4294967295}})", "image.height"},
      {R"({"version": 4294967297})", "version"},
      {R"({"volume": {"source": "a.raw", "dims": [4294967297, 1, 1]}})", "volume.dims[0]"},
      {R"({"volume": {"source": "a.raw", "dims": [1, 1, 70000]}})", "volume.dims[2]"},
      {R"({"render": {"max_segments": 2147483647}})", "render.max_segments"},
      {R"({"render": {"max_segments": 0}})", "render.max_segments"},
      {R"({"virtual_screen": {"width": 4294967297}})", "virtual_screen.width"},
      {R"({"render": {"ambient": 3e38}})", "render.ambient"},
      {R"({"render": {"diffuse": 3e38}})", "render.diffuse"},
      {R"({"render": {"shininess": 1e30}})", "render.shininess"},
      {R"({"camera": {"eye": [1e30, 0, 0]}})", "camera.eye"},
      {R"({"render": null})", "render"},
      {R"({"camera": {"fov": null}})", "camera.fov"},
  };
  for (const Case& c : cases) {
    const std::string message = errorOf([&] { (void)sceneFromJson(c.text, "hostile.json"); });
    expectSays(message, {"hostile.json", "'" + c.field + "'"});
  }
  // The limits themselves are accepted.
  EXPECT_NO_THROW((void)sceneFromJson(R"({"render": {"max_segments": 262144}, "image": {"width": 16384}})", "ok.json"));
}

TEST(InputLimits, TwoTransferFunctionFormsAreReportedBeforeLoadingEither) {
  // The file does not exist: the message must be about the two forms, not the missing file.
  const std::string m = errorOf([] {
    (void)sceneFromJson(R"({"transfer_function": {"preset": "grey", "file": "missing.json"}})", "two.json",
                        "/nonexistent");
  });
  expectSays(m, {"two.json", "exactly one of"});
  EXPECT_EQ(m.find("missing.json"), std::string::npos) << m;
}

// A child process with its address space limited to what it uses now plus `headroomBytes`
// runs `load`; returns the message it wrote to the pipe (or "crashed").
template <class F>
std::string loadWithMemoryLimit(std::size_t headroomBytes, F&& load) {
  int fds[2];
  if (::pipe(fds) != 0) return "pipe failed";
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    rlimit limit{};
    ::getrlimit(RLIMIT_AS, &limit);
    std::ifstream statm("/proc/self/statm");
    std::size_t pages = 0;
    statm >> pages;
    limit.rlim_cur = pages * std::size_t(::sysconf(_SC_PAGESIZE)) + headroomBytes;
    ::setrlimit(RLIMIT_AS, &limit);
    std::string message = "loaded";
    try {
      load();
    } catch (const std::exception& e) {
      message = e.what();
    }
    (void)!::write(fds[1], message.data(), message.size());
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string message;
  char buffer[512];
  for (ssize_t n; (n = ::read(fds[0], buffer, sizeof buffer)) > 0;) message.append(buffer, std::size_t(n));
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? message : "crashed";
}

TEST(InputLimits, CompressedDataIsMeasuredBeforeTheVolumeIsAllocated) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "an address-space limit cannot be combined with ASan's shadow memory";
#endif
  test::ScratchDir dir;
  // 2 MiB of incompressible bytes pass the deflate-ratio check for a 1260³ (2 GB) claim; the
  // loader must find the data short with far less than 2 GB to spend.
  std::string noise(std::size_t(2) << 20, '\0');
  std::mt19937 rng(7);
  for (char& c : noise) c = char(rng());
  const std::string nrrd = dir.file("claims.nrrd");
  writeFile(nrrd, "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 1260 1260 1260\nencoding: gzip\n\n" + gzipped(noise));
  const std::string message = loadWithMemoryLimit(std::size_t(512) << 20, [&] { (void)loadVolume(nrrd); });
  expectSays(message, {nrrd, "truncated", "before allocating"});
}

TEST(InputLimits, LayoutHintsDoNotReinterpretAHeader) {
  test::ScratchDir dir;
  const std::string nrrd = dir.file("h.nrrd");
  writeFile(nrrd, "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n\n" + std::string(8, '\1'));
  VolumeLoadOptions o;
  o.hints.dims = glm::ivec3(1, 2, 4);
  expectSays(errorOf([&] { (void)loadVolume(nrrd, o); }), {nrrd, "1x2x4", "2x2x2", "headerless raw"});
  o = {};
  o.hints.dtype = DType::UInt16;
  expectSays(errorOf([&] { (void)loadVolume(nrrd, o); }), {nrrd, "uint16", "uint8"});
  // Hints that agree, and spacing (which a header may get wrong), are fine.
  o = {};
  o.hints.dims = glm::ivec3(2, 2, 2);
  o.hints.spacing = glm::vec3(1, 2, 3);
  EXPECT_NO_THROW((void)loadVolume(nrrd, o));
}

TEST(InputLimits, SpaceDirectionsNeedOneComponentPerSpaceAxis) {
  test::ScratchDir dir;
  const std::string nrrd = dir.file("dirs.nrrd");
  writeFile(
      nrrd,
      "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nspace directions: (1,0) (0,1,0) (0,0,1)\nencoding: raw\n\n" +
          std::string(8, '\1'));
  expectSays(errorOf([&] { (void)loadVolume(nrrd); }), {nrrd + ":5", "space directions", "2 components"});
}

TEST(InputLimits, DetachedDataStaysInTheHeadersFolder) {
  test::ScratchDir dir;
  std::filesystem::create_directories(dir.path() / "inner");
  writeFile(dir.file("outside.raw"), std::string(8, '\7'));
  writeFile(dir.file("inner/inside.raw"), std::string(8, '\7'));
  const std::string head = "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n";
  const std::string escape = dir.file("inner/escape.nhdr");
  writeFile(escape, head + "data file: ../outside.raw\n");
  expectSays(errorOf([&] { (void)loadVolume(escape); }),
             {escape + ":6", "leaves the header's folder", "--allow-data-outside"});
  const std::string absolute = dir.file("inner/abs.nhdr");
  writeFile(absolute, head + "data file: /etc/passwd\n");
  expectSays(errorOf([&] { (void)loadVolume(absolute); }), {"leaves the header's folder"});
  // A symbolic link inside the folder that points out is outside too.
  std::filesystem::create_symlink(dir.file("outside.raw"), dir.file("inner/link.raw"));
  const std::string viaLink = dir.file("inner/link.nhdr");
  writeFile(viaLink, head + "data file: link.raw\n");
  expectSays(errorOf([&] { (void)loadVolume(viaLink); }), {"leaves the header's folder"});
  const std::string self = dir.file("inner/self.nhdr");
  writeFile(self, head + "data file: self.nhdr\n");
  expectSays(errorOf([&] { (void)loadVolume(self); }), {self, "is the header itself"});
  // Beside the header it loads; outside it loads only when allowed.
  const std::string inside = dir.file("inner/ok.nhdr");
  writeFile(inside, head + "data file: inside.raw\n");
  EXPECT_EQ(loadVolume(inside).voxelCount(), 8u);
  VolumeLoadOptions allow;
  allow.allowDataOutsideHeaderFolder = true;
  EXPECT_EQ(loadVolume(escape, allow).voxelCount(), 8u);
}

TEST(InputLimits, RawLayoutMistakesAreNamed) {
  test::ScratchDir dir;
  // A zero in the file name's dimensions is reported, not taken for "no dimensions".
  const std::string zero = dir.file("scan_0x5x5.raw");
  writeFile(zero, std::string(25, '\0'));
  expectSays(errorOf([&] { (void)loadVolume(zero); }), {zero, "'0x5x5'", "at least 1"});
  // A sidecar without "dims" is named as the problem, not reported as missing.
  const std::string raw = dir.file("plain.raw");
  writeFile(raw, std::string(8, '\0'));
  writeFile(raw + ".json", "{\"dtype\": \"uint8\"}");
  expectSays(errorOf([&] { (void)loadVolume(raw); }), {raw + ".json", "no \"dims\" field"});
}

}  // namespace
}  // namespace vvrt
