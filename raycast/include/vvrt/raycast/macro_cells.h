// Empty-space skipping support: the density range of each macro cell of a volume (computed once
// per volume), and which cells a transfer function leaves invisible (computed per TF, cheap).
// Built only when a render can use it (Accumulate image renders): no other view allocates it.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "vvrt/raycast/transfer_function.h"
#include "vvrt/raycast/volume.h"

namespace vvrt {

class MacroCellGrid {
 public:
  static constexpr int kCellSize = 4;  // voxels per cell side

  explicit MacroCellGrid(const Volume& volume);

  glm::ivec3 cellDims() const { return cellDims_; }
  // 1 where the table's alpha is zero over the whole lookup footprint of the cell's range.
  std::vector<std::uint8_t> emptyFlags(const TransferFunction::Table& table) const;
  // Per cell, from emptyFlags: 0 where not empty, else the largest r ≤ maxRadius such that every
  // cell within Chebyshev distance r − 1 is empty (cells outside the grid count as empty: no
  // sample reads them). Lets the march leave a whole empty cube at one lookup.
  std::vector<std::uint8_t> emptyRadii(const std::vector<std::uint8_t>& flags, int maxRadius = 32) const;
  std::size_t bytes() const { return ranges_.size() * sizeof(glm::vec2); }
  // Per cell (x fastest): the (min, max) density described below ((1, 0) where none is finite).
  const std::vector<glm::vec2>& ranges() const { return ranges_; }

 private:
  glm::ivec3 cellDims_{0};
  // Per cell: min and max density over every voxel trilinear reconstruction may read for a
  // sample inside the cell (the cell's voxels and a two-voxel border, clamped to the grid).
  std::vector<glm::vec2> ranges_;
};

}  // namespace vvrt
