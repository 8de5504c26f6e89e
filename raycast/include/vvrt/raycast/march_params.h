// The march's ray-independent inputs (the core's MarchParams, RENDERING.md §1–§7) from what the
// user set: the render settings, the volume's shape and its model transform. The one place they
// are derived: the tracer hands them to its kernel, the live raycaster sets its uniforms from
// them, the ray-calculation panel asks the core with them. A template because each precision's
// kernel (float, double) has its own MarchParams type.
#pragma once

#include <glm/glm.hpp>

#include "vvrt/raycast/macro_cells.h"
#include "vvrt/raycast/render_settings.h"
#include "vvrt/raycast/volume.h"

namespace vvrt {

// What the march needs of a volume (§1): its grid and its world box [−e/2, e/2].
struct VolumeShape {
  glm::ivec3 dims{1};
  glm::vec3 extent{1.0f};  // e
  float voxelSize = 1.0f;  // δ before the model's scale
  static VolumeShape of(const Volume& volume);
};

// `cells`: the macro cells to skip empty space with, or null (no skipping). Accumulate only, and
// only with settings.skipEmptySpace. No near cut (nearCut = 0).
template <class MarchParams>
MarchParams marchParams(const RenderSettings& s, const VolumeShape& volume, const ModelTransform& model,
                        const MacroCellGrid* cells = nullptr) {
  using Real = decltype(MarchParams::dt);
  using vec3 = decltype(MarchParams::boxMin);
  // δ and Δ scale with the model (§1): a step in voxels means the same samples per voxel
  // wherever the volume is placed.
  const Real delta = Real(volume.voxelSize) * Real(model.scale);
  MarchParams P{};
  P.boxMin = vec3(-volume.extent * 0.5f);
  P.boxMax = vec3(volume.extent * 0.5f);
  P.dims = volume.dims;
  P.dt = Real(s.stepVoxels) * delta;
  P.dt0 = delta;
  P.method = int(s.compositing);
  P.earlyTermination = s.earlyTermination;
  P.cutoff = Real(s.opacityCutoff);
  P.isoValue = Real(s.isoValue);
  P.lighting = s.lighting;
  P.opacityCorrection = s.opacityCorrection;
  P.maxSegments = s.maxSegments;
  P.ka = Real(s.ambient);
  P.kd = Real(s.diffuse);
  P.ks = Real(s.specular);
  P.shininess = Real(s.shininess);
  P.pointLight = s.pointLight.has_value();
  // The light in box space, where the march shades.
  const glm::mat<4, 4, Real> inverseModel(glm::inverse(model.matrix()));
  P.lightPosition = P.pointLight ? vec3(inverseModel * glm::vec<4, Real>(vec3(*s.pointLight), Real(1))) : vec3(0);
  P.skipEmpty = cells != nullptr && s.skipEmptySpace && s.compositing == Compositing::Accumulate;
  P.cellSize = MacroCellGrid::kCellSize;
  P.cellDims = P.skipEmpty ? cells->cellDims() : glm::ivec3(1);
  P.jitter = s.jitter;
  P.nearCut = Real(0);
  return P;
}

}  // namespace vvrt
