#include "vvrt/engine/desktop/desktop_input.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

namespace vvrt::engine {

namespace {
// A frame that never comes (a hidden, stalled window) must not grow the queue without bound; the
// oldest half goes when it is full (at a time, so that pushing stays cheap).
constexpr std::size_t kMaxQueuedEvents = 4096;
}  // namespace

WindowInput::WindowInput(GLFWwindow* window) : window_(window) {
  if (!window_) return;
  glfwSetWindowUserPointer(window_, this);
  glfwSetKeyCallback(window_, onKey);
  glfwSetCharCallback(window_, onChar);
  glfwSetMouseButtonCallback(window_, onMouseButton);
  glfwSetScrollCallback(window_, onScroll);
}

WindowInput::~WindowInput() {
  if (window_ && glfwGetWindowUserPointer(window_) == this) glfwSetWindowUserPointer(window_, nullptr);
}

WindowInput* WindowInput::of(GLFWwindow* window) { return static_cast<WindowInput*>(glfwGetWindowUserPointer(window)); }

void WindowInput::onKey(GLFWwindow* window, int key, int, int action, int mods) {
  if (WindowInput* in = of(window)) in->push(InputEvent::key(key, action, mods));
}

void WindowInput::onChar(GLFWwindow* window, unsigned int codepoint) {
  if (WindowInput* in = of(window)) in->push(InputEvent::character(codepoint));
}

void WindowInput::onMouseButton(GLFWwindow* window, int button, int action, int mods) {
  WindowInput* in = of(window);
  if (!in) return;
  double x = 0, y = 0;
  glfwGetCursorPos(window, &x, &y);
  in->push(InputEvent::mouseButton(button, action, {x, y}, mods));
}

void WindowInput::onScroll(GLFWwindow* window, double dx, double dy) {
  if (WindowInput* in = of(window)) in->push(InputEvent::scroll(dx, dy));
}

void WindowInput::push(const InputEvent& event) {
  if (queue_.size() >= kMaxQueuedEvents) queue_.erase(queue_.begin(), queue_.begin() + kMaxQueuedEvents / 2);
  queue_.push_back(event);
}

void WindowInput::beginFrame() {
  frame_.clear();
  frame_.swap(queue_);
}

void WindowInput::resetCursor() {
  if (window_) glfwGetCursorPos(window_, &lastX_, &lastY_);
}

void WindowInput::moveCamera(OrbitController& orbit, glm::ivec2 size, double dt, bool mouseFree, bool keyboardFree) {
  if (!window_) return;
  double x = 0, y = 0;
  glfwGetCursorPos(window_, &x, &y);
  const float dx = float(x - lastX_), dy = float(y - lastY_);
  lastX_ = x;
  lastY_ = y;
  if (mouseFree) {
    // A drag lasts for frames: the buttons' state, not their events, says whether it goes on.
    if (glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS) orbit.orbitDrag(dx, dy, float(size.y));
    if (glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS ||
        glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS) {
      orbit.pan(dx, dy, float(size.y));
    }
    double wheel = 0;
    for (const InputEvent& e : frame_) {
      if (e.kind == InputEvent::Kind::Scroll) wheel += e.value.y;
    }
    if (wheel != 0) orbit.zoom(float(wheel));
  }
  if (!keyboardFree) return;
  const auto down = [&](int key) { return glfwGetKey(window_, key) == GLFW_PRESS; };
  const bool ctrl = down(GLFW_KEY_LEFT_CONTROL) || down(GLFW_KEY_RIGHT_CONTROL);
  const float keyRate = float(dt) * 1.5f;
  const float ax = float(down(GLFW_KEY_RIGHT)) - float(down(GLFW_KEY_LEFT));
  const float ay = float(down(GLFW_KEY_UP)) - float(down(GLFW_KEY_DOWN));
  if (ctrl) orbit.orbit(-ax * keyRate, ay * keyRate);
  else orbit.pan(ax * keyRate * 300.0f, -ay * keyRate * 300.0f, float(size.y));
}

int keyPresses(const std::vector<InputEvent>* events, int key) {
  if (!events) return 0;
  int n = 0;
  for (const InputEvent& e : *events) n += e.kind == InputEvent::Kind::Key && e.action == GLFW_PRESS && e.code == key;
  return n;
}

void applyKeyPresses(const std::vector<InputEvent>& events, KeyActionTarget& target) {
  const std::vector<KeyBinding>& table = desktopKeyTable();
  for (const InputEvent& e : events) {
    if (e.kind != InputEvent::Kind::Key || e.action != GLFW_PRESS) continue;
    for (const KeyBinding& b : table) {
      if (b.key == e.code) b.apply(target);
    }
  }
}

void WindowInput::applyShortcuts(KeyActionTarget& target, bool keyboardFree) const {
  if (keyboardFree) applyKeyPresses(frame_, target);
}

}  // namespace vvrt::engine
