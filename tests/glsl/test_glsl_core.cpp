// ctest-labels: unit glsl
// The shared math (raycast_core.glsl) must stay valid GLSL 4.50: glslangValidator compiles it
// inside a small fragment shader. A negative control shows the check can fail.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Writes `source` to a .frag file and runs glslangValidator on it; returns its exit status and
// fills `log` with what it printed.
int validate(const std::string& source, std::string& log) {
  const auto dir = std::filesystem::temp_directory_path() / ("vvrt-glsl-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto file = dir / "core.frag";
  std::ofstream(file) << source;
  const std::string cmd = std::string(GLSLANG_VALIDATOR) + " " + file.string() + " 2>&1";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return -1;
  char buf[512];
  log.clear();
  while (std::fgets(buf, sizeof buf, pipe)) log += buf;
  const int status = ::pclose(pipe);
  std::filesystem::remove_all(dir);
  return status;
}

std::string shader(const std::string& coreOverride = "") {
  const std::string shaders = std::string(VVRT_SOURCE_DIR "/raycast/shaders/");
  return "#version 450 core\n" + readFile(shaders + "raycast_prelude.glsl") +
         (coreOverride.empty() ? readFile(shaders + "raycast_core.glsl") : coreOverride) +
         readFile(std::string(VVRT_SOURCE_DIR "/tests/glsl/core_harness.frag"));
}

}  // namespace

TEST(GlslCore, CompilesAsGlsl450) {
  std::string log;
  const int status = validate(shader(), log);
  EXPECT_EQ(status, 0) << log;
}

TEST(GlslCore, ValidatorRejectsABrokenCore) {
  // Negative control: a C++-only construct in the core must make the check fail.
  std::string core = readFile(std::string(VVRT_SOURCE_DIR "/raycast/shaders/raycast_core.glsl"));
  core += "\nreal brokenForGlsl(real x) { return static_cast<real>(x); }\n";
  std::string log;
  EXPECT_NE(validate(shader(core), log), 0) << "glslangValidator accepted a static_cast";
}
