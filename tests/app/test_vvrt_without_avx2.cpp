// ctest-labels: unit
// The vvrt program on a CPU without AVX2: run under qemu-x86_64 emulating a Nehalem (x86-64-v2,
// no AVX), `vvrt render` takes the baseline copy of the march instead of stopping on an illegal
// instruction, and writes the same PNG, byte for byte, as the native run. An emulated Haswell
// takes the x86-64-v3 copy; VVRT_SIMD=baseline forces the baseline one natively; a bad value is
// refused. Skipped where qemu-x86_64 (Debian's qemu-user) is not installed.
//
// Debian 12's qemu-user (7.2) decodes an AVX2 gather whose index register is xmm4/ymm4 as "no
// index": every lane loads base[0]. The emulated Haswell then differs for the emulator's sake, not
// ours, so its failure message names any such gather in the binary (`gatherFloats` in
// raycast_kernel.h pins its index to ymm1 for this reason).
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <sstream>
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

// The lines of an `objdump -d` listing whose gather indexes through xmm4/ymm4 (the VSIB operand
// "(base,%ymm4,scale)"), each with the function it is in.
std::string gathersIndexedByRegister4(const std::string& listing) {
  static const std::regex gather(R"(\bv(p)?gather\w*\s.*\((%\w+)?,%[xy]mm4,)");
  static const std::regex function(R"(^[0-9a-f]+ <(.+)>:$)");
  std::istringstream lines(listing);
  std::string line, current, found;
  std::smatch m;
  while (std::getline(lines, line)) {
    // The substring tests first: std::regex over a whole listing of vvrt takes half a minute.
    if (line.size() > 2 && line.compare(line.size() - 2, 2, ">:") == 0 && std::regex_match(line, m, function)) {
      current = m[1];
    } else if (line.find("gather") != std::string::npos && std::regex_search(line, gather)) {
      found += "  in " + current + ":" + line + "\n";
    }
  }
  return found;
}

std::string haswellTrapReport() {
  const fs::path listing = kOut / "vvrt.objdump";
  if (exitCode("objdump -d --no-show-raw-insn -C '" + kVvrt.string() + "' >'" + listing.string() + "' 2>/dev/null") !=
      0) {
    return "(objdump failed, so the binary's gathers were not checked)";
  }
  const std::string found = gathersIndexedByRegister4(fileText(listing));
  return found.empty() ? "no gather in vvrt indexes through xmm4/ymm4, so it is not qemu 7.2's gather bug"
                       : "these gathers index through xmm4/ymm4, which qemu 7.2 decodes as no index (pin the index "
                         "register as gatherFloats does):\n" +
                             found;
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
  if (fileText(kOut / "haswell.png") != native_) {
    ADD_FAILURE() << "haswell.png differs from native.png in " << kOut << "; " << haswellTrapReport();
  }
}

TEST(QemuGatherTrap, FindsTheGathersThatIndexThroughRegister4) {
  const std::string listing =
      "0000000000401000 <vvrt::tfAlphaBatch(int)>:\n"
      "  401004:\tvgatherdps %ymm2,(%rax,%ymm4,4),%ymm0\n"
      "  401010:\tvgatherdps %ymm3,(%rax,%ymm1,4),%ymm5\n"
      "  401018:\tvpgatherdd %xmm6,0x8(%rdx,%xmm4,4),%xmm7\n"
      "0000000000402000 <vvrt::other()>:\n"
      "  402000:\tvgatherdps %ymm2,(%rax,%ymm14,4),%ymm0\n"
      "  402008:\tvmovaps %ymm4,%ymm0\n"
      "  402010:\tvgatherqps %xmm2,(,%xmm4,8),%xmm0\n";
  const std::string found = gathersIndexedByRegister4(listing);
  EXPECT_NE(found.find("401004"), std::string::npos) << found;
  EXPECT_NE(found.find("401018"), std::string::npos) << found;
  EXPECT_EQ(found.find("401010"), std::string::npos) << found;
  EXPECT_EQ(found.find("402000"), std::string::npos) << "ymm14 is not ymm4: " << found;
  EXPECT_EQ(found.find("402008"), std::string::npos) << "not a gather: " << found;
  EXPECT_NE(found.find("402010"), std::string::npos) << "no base register: " << found;
  EXPECT_NE(found.find("in vvrt::tfAlphaBatch(int)"), std::string::npos) << found;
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
