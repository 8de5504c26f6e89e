#include "vvrt/engine/input/orbit_controller.h"

#include <algorithm>
#include <cmath>

#include "vvrt/raycast/camera_frame.h"

namespace vvrt::engine {

namespace {
constexpr float kPi = 3.14159265358979f;
// An orthonormal frame with `up` as its third axis, so yaw turns about the world's up.
void frame(glm::vec3 up, glm::vec3& a, glm::vec3& b) {
  const glm::vec3 helper = std::abs(up.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
  a = glm::normalize(glm::cross(helper, up));
  b = glm::cross(up, a);
}
}  // namespace

OrbitController::OrbitController(const Camera& start) : OrbitController(start, start.up) {}

OrbitController::OrbitController(const Camera& start, glm::vec3 up) {
  worldUp_ = glm::length(up) > 1e-6f ? glm::normalize(up) : glm::vec3(0, 1, 0);
  setCamera(start);
}

void OrbitController::setWorldUp(glm::vec3 up) {
  if (!(glm::length(up) > 1e-6f)) return;
  const Camera c = camera();
  worldUp_ = glm::normalize(up);
  setCamera(c);
}

void OrbitController::setCamera(const Camera& c) {
  target_ = c.target;
  fovDegrees_ = c.fovDegrees;
  const glm::vec3 offset = c.eye - c.target;
  distance_ = std::max(1e-3f, glm::length(offset));
  glm::vec3 a, b;
  frame(worldUp_, a, b);
  const glm::vec3 d = offset / distance_;
  // Short of the poles, as orbit() keeps it: along the up the view would have no upright roll.
  pitch_ = std::clamp(std::asin(std::clamp(glm::dot(d, worldUp_), -1.0f, 1.0f)), -0.49f * kPi, 0.49f * kPi);
  yaw_ = std::atan2(glm::dot(d, b), glm::dot(d, a));
  flightDuration_ = flightTime_ = 0.0f;
}

Camera OrbitController::camera() const {
  if (flying()) {
    const float s = flightTime_ / flightDuration_;
    const float w = s * s * (3.0f - 2.0f * s);  // smoothstep: no jolt at either end
    Camera c;
    c.eye = glm::mix(flightFrom_.eye, flightTo_.eye, w);
    c.target = glm::mix(flightFrom_.target, flightTo_.target, w);
    c.up = glm::normalize(glm::mix(flightFrom_.up, flightTo_.up, w));
    c.fovDegrees = glm::mix(flightFrom_.fovDegrees, flightTo_.fovDegrees, w);
    return c;
  }
  glm::vec3 a, b;
  frame(worldUp_, a, b);
  const glm::vec3 d = std::cos(pitch_) * (std::cos(yaw_) * a + std::sin(yaw_) * b) + std::sin(pitch_) * worldUp_;
  Camera c;
  c.eye = target_ + d * distance_;
  c.target = target_;
  c.up = worldUp_;
  c.fovDegrees = fovDegrees_;
  return c;
}

void OrbitController::orbit(float yaw, float pitch) {
  yaw_ += yaw;
  // Stay short of the poles, where up and the view direction would be parallel (§3).
  pitch_ = std::clamp(pitch_ + pitch, -0.49f * kPi, 0.49f * kPi);
}

void OrbitController::orbitDrag(float dx, float dy, float viewportHeight) {
  const float perPixel = kPi / std::max(1.0f, viewportHeight);
  orbit(-dx * perPixel, dy * perPixel);
}

void OrbitController::pan(float dx, float dy, float viewportHeight) {
  const CameraFrame frame(camera());
  // One pixel moves the target by one pixel's worth of world at the target's distance.
  const float perPixel = 2.0f * distance_ * std::tan(glm::radians(fovDegrees_) * 0.5f) / std::max(1.0f, viewportHeight);
  target_ += (-dx * frame.R + dy * frame.U) * perPixel;
}

void OrbitController::zoom(float steps) { distance_ = std::clamp(distance_ * std::pow(0.9f, steps), 0.05f, 100.0f); }

void OrbitController::flyTo(const Camera& pose, float seconds) {
  flightFrom_ = camera();
  // Land upright: where the flight ends, setCamera makes the pose the orbit's, up included.
  OrbitController landing(pose, worldUp_);
  flightTo_ = landing.camera();
  flightTime_ = 0.0f;
  flightDuration_ = std::max(1e-3f, seconds);
}

void OrbitController::advance(float dt) {
  if (!flying()) return;
  flightTime_ += dt;
  if (flightTime_ >= flightDuration_) setCamera(flightTo_);
}

}  // namespace vvrt::engine
