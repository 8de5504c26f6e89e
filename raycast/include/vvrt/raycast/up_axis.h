// Which world direction is up: the floor grid lies across it, the observer orbits about it and
// the headset stands it on the room's vertical. It comes, first found first, from the scene file
// (`up`), a raw sidecar's `up` (a direction in the grid's index axes), the data's anatomical
// orientation (RAS superior: NIfTI sform/qform, NRRD `space`), or +Y. The grid's index axes are
// the world box's axes (RENDERING.md §1), so a grid direction is placed by the model transform.
#pragma once

#include <string>

#include <glm/glm.hpp>

#include "vvrt/raycast/scene.h"
#include "vvrt/raycast/volume.h"

namespace vvrt {

struct UpAxis {
  glm::vec3 up{0.0f, 1.0f, 0.0f};       // unit, in world space
  std::string source = "default (+Y)";  // what decided it: "scene file", "sidecar", "RAS superior (…)"
};

// The grid's own up (index axes, unit), or false when the volume says nothing about it.
bool gridUp(const VolumeOrientation& orientation, glm::vec3& out);

// The scene's up in world space: scene.up, else the volume's gridUp() turned by the model's
// rotation, else +Y.
UpAxis resolveUpAxis(const Scene& scene, const Volume& volume);

// A right-handed orthonormal frame with `up` (unit) as its second column: columns (a, up, b)
// with a × up = b, a the world axis least aligned with up, made perpendicular (X before Y before
// Z on ties). For +Y it is the identity, so a Y-up scene keeps the placements it always had.
glm::mat3 upFrame(glm::vec3 up);

}  // namespace vvrt
