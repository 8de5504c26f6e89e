// ctest-labels: xr
// Khronos' hello_xr (Debian's libopenxr-utils) against the VVRT test runtime, under the core
// validation layer: an independent client that must run to its own end, submit the scripted
// number of frames with non-blank images, and draw no complaint from the layer.
//
// hello_xr's GL path needs a real Xorg (it asks for XFree86-VidModeExtension, absent from Xvfb),
// so a private Xorg with the dummy driver is started. Its stdin must stay open without data:
// hello_xr runs a thread that waits on getchar() ("Press any key to shutdown...") and leaves its
// render loop as soon as that returns, which /dev/null or a closed pipe make immediate.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "vvrt/raycast/image.h"
#include "vvrt/tests/support/lsan_mesa.h"
#include "vvrt/tests/xr/xorg_server.h"

#ifndef VVRT_XR_TEST_RUNTIME_JSON
#error "VVRT_XR_TEST_RUNTIME_JSON comes from tests/xr_runtime/CMakeLists.txt"
#endif

extern char** environ;

namespace {

namespace fs = std::filesystem;
constexpr const char* kHelloXr = "/usr/bin/hello_xr";
constexpr const char* kValidationLayer = "XR_APILAYER_LUNARG_core_validation";

std::string readFile(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

bool layerInstalled() {
  for (const char* dir : {"/usr/share/openxr/1/api_layers/explicit.d", "/etc/openxr/1/api_layers/explicit.d"}) {
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
      if (readFile(entry.path()).find(kValidationLayer) != std::string::npos) return true;
    }
  }
  return false;
}

struct RunResult {
  int exitCode = -1;
  bool timedOut = false;
  std::string output;
};

// Runs hello_xr with `env` added, stdin a pipe held open by this process, stdout and stderr to a
// file; kills it after `timeout`.
RunResult runHelloXr(const std::vector<std::string>& env, const fs::path& outputFile, std::chrono::seconds timeout) {
  RunResult result;
  int stdinPipe[2];
  if (pipe(stdinPipe) != 0) return result;
  std::vector<std::string> envStrings;
  for (char** e = environ; *e; ++e) envStrings.emplace_back(*e);
  for (const std::string& e : env) envStrings.push_back(e);
  std::vector<char*> envp;
  for (std::string& e : envStrings) envp.push_back(e.data());
  envp.push_back(nullptr);
  std::string args[] = {kHelloXr, "-g", "OpenGL", "-v"};
  char* argv[] = {args[0].data(), args[1].data(), args[2].data(), args[3].data(), nullptr};

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, stdinPipe[0], STDIN_FILENO);
  posix_spawn_file_actions_addclose(&actions, stdinPipe[1]);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, outputFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, kHelloXr, &actions, nullptr, argv, envp.data());
  posix_spawn_file_actions_destroy(&actions);
  close(stdinPipe[0]);
  if (rc != 0) {
    close(stdinPipe[1]);
    result.output = std::string("posix_spawn failed: ") + std::strerror(rc);
    return result;
  }
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  int status = 0;
  while (true) {
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    if (std::chrono::steady_clock::now() > deadline) {
      result.timedOut = true;
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  close(stdinPipe[1]);
  if (WIFEXITED(status)) result.exitCode = WEXITSTATUS(status);
  result.output = readFile(outputFile);
  return result;
}

// True when the image has more than one colour (hello_xr draws cubes on a cleared background).
bool notBlank(const fs::path& png, std::string& why) {
  int w = 0, h = 0;
  std::vector<std::uint8_t> pixels;
  try {
    pixels = vvrt::readPngRgb8(png.string(), w, h);
  } catch (const std::exception& e) {
    why = e.what();
    return false;
  }
  std::set<uint32_t> colours;
  for (size_t i = 0; i + 2 < pixels.size() && colours.size() < 3; i += 3) {
    colours.insert(uint32_t(pixels[i]) << 16 | uint32_t(pixels[i + 1]) << 8 | pixels[i + 2]);
  }
  if (colours.size() < 2) why = png.string() + " has a single colour";
  return colours.size() >= 2;
}

}  // namespace

