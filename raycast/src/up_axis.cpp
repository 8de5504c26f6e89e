// The scene's up axis (up_axis.h).
#include "vvrt/raycast/up_axis.h"

#include <cmath>

namespace vvrt {

namespace {
bool usable(glm::vec3 v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) && glm::length(v) > 1e-6f;
}
}  // namespace

bool gridUp(const VolumeOrientation& o, glm::vec3& out) {
  if (o.up && usable(*o.up)) {
    out = glm::normalize(*o.up);
    return true;
  }
  if (!o.known || o.space != "RAS") return false;
  // axes maps grid directions to RAS; superior (0,0,1) back in the grid is inverse(axes)·S. The
  // columns are unit but need not be orthogonal (a sheared sform), hence the inverse, not the
  // transpose.
  if (std::abs(glm::determinant(o.axes)) < 1e-6f) return false;
  const glm::vec3 g = glm::inverse(o.axes) * glm::vec3(0.0f, 0.0f, 1.0f);
  if (!usable(g)) return false;
  out = glm::normalize(g);
  return true;
}

UpAxis resolveUpAxis(const Scene& scene, const Volume& volume) {
  UpAxis a;
  if (scene.up && usable(*scene.up)) {
    a.up = glm::normalize(*scene.up);
    a.source = "scene file";
    return a;
  }
  glm::vec3 g;
  if (gridUp(volume.orientation, g)) {
    const glm::vec3 w = glm::mat3(scene.model.matrix()) * g;
    if (usable(w)) {
      a.up = glm::normalize(w);
      a.source = volume.orientation.up ? "sidecar" : "RAS superior (" + volume.orientation.source + ")";
      return a;
    }
  }
  return a;
}

glm::mat3 upFrame(glm::vec3 up) {
  up = glm::normalize(up);
  int axis = 0;
  for (int i = 1; i < 3; ++i) {
    if (std::abs(up[i]) < std::abs(up[axis]) - 1e-6f) axis = i;
  }
  glm::vec3 a(0.0f);
  a[axis] = 1.0f;
  a = glm::normalize(a - glm::dot(a, up) * up);
  return glm::mat3(a, up, glm::cross(a, up));
}

}  // namespace vvrt
