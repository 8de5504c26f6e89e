// A private Xorg server with the dummy video driver, for programs that need more of X than Xvfb
// offers (Khronos' hello_xr asks for XFree86-VidModeExtension, which only Xorg has). It writes
// an xorg.conf into a temporary folder, picks a free display number, waits (bounded) for the
// server's socket, and stops the server when it goes away. Header-only, for tests; modelled on
// tests/engine/xvfb_server.h.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

extern char** environ;

#include "vvrt/tests/support/x_server_process.h"

namespace vvrt::test {

class XorgServer {
 public:
  XorgServer() = default;
  ~XorgServer() { stop(); }
  XorgServer(const XorgServer&) = delete;
  XorgServer& operator=(const XorgServer&) = delete;

  // Why a test cannot run here (no Xorg, no dummy driver), or empty when it can.
  static std::string unavailableReason() {
    if (findInPath("Xorg").empty()) return "Xorg not found in PATH (install xserver-xorg-core)";
    for (const char* dir : {"/usr/lib/xorg/modules/drivers", "/usr/lib/x86_64-linux-gnu/xorg/modules/drivers"}) {
      if (exists(std::string(dir) + "/dummy_drv.so")) return {};
    }
    return "the Xorg dummy video driver is not installed (install xserver-xorg-video-dummy)";
  }

  // Starts Xorg on the first free display number it finds within `timeout`. False with `error`.
  bool start(std::string& error, std::chrono::milliseconds timeout = std::chrono::seconds(30)) {
    error = unavailableReason();
    if (!error.empty()) return false;
    char pattern[] = "/tmp/vvrt-xorg-XXXXXX";
    if (!mkdtemp(pattern)) {
      error = std::string("mkdtemp: ") + std::strerror(errno);
      return false;
    }
    dir_ = pattern;
    std::filesystem::create_directories(dir_ + "/conf.d");  // -configdir: nothing from /etc
    std::ofstream(dir_ + "/xorg.conf") << kConfig;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    const int first = 200 + int(getpid() % 200);
    for (int attempt = 0; attempt < 50 && std::chrono::steady_clock::now() < deadline; ++attempt) {
      const int number = 200 + (first - 200 + attempt) % 400;
      if (exists(socketPath(number)) || exists("/tmp/.X" + std::to_string(number) + "-lock")) continue;
      if (launch(number, deadline, error)) return true;
    }
    if (error.empty()) error = "no free X display number found for Xorg";
    return false;
  }

  // SIGTERM, a bounded wait, then SIGKILL; removes the temporary folder.
  void stop() {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      if (!waitFor(std::chrono::seconds(5))) {
        kill(pid_, SIGKILL);
        waitFor(std::chrono::seconds(5));
      }
      pid_ = -1;
    }
    if (!dir_.empty()) {
      std::error_code ignored;
      std::filesystem::remove_all(dir_, ignored);
      dir_.clear();
    }
  }

  // Appended, not ":" + ...: GCC 12 at -O2 reports that operator+'s insert may overlap (-Wrestrict,
  // a false positive) once this is inlined into a test.
  std::string display() const {
    std::string name = ":";
    name += std::to_string(number_);
    return name;
  }
  bool running() const { return pid_ > 0; }
  std::string log() const { return readFile(dir_ + "/xorg.log"); }

 private:
  // One screen on the dummy driver; no input devices, no VT switching.
  static constexpr const char* kConfig = R"(Section "ServerFlags"
  Option "DontVTSwitch" "true"
  Option "AllowMouseOpenFail" "true"
  Option "AutoAddDevices" "false"
  Option "AutoEnableDevices" "false"
EndSection
Section "Device"
  Identifier "dummy"
  Driver "dummy"
  VideoRam 65536
EndSection
Section "Monitor"
  Identifier "monitor"
  HorizSync 5.0 - 1000.0
  VertRefresh 5.0 - 200.0
  Modeline "1024x768" 63.50 1024 1072 1176 1328 768 771 775 798
EndSection
Section "Screen"
  Identifier "screen"
  Device "dummy"
  Monitor "monitor"
  DefaultDepth 24
  SubSection "Display"
    Depth 24
    Modes "1024x768"
  EndSubSection
EndSection
)";

  static std::string socketPath(int number) { return xserver::socketPath(number); }
  static bool exists(const std::string& path) { return xserver::exists(path); }
  static std::string readFile(const std::string& path) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }
  static std::string findInPath(const std::string& name) { return xserver::findInPath(name); }

  // Reaps the server if it exited within `wait`; true when it is gone.
  bool waitFor(std::chrono::milliseconds wait) { return xserver::reapWithin(pid_, wait); }

  bool launch(int number, std::chrono::steady_clock::time_point deadline, std::string& error) {
    const std::string xorg = findInPath("Xorg");
    const std::string displayArg = ":" + std::to_string(number);
    const std::string outPath = dir_ + "/xorg.out";
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, outPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    // -noreset: do not reset (and refuse connections for a moment) when the last client leaves.
    std::string args[] = {xorg,         displayArg,       "-config",  dir_ + "/xorg.conf",
                          "-configdir", dir_ + "/conf.d", "-logfile", dir_ + "/xorg.log",
                          "-noreset",   "-nolisten",      "tcp",      "-novtswitch"};
    char* argv[sizeof(args) / sizeof(args[0]) + 1];
    for (size_t i = 0; i < sizeof(args) / sizeof(args[0]); ++i) argv[i] = args[i].data();
    argv[sizeof(args) / sizeof(args[0])] = nullptr;
    pid_t pid = -1;
    const int rc = posix_spawn(&pid, xorg.c_str(), &actions, nullptr, argv, environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) {
      error = "could not start " + xorg + ": " + std::strerror(rc);
      return false;
    }
    pid_ = pid;
    number_ = number;
    while (std::chrono::steady_clock::now() < deadline) {
      if (waitFor(std::chrono::milliseconds(0))) {
        error = "Xorg " + displayArg + " exited: " + readFile(outPath);
        pid_ = -1;
        return false;  // e.g. the number was taken meanwhile: the caller tries the next
      }
      if (exists(socketPath(number))) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(25));
    }
    error = "Xorg " + displayArg + " did not create " + socketPath(number) + " in time";
    kill(pid_, SIGKILL);
    waitFor(std::chrono::seconds(5));
    pid_ = -1;
    return false;
  }

  pid_t pid_ = -1;
  int number_ = -1;
  std::string dir_;
};

}  // namespace vvrt::test