TEST(HelloXr, RunsToItsEndUnderTheValidationLayer) {
  if (access(kHelloXr, X_OK) != 0) GTEST_SKIP() << kHelloXr << " not installed (Debian package libopenxr-utils)";
  if (const std::string why = vvrt::test::XorgServer::unavailableReason(); !why.empty()) GTEST_SKIP() << why;
  if (!layerInstalled())
    GTEST_SKIP() << kValidationLayer << " not installed (Debian package openxr-layer-corevalidation)";
  ASSERT_TRUE(fs::exists(VVRT_XR_TEST_RUNTIME_JSON)) << VVRT_XR_TEST_RUNTIME_JSON;

  vvrt::test::XorgServer xorg;
  std::string error;
  ASSERT_TRUE(xorg.start(error)) << error;

  const fs::path dir = fs::temp_directory_path() / ("vvrt-hello-xr-" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "dump");
  // Frame 0 is SYNCHRONIZED (not rendered); frames 1..N render; the exit at N + 1 ends it.
  constexpr int kRenderedFrames = 8;
  std::ofstream(dir / "script.json") << R"({"view": {"size": [160, 128]},
    "keyframes": [{"frame": 0, "head": {"position": [0, 1.6, 0]}},
                  {"frame": 9, "head": {"position": [0.1, 1.6, 0], "orientation": [0, 0.0871557, 0, 0.9961947]}}],
    "events": [{"frame": )" << (kRenderedFrames + 1)
                                     << R"(, "request_exit": true}]})";
  const fs::path validationLog = dir / "validation.txt";
  const RunResult run =
      runHelloXr({"DISPLAY=" + xorg.display(), std::string("XR_RUNTIME_JSON=") + VVRT_XR_TEST_RUNTIME_JSON,
                  "VVRT_XR_SCRIPT=" + (dir / "script.json").string(), "VVRT_XR_DUMP_DIR=" + (dir / "dump").string(),
                  std::string("XR_ENABLE_API_LAYERS=") + kValidationLayer, "XR_CORE_VALIDATION_EXPORT_TYPE=text",
                  "XR_CORE_VALIDATION_FILE_NAME=" + validationLog.string()},
                 dir / "hello_xr.txt", std::chrono::seconds(120));
  ASSERT_FALSE(run.timedOut) << "hello_xr did not finish in 120 s:\n" << run.output;
  EXPECT_EQ(run.exitCode, 0) << run.output;
  // The loader logs the runtime it loaded; hello_xr the runtime's name.
  EXPECT_NE(run.output.find("RuntimeName=VVRT test runtime"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("XR_SESSION_STATE_EXITING"), std::string::npos) << run.output;

  // The layer writes "[VALID_ERROR | VUID-... | xrFunction]: message" (or VALID_WARNING) to its
  // file; test_xr_runtime.cpp's ValidationLayerReportsMisuseToItsFile checks that it does.
  const std::string validation = readFile(validationLog);
  EXPECT_EQ(validation.find("VALID_ERROR"), std::string::npos) << validation;
  EXPECT_EQ(validation.find("VALID_WARNING"), std::string::npos) << validation;
  EXPECT_EQ(validation.find("VUID-"), std::string::npos) << validation;
  EXPECT_EQ(run.output.find("VALID_ERROR"), std::string::npos) << run.output;

  // frames.jsonl: every frame in order; the rendered ones carry two readable, non-blank eyes.
  std::ifstream frames(dir / "dump" / "frames.jsonl");
  ASSERT_TRUE(frames) << "no frames.jsonl; hello_xr output:\n" << run.output;
  int lineCount = 0, rendered = 0;
  for (std::string line; std::getline(frames, line); ++lineCount) {
    const auto frame = nlohmann::json::parse(line);
    EXPECT_EQ(frame["frame"].get<int>(), lineCount);
    if (!frame["should_render"].get<bool>()) continue;
    ASSERT_EQ(frame["layers"].size(), 1u) << line;
    const auto& views = frame["layers"][0]["views"];
    ASSERT_EQ(views.size(), 2u);
    for (int eye = 0; eye < 2; ++eye) {
      ASSERT_TRUE(views[eye]["image"].is_string()) << line;
      const fs::path png = dir / "dump" / views[eye]["image"].get<std::string>();
      std::string why;
      EXPECT_TRUE(notBlank(png, why)) << why;
      EXPECT_EQ(views[eye]["image_rect"], nlohmann::json({0, 0, 160, 128}));
    }
    // hello_xr submits the poses it was given: the runtime's answer for that frame.
    const auto& located = frame["located_views"]["views"];
    for (int eye = 0; eye < 2; ++eye) EXPECT_EQ(views[eye]["pose"], located[eye]["pose"]) << line;
    ++rendered;
  }
  EXPECT_EQ(rendered, kRenderedFrames);
  EXPECT_EQ(lineCount, kRenderedFrames + 2);  // + frame 0 (synchronizing) and the exit frame
  if (!HasFailure()) fs::remove_all(dir);
}
