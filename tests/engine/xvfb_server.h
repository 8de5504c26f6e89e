// A private Xvfb for window tests on machines without a display. It picks a free display
// number, waits (bounded) for the server's socket, and kills the server when it goes away.
// Header-only, for tests; not part of the engine.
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
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

extern char** environ;

#include "vvrt/tests/support/x_server_process.h"

namespace vvrt::test {

class XvfbServer {
 public:
  XvfbServer() = default;
  ~XvfbServer() { stop(); }
  XvfbServer(const XvfbServer&) = delete;
  XvfbServer& operator=(const XvfbServer&) = delete;

  // The screen Xvfb makes (WxHxDEPTH); a window larger than it is cut, and so is the pointer's
  // reach (xdotool cannot move it past the screen's edge).
  std::string screen = "640x480x24";

  // Starts `Xvfb :N -screen 0 <screen>` on the first free N it finds, trying a few numbers
  // (a parallel test may take the same one) within `timeout` in all. False with `error`.
  bool start(std::string& error, std::chrono::milliseconds timeout = std::chrono::seconds(15)) {
    const std::string xvfb = findInPath("Xvfb");
    if (xvfb.empty()) {
      error = "Xvfb not found in PATH (install the xvfb package)";
      return false;
    }
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    // Start the search at a pid-dependent number so that parallel tests rarely collide.
    const int first = 100 + int(getpid() % 100);
    for (int attempt = 0; attempt < 50 && std::chrono::steady_clock::now() < deadline; ++attempt) {
      const int number = 100 + (first - 100 + attempt) % 400;
      if (exists(socketPath(number)) || exists("/tmp/.X" + std::to_string(number) + "-lock")) {
        continue;
      }
      if (launch(xvfb, number, deadline, error)) return true;
    }
    if (error.empty()) error = "no free X display number found for Xvfb";
    return false;
  }

  // SIGTERM, a bounded wait, then SIGKILL.
  void stop() {
    if (pid_ <= 0) return;
    kill(pid_, SIGTERM);
    if (!waitFor(std::chrono::seconds(3))) {
      kill(pid_, SIGKILL);
      waitFor(std::chrono::seconds(3));
    }
    pid_ = -1;
  }

  // Appended, not ":" + ...: GCC 12 at -O2 reports that operator+'s insert may overlap (-Wrestrict,
  // a false positive) once this is inlined into a test.
  std::string display() const {
    std::string name = ":";
    name += std::to_string(number_);
    return name;
  }
  bool running() const { return pid_ > 0; }

 private:
  static std::string socketPath(int number) { return xserver::socketPath(number); }
  static bool exists(const std::string& path) { return xserver::exists(path); }
  static std::string findInPath(const std::string& name) { return xserver::findInPath(name); }

  // The pid an X server writes into /tmp/.X<number>-lock, or -1.
  static pid_t lockHolder(int number) {
    std::ifstream lock("/tmp/.X" + std::to_string(number) + "-lock");
    long pid = -1;
    return lock >> pid ? pid_t(pid) : pid_t(-1);
  }

  // Reaps the server if it exited within `wait`; true when it is gone.
  bool waitFor(std::chrono::milliseconds wait) { return xserver::reapWithin(pid_, wait); }

  bool launch(const std::string& xvfb, int number, std::chrono::steady_clock::time_point deadline, std::string& error) {
    const std::string displayArg = ":" + std::to_string(number);
    const std::string logPath = "/tmp/vvrt-xvfb-" + std::to_string(getpid()) + ".log";
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, logPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    // -noreset: Xvfb otherwise resets when its last client leaves, refusing connections for a
    // moment, and a test that opens a second window right after the first fails at random.
    std::string args[] = {xvfb, displayArg, "-screen", "0", screen, "-nolisten", "tcp", "-noreset"};
    char* argv[] = {args[0].data(), args[1].data(), args[2].data(), args[3].data(), args[4].data(),
                    args[5].data(), args[6].data(), args[7].data(), nullptr};
    pid_t pid = -1;
    const int rc = posix_spawn(&pid, xvfb.c_str(), &actions, nullptr, argv, environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) {
      error = "could not start " + xvfb + ": " + std::strerror(rc);
      return false;
    }
    pid_ = pid;
    number_ = number;
    // Ready when the socket exists and the server is still ours (alive).
    while (std::chrono::steady_clock::now() < deadline) {
      if (waitFor(std::chrono::milliseconds(0))) {
        std::ifstream log(logPath);
        std::stringstream text;
        text << log.rdbuf();
        error = "Xvfb " + displayArg + " exited: " + text.str();
        pid_ = -1;
        std::remove(logPath.c_str());
        return false;  // e.g. the number was taken meanwhile: the caller tries the next
      }
      // The socket alone is not enough: a parallel test's Xvfb may have taken this number a moment
      // earlier, and ours then dies on its lock while the socket is the other's (this test would
      // draw on the other's server and lose it when that test ends). Ours holds the lock file.
      if (exists(socketPath(number)) && lockHolder(number) == pid_) {
        std::remove(logPath.c_str());
        return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(25));
    }
    error = "Xvfb " + displayArg + " did not create " + socketPath(number) + " in time";
    stop();
    std::remove(logPath.c_str());
    return false;
  }

  pid_t pid_ = -1;
  int number_ = -1;
};

}  // namespace vvrt::test
