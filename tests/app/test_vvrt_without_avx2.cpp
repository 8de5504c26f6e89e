// ctest-labels: unit
// The vvrt program on a CPU without AVX2: run under qemu-x86_64 emulating a Nehalem (x86-64-v2,
// no AVX), `vvrt render` takes the baseline copy of the march instead of stopping on an illegal
// instruction, and writes the same PNG, byte for byte, as the native run. An emulated Haswell
// takes the x86-64-v3 copy; VVRT_SIMD=baseline forces the baseline one natively; a bad value is
// refused. Skipped where qemu-x86_64 (Debian's qemu-user) is not installed.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <nlohmann/json.hpp>

namespace vvrt {
namespace {

namespace fs = std::filesystem;

const fs::path kVvrt = fs::path(VVRT_BINARY_DIR) / "vvrt";
const fs::path kOut = fs::path(VVRT_BINARY_DIR) / "test_output" / "app" / "vvrt_without_avx2";

// A small scene, so that the emulated runs take a second or two.
const std::string kScene = "--volume builtin:sphere --dims 40,40,40 --size 48x40 --lighting on --threads 2";

int exitCode(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string fileText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// `vvrt render` of the scene, prefixed by `runner` (an emulator, an environment); returns the
// exit code and leaves NAME.png, NAME.json and NAME.log in the output folder.
int render(const std::string& runner, const std::string& name) {
  const fs::path base = kOut / name;
  const std::string files = " --out '" + base.string() + ".png' --stats '" + base.string() + ".json'";
  return exitCode(runner + " '" + kVvrt.string() + "' render " + kScene + files + " >'" + base.string() + ".log' 2>&1");
}

std::string simdOf(const std::string& name) {
  return nlohmann::json::parse(fileText(kOut / (name + ".json"))).at("simd").get<std::string>();
}

class VvrtWithoutAvx2 : public ::testing::Test {
 protected:
  void SetUp() override {
#if !defined(__x86_64__)
    GTEST_SKIP() << "an x86-64 check";
#endif
#if defined(__SANITIZE_ADDRESS__)
    // qemu-user cannot map ASan's shadow memory for the emulated program (it is killed), and the
    // check is about the release binary's instructions, which the release run covers.
    GTEST_SKIP() << "the sanitizer build's vvrt does not run under qemu-user; the release run checks this";
#endif
    ASSERT_TRUE(fs::exists(kVvrt)) << kVvrt << " is not built (the vvrt target)";
    if (exitCode("command -v qemu-x86_64 >/dev/null 2>&1") != 0) {
      GTEST_SKIP() << "qemu-x86_64 is not installed (Debian: qemu-user; scripts/setup.sh installs it)";
    }
    fs::create_directories(kOut);
    // The native run, on the path the CPU picks, whatever VVRT_SIMD the caller has set.
    ASSERT_EQ(render("env -u VVRT_SIMD", "native"), 0) << fileText(kOut / "native.log");
    native_ = fileText(kOut / "native.png");
    ASSERT_FALSE(native_.empty());
  }
  std::string native_;
};

TEST_F(VvrtWithoutAvx2, NehalemRendersTheSameBytesOnTheBaselinePath) {
  ASSERT_EQ(render("env -u VVRT_SIMD qemu-x86_64 -cpu Nehalem", "nehalem"), 0) << fileText(kOut / "nehalem.log");
  EXPECT_EQ(simdOf("nehalem"), "baseline");
  EXPECT_TRUE(fileText(kOut / "nehalem.png") == native_) << "nehalem.png differs from native.png in " << kOut;
}

TEST_F(VvrtWithoutAvx2, HaswellRendersTheSameBytesOnTheAvx2Path) {
  ASSERT_EQ(render("env -u VVRT_SIMD qemu-x86_64 -cpu Haswell", "haswell"), 0) << fileText(kOut / "haswell.log");
  EXPECT_EQ(simdOf("haswell"), "x86-64-v3");
  EXPECT_TRUE(fileText(kOut / "haswell.png") == native_) << "haswell.png differs from native.png in " << kOut;
}

TEST_F(VvrtWithoutAvx2, TheEnvironmentForcesOrRefusesAPath) {
  ASSERT_EQ(render("env VVRT_SIMD=baseline", "forced_baseline"), 0) << fileText(kOut / "forced_baseline.log");
  EXPECT_EQ(simdOf("forced_baseline"), "baseline");
  EXPECT_TRUE(fileText(kOut / "forced_baseline.png") == native_);
  EXPECT_EQ(render("env VVRT_SIMD=avx9", "bad_value"), 1);
  EXPECT_NE(fileText(kOut / "bad_value.log").find("VVRT_SIMD=avx9"), std::string::npos)
      << fileText(kOut / "bad_value.log");
  EXPECT_EQ(render("env VVRT_SIMD=x86-64-v3 qemu-x86_64 -cpu Nehalem", "v3_on_nehalem"), 1)
      << fileText(kOut / "v3_on_nehalem.log");
}

}  // namespace
}  // namespace vvrt
