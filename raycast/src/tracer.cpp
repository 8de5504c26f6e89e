// The CPU reference tracer's march: ray set-up from cameras, the voxel fetch per stored type,
// and the tile loop. The per-sample math is raycast_core.glsl (through RaycastKernel). Compiled
// once per SimdPath (raycast/CMakeLists.txt, tracer_march.h); the parts of the Tracer built once
// are in tracer_api.cpp.
#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <ctime>
#include <iterator>
#include <thread>
#include <type_traits>

#include <glm/gtc/matrix_transform.hpp>

#include "vvrt/raycast/camera_frame.h"
#include "vvrt/raycast/error.h"
#include "vvrt/raycast/gradient_table.h"
#include "vvrt/raycast/march_params.h"
#include "vvrt/raycast/raycast_kernel.h"
#include "vvrt/raycast/tracer_march.h"

#if !defined(VVRT_SIMD_NS) || !defined(VVRT_SIMD_PATH)
#error "tracer.cpp is compiled once per SimdPath, with VVRT_SIMD_NS and VVRT_SIMD_PATH defined"
#endif

namespace vvrt {

static_assert(kMaxClipPlanes == VVRT_MAX_CLIP_PLANES, "the settings' plane limit is the core's");

namespace VVRT_SIMD_NS {
struct Isa {};
}  // namespace VVRT_SIMD_NS
using Isa = VVRT_SIMD_NS::Isa;

namespace {

// The 8 corner fetches of a trilinear sample, with the row and slice offsets computed once.
// Index is the offset type: 32-bit when the volume has fewer than 2^32 voxels (no sign
// extensions, narrower multiplies), size_t otherwise.
template <class Index, class Source, class C>
inline void fetchCorners(const Source& s, glm::ivec3 lo, glm::ivec3 hi, C& c) {
  const Index x0 = Index(lo.x), x1 = Index(hi.x);
  const Index y0 = s.nx * Index(lo.y), y1 = s.nx * Index(hi.y);
  const Index z0 = s.nxy * Index(lo.z), z1 = s.nxy * Index(hi.z);
  const Index r00 = y0 + z0, r10 = y1 + z0, r01 = y0 + z1, r11 = y1 + z1;
  c.c000 = s.at(r00 + x0);
  c.c100 = s.at(r00 + x1);
  c.c010 = s.at(r10 + x0);
  c.c110 = s.at(r10 + x1);
  c.c001 = s.at(r01 + x0);
  c.c101 = s.at(r01 + x1);
  c.c011 = s.at(r11 + x0);
  c.c111 = s.at(r11 + x1);
}

// Voxel fetches, one per stored type (RENDERING.md §1). Indices are in range (the core clamps).
template <class Index>
struct VoxelsU8 {
  const std::uint8_t* data;
  Index nx, nxy;
  const float* lut;  // v/255 for each of the 256 values: exact, and one load instead of a divide
  // The largest offset from which 2 bytes can be read inside the buffer (voxelCount − 2), or −1
  // when the batched path is off (fewer than 2 voxels, or offsets beyond int32).
  std::int32_t lastPairStart;
  // The table of central differences (gradient_table.h) lit marches read gradients from, or
  // null (unlit, or no table for this volume), and its bricks per row and per slice of bricks.
  const std::uint32_t* differences;
  std::uint32_t differenceBricksX, differenceBricksXY;
  // The bricked copy (voxel_bricks.h) the batched fetch reads where there is one (image renders
  // on the AVX2 copy), else null, with its bricks per row and per slice of bricks.
  const std::uint8_t* bricks;
  std::uint32_t bricksX, bricksXY;
  float at(Index i) const { return lut[data[i]]; }
  template <class C>
  void corners(glm::ivec3 lo, glm::ivec3 hi, C& c) const {
    fetchCorners<Index>(*this, lo, hi, c);
  }

