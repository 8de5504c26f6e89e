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
// the bias's subtraction), so an entry is one exact 32-bit word.
//
// Laid out in bricks, as the density's bricked copy is (voxel_bricks.h): bricks of 8³ cells of the
// widened grid (cell lo ∈ [0, n], its entries lo + {0, 1}³), each holding the 9³ entries its cells
// read (an apron on the high side) in 736 words (2944 bytes, 46 cache lines, aligned), so that a
// cell's 8 words are 4 pairs of adjacent words at fixed strides in one brick (+0, +9, +81, +90
// words) where the linear table's were in 4 rows up to a slice (~190 KB for the MRI) apart, and a
// ray's neighbouring samples and rays share bricks. Why: the lit march's word fetch waited on its
// first loads (docs/performance.md, "CPU lit table in bricks"). 2944 bytes per 8³ cells: ~6× the
// volume's own bytes (the linear table took ~4×; bricks of 4³ cells, 5³ entries in 512 bytes,
// took ~8× and were no faster).
//
// Other stored types keep the six reads: uint16 and int16 differences need 17 bits per axis (a
// 64-bit entry, 8× a uint16 volume), and float32 volumes map through a clamp (VoxelsRanged),
// which a difference of stored values does not commute with.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>

#include <glm/glm.hpp>

namespace vvrt {

class Volume;

std::uint32_t packDifferences(glm::ivec3 d);
glm::ivec3 unpackDifferences(std::uint32_t word);

class GradientTable {
 public:
  static constexpr int kCellShift = 3;
  static constexpr int kCells = 1 << kCellShift;  // cells per brick side: 8
  static constexpr int kSide = kCells + 1;        // entries per brick side (the apron)
  static constexpr int kRowStride = kSide;        // words from one y row of a brick to the next
  static constexpr int kSliceStride = kSide * kSide;
  // Words a brick: its kSide³ entries, rounded up to whole cache lines (736 for 9³).
  static constexpr std::size_t kBrickWords = (std::size_t(kSide * kSliceStride) + 15) / 16 * 16;
  // The largest table built (a ~560³ uint8 volume's): past it the tracer keeps the six reads
  // rather than allocate more than the volume's own memory can justify. Word offsets fit 32 bits.
  static constexpr std::size_t kMaxBytes = std::size_t(1) << 30;
  // Bytes of the table for a grid of these dimensions: 2944 per brick, ⌈(n + 1)/8⌉ bricks an axis.
  static std::size_t bytesFor(glm::ivec3 dims);
  // Does this volume get a table: uint8, and at most kMaxBytes.
  static bool suits(const Volume& volume);

  // Builds the table of a volume that suits (VVRT_CHECK otherwise).
  explicit GradientTable(const Volume& volume);

  const std::uint32_t* words() const { return words_.get(); }
  // Bricks per row and per slice of bricks (the brick grid is x fastest).
  std::uint32_t bricksX() const { return bricksX_; }
  std::uint32_t bricksXY() const { return bricksXY_; }
  // Word offset of cell lo's first entry (lo ∈ [0, n] per axis): its brick's start plus the
  // cell's place in it. Its other entries are at + 1 (x), + kRowStride (y), + kSliceStride (z).
  std::size_t offset(glm::ivec3 lo) const {
    const glm::ivec3 b = lo / kCells, l = lo % kCells;
    const std::size_t brick =
        std::size_t(b.x) + std::size_t(bricksX_) * std::size_t(b.y) + std::size_t(bricksXY_) * std::size_t(b.z);
    return brick * kBrickWords + std::size_t(l.x + kRowStride * l.y + kSliceStride * l.z);
  }
  // The entry at a ∈ [0, n + 1] per axis of the widened grid (voxel index a − 1).
  std::uint32_t entry(glm::ivec3 a) const {
    const glm::ivec3 lo = glm::min(a, dims_);
    const glm::ivec3 d = a - lo;
    return words_[offset(lo) + std::size_t(d.x + kRowStride * d.y + kSliceStride * d.z)];
  }
  std::size_t bytes() const { return bytes_; }
  // The density of one stored unit, in float (the volume's densityScale, 1/255; the march takes
  // 1/255 in its own precision).
  float scale() const { return scale_; }
  double buildMs() const { return buildMs_; }

 private:
  struct Free {
    void operator()(std::uint32_t* p) const;
  };
  // 64-byte aligned (a brick is whole cache lines), and written once by the build, not zeroed
  // first (the kernel zeroes each page once, at its first touch).
  std::unique_ptr<std::uint32_t[], Free> words_;
  std::size_t bytes_ = 0;
  std::uint32_t bricksX_ = 0, bricksXY_ = 0;
  glm::ivec3 dims_{0};
  float scale_ = 0.0f;
  double buildMs_ = 0.0;
};

}  // namespace vvrt
