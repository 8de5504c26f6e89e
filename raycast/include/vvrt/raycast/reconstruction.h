// The core's trilinear reconstruction (RENDERING.md §2) as plain functions, for code that
// explains a sample instead of marching (the ray-calculation panel's breakdown). Compiled once,
// here, from raycast_core.glsl, as the tracer compiles it (no FMA contraction), so a blend of
// the tracer's voxels is bit for bit the tracer's density.
#pragma once

#include <array>

#include <glm/glm.hpp>

namespace vvrt {

// The cell of voxel coordinate g: its corners per axis, clamped to [0, n−1], and the weights.
struct TrilinearWeights {
  glm::ivec3 lo{0};
  glm::ivec3 hi{0};
  glm::vec3 w{0.0f};  // g − floor(g)
};
TrilinearWeights trilinearCellOf(glm::vec3 g, glm::ivec3 dims);

// The blend of the 8 corner densities, in the core's order: c000, c100, c010, c110, c001, c101,
// c011, c111 (bit 0 = x, bit 1 = y, bit 2 = z takes hi).
float trilinearBlendOf(const std::array<float, 8>& corners, glm::vec3 w);

}  // namespace vvrt
