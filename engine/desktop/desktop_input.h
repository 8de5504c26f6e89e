// The desktop window's own mouse and keys: left (or Ctrl+left) drag orbits the observer camera,
// middle or right drag pans, the wheel zooms; Ctrl+arrows orbit, arrows pan; the single-key
// shortcuts come from desktopKeyTable() (desktop_keys.h).
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "vvrt/engine/desktop/desktop_keys.h"
#include "vvrt/engine/input/orbit_controller.h"

struct GLFWwindow;

namespace vvrt::engine {

class WindowInput {
 public:
  // Takes the window's scroll callback and user pointer (before the extensions attach: ImGui's
  // backend chains to the callback it finds).
  explicit WindowInput(GLFWwindow* window);
  WindowInput(const WindowInput&) = delete;
  WindowInput& operator=(const WindowInput&) = delete;

  // Starts the cursor's motion from where it is now.
  void resetCursor();
  // The mouse (while mouseFree) and the held arrows (while keyboardFree) move `orbit`; `size` is
  // the framebuffer's, `dt` the frame's seconds. Wheel steps from other frames are dropped.
  void moveCamera(OrbitController& orbit, glm::ivec2 size, double dt, bool mouseFree, bool keyboardFree);
  // Every table key is read each frame (so a key held while a text field had focus does not
  // act when it lets go); a press acts only while keyboardFree.
  void applyShortcuts(KeyActionTarget& target, bool keyboardFree);

 private:
  static void onScroll(GLFWwindow* window, double dx, double dy);
  bool pressed(int key);  // down now, up at the last read

  GLFWwindow* window_;
  double scroll_ = 0;  // wheel steps since the last frame (the callback adds them)
  double lastX_ = 0, lastY_ = 0;
  std::vector<int> previousKeys_;
};

}  // namespace vvrt::engine
