// The march's ray-independent inputs (the core's MarchParams, RENDERING.md §1–§7) from what the
// user set: the render settings, the volume's shape and its model transform. The one place they
// are derived: the tracer hands them to its kernel, the live raycaster sets its uniforms from
// them, the ray-calculation panel asks the core with them. A template because each precision's
// kernel (float, double) has its own MarchParams type.
#pragma once

#include <algorithm>
#include <cstddef>
#include <type_traits>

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

// Clipping (§9): the settings' world-space planes and box carried into box space, where the
// march runs. With world = M·p, M = [A | T]: a plane n·x ≤ c (n made unit) becomes
// (Aᵀn)·p ≤ c − n·T, and the box's own coordinate R_bᵀ(x − centre) becomes
// (R_bᵀA)·p + R_bᵀ(T − centre). Worked in double, rounded once.
template <class MarchParams>
void setClipParams(MarchParams& P, const RenderSettings& s, const ModelTransform& model) {
  using Real = decltype(MarchParams::dt);
  using vec3 = decltype(MarchParams::boxMin);
  using vec4 = std::remove_cvref_t<decltype(P.clipPlanes[0])>;
  const glm::dmat4 M(model.matrix());
  const glm::dmat3 A(M);
  const glm::dvec3 T(M[3]);
  const std::size_t planes = std::min(s.clipPlanes.size(), std::size_t(kMaxClipPlanes));  // validate() says so
  P.clipPlaneCount = int(planes);
  for (std::size_t i = 0; i < planes; ++i) {
    const glm::dvec3 normal(s.clipPlanes[i].normal);
    const double length = glm::length(normal);
    const glm::dvec3 n = normal / length;
    const double c = double(s.clipPlanes[i].offset) / length;
    P.clipPlanes[i] = vec4(vec3(glm::transpose(A) * n), Real(c - glm::dot(n, T)));
  }
  P.clipBox = s.clipBox.has_value();
  if (P.clipBox) {
    const ClipBox& b = *s.clipBox;
    const glm::dvec3 lo(b.min), hi(b.max);
    const glm::dmat3 inverseRotation = glm::transpose(glm::dmat3(b.rotation()));
    const glm::dmat3 Q = inverseRotation * A;
    // Rows of Q (glm is column-major: Q[column][row]).
    P.clipBoxRow0 = vec3(glm::dvec3(Q[0][0], Q[1][0], Q[2][0]));
    P.clipBoxRow1 = vec3(glm::dvec3(Q[0][1], Q[1][1], Q[2][1]));
    P.clipBoxRow2 = vec3(glm::dvec3(Q[0][2], Q[1][2], Q[2][2]));
    P.clipBoxOffset = vec3(inverseRotation * (T - 0.5 * (lo + hi)));
    P.clipBoxHalf = vec3(0.5 * (hi - lo));
  }
}

// `cells`: the macro cells to skip empty space with, or null (no skipping). Accumulate only, and
// only with settings.skipEmptySpace. No near cut (nearCut = 0: the caller sets a camera's).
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
  setClipParams(P, s, model);
  return P;
}

}  // namespace vvrt
