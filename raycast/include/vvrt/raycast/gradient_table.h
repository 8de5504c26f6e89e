// A uint8 volume's central differences (RENDERING.md §7) as a table the CPU tracer's lit march
// reads its gradients from (raycast_core.glsl's gradientFromCentralDifferences): one trilinear
// blend of 8 entries per axis, from 8 words, in place of the six trilinear reads of
// gradientPerVoxel (48 voxels).
//
// The table covers the grid widened by one entry on every side: entry (a, b, c), a ∈ [0, n.x + 1],
// stands for voxel index i = a − 1 ∈ [−1, n.x] (likewise b, c), and holds, in stored values,
//   D_x = v(c(i + 1), c(j), c(k)) − v(c(i − 1), c(j), c(k))   (c: the clamp to [0, n − 1] of §1)
// and D_y, D_z alike. The widening makes the blend hold in the outer half voxel too, where the
// six reads clamp: the difference of two trilinear reads one voxel apart is the blend of these D
// with the sample's own cell and weights. For uint8 each D lies in [−255, 255]: 9 bits of two's
// complement (x in bits 5–13, y in 14–22, z in 23–31: each field out by at most two shifts, the
// last one arithmetic, which sign-extends; a biased field at the bottom took a shift, a mask and
// the bias's subtraction), so an entry is one exact 32-bit word, 4 bytes per entry: about 4× the
// volume's own bytes.
//
// Other stored types keep the six reads: uint16 and int16 differences need 17 bits per axis (a
// 64-bit entry, 8× a uint16 volume), and float32 volumes map through a clamp (VoxelsRanged),
// which a difference of stored values does not commute with.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace vvrt {

class Volume;

std::uint32_t packDifferences(glm::ivec3 d);
glm::ivec3 unpackDifferences(std::uint32_t word);

class GradientTable {
 public:
  // The largest table built (a 645³ uint8 volume's): past it the tracer keeps the six reads
  // rather than allocate more than the volume's own memory can justify.
  static constexpr std::size_t kMaxBytes = std::size_t(1) << 30;
  // Bytes of the table for a grid of these dimensions: 4 per entry of the widened grid.
  static std::size_t bytesFor(glm::ivec3 dims);
  // Does this volume get a table: uint8, and at most kMaxBytes.
  static bool suits(const Volume& volume);

  // Builds the table of a volume that suits (VVRT_CHECK otherwise).
  explicit GradientTable(const Volume& volume);

  const std::uint32_t* words() const { return words_.data(); }
  // The widened grid's row and slice strides, in entries (n.x + 2, (n.x + 2)·(n.y + 2)).
  std::size_t rowStride() const { return rowStride_; }
  std::size_t sliceStride() const { return sliceStride_; }
  std::size_t bytes() const { return words_.size() * sizeof(std::uint32_t); }
  // The density of one stored unit, in float (the volume's densityScale, 1/255; the march takes
  // 1/255 in its own precision).
  float scale() const { return scale_; }
  double buildMs() const { return buildMs_; }

 private:
  std::vector<std::uint32_t> words_;
  std::size_t rowStride_ = 0, sliceStride_ = 0;
  float scale_ = 0.0f;
  double buildMs_ = 0.0;
};

}  // namespace vvrt
