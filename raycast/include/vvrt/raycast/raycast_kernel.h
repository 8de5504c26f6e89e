// The C++ side of the shared math: raycast_core.glsl compiled as the body of a class template,
// once per precision (float for the tracer, double for the precision reference). The class
// supplies the hooks the core calls: voxel fetches from a VoxelSource, TF entries from a table,
// and a per-sample sink that only exists when records are wanted (so image renders pay nothing).
// The batched hooks (a batch of samples' corner voxels, a batch of TF alphas) are fetches only:
// on AVX2 they compute offsets and load in SIMD lanes; the math stays in the core.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include <glm/glm.hpp>

#if defined(__AVX2__)
#include <immintrin.h>
#endif

// Forces a function, or a lambda's call, inline where the optimiser runs: the march's helpers and
// the fetches it calls per batch, whose arguments and results otherwise went through memory (GCC
// kept them calls: docs/performance.md, issue 15). At -O0 (the sanitizer build) forcing buys
// nothing and costs compile time. The GNU spelling, because after a lambda's parameter list it
// applies to the call operator, where [[gnu::always_inline]] would apply to the lambda's type.
#if defined(__OPTIMIZE__)
#define VVRT_ALWAYS_INLINE __attribute__((always_inline))
#else
#define VVRT_ALWAYS_INLINE
#endif

namespace vvrt {
namespace kernel_detail {

#if defined(__AVX2__)
// base[index[j]] for the 8 lanes: _mm256_i32gather_ps's vgatherdps, written out so that its index
// is always in ymm1. qemu-x86_64 7.2 (Debian 12's, which VvrtWithoutAvx2 runs the x86-64-v3 copy
// under as a Haswell) decodes a VSIB index of xmm4/ymm4 as "no index" (SIB index 100 means none
// for general registers, not for VSIB) and loads base[0] into every lane; hardware and valgrind
// do not. Where GCC happened to give the intrinsic ymm4 (the integer specular power's register
// allocation did) the emulated run's TF alphas, and so its image, differed from the native run's;
// pinned, the emulator checks the copy's bytes whatever the allocation. The same instruction, so
// the same bits; at most one register move more.
inline __m256 gatherFloats(const float* base, __m256i index) {
  register __m256i pinned asm("xmm1") = index;
  __m256 mask = _mm256_castsi256_ps(_mm256_set1_epi32(-1));
  __m256 r = _mm256_setzero_ps();
  // The early clobbers keep r and the mask out of ymm1 (the three must differ, or #UD); the
  // memory operand tells the compiler the table is read (its extent is not known here).
  asm("vgatherdps %[mask], (%[base],%[index],4), %[r]"
      : [r] "+&x"(r), [mask] "+&x"(mask)
      : [base] "r"(base), [index] "x"(pinned), "m"(*reinterpret_cast<const float(*)[]>(base)));
  return r;
}
#endif
// The core calls GLSL's built-ins unqualified (min, max, mix, floor, pow, ...): bring glm's
// versions into the namespace the kernel is defined in.
using namespace glm;

// A sink that asks only which samples empty-space skipping left out (the teaching view's
// skipped intervals): `void skip(int from, int to, ivec3 cellLow, ivec3 cellHigh)`. With it the
// march runs as an image render's (no per-sample records, skipping on).
template <class S>
concept SkipSink = requires(S& s) {
  s.skip(0, 0, glm::ivec3(0), glm::ivec3(0));
};

// Sink is a type with `void push(int k, const SampleRecordT& s)`, a SkipSink, or void for no
// records.
// VoxelSource has `template <class C> void corners(ivec3 lo, ivec3 hi, C& out) const` filling
// out.c000..c111 with the densities of the 8 voxels (indices in range), and optionally
// `template <class I, class B> bool cornersBatch(const I& in, B& out) const` doing the same for
// a batch (in.loX[j]..., out.c000[j]...) and returning false where it leaves a batch to the
// kernel, which otherwise loops over corners().
template <class Real, class VoxelSource, class Sink>
class RaycastKernel {
 public:
  using real = Real;
  using vec2 = glm::vec<2, Real>;
  using vec3 = glm::vec<3, Real>;
  using vec4 = glm::vec<4, Real>;
  using ivec3 = glm::ivec3;
  using uint = unsigned int;  // GLSL's uint (the jitter hash wraps around)
  static constexpr bool RECORD_SKIPS = SkipSink<Sink>;
  static constexpr bool RECORD_SAMPLES = !std::is_void_v<Sink> && !RECORD_SKIPS;

