// A 3-D DDA (Amanatides & Woo) over the voxel-centre lattice, then one line box per cell.
#include "vvrt/engine/scene/voxel_grid.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <glm/gtc/matrix_transform.hpp>

namespace vvrt::engine {

namespace {
// The continuous voxel coordinate g of a world point: voxel v's centre at g = v (as the tracer's
// records and trilinearBreakdown: a cell's base is floor(g)).
glm::vec3 voxelCoordOf(glm::vec3 world, glm::ivec3 dims, glm::vec3 extent, const glm::mat4& inverseModel) {
  const glm::vec3 box(inverseModel * glm::vec4(world, 1.0f));
  return (box / extent + 0.5f) * glm::vec3(dims) - 0.5f;
}
}  // namespace

glm::vec3 voxelCentreWorld(glm::vec3 v, glm::ivec3 dims, glm::vec3 extent, const glm::mat4& model) {
  const glm::vec3 box = ((v + 0.5f) / glm::vec3(dims) - 0.5f) * extent;
  return glm::vec3(model * glm::vec4(box, 1.0f));
}

std::vector<glm::ivec3> cellsAlongSegment(glm::vec3 from, glm::vec3 to, glm::ivec3 dims, glm::vec3 extent,
                                          const glm::mat4& model, int maxCells, bool* truncated) {
  std::vector<glm::ivec3> cells;
  if (truncated) *truncated = false;
  if (glm::any(glm::lessThan(dims, glm::ivec3(2))) || maxCells <= 0) return cells;
  const glm::mat4 inverse = glm::inverse(model);
  const glm::vec3 a = voxelCoordOf(from, dims, extent, inverse), b = voxelCoordOf(to, dims, extent, inverse);
  const auto finite = [](glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); };
  if (!finite(a) || !finite(b)) return cells;
  const glm::vec3 d = b - a;
  glm::ivec3 cell(glm::floor(a));
  const glm::ivec3 last(glm::floor(b));
  glm::ivec3 step(0);
  glm::vec3 tMax(std::numeric_limits<float>::infinity()), tDelta(std::numeric_limits<float>::infinity());
  for (int i = 0; i < 3; ++i) {
    if (d[i] > 0.0f) {
      step[i] = 1;
      tMax[i] = (float(cell[i]) + 1.0f - a[i]) / d[i];
      tDelta[i] = 1.0f / d[i];
    } else if (d[i] < 0.0f) {
      step[i] = -1;
      tMax[i] = (a[i] - float(cell[i])) / -d[i];
      tDelta[i] = -1.0f / d[i];
    }
  }
  const glm::ivec3 top = dims - 2;
  // Every step crosses one lattice plane: the walk is at most |Δg|₁ + 3 cells long.
  const double walk = double(std::abs(d.x)) + double(std::abs(d.y)) + double(std::abs(d.z)) + 3.0;
  const std::int64_t limit = std::int64_t(std::min(walk, 4.0e6));
  for (std::int64_t n = 0; n <= limit; ++n) {
    if (glm::all(glm::greaterThanEqual(cell, glm::ivec3(0))) && glm::all(glm::lessThanEqual(cell, top))) {
      if (int(cells.size()) == maxCells) {
        if (truncated) *truncated = true;
        break;
      }
      cells.push_back(cell);
    }
    if (cell == last) break;
    const int axis = tMax.x <= tMax.y ? (tMax.x <= tMax.z ? 0 : 2) : (tMax.y <= tMax.z ? 1 : 2);
    if (tMax[axis] > 1.0f) break;
    cell[axis] += step[axis];
    tMax[axis] += tDelta[axis];
  }
  return cells;
}

int addVoxelGrid(const RayRecord& ray, glm::ivec3 dims, glm::vec3 extent, const glm::mat4& model,
                 const VoxelGridOptions& options, GeometryList& out, bool* truncated) {
  if (truncated) *truncated = false;
  if (!ray.hitBox || !(ray.t1 > ray.t0)) return 0;
  const std::vector<glm::ivec3> cells =
      cellsAlongSegment(ray.entry, ray.exit, dims, extent, model, options.maxCells, truncated);
  const glm::vec3 half = 0.5f * extent / glm::vec3(dims);  // half a cell, box units
  for (const glm::ivec3& c : cells) {
    // The cell between voxel centres c and c + 1: its middle at c + 0.5.
    const glm::vec3 mid = ((glm::vec3(c) + 1.0f) / glm::vec3(dims) - 0.5f) * extent;
    out.boxEdges.push_back({model * glm::scale(glm::translate(glm::mat4(1.0f), mid), half), options.cellColour});
  }
  if (options.centres && !cells.empty()) {
    // Each voxel centre once (neighbouring cells share corners).
    std::vector<std::uint64_t> keys;
    keys.reserve(cells.size() * 8);
    for (const glm::ivec3& c : cells)
      for (int i = 0; i < 8; ++i) {
        const glm::ivec3 v = c + glm::ivec3(i & 1, (i >> 1) & 1, (i >> 2) & 1);
        keys.push_back((std::uint64_t(v.z) << 42) | (std::uint64_t(v.y) << 21) | std::uint64_t(v.x));
      }
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    const glm::vec3 voxel = extent / glm::vec3(dims);
    const float scale = glm::length(glm::vec3(model[0]));  // uniform (ModelTransform)
    const float radius = options.centreRadiusVoxels * std::min({voxel.x, voxel.y, voxel.z}) * scale;
    for (const std::uint64_t k : keys) {
      const glm::vec3 v(float(k & 0x1FFFFF), float((k >> 21) & 0x1FFFFF), float(k >> 42));
      out.spheres.push_back({voxelCentreWorld(v, dims, extent, model), radius, options.centreColour});
    }
  }
  return int(cells.size());
}

}  // namespace vvrt::engine
