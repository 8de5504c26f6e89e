// The central-difference table of a uint8 volume (gradient_table.h).
#include "vvrt/raycast/gradient_table.h"

#include <algorithm>
#include <chrono>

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

std::size_t GradientTable::bytesFor(glm::ivec3 dims) {
  return std::size_t(dims.x + 2) * std::size_t(dims.y + 2) * std::size_t(dims.z + 2) * sizeof(std::uint32_t);
}

bool GradientTable::suits(const Volume& volume) {
  return volume.dtype() == DType::UInt8 && volume.voxelCount() > 0 && bytesFor(volume.dims()) <= kMaxBytes;
}

GradientTable::GradientTable(const Volume& volume) {
  VVRT_CHECK(suits(volume), "a gradient table needs a uint8 volume of at most 1 GiB of table");
  const auto start = std::chrono::steady_clock::now();
  const glm::ivec3 n = volume.dims();
  const std::size_t mx = std::size_t(n.x) + 2, my = std::size_t(n.y) + 2, mz = std::size_t(n.z) + 2;
  rowStride_ = mx;
  sliceStride_ = mx * my;
  scale_ = volume.densityScale();
  words_.resize(mx * my * mz);
  const std::uint8_t* v = volume.as<std::uint8_t>();
  const std::size_t nx = std::size_t(n.x), nxy = nx * std::size_t(n.y);
  const auto clampTo = [](int i, int size) { return std::size_t(std::clamp(i, 0, size - 1)); };
  std::uint32_t* out = words_.data();
  for (int k = -1; k <= n.z; ++k) {
    const std::size_t z = clampTo(k, n.z) * nxy, zm = clampTo(k - 1, n.z) * nxy, zp = clampTo(k + 1, n.z) * nxy;
    for (int j = -1; j <= n.y; ++j, out += mx) {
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
      // The interior without clamps, a loop the compiler runs in SIMD lanes (the clamped form
      // took ~35 instructions an entry, a third of a lit engine frame's instructions).
      for (std::size_t i = 1; i + 1 < nx; ++i) {
        out[i + 1] = ((std::uint32_t(int(row[i + 1]) - int(row[i - 1])) & 511u) << 5) |
                     ((std::uint32_t(int(rowYp[i]) - int(rowYm[i])) & 511u) << 14) |
                     (std::uint32_t(int(rowZp[i]) - int(rowZm[i])) << 23);
      }
      if (n.x > 1) out[nx] = entry(n.x - 1);
      out[nx + 1] = entry(n.x);
    }
  }
  buildMs_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace vvrt