  // emptyCells: one empty radius per macro cell (x fastest; MacroCellGrid::emptyRadii), or null
  // when skipping is off. tfAlphas: the
  // table's alphas alone (tfTable[j].w), contiguous so that a batch of them is one gather; null
  // reads them from tfTable.
  RaycastKernel(const VoxelSource& source, const glm::vec4* tfTable, Sink* sink = nullptr,
                const std::uint8_t* emptyCells = nullptr, glm::ivec3 cellDims = glm::ivec3(0),
                const float* tfAlphas = nullptr)
      : source_(source), tfTable_(tfTable), tfAlphas_(tfAlphas), sink_(sink), emptyCells_(emptyCells),
        cellDims_(cellDims) {}

  vec4 tfEntry(int j) const { return vec4(tfTable_[j]); }
  // Four floats in one SIMD register (GCC's and Clang's vector extension: SSE on the baseline
  // copy, the same IEEE operation per lane as the scalar code), for the float march's colour
  // lookups and compositing, where glm's vec4 runs one lane at a time (compositeUnlitBatch).
  using float4 = float __attribute__((vector_size(16)));
  using int4 = int __attribute__((vector_size(16)));  // macroCellStepLanes' cells and masks
  float4 tfEntry4(int j) const {
    float4 v;
    std::memcpy(&v, &tfTable_[j], sizeof v);
    return v;
  }
  int emptyRadius(ivec3 c) const {
    return emptyCells_[std::size_t(c.x) +
                       std::size_t(cellDims_.x) * (std::size_t(c.y) + std::size_t(cellDims_.y) * std::size_t(c.z))];
  }

// The core's read-only struct parameters (IN_REF(T): plain T in GLSL) are const references here:
// by value, GCC copied MarchParams, Segments and the rest onto the stack for every sample.
#define IN_REF(T) const T&
// A helper the march calls several times per batch (batchTrilinear), inlined into each: as a
// call (GCC's choice), its argument and result went through memory in pieces that wider loads
// read back, and the march took 4–15 % more CPU time than before the helper existed with about
// as many instructions (docs/performance.md, issue 15's second pass).
#define VVRT_INLINE VVRT_ALWAYS_INLINE inline
#include "raycast_core.glsl"
#undef VVRT_INLINE
#undef IN_REF

  // Hooks whose signatures use the core's types come after it (their bodies are seen anyway).
  Corners voxelCorners(ivec3 lo, ivec3 hi) const {
    Corners c;
    source_.corners(lo, hi, c);
    return c;
  }

  CornerBatch voxelCornersBatch(const CornerIndices& in) const {
    CornerBatch b;
    bool gathered = false;
    if constexpr (requires { source_.cornersBatch(in, b); }) gathered = source_.cornersBatch(in, b);
    if (!gathered) {
      for (int j = 0; j < VVRT_BATCH; ++j) {
        const Corners c = voxelCorners(ivec3(in.loX[j], in.loY[j], in.loZ[j]), ivec3(in.hiX[j], in.hiY[j], in.hiZ[j]));
        b.c000[j] = c.c000;
        b.c100[j] = c.c100;
        b.c010[j] = c.c010;
        b.c110[j] = c.c110;
        b.c001[j] = c.c001;
        b.c101[j] = c.c101;
        b.c011[j] = c.c011;
        b.c111[j] = c.c111;
      }
    }
    return b;
  }

  // A batch's corners by cell, where the source has that fetch (`bool hasCellBatch() const` and
  // `template <class I, class B> void cellBatch(const I& in, ivec3 n, B& out) const`, in.x[j]..
  // the cells floor(g) before any clamp; out as voxelCornersBatch gives them for the clamped
  // trilinearCell): forced inline, so that the cells and corners stay in the march's registers.
  bool hasCellBatch() const {
    if constexpr (std::is_same_v<Real, float> && requires { source_.hasCellBatch(); }) return source_.hasCellBatch();
    return false;
  }

