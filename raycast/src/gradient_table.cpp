// The central-difference table of a uint8 volume (gradient_table.h).
#include "vvrt/raycast/gradient_table.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <new>
#include <thread>
#include <vector>

#include "vvrt/raycast/error.h"
#include "vvrt/raycast/volume.h"

namespace vvrt {

// Two's-complement 9-bit fields at the top of the word (x in bits 5–13, y in 14–22, z in 23–31),
// so that a field is one or two shifts out (an arithmetic shift right sign-extends it): no mask,
// no bias (gradient_table.h).
namespace {
std::uint32_t packField(int d, int shift) { return (std::uint32_t(d) & 511u) << shift; }
}  // namespace

std::uint32_t packDifferences(glm::ivec3 d) { return packField(d.x, 5) | packField(d.y, 14) | packField(d.z, 23); }

glm::ivec3 unpackDifferences(std::uint32_t word) {
  return glm::ivec3(std::int32_t(word << 18) >> 23, std::int32_t(word << 9) >> 23, std::int32_t(word) >> 23);
}

namespace {
// Bricks along an axis of n voxels: cells lo ∈ [0, n] of the widened grid, kCells to a brick.
std::size_t bricksAlong(int n) { return (std::size_t(n) + 1 + GradientTable::kCells - 1) / GradientTable::kCells; }

// Entries a ∈ [0, n.x + 1] of the widened grid's row (b, c) (voxel indices i = a − 1, j = b − 1,
// k = c − 1), into out[0 .. n.x + 1].
void differenceRow(const std::uint8_t* v, glm::ivec3 n, int b, int c, std::uint32_t* out) {
  const auto clampTo = [](int i, int size) { return std::size_t(std::clamp(i, 0, size - 1)); };
  const int j = b - 1, k = c - 1;
  const std::size_t nx = std::size_t(n.x), nxy = nx * std::size_t(n.y);
  const std::size_t z = clampTo(k, n.z) * nxy, zm = clampTo(k - 1, n.z) * nxy, zp = clampTo(k + 1, n.z) * nxy;
  const std::size_t y = clampTo(j, n.y) * nx, ym = clampTo(j - 1, n.y) * nx, yp = clampTo(j + 1, n.y) * nx;
  const std::uint8_t* row = v + z + y;
  const std::uint8_t* rowYm = v + z + ym;
  const std::uint8_t* rowYp = v + z + yp;
  const std::uint8_t* rowZm = v + zm + y;
  const std::uint8_t* rowZp = v + zp + y;
  // Entry a = i + 1 of the row; x clamps only at the row's two ends and its widened entries.
  const auto entry = [&](int i) {
    const std::size_t x = clampTo(i, n.x), xm = clampTo(i - 1, n.x), xp = clampTo(i + 1, n.x);
    return packDifferences(
        glm::ivec3(int(row[xp]) - int(row[xm]), int(rowYp[x]) - int(rowYm[x]), int(rowZp[x]) - int(rowZm[x])));
  };
  out[0] = entry(-1);
  out[1] = entry(0);
  // The interior without clamps, a loop the compiler runs in SIMD lanes (the clamped form took
  // ~35 instructions an entry, a third of a lit engine frame's instructions).
  for (std::size_t i = 1; i + 1 < nx; ++i) {
    out[i + 1] = ((std::uint32_t(int(row[i + 1]) - int(row[i - 1])) & 511u) << 5) |
                 ((std::uint32_t(int(rowYp[i]) - int(rowYm[i])) & 511u) << 14) |
                 (std::uint32_t(int(rowZp[i]) - int(rowZm[i])) << 23);
  }
  if (n.x > 1) out[nx] = entry(n.x - 1);
  out[nx + 1] = entry(n.x);
}
}  // namespace

void GradientTable::Free::operator()(std::uint32_t* p) const { std::free(p); }

std::size_t GradientTable::bytesFor(glm::ivec3 dims) {
  if (dims.x < 1 || dims.y < 1 || dims.z < 1) return 0;
  return bricksAlong(dims.x) * bricksAlong(dims.y) * bricksAlong(dims.z) * kBrickWords * sizeof(std::uint32_t);
}

bool GradientTable::suits(const Volume& volume) {
  return volume.dtype() == DType::UInt8 && volume.voxelCount() > 0 && bytesFor(volume.dims()) <= kMaxBytes;
}

GradientTable::GradientTable(const Volume& volume) {
  VVRT_CHECK(suits(volume), "a gradient table needs a uint8 volume of at most 1 GiB of table");
  const auto start = std::chrono::steady_clock::now();
  const glm::ivec3 n = volume.dims();
  dims_ = n;
  scale_ = volume.densityScale();
  const std::size_t bx = bricksAlong(n.x), by = bricksAlong(n.y), bz = bricksAlong(n.z);
  bricksX_ = std::uint32_t(bx);
  bricksXY_ = std::uint32_t(bx * by);
  bytes_ = bytesFor(n);
  // Aligned to a cache line, so that a brick is whole lines (bytes_ is a multiple of 64).
  words_.reset(static_cast<std::uint32_t*>(std::aligned_alloc(64, bytes_)));
  if (!words_) throw std::bad_alloc();
  std::uint32_t* out = words_.get();
  const std::uint8_t* v = volume.as<std::uint8_t>();
  // The widened rows (b, c) the bricks hold: b ∈ [0, 4·by] (entries past n.y + 1, the last
  // bricks' unread apron, are 0), likewise c; each row is computed once and copied, 5 entries a
  // brick, into every brick that holds it (a row on a brick boundary is the apron of the brick
  // below too). Rows of z range [cBegin, cEnd) per task: each brick word has one source row, so
  // tasks write disjoint words.
  const int rows = int(bx) * kCells + 1;
  auto work = [&](int cBegin, int cEnd) {
    std::vector<std::uint32_t> row(std::size_t(rows), 0u);
    for (int c = cBegin; c < cEnd; ++c) {
      for (int b = 0; b <= int(by) * kCells; ++b) {
        if (b <= n.y + 1 && c <= n.z + 1) {
          differenceRow(v, n, b, c, row.data());
        } else {
          std::fill(row.begin(), row.begin() + n.x + 2, 0u);
        }
        // The bricks (along y, then z) whose place l ∈ [0, kCells] holds this row.
        for (int tz = 0; tz < 2; ++tz) {
          const int brickZ = c / kCells - tz, lz = c - brickZ * kCells;
          if (brickZ < 0 || std::size_t(brickZ) >= bz || lz > kCells) continue;
          for (int ty = 0; ty < 2; ++ty) {
            const int brickY = b / kCells - ty, ly = b - brickY * kCells;
            if (brickY < 0 || std::size_t(brickY) >= by || ly > kCells) continue;
            std::uint32_t* dst = out + (std::size_t(brickY) * bx + std::size_t(brickZ) * bx * by) * kBrickWords +
                                 std::size_t(kRowStride * ly + kSliceStride * lz);
            const std::uint32_t* src = row.data();
            for (std::size_t i = 0; i < bx; ++i, dst += kBrickWords, src += kCells) std::memcpy(dst, src, kSide * 4);
          }
        }
      }
    }
  };
  const int planes = int(bz) * kCells + 1;
  const int threads = std::clamp(int(std::thread::hardware_concurrency()), 1, planes);
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work, planes * t / threads, planes * (t + 1) / threads);
  work(0, planes / threads);
  for (auto& th : pool) th.join();
  // The words past each brick's kSide³ (never read; written so that the table is all defined).
  const std::size_t bricks = bx * by * bz;
  for (std::size_t i = 0; i < bricks; ++i) {
    for (std::size_t w = std::size_t(kSide * kSliceStride); w < kBrickWords; ++w) out[i * kBrickWords + w] = 0;
  }
  buildMs_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace vvrt
