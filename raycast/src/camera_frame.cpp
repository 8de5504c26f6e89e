// The camera frame of RENDERING.md §3; the pixel direction is the shared core's.
#include "vvrt/raycast/camera_frame.h"

#include <cmath>

#include "vvrt/raycast/raycast_kernel.h"

namespace vvrt {

CameraFrame::CameraFrame(const Camera& camera)
    : eye(camera.eye), F(glm::normalize(camera.target - camera.eye)), R(glm::normalize(glm::cross(F, camera.up))),
      U(glm::cross(R, F)), tanHalfFov(std::tan(glm::radians(camera.fovDegrees) * 0.5f)) {}

glm::vec3 CameraFrame::pixelDirection(float px, float py, int width, int height) const {
  NoVoxels none;
  RaycastKernel<float, NoVoxels, void> core(none, nullptr);
  return core.pinholeDirection(px, py, float(width), float(height), tanHalfFov, R, U, F);
}

}  // namespace vvrt
