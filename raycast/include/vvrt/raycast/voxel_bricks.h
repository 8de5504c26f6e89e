// A copy of a uint8 volume laid out for the CPU tracer's batched corner fetch (tracer.cpp,
// VoxelsU8::cornersBatch): bricks of 4³ trilinear cells, each brick holding the 5³ voxels its
// cells read (a one-voxel apron on the high side) in 128 bytes, so that a cell's 8 corners are in
// one brick at fixed strides and its two z layers are two 8-byte loads (the x pair at bytes 0, 1,
// the y + 1 pair at bytes 5, 6).
//
// The cells are those of the grid padded by one voxel on every side with the clamp of §1:
// padded coordinate p ∈ [0, n + 1] holds v(clamp(p − 1)), and cell q ∈ [0, n] has its corners at
// p = q and q + 1. The clamped corners of trilinearCell (lo, hi) are cell q = lo + min(hi, 1)'s:
// hi > lo gives q = lo + 1 (v(lo), v(hi)); lo = hi = 0 gives q = 0 (v(0) twice); lo = hi = n − 1
// gives q = n (v(n − 1) twice). So every read is unconditional, the edges included, and the
// values are the volume's bytes: a render that reads the copy is bit for bit one that does not.
//
// Why: the linear volume's 4 row pairs per sample were 32 scalar loads a batch from 4 rows a
// slice apart, which the march waited on (docs/performance.md, "Issue 15, CPU fetch and layout").
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace vvrt {

class Volume;

class VoxelBricks {
 public:
  static constexpr int kCells = 4;          // cells per brick side
  static constexpr int kSide = kCells + 1;  // voxels per brick side (the apron)
  static constexpr int kRowStride = kSide;  // bytes from one y row of a brick to the next
  static constexpr int kSliceStride = kSide * kSide;
  static constexpr int kBrickShift = 7;  // 128 bytes a brick (125 used), two cache lines
  static constexpr std::size_t kBrickBytes = std::size_t(1) << kBrickShift;
  // The largest copy built: past it (a uint8 volume of more than ~800³) the tracer reads the
  // volume itself. Offsets into the copy are 32-bit in the fetch's lanes.
  static constexpr std::size_t kMaxBytes = std::size_t(1) << 30;

  // Bytes of the copy for a volume of these dimensions (0 for an empty one).
  static std::size_t bytesFor(glm::ivec3 dims);
  // Does this volume get a copy: uint8, and at most kMaxBytes.
  static bool suits(const Volume& volume);

  // Builds the copy of a volume that suits (VVRT_CHECK otherwise).
  explicit VoxelBricks(const Volume& volume);

  const std::uint8_t* data() const { return bytes_.data(); }
  // Bricks per row and per slice of bricks (the brick grid is x fastest).
  std::uint32_t bricksX() const { return bricksX_; }
  std::uint32_t bricksXY() const { return bricksXY_; }
  glm::ivec3 dims() const { return dims_; }  // the volume's
  std::size_t bytes() const { return bytes_.size(); }
  double buildMs() const { return buildMs_; }

  // Byte offset of cell q's first corner (padded coordinate q): the brick's start plus the
  // cell's place in it. Its other corners are at + 1 (x), + kRowStride (y), + kSliceStride (z).
  std::size_t offset(glm::ivec3 q) const {
    const glm::ivec3 b = q / kCells, l = q % kCells;
    const std::size_t brick =
        std::size_t(b.x) + std::size_t(bricksX_) * std::size_t(b.y) + std::size_t(bricksXY_) * std::size_t(b.z);
    return (brick << kBrickShift) + std::size_t(l.x + kRowStride * l.y + kSliceStride * l.z);
  }

 private:
  std::vector<std::uint8_t> bytes_;
  std::uint32_t bricksX_ = 0, bricksXY_ = 0;
  glm::ivec3 dims_{0};
  double buildMs_ = 0.0;
};

}  // namespace vvrt
