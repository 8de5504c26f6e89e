// The desktop window's own mouse and keys: left (or Ctrl+left) drag orbits the observer camera,
// middle or right drag pans, the wheel zooms; Ctrl+arrows orbit, arrows pan; the single-key
// shortcuts come from desktopKeyTable() (desktop_keys.h).
//
// Keys, characters, mouse buttons and the wheel arrive through GLFW's callbacks into a queue
// that the next frame takes whole (beginFrame), so a press shorter than a frame still acts: at a
// software-GL frame rate of a few frames per second a tap goes down and up between two polls,
// and reading the key's state once per frame would miss it. Held keys (the arrows) and the
// cursor's motion are still read as state, since they act for as long as they last.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "vvrt/engine/desktop/desktop_keys.h"
#include "vvrt/engine/input/orbit_controller.h"

struct GLFWwindow;

namespace vvrt::engine {

// One input event as GLFW reported it.
struct InputEvent {
  enum class Kind { Key, Char, MouseButton, Scroll };
  Kind kind = Kind::Key;
  int code = 0;    // Key: GLFW_KEY_*; Char: the Unicode code point; MouseButton: GLFW_MOUSE_BUTTON_*
  int action = 0;  // Key, MouseButton: GLFW_PRESS, GLFW_RELEASE or GLFW_REPEAT
  int mods = 0;    // GLFW_MOD_* bits
  // Scroll: the wheel's x, y offsets; MouseButton: the cursor (window coordinates) at the event.
  glm::dvec2 value{0.0};

  static InputEvent key(int key, int action, int mods = 0) { return {Kind::Key, key, action, mods, {}}; }
  static InputEvent mouseButton(int button, int action, glm::dvec2 cursor, int mods = 0) {
    return {Kind::MouseButton, button, action, mods, cursor};
  }
  static InputEvent scroll(double dx, double dy) { return {Kind::Scroll, 0, 0, 0, {dx, dy}}; }
  static InputEvent character(unsigned int codepoint) { return {Kind::Char, int(codepoint), 0, 0, {}}; }
};

class WindowInput {
 public:
  // Installs the window's key, character, mouse-button and scroll callbacks and takes its user
  // pointer; construct it before the extensions attach (ImGui's backend chains to the callbacks
  // it finds, so the panels still get every event). window may be null (tests feed push()).
  explicit WindowInput(GLFWwindow* window);
  ~WindowInput();
  WindowInput(const WindowInput&) = delete;
  WindowInput& operator=(const WindowInput&) = delete;

  // What the callbacks call: appends one event to the queue of the next frame.
  void push(const InputEvent& event);
  // Takes the queue (everything since the last call) as this frame's events; call once a frame,
  // after polling the window's events.
  void beginFrame();
  // This frame's events in the order they arrived.
  const std::vector<InputEvent>& events() const { return frame_; }

  // Starts the cursor's motion from where it is now.
  void resetCursor();
  // The mouse (while mouseFree) and the held arrows (while keyboardFree) move `orbit`; `size` is
  // the framebuffer's, `dt` the frame's seconds. This frame's wheel steps zoom (while mouseFree).
  void moveCamera(OrbitController& orbit, glm::ivec2 size, double dt, bool mouseFree, bool keyboardFree);
  // This frame's key presses, in the order they arrived, act while keyboardFree (a press made
  // while a text field had focus belongs to the field and is dropped).
  void applyShortcuts(KeyActionTarget& target, bool keyboardFree) const;

 private:
  static void onKey(GLFWwindow* window, int key, int scancode, int action, int mods);
  static void onChar(GLFWwindow* window, unsigned int codepoint);
  static void onMouseButton(GLFWwindow* window, int button, int action, int mods);
  static void onScroll(GLFWwindow* window, double dx, double dy);
  static WindowInput* of(GLFWwindow* window);

  GLFWwindow* window_;
  std::vector<InputEvent> queue_;  // since the last beginFrame (the callbacks append)
  std::vector<InputEvent> frame_;  // this frame's
  double lastX_ = 0, lastY_ = 0;
};

// How many times `key` went down in `events` (presses, not the auto-repeat), whatever the
// modifiers; null events: none. For the keys an extension reads itself (the headset's M, X, C):
// a tap shorter than a frame counts, and two taps in one frame count twice.
int keyPresses(const std::vector<InputEvent>* events, int key);

// Applies every key press of `events` that the shortcut table binds, in arrival order.
void applyKeyPresses(const std::vector<InputEvent>& events, KeyActionTarget& target);

}  // namespace vvrt::engine
