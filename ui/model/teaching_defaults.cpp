#include "vvrt/ui/model/teaching_defaults.h"

#include <algorithm>
#include <cmath>

namespace vvrt::ui {

float teachingStepVoxels(glm::ivec3 dims) {
  const glm::vec3 d = glm::max(glm::vec3(dims), glm::vec3(1.0f));
  const float diagonal = std::sqrt(glm::dot(d, d));
  return std::max(0.25f, std::round(diagonal / 24.0f * 4.0f) / 4.0f);
}

float finePictureStep(float raysStepVoxels) { return std::min(raysStepVoxels, kFinePictureStepVoxels); }

}  // namespace vvrt::ui
