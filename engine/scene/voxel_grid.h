// The voxel grid along one ray (issue 11: "to see the voxel grid and where samples fall in it"):
// the cells of the lattice whose corners are the voxel centres — the cells trilinear
// reconstruction interpolates in (RENDERING.md §2) — that the ray's marched interval crosses,
// as line boxes, and their corners (the voxel centres) as small spheres. The samples then show
// where they fall between voxel centres. Plain geometry, no GL, tested on the CPU.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "vvrt/engine/render/geometry_list.h"
#include "vvrt/raycast/tracer.h"

namespace vvrt::engine {

struct VoxelGridOptions {
  int maxCells = 4096;  // a longer walk draws its first maxCells cells (and says so)
  glm::vec4 cellColour{0.35f, 0.62f, 0.95f, 1.0f};
  glm::vec4 centreColour{0.6f, 0.82f, 1.0f, 1.0f};
  float centreRadiusVoxels = 0.09f;  // the voxel centres' spheres, in voxel sizes
  bool centres = true;
};

// The cells (base index b: the cell spans voxel centres b … b+1 on each axis, 0 ≤ b ≤ dims−2)
// the segment from world point `from` to `to` crosses, in order along it, each once. `model`
// places the box of `extent` (world = model · box). At most maxCells; `truncated` says there were
// more.
std::vector<glm::ivec3> cellsAlongSegment(glm::vec3 from, glm::vec3 to, glm::ivec3 dims, glm::vec3 extent,
                                          const glm::mat4& model, int maxCells, bool* truncated = nullptr);

// The world point of voxel centre v (fractional v allowed): box ((v + 0.5)/dims − 0.5)·extent.
glm::vec3 voxelCentreWorld(glm::vec3 v, glm::ivec3 dims, glm::vec3 extent, const glm::mat4& model);

// Appends the ray's cells (boxEdges) and, with options.centres, their voxel centres (spheres).
// A ray that misses the volume adds nothing. Returns the number of cells drawn.
int addVoxelGrid(const RayRecord& ray, glm::ivec3 dims, glm::vec3 extent, const glm::mat4& model,
                 const VoxelGridOptions& options, GeometryList& out, bool* truncated = nullptr);

}  // namespace vvrt::engine