  bool hasDifferences() const { return differences != nullptr; }
  // A batch's 8 words per sample (the cell lo + {0,1}³ of the widened grid: two adjacent words
  // in each of 4 rows of its brick, read as one 64-bit load a row: half the loads and stores of
  // a word at a time), then the 9-bit fields as integers in lanes (gradient_table.h: two shifts
  // at most a field); exact in any precision, and the same bits on either SIMD path (integer
  // operations and exact conversions only).
  template <class I, class B>
  VVRT_ALWAYS_INLINE void differencesBatch(const I& in, B& out) const {
    static_assert(std::endian::native == std::endian::little, "a row's pair is read as one 64-bit word");
    constexpr int n = int(std::extent_v<decltype(I::x)>);
    using R = std::remove_cvref_t<decltype(out.scale)>;
    using T = GradientTable;
    constexpr std::uint32_t shift = T::kCellShift, low = T::kCells - 1;
#if defined(__AVX2__)
    if constexpr (n == 8 && std::is_same_v<R, float>) {
      differencesBatch8(in, out);
      return;
    }
#endif
    // The cells' word offsets (GradientTable::offset) in a loop of their own, which runs in lanes.
    std::uint32_t offsets[n];
    for (int j = 0; j < n; ++j) {
      const std::uint32_t x = std::uint32_t(in.x[j]), y = std::uint32_t(in.y[j]), z = std::uint32_t(in.z[j]);
      offsets[j] = ((x >> shift) + differenceBricksX * (y >> shift) + differenceBricksXY * (z >> shift)) *
                       std::uint32_t(T::kBrickWords) +
                   ((x & low) + std::uint32_t(T::kRowStride) * (y & low) + std::uint32_t(T::kSliceStride) * (z & low));
    }
    std::uint64_t w[4][n];
    const auto pair = [](const std::uint32_t* e) {
      std::uint64_t v;
      std::memcpy(&v, e, sizeof v);
      return v;
    };
    for (int j = 0; j < n; ++j) {
      const std::uint32_t* e = differences + offsets[j];
      w[0][j] = pair(e);
      w[1][j] = pair(e + T::kRowStride);
      w[2][j] = pair(e + T::kSliceStride);
      w[3][j] = pair(e + T::kSliceStride + T::kRowStride);
    }
    // Row q's two words: the low one is the entry at lo.x, the high one at lo.x + 1.
    const auto unpack = [&](int q, int half, R* x, R* y, R* z) {
      for (int j = 0; j < n; ++j) {
        const std::uint32_t v = std::uint32_t(w[q][j] >> (32 * half));
        x[j] = R(std::int32_t(v << 18) >> 23);
        y[j] = R(std::int32_t(v << 9) >> 23);
        z[j] = R(std::int32_t(v) >> 23);
      }
    };
    unpack(0, 0, out.x.c000, out.y.c000, out.z.c000);
    unpack(0, 1, out.x.c100, out.y.c100, out.z.c100);
    unpack(1, 0, out.x.c010, out.y.c010, out.z.c010);
    unpack(1, 1, out.x.c110, out.y.c110, out.z.c110);
    unpack(2, 0, out.x.c001, out.y.c001, out.z.c001);
    unpack(2, 1, out.x.c101, out.y.c101, out.z.c101);
    unpack(3, 0, out.x.c011, out.y.c011, out.z.c011);
    unpack(3, 1, out.x.c111, out.y.c111, out.z.c111);
    out.scale = R(1) / R(255);  // a stored unit in density, in the march's precision
  }

#if defined(__AVX2__)
  // differencesBatch for a batch of 8 in AVX2 lanes: the cells' offsets in lanes, each row's two
  // words as one 64-bit load straight into a register (samples 0, 1 | 4, 5 in `a`, 2, 3 | 6, 7 in
  // `b`, so that one shuffle puts the 8 low words, another the 8 high ones, in sample order),
  // then the fields. (Written out: GCC's code for the loops stored the loads' pairs and read
  // them back 32 bytes at a time, which the store buffer cannot forward.)
  template <class I, class B>
  VVRT_ALWAYS_INLINE void differencesBatch8(const I& in, B& out) const {
    using T = GradientTable;
    const auto load = [](const int* p) { return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)); };
    const __m256i x = load(in.x), y = load(in.y), z = load(in.z);
    const __m256i low = _mm256_set1_epi32(T::kCells - 1);
    constexpr int shift = T::kCellShift;
    const __m256i brick = _mm256_add_epi32(
        _mm256_srli_epi32(x, shift),
        _mm256_add_epi32(
            _mm256_mullo_epi32(_mm256_srli_epi32(y, shift), _mm256_set1_epi32(std::int32_t(differenceBricksX))),
            _mm256_mullo_epi32(_mm256_srli_epi32(z, shift), _mm256_set1_epi32(std::int32_t(differenceBricksXY)))));
    const __m256i place = _mm256_add_epi32(
        _mm256_and_si256(x, low),
        _mm256_add_epi32(_mm256_mullo_epi32(_mm256_and_si256(y, low), _mm256_set1_epi32(T::kRowStride)),
                         _mm256_mullo_epi32(_mm256_and_si256(z, low), _mm256_set1_epi32(T::kSliceStride))));
    alignas(32) std::int32_t offsets[8];
    _mm256_store_si256(
        reinterpret_cast<__m256i*>(offsets),
        _mm256_add_epi32(_mm256_mullo_epi32(brick, _mm256_set1_epi32(std::int32_t(T::kBrickWords))), place));
    // (Lambdas forced inline: GCC kept `row` a call of its own, four a batch.)
    const auto pair = [&](int j, int d) VVRT_ALWAYS_INLINE {
      long long v;
      std::memcpy(&v, differences + offsets[j] + d, 8);
      return v;
    };
    const auto fields = [](__m256i v, float* dx, float* dy, float* dz) VVRT_ALWAYS_INLINE {
      _mm256_storeu_ps(dx, _mm256_cvtepi32_ps(_mm256_srai_epi32(_mm256_slli_epi32(v, 18), 23)));
      _mm256_storeu_ps(dy, _mm256_cvtepi32_ps(_mm256_srai_epi32(_mm256_slli_epi32(v, 9), 23)));
      _mm256_storeu_ps(dz, _mm256_cvtepi32_ps(_mm256_srai_epi32(v, 23)));
    };
    const auto row = [&](int d, float* x0, float* y0, float* z0, float* x1, float* y1, float* z1) VVRT_ALWAYS_INLINE {
      const __m256 a = _mm256_castsi256_ps(_mm256_set_epi64x(pair(5, d), pair(4, d), pair(1, d), pair(0, d)));
      const __m256 b = _mm256_castsi256_ps(_mm256_set_epi64x(pair(7, d), pair(6, d), pair(3, d), pair(2, d)));
      fields(_mm256_castps_si256(_mm256_shuffle_ps(a, b, 0x88)), x0, y0, z0);
      fields(_mm256_castps_si256(_mm256_shuffle_ps(a, b, 0xDD)), x1, y1, z1);
    };
    row(0, out.x.c000, out.y.c000, out.z.c000, out.x.c100, out.y.c100, out.z.c100);
    row(T::kRowStride, out.x.c010, out.y.c010, out.z.c010, out.x.c110, out.y.c110, out.z.c110);
    row(T::kSliceStride, out.x.c001, out.y.c001, out.z.c001, out.x.c101, out.y.c101, out.z.c101);
    row(T::kSliceStride + T::kRowStride, out.x.c011, out.y.c011, out.z.c011, out.x.c111, out.y.c111, out.z.c111);
    out.scale = 1.0f / 255.0f;
  }
#endif

