// Validation of the settings model, camera and model transform: every bad value is a SceneError
// naming the field.
#include "vvrt/raycast/render_settings.h"

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "vvrt/raycast/error.h"

namespace vvrt {

namespace {
bool finite3(glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
void require(bool ok, const std::string& message) {
  if (!ok) throw SceneError(message);
}
}  // namespace

void RenderSettings::validate() const {
  require(std::isfinite(stepVoxels) && stepVoxels > 0.0f,
          "step must be a positive number of voxels, got " + std::to_string(stepVoxels));
  require(std::isfinite(opacityCutoff) && opacityCutoff >= 0.0f && opacityCutoff <= 1.0f,
          "cutoff must be in [0,1], got " + std::to_string(opacityCutoff));
  require(std::isfinite(isoValue) && isoValue >= 0.0f && isoValue <= 1.0f,
          "iso value must be in [0,1], got " + std::to_string(isoValue));
  require(finite3(background), "background must be finite");
  require(std::isfinite(ambient) && std::isfinite(diffuse) && std::isfinite(specular) && ambient >= 0 && diffuse >= 0 &&
              specular >= 0,
          "lighting coefficients must be finite and non-negative");
  require(std::isfinite(shininess) && shininess > 0.0f, "shininess must be positive");
  require(!pointLight || finite3(*pointLight), "point light position must be finite");
  require(maxSegments >= 1, "maxSegments must be at least 1");
  require(clipPlanes.size() <= std::size_t(kMaxClipPlanes),
          "at most " + std::to_string(kMaxClipPlanes) + " clip planes, got " + std::to_string(clipPlanes.size()));
  for (std::size_t i = 0; i < clipPlanes.size(); ++i) {
    const ClipPlane& p = clipPlanes[i];
    const std::string name = "clip plane " + std::to_string(i + 1);
    require(finite3(p.normal) && std::isfinite(p.offset), name + ": normal and offset must be finite");
    // In double: the length of a float vector can overflow or underflow in float.
    require(glm::length(glm::dvec3(p.normal)) > 0.0, name + ": the normal is zero (it must give a direction)");
  }
  if (clipBox) {
    const ClipBox& b = *clipBox;
    require(finite3(b.min) && finite3(b.max) && finite3(b.rotationDegrees),
            "clip box: min, max and rotation must be finite");
    require(b.min.x < b.max.x && b.min.y < b.max.y && b.min.z < b.max.z,
            "clip box: min must be below max on every axis (an inverted or flat box keeps nothing)");
  }
}

glm::mat3 ClipBox::rotation() const {
  glm::mat4 m(1.0f);
  m = glm::rotate(m, glm::radians(rotationDegrees.z), glm::vec3(0, 0, 1));
  m = glm::rotate(m, glm::radians(rotationDegrees.y), glm::vec3(0, 1, 0));
  m = glm::rotate(m, glm::radians(rotationDegrees.x), glm::vec3(1, 0, 0));
  return glm::mat3(m);
}

void Camera::validate() const {
  require(finite3(eye) && finite3(target) && finite3(up), "camera: eye, target and up must be finite");
  const glm::vec3 F = target - eye;
  require(glm::length(F) > 0.0f, "camera: eye and target are the same point");
  require(glm::length(up) > 0.0f, "camera: up is zero");
  const glm::vec3 R = glm::cross(glm::normalize(F), glm::normalize(up));
  require(glm::length(R) > 1e-6f, "camera: up is parallel to the view direction (RENDERING.md §3)");
  require(std::isfinite(fovDegrees) && fovDegrees > 0.0f && fovDegrees < 180.0f,
          "camera: fov must be in (0, 180) degrees, got " + std::to_string(fovDegrees));
  require(std::isfinite(nearCut) && nearCut >= 0.0f,
          "camera: the near cut must be a distance of 0 or more, got " + std::to_string(nearCut));
}

glm::mat4 ModelTransform::matrix() const {
  glm::mat4 m = glm::translate(glm::mat4(1.0f), translation);
  m = glm::rotate(m, glm::radians(rotationDegrees.z), glm::vec3(0, 0, 1));
  m = glm::rotate(m, glm::radians(rotationDegrees.y), glm::vec3(0, 1, 0));
  m = glm::rotate(m, glm::radians(rotationDegrees.x), glm::vec3(1, 0, 0));
  return glm::scale(m, glm::vec3(scale));
}

void ModelTransform::validate() const {
  require(finite3(translation) && finite3(rotationDegrees), "model: translation and rotation must be finite");
  require(std::isfinite(scale) && scale > 0.0f, "model: scale must be positive, got " + std::to_string(scale));
}

}  // namespace vvrt
