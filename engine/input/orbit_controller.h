// The desktop observer camera, as in the original VVRT: orbit around a target (Ctrl + left drag,
// or Ctrl + arrows), pan (middle drag, or arrows), zoom (wheel), and a smooth flight to a pose
// ("fly to the virtual camera"). Pure state: the window feeds it input, the renderer reads
// camera(). No GL, no GLFW.
//
// It turns about the world's up (the scene's, up_axis.h), not about whichever up a camera it is
// given carries: a pose set or flown to keeps its eye and target, and is made upright, so the
// floor stays level however the observer got there.
#pragma once

#include <glm/glm.hpp>

#include "vvrt/raycast/render_settings.h"

namespace vvrt::engine {

class OrbitController {
 public:
  // `up`: the world's up; the start camera's own up when not given.
  explicit OrbitController(const Camera& start = {});
  OrbitController(const Camera& start, glm::vec3 up);

  // A new world up (a dataset with another orientation): the eye and target stay.
  void setWorldUp(glm::vec3 up);
  glm::vec3 worldUp() const { return worldUp_; }

  // Angles in radians; drag deltas in pixels of a viewport `height` tall.
  void orbit(float yaw, float pitch);
  void pan(float dxPixels, float dyPixels, float viewportHeight);
  void zoom(float wheelSteps);  // positive: closer
  void orbitDrag(float dxPixels, float dyPixels, float viewportHeight);

  // Starts a flight to `pose` (made upright) lasting `seconds`; advance() moves along it.
  void flyTo(const Camera& pose, float seconds = 1.0f);
  void advance(float dtSeconds);
  bool flying() const { return flightTime_ < flightDuration_; }

  Camera camera() const;
  void setCamera(const Camera& camera);

 private:
  glm::vec3 target_{0.0f};
  float distance_ = 3.0f;
  float yaw_ = 0.0f, pitch_ = 0.0f;
  glm::vec3 worldUp_{0.0f, 1.0f, 0.0f};
  float fovDegrees_ = 30.0f;
  Camera flightFrom_, flightTo_;
  float flightTime_ = 0.0f, flightDuration_ = 0.0f;
};

}  // namespace vvrt::engine