  // A batch of 8 samples' corners. AVX2: offsets in 8 lanes, and one 2-byte load per row of each
  // sample's cell (4 per sample): bytes 0 and 1 at row + lo.x are the voxels at lo.x and lo.x + 1
  // (= hi.x, or lo.x again at the clamped edge, where byte 1 is replaced). A batch that would
  // read past the end of the buffer takes the scalar path.
  // True when the batch was read; false leaves it to the kernel's scalar fallback.
  template <class I, class B>
  bool cornersBatch(const I& in, B& out) const {
#if defined(__AVX2__)
    if constexpr (std::is_same_v<Index, std::uint32_t> &&
                  std::is_same_v<std::remove_cvref_t<decltype(out.c000[0])>, float> &&
                  std::extent_v<decltype(I::loX)> == 8) {
      const auto load = [](const int* p) { return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)); };
      if (bricks) {
        bricksBatch(in, out);
        return true;
      }
      const __m256i x0 = load(in.loX), x1 = load(in.hiX);
      const __m256i nxv = _mm256_set1_epi32(std::int32_t(nx)), nxyv = _mm256_set1_epi32(std::int32_t(nxy));
      const __m256i y0 = _mm256_mullo_epi32(load(in.loY), nxv), y1 = _mm256_mullo_epi32(load(in.hiY), nxv);
      const __m256i z0 = _mm256_mullo_epi32(load(in.loZ), nxyv), z1 = _mm256_mullo_epi32(load(in.hiZ), nxyv);
      const __m256i r00 = _mm256_add_epi32(_mm256_add_epi32(y0, z0), x0);
      const __m256i r10 = _mm256_add_epi32(_mm256_add_epi32(y1, z0), x0);
      const __m256i r01 = _mm256_add_epi32(_mm256_add_epi32(y0, z1), x0);
      const __m256i r11 = _mm256_add_epi32(_mm256_add_epi32(y1, z1), x0);
      // r11 is the largest of the four (hi ≥ lo per axis).
      if (_mm256_movemask_epi8(_mm256_cmpgt_epi32(r11, _mm256_set1_epi32(lastPairStart))) == 0) {
        const __m256i byteMask = _mm256_set1_epi32(0xFF);
        const __m256i sameX = _mm256_cmpeq_epi32(x0, x1);
        const __m256 scale = _mm256_set1_ps(255.0f), inverse = _mm256_set1_ps(1.0f / 255.0f);
        // v/255 bit for bit as the table's correctly rounded float(v)/255, without a divide: the
        // product with 1/255 (wrong in the last bit for 126 of the 256 values), corrected by one
        // Newton step on its exact residual (two FMAs; exact for all 256 values, checked
        // exhaustively by u8DivideByFmaIsExact, which the caller consults).
        const auto toDensity = [&](__m256i v) {
          const __m256 x = _mm256_cvtepi32_ps(v);
          const __m256 q = _mm256_mul_ps(x, inverse);
          return _mm256_fmadd_ps(_mm256_fnmadd_ps(q, scale, x), inverse, q);
        };
        // The 32 pairs as scalar 16-bit loads, not as 4 dword gathers: on the AMD Zen 3 this is
        // measured on, the march waited on the gathers (the profile's samples landed after them),
        // and the loads made it 10-12 % faster (engine scene), though on independent cached
        // points (bench_roofline) both run at about the same rate. The values are the same
        // bytes, so the densities are bit for bit the gathers' (docs/performance.md).
        alignas(32) std::int32_t offsets[4][8];
        _mm256_store_si256(reinterpret_cast<__m256i*>(offsets[0]), r00);
        _mm256_store_si256(reinterpret_cast<__m256i*>(offsets[1]), r10);
        _mm256_store_si256(reinterpret_cast<__m256i*>(offsets[2]), r01);
        _mm256_store_si256(reinterpret_cast<__m256i*>(offsets[3]), r11);
        alignas(16) std::uint16_t pairs[4][8];
        for (int q = 0; q < 4; ++q) {
          for (int j = 0; j < 8; ++j) std::memcpy(&pairs[q][j], data + offsets[q][j], 2);
        }
        const auto row = [&](int q, float* lo, float* hi) {
          const __m256i g = _mm256_cvtepu16_epi32(_mm_load_si128(reinterpret_cast<const __m128i*>(pairs[q])));
          const __m256i vLo = _mm256_and_si256(g, byteMask);
          const __m256i vHi = _mm256_blendv_epi8(_mm256_and_si256(_mm256_srli_epi32(g, 8), byteMask), vLo, sameX);
          _mm256_storeu_ps(lo, toDensity(vLo));
          _mm256_storeu_ps(hi, toDensity(vHi));
        };
        row(0, out.c000, out.c100);
        row(1, out.c010, out.c110);
        row(2, out.c001, out.c101);
        row(3, out.c011, out.c111);
        return true;
      }
    }
#else
    (void)in;
    (void)out;
#endif
    return false;
  }

