// The bricked copy of a uint8 volume the CPU tracer's corner fetch reads (voxel_bricks.h).
#include "vvrt/raycast/voxel_bricks.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <thread>

#include "vvrt/raycast/error.h"
#include "vvrt/raycast/volume.h"

namespace vvrt {

namespace {
// Bricks along an axis of n voxels: cells q ∈ [0, n], kCells to a brick.
std::size_t bricksAlong(int n) { return (std::size_t(n) + 1 + VoxelBricks::kCells - 1) / VoxelBricks::kCells; }
}  // namespace

std::size_t VoxelBricks::bytesFor(glm::ivec3 dims) {
  if (dims.x < 1 || dims.y < 1 || dims.z < 1) return 0;
  return bricksAlong(dims.x) * bricksAlong(dims.y) * bricksAlong(dims.z) * kBrickBytes;
}

bool VoxelBricks::suits(const Volume& volume) {
  return volume.dtype() == DType::UInt8 && volume.voxelCount() > 0 && bytesFor(volume.dims()) <= kMaxBytes;
}

VoxelBricks::VoxelBricks(const Volume& volume) {
  VVRT_CHECK(suits(volume), "a bricked voxel copy needs a uint8 volume of at most 1 GiB of copy");
  const auto start = std::chrono::steady_clock::now();
  dims_ = volume.dims();
  const glm::ivec3 n = dims_;
  const std::size_t bx = bricksAlong(n.x), by = bricksAlong(n.y), bz = bricksAlong(n.z);
  bricksX_ = std::uint32_t(bx);
  bricksXY_ = std::uint32_t(bx * by);
  bytes_.assign(bytesFor(n), 0);
  // The voxel each padded coordinate p holds along an axis: clamp(p − 1) (p up to the last
  // brick's apron, beyond n + 1 too, which clamps the same way and is never read).
  const auto clampTable = [](int size, std::size_t bricks, std::size_t stride) {
    std::vector<std::size_t> t(bricks * kCells + 1);
    for (std::size_t p = 0; p < t.size(); ++p) t[p] = std::size_t(std::clamp(int(p) - 1, 0, size - 1)) * stride;
    return t;
  };
  const std::vector<std::size_t> xs = clampTable(n.x, bx, 1), ys = clampTable(n.y, by, std::size_t(n.x)),
                                 zs = clampTable(n.z, bz, std::size_t(n.x) * std::size_t(n.y));
  const std::uint8_t* v = volume.as<std::uint8_t>();
  std::uint8_t* out = bytes_.data();
  // One brick layer (a z range of bricks) per task: each writes only its own bricks.
  auto work = [&](std::size_t zBegin, std::size_t zEnd) {
    for (std::size_t b2 = zBegin; b2 < zEnd; ++b2) {
      for (int k = 0; k < kSide; ++k) {
        const std::size_t z = zs[b2 * kCells + std::size_t(k)];
        for (std::size_t b1 = 0; b1 < by; ++b1) {
          for (int j = 0; j < kSide; ++j) {
            const std::uint8_t* row = v + z + ys[b1 * kCells + std::size_t(j)];
            std::uint8_t* brickRow = out + ((b1 * bx + b2 * bx * by) << kBrickShift) + std::size_t(kRowStride * j) +
                                     std::size_t(kSliceStride * k);
            for (std::size_t b0 = 0; b0 < bx; ++b0, brickRow += kBrickBytes) {
              const std::size_t* x = xs.data() + b0 * kCells;
              if (x[kSide - 1] == x[0] + kSide - 1) {
                std::memcpy(brickRow, row + x[0], kSide);  // no clamp in this brick's row
              } else {
                for (int i = 0; i < kSide; ++i) brickRow[i] = row[x[i]];
              }
            }
          }
        }
      }
    }
  };
  const std::size_t threads = std::clamp<std::size_t>(std::thread::hardware_concurrency(), 1, bz);
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(work, bz * t / threads, bz * (t + 1) / threads);
  work(0, bz / threads);
  for (auto& th : pool) th.join();
  buildMs_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace vvrt
