// This machine's ceilings for the tracer (issue 15's roofline): memory bandwidth with a
// STREAM-like triad, on one core and on all of them, and how many trilinear reconstructions per
// second one core can do when the voxels are in cache (a 64³ uint8 volume: 256 KiB, inside L2),
// scalar, with AVX2 gathers (one dword gather per cell row, as the tracer fetched) and with
// scalar 16-bit loads per row into AVX2 lanes (as it fetches now), and
// how many samples per second one core can composite front to back in sample order (the chain
// A ← A + (1 − A)·α that no lanes can shorten: each sample waits for the one before).
// docs/performance.md sets the tracer's samples/s against these. Prints figures; asserts nothing.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <random>
#include <thread>
#include <vector>

#include <benchmark/benchmark.h>

#if defined(__x86_64__) || defined(_M_X64)
#include <immintrin.h>
#define VVRT_ROOFLINE_X86 1
#endif

namespace {

// STREAM's triad a = b + s·c over arrays far larger than the caches (3 × 64 MiB against a 32 MiB
// L3). Bytes counted as STREAM counts them: two reads and one write per element.
constexpr std::size_t kStreamFloats = std::size_t(1) << 24;

void streamTriad(benchmark::State& state) {
  const std::size_t threads = std::size_t(state.threads());
  const std::size_t n = kStreamFloats / threads;  // each thread its share of the arrays
  std::vector<float> a(n, 0.0f), b(n, 1.0f), c(n, 2.0f);
  const float s = 3.0f;
  for (auto _ : state) {
    float* __restrict pa = a.data();
    const float* __restrict pb = b.data();
    const float* __restrict pc = c.data();
    for (std::size_t i = 0; i < n; ++i) pa[i] = pb[i] + s * pc[i];
    benchmark::DoNotOptimize(a.data());
    benchmark::ClobberMemory();
  }
  state.counters["bytes/s"] =
      benchmark::Counter(double(state.iterations()) * double(n) * 3.0 * sizeof(float), benchmark::Counter::kIsRate);
}

// A cached 64³ uint8 volume and random continuous voxel coordinates inside it (the cells of a
// tracer's samples are as scattered as this only across rays; along a ray they are neighbours,
// which the caches only help more).
constexpr int kN = 64;
constexpr int kPoints = 4096;

struct TrilinearFixture {
  std::vector<std::uint8_t> voxels;
  std::vector<float> gx, gy, gz;
  TrilinearFixture() : voxels(std::size_t(kN) * kN * kN + 4), gx(kPoints), gy(kPoints), gz(kPoints) {
    std::mt19937 rng(15);
    for (auto& v : voxels) v = std::uint8_t(rng() & 0xFF);
    std::uniform_real_distribution<float> u(0.0f, float(kN - 1) - 1e-3f);
    for (int i = 0; i < kPoints; ++i) {
      gx[std::size_t(i)] = u(rng);
      gy[std::size_t(i)] = u(rng);
      gz[std::size_t(i)] = u(rng);
    }
  }
};

const TrilinearFixture& fixture() {
  static const TrilinearFixture f;
  return f;
}

inline float lerp(float a, float b, float w) { return a + (b - a) * w; }

// 8 byte fetches, the weights and 7 lerps per point, one point at a time (what the compiler makes
// of it for the build's baseline instruction set).
void trilinearScalar(benchmark::State& state) {
  const TrilinearFixture& f = fixture();
  const std::uint8_t* v = f.voxels.data();
  float sum = 0.0f;
  for (auto _ : state) {
    for (int i = 0; i < kPoints; ++i) {
      const float x = f.gx[std::size_t(i)], y = f.gy[std::size_t(i)], z = f.gz[std::size_t(i)];
      const int x0 = int(x), y0 = int(y), z0 = int(z);
      const float wx = x - float(x0), wy = y - float(y0), wz = z - float(z0);
      const std::uint8_t* p = v + (std::size_t(z0) * kN + std::size_t(y0)) * kN + std::size_t(x0);
      const float c00 = lerp(float(p[0]), float(p[1]), wx);
      const float c10 = lerp(float(p[kN]), float(p[kN + 1]), wx);
      const float c01 = lerp(float(p[kN * kN]), float(p[kN * kN + 1]), wx);
      const float c11 = lerp(float(p[kN * kN + kN]), float(p[kN * kN + kN + 1]), wx);
      sum += lerp(lerp(c00, c10, wy), lerp(c01, c11, wy), wz);
    }
    benchmark::DoNotOptimize(sum);
  }
  state.counters["trilinear/s"] = benchmark::Counter(double(state.iterations()) * kPoints, benchmark::Counter::kIsRate);
}

#if defined(VVRT_ROOFLINE_X86)
// A row of 8 points without a gather: the offsets stored, 8 scalar 16-bit loads, the pairs
// widened from memory into dwords (byte 0 at lo.x, byte 1 at lo.x + 1), as cornersBatch now does.
__attribute__((target("avx2"))) inline __m256i pairsOf(const std::uint8_t* bytes, __m256i offsets) {
  alignas(32) std::int32_t o[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(o), offsets);
  alignas(16) std::uint16_t pairs[8];
  for (int j = 0; j < 8; ++j) std::memcpy(&pairs[j], bytes + o[j], 2);
  return _mm256_cvtepu16_epi32(_mm_load_si128(reinterpret_cast<const __m128i*>(pairs)));
}

// Eight points at a time in AVX2 lanes: offsets, four rows (dword gathers or pairsOf: a cell
// row's two voxels are bytes 0 and 1 of the dword at its start), the blends.
// (Macros, not lambdas: a lambda does not inherit the function's target attribute.)
#define VVRT_LERP8(a, b, w) _mm256_add_ps((a), _mm256_mul_ps(_mm256_sub_ps((b), (a)), (w)))
#define VVRT_ROW8(offset, w, out)                                                                    \
  do {                                                                                               \
    const __m256i g_ = Pairs ? pairsOf(bytes, (offset)) : _mm256_i32gather_epi32(base, (offset), 1); \
    const __m256 lo_ = _mm256_cvtepi32_ps(_mm256_and_si256(g_, mask));                               \
    const __m256 hi_ = _mm256_cvtepi32_ps(_mm256_and_si256(_mm256_srli_epi32(g_, 8), mask));         \
    (out) = VVRT_LERP8(lo_, hi_, (w));                                                               \
  } while (false)

// The same rows read as the tracer reads them now (VoxelsU8::cornersBatch): the offsets stored,
// one scalar 16-bit load per row and point, the pairs widened from memory (Pairs = true); or
// with the dword gathers it read them with before (Pairs = false).
template <bool Pairs>
__attribute__((target("avx2,fma"))) float trilinearAvx2Pass(const TrilinearFixture& f) {
  const int* base = reinterpret_cast<const int*>(f.voxels.data());
  const std::uint8_t* bytes = f.voxels.data();
  const __m256i mask = _mm256_set1_epi32(0xFF);
  const __m256i n = _mm256_set1_epi32(kN), dy = _mm256_set1_epi32(kN), dz = _mm256_set1_epi32(kN * kN);
  __m256 sum = _mm256_setzero_ps();
  for (int i = 0; i < kPoints; i += 8) {
    const __m256 x = _mm256_loadu_ps(&f.gx[std::size_t(i)]);
    const __m256 y = _mm256_loadu_ps(&f.gy[std::size_t(i)]);
    const __m256 z = _mm256_loadu_ps(&f.gz[std::size_t(i)]);
    const __m256 fx = _mm256_floor_ps(x), fy = _mm256_floor_ps(y), fz = _mm256_floor_ps(z);
    const __m256 wx = _mm256_sub_ps(x, fx), wy = _mm256_sub_ps(y, fy), wz = _mm256_sub_ps(z, fz);
    const __m256i zy = _mm256_add_epi32(_mm256_mullo_epi32(_mm256_cvttps_epi32(fz), n), _mm256_cvttps_epi32(fy));
    const __m256i r00 = _mm256_add_epi32(_mm256_mullo_epi32(zy, n), _mm256_cvttps_epi32(fx));
    __m256 c00, c10, c01, c11;
    VVRT_ROW8(r00, wx, c00);
    VVRT_ROW8(_mm256_add_epi32(r00, dy), wx, c10);
    VVRT_ROW8(_mm256_add_epi32(r00, dz), wx, c01);
    VVRT_ROW8(_mm256_add_epi32(r00, _mm256_add_epi32(dy, dz)), wx, c11);
    sum = _mm256_add_ps(sum, VVRT_LERP8(VVRT_LERP8(c00, c10, wy), VVRT_LERP8(c01, c11, wy), wz));
  }
  alignas(32) float lanes[8];
  _mm256_store_ps(lanes, sum);
  return lanes[0] + lanes[1] + lanes[2] + lanes[3] + lanes[4] + lanes[5] + lanes[6] + lanes[7];
}
#undef VVRT_ROW8
#undef VVRT_LERP8

template <bool Pairs>
void trilinearAvx2(benchmark::State& state) {
  if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma")) {
    state.SkipWithError("this CPU has no AVX2");
    return;
  }
  const TrilinearFixture& f = fixture();
  for (auto _ : state) benchmark::DoNotOptimize(trilinearAvx2Pass<Pairs>(f));
  state.counters["trilinear/s"] = benchmark::Counter(double(state.iterations()) * kPoints, benchmark::Counter::kIsRate);
}
#endif

