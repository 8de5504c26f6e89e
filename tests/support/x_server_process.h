// What the tests' private X servers (tests/engine/xvfb_server.h: Xvfb for GLFW windows;
// tests/xr/xorg_server.h: Xorg with the dummy driver for hello_xr) share: finding the binary,
// the display's socket, and reaping the server process. Header-only, for tests.
#pragma once

#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <sstream>
#include <string>
#include <thread>

namespace vvrt::test::xserver {

inline std::string socketPath(int number) { return "/tmp/.X11-unix/X" + std::to_string(number); }

inline bool exists(const std::string& path) {
  struct stat info {};
  return stat(path.c_str(), &info) == 0;
}

// The executable `name` on PATH (empty when absent).
inline std::string findInPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const std::string candidate = dir + "/" + name;
    if (access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return {};
}

// Reaps `pid` if it exited within `wait`; true when it is gone.
inline bool reapWithin(pid_t pid, std::chrono::milliseconds wait) {
  const auto until = std::chrono::steady_clock::now() + wait;
  while (true) {
    int status = 0;
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid || r < 0) return true;
    if (std::chrono::steady_clock::now() >= until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

}  // namespace vvrt::test::xserver
