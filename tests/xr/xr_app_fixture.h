// Shared by the headset-mode tests that run against the project's OpenXR test runtime
// (tests/xr_runtime): a private Xvfb when there is no display, scoped environment variables,
// scripts written to temporary files, and frames.jsonl read back. Header-only, for tests.
#pragma once

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>

#include "vvrt/raycast/procedural.h"
#include "vvrt/raycast/scene.h"
#include "vvrt/raycast/volume.h"
#include "vvrt/tests/support/display_test.h"
#include "vvrt/tests/support/scoped_env.h"

namespace vvrt::test {

inline std::string testRuntimeJson() {
#ifdef VVRT_XR_TEST_RUNTIME_JSON
  return VVRT_XR_TEST_RUNTIME_JSON;
#else
  return {};
#endif
}

inline std::string readText(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::vector<nlohmann::json> readFrames(const std::filesystem::path& dir) {
  std::vector<nlohmann::json> frames;
  std::ifstream in(dir / "frames.jsonl");
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) frames.push_back(nlohmann::json::parse(line));
  }
  return frames;
}

// A display (a private Xvfb when DISPLAY is unset), the test runtime selected through
// XR_RUNTIME_JSON, the core validation layer writing to a file, and a dump folder per test.
class XrRuntimeTest : public DisplayTest {
 protected:
  void SetUp() override {
    runtime_ = testRuntimeJson();
    if (runtime_.empty()) GTEST_SKIP() << "VVRT_XR_TEST_RUNTIME_JSON is not defined (the test runtime is not built)";
    if (!std::filesystem::exists(runtime_)) GTEST_SKIP() << "the test runtime's manifest " << runtime_ << " is missing";
    useDisplay();
    if (IsSkipped() || HasFatalFailure()) return;
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("vvrt-xr-" + std::to_string(getpid()) + "-" + info->test_suite_name() + "-" + info->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_ / "dump");
    validationLog_ = dir_ / "validation.txt";
    env_.emplace_back(std::make_unique<ScopedEnv>("XR_RUNTIME_JSON", runtime_));
    env_.emplace_back(std::make_unique<ScopedEnv>("XR_ENABLE_API_LAYERS", "XR_APILAYER_LUNARG_core_validation"));
    env_.emplace_back(std::make_unique<ScopedEnv>("XR_CORE_VALIDATION_EXPORT_TYPE", "text"));
    env_.emplace_back(std::make_unique<ScopedEnv>("XR_CORE_VALIDATION_FILE_NAME", validationLog_.string()));
    env_.emplace_back(std::make_unique<ScopedEnv>("VVRT_XR_DUMP_DIR", (dir_ / "dump").string()));
#if defined(VVRT_TEST_HAS_ASAN) && defined(VVRT_SOURCE_DIR)
    // `vvrt` run as a child in the sanitizer build: address errors still abort it, but its leak
    // check is off — GLX unloads Mesa's driver before the report, leaving driver leaks with no
    // module to suppress by. The same code paths run in-process in the other tests of this
    // program, under LeakSanitizer with the driver pinned (support/lsan_mesa.h).
    env_.emplace_back(std::make_unique<ScopedEnv>("ASAN_OPTIONS", "detect_leaks=0"));
#endif
  }
  void TearDown() override {
    env_.clear();
    DisplayTest::TearDown();
    if (!HasFailure() && !dir_.empty() && !std::getenv("VVRT_KEEP_TEST_OUTPUT")) std::filesystem::remove_all(dir_);
  }

  // Writes the script and points VVRT_XR_SCRIPT at it.
  void useScript(const nlohmann::json& script) {
    const std::filesystem::path path = dir_ / "script.json";
    std::ofstream(path) << script.dump(2);
    env_.emplace_back(std::make_unique<ScopedEnv>("VVRT_XR_SCRIPT", path.string()));
  }

  // Lines of the validation layer's report that are errors (empty: none).
  std::vector<std::string> validationErrors() const {
    std::vector<std::string> errors;
    std::ifstream in(validationLog_);
    for (std::string line; std::getline(in, line);) {
      if (line.find("VUID") != std::string::npos || line.find("Error") != std::string::npos ||
          line.find("ERROR") != std::string::npos) {
        errors.push_back(line);
      }
    }
    return errors;
  }

  std::string runtime_;
  std::vector<std::unique_ptr<ScopedEnv>> env_;
  std::filesystem::path dir_, validationLog_;
};

// The headset tests' scene: a 32³ sphere with its preset TF, the rest the defaults.
inline Scene sphereScene() {
  Scene scene;
  scene.volume.source = "builtin:sphere";
  scene.volume.builtinDims = glm::ivec3(32);
  scene.transferFunction = TransferFunction::preset("sphere");
  return scene;
}
inline std::shared_ptr<const Volume> sphereVolume() {
  return std::make_shared<const Volume>(makeBuiltinVolume("sphere", glm::ivec3(32)));
}

inline nlohmann::json pose(glm::vec3 p, glm::quat q = glm::quat(1, 0, 0, 0)) {
  return {{"position", {p.x, p.y, p.z}}, {"orientation", {q.x, q.y, q.z, q.w}}};
}

}  // namespace vvrt::test
