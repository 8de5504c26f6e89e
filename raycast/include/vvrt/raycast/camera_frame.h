// The pinhole camera's frame (RENDERING.md §3): the basis F, R, U, the half-angle tangent, and
// the ray of a pixel. The one place this basis is computed: the tracer's rays, the live views'
// stereo eyes, the headset's virtual screen, the orbit camera's pan and the teaching scene's
// placements all read it from here. The pixel direction is the core's pinholeDirection.
#pragma once

#include <glm/glm.hpp>

#include "vvrt/raycast/render_settings.h"

namespace vvrt {

struct CameraFrame {
  glm::vec3 eye{0.0f};
  glm::vec3 F{0.0f, 0.0f, -1.0f};  // forward: normalize(target − eye)
  glm::vec3 R{1.0f, 0.0f, 0.0f};   // right: normalize(F × up)
  glm::vec3 U{0.0f, 1.0f, 0.0f};   // up: R × F (unit, orthogonal to F and R)
  float tanHalfFov = 0.0f;         // tan(fov/2), vertical

  CameraFrame() = default;
  // The camera as given (Camera::validate() says whether it makes a frame).
  explicit CameraFrame(const Camera& camera);

  // The unit world direction D of the ray through the centre of pixel (px, py) of a
  // width × height image, py = 0 the top row (from the eye).
  glm::vec3 pixelDirection(float px, float py, int width, int height) const;
};

}  // namespace vvrt