#if defined(__AVX2__)
  // cornersBatch from the bricked copy: the cell q = lo + min(hi, 1) of the padded grid per axis
  // (voxel_bricks.h: the clamped corners without a test), its brick and place in lanes, then per
  // sample two 8-byte loads (the cell's z and z + 1 layers: bytes 0, 1 are the x pair of row y,
  // bytes 5, 6 that of row y + 1) and byte shuffles into the 8 corners' lanes.
  template <class I, class B>
  void bricksBatch(const I& in, B& out) const {
    const auto load = [](const int* p) { return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)); };
    const __m256i one = _mm256_set1_epi32(1);
    const auto cell = [&](const int* lo, const int* hi) {
      return _mm256_add_epi32(load(lo), _mm256_min_epi32(load(hi), one));
    };
    bricksAt(cell(in.loX, in.hiX), cell(in.loY, in.hiY), cell(in.loZ, in.hiZ), out);
  }

  // The kernel's fetch by cell (raycast_kernel.h, voxelCellBatch), where there is a bricked copy:
  // from the unclamped cell i = floor(g) per axis, the padded grid's cell q = clamp(i + 1, 0, n).
  // It reads v(clamp(q − 1)) and v(clamp(q)) (voxel_bricks.h), which are v(lo) and v(hi) of
  // trilinearCell (lo = clamp(i), hi = clamp(i + 1), both clamps to [0, n − 1]); also for the
  // INT_MIN a NaN or huge g converts to (q = 0, as lo = hi = 0). So the same bytes as
  // bricksBatch's q = lo + min(hi, 1), with one clamp an axis instead of two and a min.
  // (The 32-bit lanes' offsets: as cornersBatch, only where Index is 32-bit.)
  bool hasCellBatch() const { return std::is_same_v<Index, std::uint32_t> && bricks != nullptr; }

  template <class I, class B>
  VVRT_ALWAYS_INLINE void cellBatch(const I& in, glm::ivec3 n, B& out) const {
    const auto load = [](const int* p) { return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)); };
    const __m256i zero = _mm256_setzero_si256(), one = _mm256_set1_epi32(1);
    const auto cell = [&](const int* i, int size) {
      return _mm256_min_epi32(_mm256_max_epi32(_mm256_add_epi32(load(i), one), zero), _mm256_set1_epi32(size));
    };
    bricksAt(cell(in.x, n.x), cell(in.y, n.y), cell(in.z, n.z), out);
  }

  // The 8 corners of the padded grid's cells (qx, qy, qz) from the bricked copy.
  template <class B>
  VVRT_ALWAYS_INLINE void bricksAt(__m256i qx, __m256i qy, __m256i qz, B& out) const {
    const __m256i low = _mm256_set1_epi32(VoxelBricks::kCells - 1);
    constexpr int shift = 2;  // log2 of VoxelBricks::kCells
    static_assert(VoxelBricks::kCells == 1 << shift);
    const __m256i brick = _mm256_add_epi32(
        _mm256_srli_epi32(qx, shift),
        _mm256_add_epi32(_mm256_mullo_epi32(_mm256_srli_epi32(qy, shift), _mm256_set1_epi32(std::int32_t(bricksX))),
                         _mm256_mullo_epi32(_mm256_srli_epi32(qz, shift), _mm256_set1_epi32(std::int32_t(bricksXY)))));
    const __m256i place = _mm256_add_epi32(
        _mm256_and_si256(qx, low),
        _mm256_add_epi32(_mm256_mullo_epi32(_mm256_and_si256(qy, low), _mm256_set1_epi32(VoxelBricks::kRowStride)),
                         _mm256_mullo_epi32(_mm256_and_si256(qz, low), _mm256_set1_epi32(VoxelBricks::kSliceStride))));
    alignas(32) std::int32_t offsets[8];
    _mm256_store_si256(reinterpret_cast<__m256i*>(offsets),
                       _mm256_add_epi32(_mm256_slli_epi32(brick, VoxelBricks::kBrickShift), place));
    // The samples' layers in the order the shuffles below put back in sample order: a lane pair
    // (128 bits) of `a` holds samples 0, 1 | 4, 5, of `b` 2, 3 | 6, 7.
    const auto layer = [&](int j, int dz) {
      long long v;
      std::memcpy(&v, bricks + offsets[j] + dz, 8);
      return v;
    };
    constexpr int dz = VoxelBricks::kSliceStride;
    const __m256i a0 = _mm256_set_epi64x(layer(5, 0), layer(4, 0), layer(1, 0), layer(0, 0));
    const __m256i b0 = _mm256_set_epi64x(layer(7, 0), layer(6, 0), layer(3, 0), layer(2, 0));
    const __m256i a1 = _mm256_set_epi64x(layer(5, dz), layer(4, dz), layer(1, dz), layer(0, dz));
    const __m256i b1 = _mm256_set_epi64x(layer(7, dz), layer(6, dz), layer(3, dz), layer(2, dz));
    // Each layer's four corners packed: in each 128-bit lane, sample s's bytes 0, 1, y1, y1 + 1
    // (x, x + 1 of rows y and y + 1) at bytes 4s to 4s + 3, lane 0 holding samples 0 to 3 and
    // lane 1 samples 4 to 7 (two shuffles and an or a layer, where each corner took as many).
    constexpr char y1 = char(VoxelBricks::kRowStride), z = char(0x80);
    const __m256i ma =
        _mm256_setr_epi8(0, 1, y1, char(y1 + 1), 8, 9, char(y1 + 8), char(y1 + 9), z, z, z, z, z, z, z, z,  //
                         0, 1, y1, char(y1 + 1), 8, 9, char(y1 + 8), char(y1 + 9), z, z, z, z, z, z, z, z);
    const __m256i mb =
        _mm256_setr_epi8(z, z, z, z, z, z, z, z, 0, 1, y1, char(y1 + 1), 8, 9, char(y1 + 8), char(y1 + 9),  //
                         z, z, z, z, z, z, z, z, 0, 1, y1, char(y1 + 1), 8, 9, char(y1 + 8), char(y1 + 9));
    const __m256i l0 = _mm256_or_si256(_mm256_shuffle_epi8(a0, ma), _mm256_shuffle_epi8(b0, mb));
    const __m256i l1 = _mm256_or_si256(_mm256_shuffle_epi8(a1, ma), _mm256_shuffle_epi8(b1, mb));
    // Corner c of every sample into its lane (byte 4s + c of each 128-bit lane to dword s: the
    // samples in order), then v/255 as one correctly rounded division: u8Table's float(v)/255
    // bit for bit, in one instruction where the product and its Newton step took three.
    const __m256 d255 = _mm256_set1_ps(255.0f);
    const auto corner = [&](__m256i l, char c, float* dst) {
      const __m256i m =
          _mm256_setr_epi8(c, z, z, z, char(c + 4), z, z, z, char(c + 8), z, z, z, char(c + 12), z, z, z,  //
                           c, z, z, z, char(c + 4), z, z, z, char(c + 8), z, z, z, char(c + 12), z, z, z);
      _mm256_storeu_ps(dst, _mm256_div_ps(_mm256_cvtepi32_ps(_mm256_shuffle_epi8(l, m)), d255));
    };
    corner(l0, 0, out.c000);
    corner(l0, 1, out.c100);
    corner(l0, 2, out.c010);
    corner(l0, 3, out.c110);
    corner(l1, 0, out.c001);
    corner(l1, 1, out.c101);
    corner(l1, 2, out.c011);
    corner(l1, 3, out.c111);
  }
#endif
};

template <class Index>
struct VoxelsU16 {
  const std::uint16_t* data;
  Index nx, nxy;
  float at(Index i) const { return float(data[i]) * (1.0f / 65535.0f); }
  template <class C>
  void corners(glm::ivec3 lo, glm::ivec3 hi, C& c) const {
    fetchCorners<Index>(*this, lo, hi, c);
  }
};

// int16 and float32 map through the value range and may fall outside [0,1] when a narrower
// range was given: clamp.
template <class T, class Index>
struct VoxelsRanged {
  const T* data;
  Index nx, nxy;
  float scale, offset;
  float at(Index i) const { return std::clamp(float(data[i]) * scale + offset, 0.0f, 1.0f); }
  template <class C>
  void corners(glm::ivec3 lo, glm::ivec3 hi, C& c) const {
    fetchCorners<Index>(*this, lo, hi, c);
  }
};

const float* u8Table() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (int i = 0; i < 256; ++i) t[std::size_t(i)] = float(i) / 255.0f;
    return t;
  }();
  return table.data();
}

// Does the batched path's divide-free v/255 (VoxelsU8::cornersBatch) give the table's value for
// every v? It does under IEEE arithmetic (checked once; the scalar path is taken otherwise).
bool u8DivideByFmaIsExact() {
  static const bool exact = [] {
    const float* table = u8Table();
    volatile float scale = 255.0f;  // keeps the check a run-time one
    const float inverse = 1.0f / scale;
    for (int v = 0; v < 256; ++v) {
      const float x = float(v);
      const float q = x * inverse;
      const float corrected = std::fma(std::fma(-q, float(scale), x), inverse, q);
      if (corrected != table[v]) return false;
    }
    return true;
  }();
  return exact;
}

// Collects the core's per-sample records, converted to world space.
struct RecordSink {
  std::vector<SampleRecord>* out;
  glm::mat4 model;
  template <class S>
  void push(int, const S& s) {
    SampleRecord r;
    r.t = float(s.t);
    r.position = glm::vec3(model * glm::vec4(glm::vec3(s.position), 1.0f));
    r.voxelCoord = glm::vec3(s.voxelCoord);  // the coordinate the density was reconstructed at
    r.segmentLength = float(s.segmentLength);
    r.density = float(s.density);
    r.tfColor = glm::vec4(s.tfColor);
    r.shadedColor = glm::vec3(s.shadedColor);
    r.alpha = float(s.alpha);
    r.C = glm::vec3(s.C);
    r.A = float(s.A);
    out->push_back(r);
  }
};

