// A desktop extension that sends X input from outside the window (xdotool's XTEST) during one
// frame, after that frame's poll, and then keeps the frame slow: a key tapped so goes down and up
// long before the next poll looks, as a short press at software-GL frame rates does. What the
// window does with it is read by the test afterwards. Header-only, for tests.
#pragma once

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>

#include "vvrt/engine/desktop/desktop_extension.h"

namespace vvrt::test {

class TapDuringAFrame : public engine::DesktopExtension {
 public:
  // xdotoolCommand: the whole command line (e.g. "/usr/bin/xdotool mousemove 40 40 key 3").
  explicit TapDuringAFrame(std::string xdotoolCommand, int frame = 3)
      : command_(std::move(xdotoolCommand)), frame_(frame) {}
  void beginFrame(engine::DesktopContext& ctx) override {
    if (ctx.frame != frame_) return;
    tapExit = std::system(command_.c_str());
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  int tapExit = -1;  // xdotool's exit status (-1: the frame never came)

 private:
  std::string command_;
  int frame_;
};

}  // namespace vvrt::test