  VVRT_ALWAYS_INLINE void voxelCellBatch(const CellIndices& in, ivec3 n, CornerBatch& out) const {
    if constexpr (std::is_same_v<Real, float> && requires { source_.cellBatch(in, n, out); }) {
      source_.cellBatch(in, n, out);
    }
  }

  // The table of central differences (sampleGradient), where the source has one: `bool
  // hasDifferences() const` and `template <class I, class B> void differencesBatch(const I& in,
  // B& out) const` filling out.x/y/z.c000[j].. with the entries of the cells
  // (in.x[j], in.y[j], in.z[j]) + {0,1}³ of the widened grid, and out.scale.
  bool hasDifferenceTable() const {
    if constexpr (requires { source_.hasDifferences(); }) return source_.hasDifferences();
    return false;
  }

  // Forced inline into the lit batch's blend (batchGradientsFromDifferences).
  VVRT_ALWAYS_INLINE DifferenceBatch voxelDifferencesBatch(const DifferenceIndices& in) const {
    // Zeroed only where no source fills it: GCC zeroed the 772 bytes with a `rep stos` per lit
    // batch before differencesBatch wrote every one of them (7 % of a lit frame's time).
    DifferenceBatch b;
    if constexpr (requires { source_.differencesBatch(in, b); }) {
      source_.differencesBatch(in, b);
    } else {
      b = DifferenceBatch{};
    }
    return b;
  }

  // One cell's entries: the batch's first sample (the fetch is the batched one's, so a lone
  // sample and a batch read the same words the same way).
  DifferenceCorners voxelDifferences(ivec3 lo) const {
    DifferenceIndices in;
    for (int j = 0; j < VVRT_BATCH; ++j) {
      in.x[j] = lo.x;
      in.y[j] = lo.y;
      in.z[j] = lo.z;
    }
    const DifferenceBatch b = voxelDifferencesBatch(in);
    const auto first = [](const CornerBatch& a) {
      return Corners{a.c000[0], a.c100[0], a.c010[0], a.c110[0], a.c001[0], a.c101[0], a.c011[0], a.c111[0]};
    };
    DifferenceCorners c;
    c.x = first(b.x);
    c.y = first(b.y);
    c.z = first(b.z);
    c.scale = b.scale;
    return c;
  }

  TableAlphas tfAlphaBatch(const TableIndices& in) const {
    TableAlphas a;
#if defined(__AVX2__)
    if constexpr (std::is_same_v<Real, float> && VVRT_BATCH == 8) {
      if (tfAlphas_) {
        const __m256i j0 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(in.j0));
        const __m256i j1 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(in.j1));
        _mm256_storeu_ps(a.a0, gatherFloats(tfAlphas_, j0));
        _mm256_storeu_ps(a.a1, gatherFloats(tfAlphas_, j1));
        return a;
      }
    }
#endif
    for (int j = 0; j < VVRT_BATCH; ++j) {
      a.a0[j] = tfAlphas_ ? real(tfAlphas_[in.j0[j]]) : real(tfTable_[in.j0[j]].w);
      a.a1[j] = tfAlphas_ ? real(tfAlphas_[in.j1[j]]) : real(tfTable_[in.j1[j]].w);
    }
    return a;
  }

  template <class S>
  void recordSample(int k, const S& s) {
    if constexpr (RECORD_SAMPLES) sink_->push(k, s);
  }
  void recordSkip(int from, int to, ivec3 cellLow, ivec3 cellHigh) {
    if constexpr (RECORD_SKIPS) sink_->skip(from, to, cellLow, cellHigh);
  }

 private:
  const VoxelSource& source_;
  const glm::vec4* tfTable_;
  const float* tfAlphas_;
  Sink* sink_;
  const std::uint8_t* emptyCells_;
  glm::ivec3 cellDims_;
};

// A voxel source for kernels that never fetch a voxel (camera rays, parameters).
struct NoVoxels {
  template <class C>
  void corners(glm::ivec3, glm::ivec3, C& c) const {
    c = C{};
  }
};

}  // namespace kernel_detail

using kernel_detail::NoVoxels;
using kernel_detail::RaycastKernel;

// The core's MarchParams in precision Real, for code that builds them without marching (the
// live raycaster's uniforms). Every kernel's MarchParams has these fields.
template <class Real>
using MarchParamsOf = typename RaycastKernel<Real, NoVoxels, void>::MarchParams;

}  // namespace vvrt