// Collects the intervals the march skips (RaycastKernel's SkipSink), the cells clamped to the grid.
struct SkipSink {
  std::vector<SkippedInterval>* out;
  glm::ivec3 cellDims;
  void skip(int from, int to, glm::ivec3 cellLow, glm::ivec3 cellHigh) {
    SkippedInterval s;
    s.from = from;
    s.to = to;
    s.cellLow = glm::clamp(cellLow, glm::ivec3(0), cellDims - 1);
    s.cellHigh = glm::clamp(cellHigh, glm::ivec3(0), cellDims - 1);
    out->push_back(s);
  }
};

// The march's result, independent of which kernel instantiation produced it.
template <class Real>
struct MarchOutput {
  glm::vec<3, Real> C;
  Real A;
  glm::vec<3, Real> pixel;  // the core's finalPixel over `behind`
  bool hitBox, clipped, capped, surfaceHit;
  Real t0, t1, tHit;
  int segments, samplesTaken, terminatedAt;
};

// The process's CPU time so far, ms (every thread's, the joined ones' included).
inline double processCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

template <class Real>
Real finiteDistance(Real t) {
  return std::isfinite(t) ? std::min(t, Real(1e30)) : Real(1e30);
}

template <class P, class Real>
P withNearCut(P params, Real nearCut) {
  params.nearCut = nearCut;
  return params;
}

// The outline of a box seen from a pinhole camera (eye; R, U, F its frame): the convex hull of
// its 8 corners' image-plane points (x, y) = ((p − eye)·R, (p − eye)·U) / (p − eye)·F, the
// plane pinholeDirection's x and y live in (D ∝ x·R + y·U + F). A ray of direction ∝ x·R + y·U +
// F meets the box only if (x, y) is inside it, when every corner is in front of the eye (valid;
// otherwise nothing is ruled out).
struct BoxOutline {
  bool valid = false;
  int n = 0;
  glm::dvec2 p[8];  // counter-clockwise
};

