// Pose and field-of-view conversions and the world placement of the tracked space (xr_math.h).
#include "vvrt/xr/xr_math.h"

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace vvrt::xr {

glm::mat4 Pose::matrix() const {
  glm::mat4 m = glm::mat4_cast(glm::normalize(orientation));
  m[3] = glm::vec4(position, 1.0f);
  return m;
}

Pose toPose(const XrPosef& p) {
  Pose out;
  out.position = glm::vec3(p.position.x, p.position.y, p.position.z);
  out.orientation = glm::quat(p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z);
  // A zero quaternion (an untracked pose some runtimes report) would make NaNs: identity.
  if (glm::length(out.orientation) < 1e-6f) out.orientation = glm::quat(1, 0, 0, 0);
  out.orientation = glm::normalize(out.orientation);
  return out;
}

glm::mat4 toMatrix(const XrPosef& pose) { return toPose(pose).matrix(); }

Pose transformPose(const glm::mat4& worldFromSpace, const Pose& pose) {
  Pose out;
  out.position = glm::vec3(worldFromSpace * glm::vec4(pose.position, 1.0f));
  out.orientation = glm::normalize(glm::quat_cast(glm::mat3(worldFromSpace)) * pose.orientation);
  return out;
}

engine::View eyeView(const XrPosef& pose, const XrFovf& fov, glm::ivec2 size, const glm::mat4& worldFromSpace,
                     float zNear, float zFar) {
  engine::View v;
  v.view = glm::inverse(worldFromSpace * toMatrix(pose));
  v.projection = engine::asymmetricProjection(fov.angleLeft, fov.angleRight, fov.angleUp, fov.angleDown, zNear, zFar);
  v.viewport = glm::ivec4(0, 0, size.x, size.y);
  return v;
}

}  // namespace vvrt::xr
