#include "vvrt/engine/desktop/desktop_input.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

namespace vvrt::engine {

WindowInput::WindowInput(GLFWwindow* window) : window_(window), previousKeys_(GLFW_KEY_LAST + 1, GLFW_RELEASE) {
  glfwSetWindowUserPointer(window_, this);
  glfwSetScrollCallback(window_, onScroll);
}

void WindowInput::onScroll(GLFWwindow* window, double, double dy) {
  if (auto* in = static_cast<WindowInput*>(glfwGetWindowUserPointer(window))) in->scroll_ += dy;
}

void WindowInput::resetCursor() { glfwGetCursorPos(window_, &lastX_, &lastY_); }

void WindowInput::moveCamera(OrbitController& orbit, glm::ivec2 size, double dt, bool mouseFree, bool keyboardFree) {
  double x = 0, y = 0;
  glfwGetCursorPos(window_, &x, &y);
  const float dx = float(x - lastX_), dy = float(y - lastY_);
  lastX_ = x;
  lastY_ = y;
  if (mouseFree) {
    if (glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS) orbit.orbitDrag(dx, dy, float(size.y));
    if (glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS ||
        glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS) {
      orbit.pan(dx, dy, float(size.y));
    }
    if (scroll_ != 0) orbit.zoom(float(scroll_));
  }
  scroll_ = 0;
  if (!keyboardFree) return;
  const auto down = [&](int key) { return glfwGetKey(window_, key) == GLFW_PRESS; };
  const bool ctrl = down(GLFW_KEY_LEFT_CONTROL) || down(GLFW_KEY_RIGHT_CONTROL);
  const float keyRate = float(dt) * 1.5f;
  const float ax = float(down(GLFW_KEY_RIGHT)) - float(down(GLFW_KEY_LEFT));
  const float ay = float(down(GLFW_KEY_UP)) - float(down(GLFW_KEY_DOWN));
  if (ctrl) orbit.orbit(-ax * keyRate, ay * keyRate);
  else orbit.pan(ax * keyRate * 300.0f, -ay * keyRate * 300.0f, float(size.y));
}

bool WindowInput::pressed(int key) {
  const int now = glfwGetKey(window_, key);
  const bool edge = now == GLFW_PRESS && previousKeys_[std::size_t(key)] != GLFW_PRESS;
  previousKeys_[std::size_t(key)] = now;
  return edge;
}

void WindowInput::applyShortcuts(KeyActionTarget& target, bool keyboardFree) {
  for (const KeyBinding& b : desktopKeyTable()) {
    if (pressed(b.key) && keyboardFree) b.apply(target);
  }
}

}  // namespace vvrt::engine
