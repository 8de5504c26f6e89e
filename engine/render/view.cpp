#include "vvrt/engine/render/view.h"

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "vvrt/raycast/camera_frame.h"

namespace vvrt::engine {

View pinholeView(glm::vec3 eye, glm::vec3 target, glm::vec3 up, float fovDegrees, glm::ivec2 size, float zNear,
                 float zFar) {
  View v;
  v.view = glm::lookAt(eye, target, up);
  v.projection = glm::perspective(glm::radians(fovDegrees), float(size.x) / float(size.y), zNear, zFar);
  v.viewport = glm::ivec4(0, 0, size.x, size.y);
  return v;
}

glm::mat4 asymmetricProjection(float angleLeft, float angleRight, float angleUp, float angleDown, float zNear,
                               float zFar) {
  const float l = std::tan(angleLeft) * zNear, r = std::tan(angleRight) * zNear;
  const float t = std::tan(angleUp) * zNear, b = std::tan(angleDown) * zNear;
  return glm::frustum(l, r, b, t, zNear, zFar);
}

std::vector<View> stereoViews(glm::vec3 eye, glm::vec3 target, glm::vec3 up, float fovDegrees, glm::ivec2 eyeSize,
                              float separation, float convergence, float zNear, float zFar) {
  const CameraFrame frame(Camera{eye, target, up, fovDegrees});
  const glm::vec3 F = frame.F, R = frame.R;
  const float halfV = glm::radians(fovDegrees) * 0.5f;
  const float aspect = float(eyeSize.x) / float(eyeSize.y);
  const float tanH = std::tan(halfV) * aspect;
  std::vector<View> views;
  for (int side = 0; side < 2; ++side) {
    const float offset = (side == 0 ? -0.5f : 0.5f) * separation;
    const glm::vec3 e = eye + R * offset;
    View v;
    v.view = glm::lookAt(e, e + F, up);
    // Shift the frustum so both eyes' frusta meet at the convergence plane (off-axis stereo).
    const float shift = offset / convergence;
    v.projection = asymmetricProjection(std::atan(-tanH - shift), std::atan(tanH - shift), halfV, -halfV, zNear, zFar);
    v.viewport = glm::ivec4(0, 0, eyeSize.x, eyeSize.y);
    views.push_back(v);
  }
  return views;
}

}  // namespace vvrt::engine
