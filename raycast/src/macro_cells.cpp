#include "vvrt/raycast/macro_cells.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>
#include <type_traits>

namespace vvrt {

namespace {
// Per-voxel density as the tracer sees it (RENDERING.md §1), for one stored type; per cell its
// min and max over the cell's voxels and a border: a sample in cell c reads voxels
// [cB − 1, (c+1)B] along each axis; one more on each side absorbs rounding, so the window is
// [cB − 2, (c+1)B + 1] clamped to the grid. Separably (x within each row, then y within each
// slice, then z), each voxel mapped once: min and max are exact in any grouping, and a NaN
// density is skipped in each pass as the one-window loop skipped it (std::min(lo, NaN) = lo), so
// the ranges are the same numbers. The window loop per cell read every voxel 8 times (a 256² ×
// 128 volume took ~100 ms of CPU).
template <class T>
void cellRanges(const Volume& v, const T* data, glm::ivec3 cells, std::vector<glm::vec2>& out) {
  const glm::ivec3 n = v.dims();
  const float scale = v.densityScale(), offset = v.densityOffset();
  const int B = MacroCellGrid::kCellSize;
  const auto map = [&](T stored) { return std::clamp(float(stored) * scale + offset, 0.0f, 1.0f); };
  const auto window = [&](int c, int size, int& from, int& to) {
    from = std::max(0, c * B - 2);
    to = std::min(size - 1, (c + 1) * B + 1);
  };
  const std::size_t cx = std::size_t(cells.x), cy = std::size_t(cells.y);
  // Per voxel slice z: the ranges of each cell's (x, y) window, cells.x × cells.y of them.
  std::vector<glm::vec2> slices(std::size_t(n.z) * cx * cy);
  auto xy = [&](int zBegin, int zEnd) {
    std::vector<float> mapped(std::size_t(n.x));
    // Integer rows: padded by 2 voxels before and enough after for the last cell's second block.
    std::vector<T> padded(std::size_t(cells.x + 1) * std::size_t(B) + 3), lo2(padded.size()), hi2(padded.size()),
        lo4(padded.size()), hi4(padded.size());
    std::vector<glm::vec2> rows(std::size_t(n.y) * cx);  // per row y, per cell x
    for (int z = zBegin; z < zEnd; ++z) {
      for (int y = 0; y < n.y; ++y) {
        const T* row = data + v.index(0, y, z);
        glm::vec2* rowRanges = rows.data() + std::size_t(y) * cx;
        if constexpr (std::is_integral_v<T>) {
          // Stored integers: the window's smallest and largest stored values, mapped after. The
          // map (an affine function in float, then the clamp) is monotone, so its min and max over
          // the window are among the two mapped ends, whichever sign the scale has.
          // The row padded with its end voxels repeated (2 before, up to 4B + 2 after: the
          // window's clamp, as repeats change no min or max), then the minima and maxima of 2 and
          // of 4 neighbours: loops over the row the compiler runs in SIMD lanes.
          T* p = padded.data();
          p[0] = p[1] = row[0];
          std::copy(row, row + n.x, p + 2);
          std::fill(p + 2 + n.x, p + padded.size(), row[n.x - 1]);
          const std::size_t m = padded.size() - 3;
          for (std::size_t i = 0; i + 1 < padded.size(); ++i) {
            lo2[i] = std::min(p[i], p[i + 1]);
            hi2[i] = std::max(p[i], p[i + 1]);
          }
          for (std::size_t i = 0; i < m; ++i) {
            lo4[i] = std::min(lo2[i], lo2[i + 2]);
            hi4[i] = std::max(hi2[i], hi2[i + 2]);
          }
          // Block b = padded [4b, 4b + 3] = voxels [4b − 2, 4b + 1] clamped; cell c's window is
          // blocks c and c + 1.
          for (int c = 0; c < cells.x; ++c) {
            const std::size_t b = std::size_t(c) * std::size_t(B);
            const float a = map(std::min(lo4[b], lo4[b + std::size_t(B)]));
            const float e = map(std::max(hi4[b], hi4[b + std::size_t(B)]));
            rowRanges[c] = glm::vec2(std::min(a, e), std::max(a, e));
          }
        } else {
          for (int x = 0; x < n.x; ++x) mapped[std::size_t(x)] = map(row[x]);
          for (int c = 0; c < cells.x; ++c) {
            int x0 = 0, x1 = 0;
            window(c, n.x, x0, x1);
            float lo = 1.0f, hi = 0.0f;
            for (int x = x0; x <= x1; ++x) {
              lo = std::min(lo, mapped[std::size_t(x)]);
              hi = std::max(hi, mapped[std::size_t(x)]);
            }
            rowRanges[c] = glm::vec2(lo, hi);
          }
        }
      }
      glm::vec2* slice = slices.data() + std::size_t(z) * cx * cy;
      for (int c = 0; c < cells.y; ++c) {
        int y0 = 0, y1 = 0;
        window(c, n.y, y0, y1);
        for (std::size_t i = 0; i < cx; ++i) {
          float lo = 1.0f, hi = 0.0f;
          for (int y = y0; y <= y1; ++y) {
            lo = std::min(lo, rows[std::size_t(y) * cx + i].x);
            hi = std::max(hi, rows[std::size_t(y) * cx + i].y);
          }
          slice[std::size_t(c) * cx + i] = glm::vec2(lo, hi);
        }
      }
    }
  };
  auto zPass = [&](int czBegin, int czEnd) {
    for (int c = czBegin; c < czEnd; ++c) {
      int z0 = 0, z1 = 0;
      window(c, n.z, z0, z1);
      glm::vec2* dst = out.data() + std::size_t(c) * cx * cy;
      for (std::size_t i = 0; i < cx * cy; ++i) {
        float lo = 1.0f, hi = 0.0f;
        for (int z = z0; z <= z1; ++z) {
          lo = std::min(lo, slices[std::size_t(z) * cx * cy + i].x);
          hi = std::max(hi, slices[std::size_t(z) * cx * cy + i].y);
        }
        dst[i] = glm::vec2(lo, hi);
      }
    }
  };
  const int threads = std::max(1, std::min<int>(int(std::thread::hardware_concurrency()), cells.z));
  const auto inParallel = [&](auto&& f, int count) {
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(f, count * t / threads, count * (t + 1) / threads);
    f(0, count / threads);
    for (auto& th : pool) th.join();
  };
  inParallel(xy, n.z);
  inParallel(zPass, cells.z);
}
}  // namespace

MacroCellGrid::MacroCellGrid(const Volume& volume) {
  const int B = kCellSize;
  const glm::ivec3 n = volume.dims();
  cellDims_ = (n + glm::ivec3(B - 1)) / B;
  ranges_.assign(std::size_t(cellDims_.x) * std::size_t(cellDims_.y) * std::size_t(cellDims_.z), glm::vec2(0.0f));
  switch (volume.dtype()) {
    case DType::UInt8: cellRanges(volume, volume.as<std::uint8_t>(), cellDims_, ranges_); break;
    case DType::UInt16: cellRanges(volume, volume.as<std::uint16_t>(), cellDims_, ranges_); break;
    case DType::Int16: cellRanges(volume, volume.as<std::int16_t>(), cellDims_, ranges_); break;
    case DType::Float32: cellRanges(volume, volume.as<float>(), cellDims_, ranges_); break;
  }
}

std::vector<std::uint8_t> MacroCellGrid::emptyFlags(const TransferFunction::Table& table) const {
  // Prefix count of non-zero alpha entries: "any visible entry in [j0, j1]" in O(1) per cell.
  const int M = TransferFunction::kTableSize;
  std::vector<int> visible(std::size_t(M) + 1, 0);
  for (int j = 0; j < M; ++j)
    visible[std::size_t(j) + 1] = visible[std::size_t(j)] + (table[std::size_t(j)].w > 0.0f ? 1 : 0);
  std::vector<std::uint8_t> flags(ranges_.size(), 0);
  for (std::size_t i = 0; i < ranges_.size(); ++i) {
    // The lookup at d reads entries floor(d·1023) and the next (§5); widen by one entry each side
    // so rounding in the interpolated density cannot reach an entry outside the footprint.
    const int j0 = std::clamp(int(std::floor(ranges_[i].x * float(M - 1))) - 1, 0, M - 1);
    const int j1 = std::clamp(int(std::floor(ranges_[i].y * float(M - 1))) + 2, 0, M - 1);
    flags[i] = visible[std::size_t(j1) + 1] - visible[std::size_t(j0)] == 0 ? 1 : 0;
  }
  return flags;
}

std::vector<std::uint8_t> MacroCellGrid::emptyRadii(const std::vector<std::uint8_t>& flags, int maxRadius) const {
  // Radius ≥ k + 1 ⟺ the (2k + 1)³ cube around the cell is empty: erode the set of cells with
  // radius ≥ k by a 3×3×3 cube (separably: x, then y, then z) to get those with radius ≥ k + 1.
  const glm::ivec3 n = cellDims_;
  const std::size_t sx = 1, sy = std::size_t(n.x), sz = std::size_t(n.x) * std::size_t(n.y);
  std::vector<std::uint8_t> radii(flags.size(), 0);
  std::vector<std::uint8_t> in(flags.size()), tmp(flags.size());
  for (std::size_t i = 0; i < flags.size(); ++i) in[i] = flags[i] != 0 ? 1 : 0;
  radii = in;
  // One axis of the erosion: out[i] = in[i−s] & in[i] & in[i+s], outside the grid counting as 1.
  auto erode = [&](const std::vector<std::uint8_t>& src, std::vector<std::uint8_t>& dst, int axis) {
    const std::size_t stride = axis == 0 ? sx : axis == 1 ? sy : sz;
    const int len = n[axis];
    for (int z = 0; z < n.z; ++z)
      for (int y = 0; y < n.y; ++y)
        for (int x = 0; x < n.x; ++x) {
          const std::size_t i = std::size_t(x) * sx + std::size_t(y) * sy + std::size_t(z) * sz;
          const int pos = axis == 0 ? x : axis == 1 ? y : z;
          std::uint8_t v = src[i];
          if (pos > 0) v &= src[i - stride];
          if (pos + 1 < len) v &= src[i + stride];
          dst[i] = v;
        }
  };
  for (int k = 1; k < std::min(maxRadius, 255); ++k) {
    erode(in, tmp, 0);
    erode(tmp, in, 1);
    erode(in, tmp, 2);
    bool any = false;
    for (std::size_t i = 0; i < tmp.size(); ++i) {
      if (tmp[i]) {
        radii[i] = std::uint8_t(k + 1);
        any = true;
      }
    }
    in.swap(tmp);
    if (!any) break;
  }
  return radii;
}

}  // namespace vvrt