// Front-to-back compositing in sample order, as the tracer's in-order loop does it: C ← C +
// c·((1 − A)·α), A ← A + (1 − A)·α, α and c from arrays (as the batch's lanes leave them). Rays
// of 256 samples (A and C start again at 0), so several rays' chains may overlap in the core as
// neighbouring rays do in the tracer; the alphas are small (the engine scene's TF), so A stays
// below the cutoff.
constexpr int kChainSamples = 256;
constexpr int kChainRays = 64;

struct ChainFixture {
  std::vector<float> alpha, r, g, b;
  ChainFixture() : alpha(kChainSamples), r(kChainSamples), g(kChainSamples), b(kChainSamples) {
    std::mt19937 rng(15);
    std::uniform_real_distribution<float> a(0.0f, 0.03f), c(0.0f, 1.0f);
    for (int i = 0; i < kChainSamples; ++i) {
      alpha[std::size_t(i)] = a(rng);
      r[std::size_t(i)] = c(rng);
      g[std::size_t(i)] = c(rng);
      b[std::size_t(i)] = c(rng);
    }
  }
};

void compositingChain(benchmark::State& state) {
  static const ChainFixture f;
  float sum = 0.0f;
  for (auto _ : state) {
    for (int ray = 0; ray < kChainRays; ++ray) {
      float A = 0.0f, Cr = 0.0f, Cg = 0.0f, Cb = 0.0f;
      for (int k = 0; k < kChainSamples; ++k) {
        const float t = (1.0f - A) * f.alpha[std::size_t(k)];
        Cr = Cr + f.r[std::size_t(k)] * t;
        Cg = Cg + f.g[std::size_t(k)] * t;
        Cb = Cb + f.b[std::size_t(k)] * t;
        A = A + t;
        if (A >= 0.99f) break;  // the cutoff test, as the loop has it (never taken here)
      }
      sum += A + Cr + Cg + Cb;
    }
    benchmark::DoNotOptimize(sum);
  }
  state.counters["samples/s"] =
      benchmark::Counter(double(state.iterations()) * kChainRays * kChainSamples, benchmark::Counter::kIsRate);
}

const int kRegistered = [] {
  const int cores = int(std::max(1u, std::thread::hardware_concurrency()));
  benchmark::RegisterBenchmark("Roofline/stream_triad", streamTriad)->Threads(1)->UseRealTime();
  if (cores > 1) benchmark::RegisterBenchmark("Roofline/stream_triad", streamTriad)->Threads(cores)->UseRealTime();
  benchmark::RegisterBenchmark("Roofline/trilinear_cached/scalar", trilinearScalar);
#if defined(VVRT_ROOFLINE_X86)
  benchmark::RegisterBenchmark("Roofline/trilinear_cached/avx2_gather", trilinearAvx2<false>);
  benchmark::RegisterBenchmark("Roofline/trilinear_cached/avx2_scalar_pairs", trilinearAvx2<true>);
#endif
  benchmark::RegisterBenchmark("Roofline/compositing_chain", compositingChain);
  return 0;
}();

}  // namespace

BENCHMARK_MAIN();