BoxOutline boxOutline(const glm::dvec3* corners, glm::dvec3 eye, glm::dvec3 R, glm::dvec3 U, glm::dvec3 F) {
  BoxOutline o;
  const double size = glm::length(corners[7] - corners[0]) + glm::length(eye);
  glm::dvec2 q[8];
  for (int c = 0; c < 8; ++c) {
    const glm::dvec3 v = corners[c] - eye;
    const double depth = glm::dot(v, F);
    if (!(depth > 1e-4 * size)) return o;
    q[c] = glm::dvec2(glm::dot(v, R), glm::dot(v, U)) / depth;
  }
  // Andrew's monotone chain.
  std::sort(q, q + 8, [](const glm::dvec2& a, const glm::dvec2& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  const auto turn = [](glm::dvec2 a, glm::dvec2 b, glm::dvec2 c) {
    return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
  };
  glm::dvec2 h[16];
  int k = 0;
  for (int i = 0; i < 8; ++i) {
    while (k >= 2 && turn(h[k - 2], h[k - 1], q[i]) <= 0.0) --k;
    h[k++] = q[i];
  }
  for (int i = 6, lower = k + 1; i >= 0; --i) {
    while (k >= lower && turn(h[k - 2], h[k - 1], q[i]) <= 0.0) --k;
    h[k++] = q[i];
  }
  o.n = k - 1;
  if (o.n < 3) return o;
  for (int i = 0; i < o.n; ++i) o.p[i] = h[i];
  o.valid = true;
  return o;
}

// Whether every ray whose image-plane point lies in [xa, xb] × [ya, yb] misses the box: the
// rectangle is outside the outline by 1e-4 (about 1e-4 rad, a thousand times the rays'
// rounding: their directions and intersectBox's slabs, ~1e-7 relative), apart along a side of
// the rectangle or of the outline (two convex polygons apart are apart along one of their
// edges' normals). Such a ray's march gives no hit whatever its near cut, geometry and clipping
// (they only shorten its span).
bool outsideOutline(const BoxOutline& o, double xa, double xb, double ya, double yb) {
  if (!o.valid) return false;
  constexpr double margin = 1e-4;
  double xMin = o.p[0].x, xMax = xMin, yMin = o.p[0].y, yMax = yMin;
  for (int i = 1; i < o.n; ++i) {
    xMin = std::min(xMin, o.p[i].x);
    xMax = std::max(xMax, o.p[i].x);
    yMin = std::min(yMin, o.p[i].y);
    yMax = std::max(yMax, o.p[i].y);
  }
  if (xMax < xa - margin || xMin > xb + margin || yMax < ya - margin || yMin > yb + margin) return true;
  const glm::dvec2 rect[4] = {{xa, ya}, {xb, ya}, {xb, yb}, {xa, yb}};
  for (int i = 0; i < o.n; ++i) {
    const glm::dvec2 a = o.p[i], b = o.p[(i + 1) % o.n];
    const glm::dvec2 outward(b.y - a.y, a.x - b.x);  // the hull is counter-clockwise
    const double room = margin * glm::length(outward);
    bool apart = true;
    for (int c = 0; c < 4 && apart; ++c) apart = glm::dot(outward, rect[c] - a) > room;
    if (apart) return true;
  }
  return false;
}

// D·F for a ray with a near cut; 1 (unread by the core) without one.
template <class Real>
Real nearCosine(const glm::vec<3, Real>& unitDirection, const NearCut& near) {
  if (!(near.distance > 0.0f)) return Real(1);
  return glm::dot(unitDirection, glm::normalize(glm::vec<3, Real>(near.axis)));
}

}  // namespace

// Builds, once, everything a march needs that does not depend on the ray (the voxel source for
// the stored type, the kernel, MarchParams, the inverse model matrix) and calls
// f(marchOne) with marchOne(origin, direction, tGeometry, behind) → MarchOutput<Real>. An image render
// calls this once per worker, so the per-ray cost is the march alone.
template <class Isa, class Real, class Sink, class F>
decltype(auto) Tracer::withMarcher(Sink* sink, bool skipEmpty, float nearCut, const VoxelBricks* bricks, F&& f) const {
  using vec3 = glm::vec<3, Real>;
  using mat4 = glm::mat<4, 4, Real>;
  const mat4 inv(inverseModel_);
  const glm::mat<3, 3, Real> invLinear(inv);

  auto run = [&](const auto& source) -> decltype(auto) {
    using Kernel = RaycastKernel<Real, std::decay_t<decltype(source)>, Sink>;
    const bool skipping = skipEmpty && !emptyFlags_.empty();
    Kernel kernel(source, table_.data(), sink, skipping ? emptyFlags_.data() : nullptr,
                  skipping ? cells_->cellDims() : glm::ivec3(0), tableAlphas_.data());
    const auto P0 = marchParams<typename Kernel::MarchParams>(settings_, VolumeShape::of(volume_), modelTransform_,
                                                              skipping ? cells_.get() : nullptr);
    const auto P = withNearCut(P0, Real(nearCut));
    // cosine: D·F, the ray against the camera's view axis (read only with a near cut, §3).
    // An image's rays share the eye: its box-space point is computed again only when the
    // origin's bits change (the same product, so the same bits).
    vec3 lastOrigin(std::numeric_limits<Real>::quiet_NaN()), boxOrigin(0);
    auto marchOne = [&](const vec3& origin, const vec3& direction, Real tGeometry, const vec3& behind, Real cosine) {
      if (std::memcmp(&origin, &lastOrigin, sizeof(vec3)) != 0) {
        lastOrigin = origin;
        boxOrigin = vec3(inv * glm::vec<4, Real>(origin, Real(1)));
      }
      const vec3 boxDir = invLinear * direction;
      const auto R = kernel.marchRay(kernel.boxRay(boxOrigin, boxDir, cosine, finiteDistance(tGeometry)), P);
      return MarchOutput<Real>{R.C,           R.A,        kernel.finalPixel(R, behind),
                               R.hitBox,      R.clipped,  R.capped,
                               R.surfaceHit,  R.t0,       R.t1,
                               R.tHit,        R.segments, R.samplesTaken,
                               R.terminatedAt};
    };
    // n rays from one origin at once (RaycastKernel::marchRays: the image march of several, lit
    // or unlit, interleaved in this thread; each ray's result is marchOne's).
    std::vector<typename Kernel::Ray> rays;
    std::vector<typename Kernel::RayResult> results;
    auto marchMany = [&](const vec3& origin, int n, const vec3* directions, const Real* tGeometry, const Real* cosines,
                         const vec3* behind, MarchOutput<Real>* out) {
      if (std::memcmp(&origin, &lastOrigin, sizeof(vec3)) != 0) {
        lastOrigin = origin;
        boxOrigin = vec3(inv * glm::vec<4, Real>(origin, Real(1)));
      }
      rays.resize(std::size_t(n));
      results.resize(std::size_t(n));
      for (int i = 0; i < n; ++i)
        rays[std::size_t(i)] =
            kernel.boxRay(boxOrigin, invLinear * directions[i], cosines[i], finiteDistance(tGeometry[i]));
      // Four at a time: 2 gave 6-10 % less than 4 (engine and MNI scenes), 8 no more than 4
      // (docs/performance.md).
      kernel.template marchRays<4>(rays.data(), n, P, results.data());
      for (int i = 0; i < n; ++i) {
        const auto& R = results[std::size_t(i)];
        out[i] = MarchOutput<Real>{R.C,           R.A,        kernel.finalPixel(R, behind[i]),
                                   R.hitBox,      R.clipped,  R.capped,
                                   R.surfaceHit,  R.t0,       R.t1,
                                   R.tHit,        R.segments, R.samplesTaken,
                                   R.terminatedAt};
      }
    };
    // The box's outline in the image plane of a camera at eye with the frame right, up, forward
    // (boxOutline).
    auto outline = [&](const glm::vec3& eye, const glm::vec3& right, const glm::vec3& up, const glm::vec3& forward) {
      const glm::dmat4 model = glm::inverse(glm::dmat4(inv));
      const glm::dvec3 lo(P.boxMin), hi(P.boxMax);
      glm::dvec3 corners[8];
      for (int c = 0; c < 8; ++c)
        corners[c] = glm::dvec3(model * glm::dvec4(c & 1 ? hi.x : lo.x, c & 2 ? hi.y : lo.y, c & 4 ? hi.z : lo.z, 1.0));
      return boxOutline(corners, glm::dvec3(eye), glm::dvec3(right), glm::dvec3(up), glm::dvec3(forward));
    };
    // The output of a ray that misses the box (marchRay's early return: no samples, the
    // composite's start over `behind`).
    typename Kernel::RaySpan missSpan{};
    missSpan.t0 = Real(0);
    missSpan.t1 = Real(-1);
    const auto missR = kernel.rayResult(missSpan, kernel.startComposite());
    auto missedRay = [&](const vec3& behind) {
      return MarchOutput<Real>{missR.C,           missR.A,        kernel.finalPixel(missR, behind),
                               missR.hitBox,      missR.clipped,  missR.capped,
                               missR.surfaceHit,  missR.t0,       missR.t1,
                               missR.tHit,        missR.segments, missR.samplesTaken,
                               missR.terminatedAt};
    };
    return f(marchOne, marchMany, outline, missedRay);
  };

  const glm::ivec3 n = volume_.dims();
  auto dispatch = [&](auto index) -> decltype(auto) {
    using Index = decltype(index);
    const Index nx = Index(n.x), nxy = Index(n.x) * Index(n.y);
    switch (volume_.dtype()) {
      case DType::UInt8: {
        const std::size_t count = volume_.voxelCount();
        const std::int32_t lastPairStart =
            count >= 2 && count <= std::size_t(std::numeric_limits<std::int32_t>::max()) && u8DivideByFmaIsExact()
                ? std::int32_t(count - 2)
                : -1;
        const GradientTable* g = gradientTable(nullptr);
        // The copy's offsets are 32-bit lanes too, and it exists only for such volumes.
        const bool useBricks = bricks && lastPairStart >= 0;
        return run(VoxelsU8<Index>{volume_.as<std::uint8_t>(), nx, nxy, u8Table(), lastPairStart,
                                   g ? g->words() : nullptr, g ? g->bricksX() : 0u, g ? g->bricksXY() : 0u,
                                   useBricks ? bricks->data() : nullptr, useBricks ? bricks->bricksX() : 0u,
                                   useBricks ? bricks->bricksXY() : 0u});
      }
      case DType::UInt16: return run(VoxelsU16<Index>{volume_.as<std::uint16_t>(), nx, nxy});
      case DType::Int16:
        return run(VoxelsRanged<std::int16_t, Index>{volume_.as<std::int16_t>(), nx, nxy, volume_.densityScale(),
                                                     volume_.densityOffset()});
      case DType::Float32: break;
    }
    return run(
        VoxelsRanged<float, Index>{volume_.as<float>(), nx, nxy, volume_.densityScale(), volume_.densityOffset()});
  };
  if (volume_.voxelCount() <= std::size_t(std::numeric_limits<std::uint32_t>::max())) {
    return dispatch(std::uint32_t{});
  }
  return dispatch(std::size_t{});
}

template <class Isa, class Real, class Sink>
auto Tracer::march(const glm::vec<3, Real>& origin, const glm::vec<3, Real>& direction, Real tGeometry,
                   const glm::vec<3, Real>& behind, Sink* sink, const NearCut& near, bool skipEmpty) const {
  return withMarcher<Isa, Real, Sink>(
      sink, skipEmpty, near.distance, nullptr, [&](auto& marchOne, auto&, auto&, auto&) {
        return marchOne(origin, direction, tGeometry, behind, nearCosine(direction, near));
      });
}

template <class Isa>
RayRecord Tracer::traceIn(glm::vec3 origin, glm::vec3 direction, float tGeometry, glm::vec3 behind,
                          NearCut near) const {
  RayRecord rec;
  rec.origin = origin;
  rec.direction = glm::normalize(direction);
  RecordSink sink{&rec.samples, model_};
  const glm::vec3 B = behind.x >= 0.0f ? behind : settings_.background;
  const auto R = march<Isa, float, RecordSink>(origin, rec.direction, tGeometry, B, &sink, near);
  rec.hitBox = R.hitBox;
  rec.clipped = R.clipped;
  rec.t0 = R.t0;
  rec.t1 = R.t1;
  rec.entry = origin + rec.direction * R.t0;
  rec.exit = origin + rec.direction * R.t1;
  rec.segments = R.segments;
  rec.terminatedAt = R.terminatedAt;
  rec.capped = R.capped;
  rec.surfaceHit = R.surfaceHit;
  rec.tHit = R.tHit;
  rec.C = R.C;
  rec.A = R.A;
  rec.pixel = R.pixel;
  // What an image render skips of this ray: the same march as render()'s (no records, skipping
  // on), telling only where it jumped.
  double prepareMs = 0;
  rec.skipping = prepareSkipping(prepareMs);
  if (rec.skipping && rec.hitBox) {
    SkipSink skips{&rec.skipped, cells_->cellDims()};
    march<Isa, float, SkipSink>(origin, rec.direction, tGeometry, B, &skips, near, true);
    for (SkippedInterval& s : rec.skipped) {
      // Records hold every sample up to the termination, which no skip passes (it only leaves
      // out samples of alpha 0); the chord's ends where an interval reaches past them.
      const std::size_t n = rec.samples.size();
      const auto start = [&](std::size_t k) { return rec.samples[k].t - 0.5f * rec.samples[k].segmentLength; };
      const auto end = [&](std::size_t k) { return rec.samples[k].t + 0.5f * rec.samples[k].segmentLength; };
      s.t0 = std::size_t(s.from) < n ? start(std::size_t(s.from)) : rec.t1;
      s.t1 = s.to >= 1 && std::size_t(s.to - 1) < n ? end(std::size_t(s.to - 1)) : rec.t1;
    }
  }
  return rec;
}

template <class Isa, class Real>
RayValue<Real> Tracer::castIn(const glm::vec<3, Real>& origin, const glm::vec<3, Real>& direction, Real tGeometry,
                              NearCut near) const {
  const auto R = march<Isa, Real, void>(origin, glm::normalize(direction), tGeometry,
                                        glm::vec<3, Real>(settings_.background), nullptr, near);
  RayValue<Real> v;
  v.C = R.C;
  v.A = R.A;
  v.pixel = R.pixel;
  v.segments = R.segments;
  v.samplesTaken = R.samplesTaken;
  v.capped = R.capped;
  v.hitBox = R.hitBox;
  return v;
}

template <class Isa>
Image Tracer::renderIn(const Camera& camera, int width, int height, const ImageRenderOptions& options,
                       RenderStats* stats) const {
  camera.validate();
  if (width < 1 || height < 1 || width > 16384 || height > 16384) {
    throw SceneError("image size must be between 1x1 and 16384x16384, got " + std::to_string(width) + "x" +
                     std::to_string(height));
  }
  if (options.supersample < 1 || options.supersample > 3)
    throw SceneError("supersample must be 1..3 (k×k rays per pixel), got " + std::to_string(options.supersample));
  const int k = options.supersample;
  double prepareMs = 0, gradientsMs = 0;
  const bool skipEmpty = prepareSkipping(prepareMs);
  // Built here, once, rather than by the first worker to need it.
  const GradientTable* gradients = gradientTable(&gradientsMs);
  prepareMs += gradientsMs;
  // The bricked copy only the AVX2 copy's batched fetch reads (VoxelsU8::cornersBatch), for a
  // render whose rays may take enough samples to repay it: building it costs about 9
  // instructions a voxel, reading it saves about 20 a sample (docs/performance.md), so an image
  // whose rays cannot take a third of the voxel count between them (a thumbnail) reads the volume
  // itself, unless the copy is there already. The images are the same bytes either way.
  const VoxelBricks* bricks = nullptr;
#if defined(__AVX2__)
  const glm::ivec3 dims = volume_.dims();
  const double samplesBound = double(width) * double(height) * double(k * k) * double(dims.x + dims.y + dims.z) /
                              double(std::max(settings_.stepVoxels, 1e-3f));
  if (samplesBound * 3.0 >= double(volume_.voxelCount()) || hasVoxelBricks()) {
    double bricksMs = 0;
    bricks = voxelBricks(&bricksMs);
    prepareMs += bricksMs;
  }
#endif
  const auto start = std::chrono::steady_clock::now();
  const double cpuStart = processCpuMs();
  Image image(width, height);
  const int tile = std::max(1, options.tileSize);
  const int tilesX = (width + tile - 1) / tile, tilesY = (height + tile - 1) / tile;
  const int tiles = tilesX * tilesY;
  int threads = options.threads > 0 ? options.threads : int(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::min(threads, tiles);

  // The camera's frame once per image (§3); per pixel only the direction, the core's
  // pinholeDirection as CameraFrame::pixelDirection computes it (this file is built without FMA
  // contraction as camera_frame.cpp is, so the same bits), here inline rather than through
  // camera_frame.cpp once per ray, and in its parts: x of each column's k sub-rays and y
  // of each row's, once per image (the same values pinholeDirection takes per ray).
  const CameraFrame frame(camera);
  const NoVoxels noVoxels;
  RaycastKernel<float, NoVoxels, void> cameraCore(noVoxels, nullptr);  // its calls read it only
  // Sub-ray s of pixel p, as an argument of pinholeDirection (the pixel's centre when k = 1).
  const auto subPixel = [&](int p, int s) { return k == 1 ? float(p) : float(p) + subPixelOffset(k, s) - 0.5f; };
  std::vector<float> columnX(std::size_t(width) * std::size_t(k)), rowY(std::size_t(height) * std::size_t(k));
  for (int px = 0; px < width; ++px) {
    for (int s = 0; s < k; ++s)
      columnX[std::size_t(px * k + s)] =
          cameraCore.pinholeX(subPixel(px, s), float(width), float(height), frame.tanHalfFov);
  }
  for (int py = 0; py < height; ++py) {
    for (int s = 0; s < k; ++s)
      rowY[std::size_t(py * k + s)] = cameraCore.pinholeY(subPixel(py, s), float(height), frame.tanHalfFov);
  }
  const bool nearCut = camera.nearCut > 0.0f;

  std::atomic<int> nextTile{0}, tilesDone{0};
  // Per-thread totals, written once per worker (not per ray: neighbouring counters of two
  // threads share a cache line).
  std::vector<std::uint64_t> samples(std::size_t(threads), 0), capped(std::size_t(threads), 0);
  auto worker = [&](int id) {
    withMarcher<Isa, float, void>(
        nullptr, skipEmpty, camera.nearCut, bricks, [&](auto&, auto& marchMany, auto& outline, auto& missedRay) {
          const BoxOutline boxSeen = outline(camera.eye, frame.R, frame.U, frame.F);
          std::uint64_t samplesHere = 0, cappedHere = 0;
          std::vector<glm::vec3> dirs, behinds;
          std::vector<float> tGeoms, cosines;
          std::vector<MarchOutput<float>> outs;
          for (;;) {
            if (options.cancel && options.cancel->load()) break;
            const int t = nextTile.fetch_add(1);
            if (t >= tiles) break;
            const int x0 = (t % tilesX) * tile, y0 = (t / tilesX) * tile;
            const int x1 = std::min(width, x0 + tile), y1 = std::min(height, y0 + tile);
            // The tile's rays together (marchMany, each ray's result as one march of it gives): per
            // pixel its k×k rays (super-sampling, §3), its P their mean, summed in sub-ray order as
            // superSampledPixel sums a traced screen's records.
            const int w = x1 - x0, kk = k * k, n = w * (y1 - y0) * kk;
            dirs.resize(std::size_t(n));
            tGeoms.resize(std::size_t(n));
            cosines.resize(std::size_t(n));
            behinds.resize(std::size_t(n));
            outs.resize(std::size_t(n));
            // A tile whose rays all miss the box (about half of the engine scene's at 512²) is its
            // pixels' backgrounds without a ray: the rectangle of its pixels' outer edges (which
            // holds every sub-ray) against the box's outline, once.
            const bool missed = outsideOutline(
                boxSeen, cameraCore.pinholeX(float(x0) - 0.5f, float(width), float(height), frame.tanHalfFov),
                cameraCore.pinholeX(float(x1) - 0.5f, float(width), float(height), frame.tanHalfFov),
                cameraCore.pinholeY(float(y1) - 0.5f, float(height), frame.tanHalfFov),
                cameraCore.pinholeY(float(y0) - 0.5f, float(height), frame.tanHalfFov));
            for (int py = y0; py < y1; ++py) {
              for (int px = x0; px < x1; ++px) {
                const std::size_t i = std::size_t(py) * std::size_t(width) + std::size_t(px);
                const std::size_t first =
                    (std::size_t(py - y0) * std::size_t(w) + std::size_t(px - x0)) * std::size_t(kk);
                const glm::vec3 B =
                    (options.geometry.color && options.geometry.distance && std::isfinite(options.geometry.distance[i]))
                        ? options.geometry.color[i]
                        : settings_.background;
                if (missed) {
                  for (int r = 0; r < kk; ++r) outs[first + std::size_t(r)] = missedRay(B);
                  continue;
                }
                const float tGeom =
                    options.geometry.distance ? options.geometry.distance[i] : std::numeric_limits<float>::infinity();
                for (int j = 0; j < k; ++j) {
                  for (int si = 0; si < k; ++si) {
                    const std::size_t r = first + std::size_t(j * k + si);
                    dirs[r] = cameraCore.pinholeDirectionAt(columnX[std::size_t(px * k + si)],
                                                            rowY[std::size_t(py * k + j)], frame.R, frame.U, frame.F);
                    tGeoms[r] = tGeom;
                    behinds[r] = B;
                    cosines[r] = nearCut ? glm::dot(dirs[r], frame.F) : 1.0f;
                  }
                }
              }
            }
            if (!missed)
              marchMany(camera.eye, n, dirs.data(), tGeoms.data(), cosines.data(), behinds.data(), outs.data());
            for (int py = y0; py < y1; ++py) {
              for (int px = x0; px < x1; ++px) {
                const std::size_t i = std::size_t(py) * std::size_t(width) + std::size_t(px);
                const std::size_t first =
                    (std::size_t(py - y0) * std::size_t(w) + std::size_t(px - x0)) * std::size_t(kk);
                for (int r = 0; r < kk; ++r) {
                  samplesHere += std::uint64_t(outs[first + std::size_t(r)].samplesTaken);
                  cappedHere += outs[first + std::size_t(r)].capped ? 1u : 0u;
                }
                if (k == 1) {
                  image.pixels[i] = outs[first].pixel;
                  continue;
                }
                glm::vec3 sum(0.0f);
                for (int r = 0; r < kk; ++r) sum += outs[first + std::size_t(r)].pixel;
                image.pixels[i] = sum / float(kk);
              }
            }
            const int done = tilesDone.fetch_add(1) + 1;
            if (options.progress) options.progress(float(done) / float(tiles));
          }
          samples[std::size_t(id)] = samplesHere;
          capped[std::size_t(id)] = cappedHere;
        });
  };
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back(worker, i);
  worker(0);
  for (auto& th : pool) th.join();
  if (options.cancel && options.cancel->load()) throw InputError("render cancelled");

  if (stats) {
    stats->renderMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    stats->renderCpuMs = processCpuMs() - cpuStart;
    stats->rays = std::uint64_t(width) * std::uint64_t(height) * std::uint64_t(k * k);
    stats->samples = 0;
    stats->cappedRays = 0;
    for (int i = 0; i < threads; ++i) {
      stats->samples += samples[std::size_t(i)];
      stats->cappedRays += capped[std::size_t(i)];
    }
    stats->threads = threads;
    stats->bytes = volume_.bytes() + sizeof(TransferFunction::Table) + image.pixels.size() * sizeof(glm::vec3) +
                   (skipEmpty ? cells_->bytes() + emptyFlags_.size() : 0) + (gradients ? gradients->bytes() : 0) +
                   (bricks ? bricks->bytes() : 0);
    stats->prepareMs = prepareMs;
    stats->skippedEmptySpace = skipEmpty;
  }
  return image;
}

template <>
const MarchPath& marchPathOf<Isa>() {
  static const MarchPath path{SimdPath::VVRT_SIMD_PATH, &Tracer::traceIn<Isa>, &Tracer::castIn<Isa, float>,
                              &Tracer::castIn<Isa, double>, &Tracer::renderIn<Isa>};
  return path;
}

}  // namespace vvrt
