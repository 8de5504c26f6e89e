// The settings a dataset opens with in the window, chosen for teaching: a sample distance that
// gives a handful of readable samples along a ray (RENDERING.md's step, in voxels), not the fine
// step a picture needs. docs/ui.md states the rule.
#pragma once

#include <glm/glm.hpp>

namespace vvrt::ui {

// The teaching step for a grid of `dims` voxels: its diagonal (in voxels) / 24, rounded to a
// quarter voxel and at least 0.25. A ray through the middle of the box then takes about 14
// (along an axis of a cube) to 24 (along its diagonal) samples; flat or long grids 8–40.
float teachingStepVoxels(glm::ivec3 dims);

// The step the live view and Render Image use with "fine picture" on: the rays' step, but at most
// kFinePictureStepVoxels (a picture free of the slicing that a teaching step leaves).
inline constexpr float kFinePictureStepVoxels = 0.5f;
float finePictureStep(float raysStepVoxels);

}  // namespace vvrt::ui
