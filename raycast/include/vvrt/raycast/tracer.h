// The CPU reference tracer (RENDERING.md): per-ray records for the virtual screen, and image
// renders on all cores. All of the math is in raycast_core.glsl; this file sets rays up from a
// camera, picks the voxel fetch for the stored type, and collects results.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <vector>

#include <glm/glm.hpp>

#include "vvrt/raycast/gradient_table.h"
#include "vvrt/raycast/image.h"
#include "vvrt/raycast/macro_cells.h"
#include "vvrt/raycast/render_settings.h"
#include "vvrt/raycast/transfer_function.h"
#include "vvrt/raycast/volume.h"
#include "vvrt/raycast/voxel_bricks.h"

namespace vvrt {

// One sample of a traced ray, in world space (RENDERING.md §4–§6).
struct SampleRecord {
  float t = 0;               // world distance of the segment midpoint from the ray origin
  glm::vec3 position{0};     // world
  glm::vec3 voxelCoord{0};   // continuous voxel coordinate g (cell-centred, §2)
  float segmentLength = 0;   // ℓ_k, world
  float density = 0;         // d_k
  glm::vec4 tfColor{0};      // TF(d_k)
  glm::vec3 shadedColor{0};  // c_k after lighting
  float alpha = 0;           // α_k (opacity-corrected when on)
  glm::vec3 C{0};            // composited colour after this sample (premultiplied)
  float A = 0;               // composited opacity after this sample
};

// Samples [from, to) of a ray that an image render skips as empty space (RENDERING.md's
// skipping: the macro cells cellLow..cellHigh, inclusive and clamped to the grid, hold nothing
// the TF makes visible), and the stretch of the ray they cover: t0 the start of sample from's
// segment, t1 the end of sample to − 1's (world distances from the ray origin).
struct SkippedInterval {
  int from = 0, to = 0;
  glm::ivec3 cellLow{0}, cellHigh{0};
  float t0 = 0, t1 = 0;
};

// A whole ray of the virtual screen: where it enters and leaves, every sample, the end result.
struct RayRecord {
  glm::vec3 origin{0}, direction{0};  // world, direction normalised
  bool hitBox = false;
  bool clipped = false;         // clipping (RENDERING.md §9) shortened or removed the marched interval
  float t0 = 0, t1 = 0;         // the marched interval: entry (after the near cut and clipping) and
                                // exit (after any geometry cut and clipping)
  glm::vec3 entry{0}, exit{0};  // world points at t0, t1
  int segments = 0;
  int terminatedAt = -1;  // sample after which the ray stopped, −1: ran to the end
  bool capped = false;
  bool surfaceHit = false;
  float tHit = 0;
  glm::vec3 C{0};
  float A = 0;
  glm::vec3 pixel{0};  // final pixel P (unclamped)
  // Every sample: records never skip. Which of them an image render of the same ray leaves out
  // is in `skipped` (in ray order), filled when the settings skip (Accumulate with
  // skipEmptySpace); skipping says whether they do.
  std::vector<SampleRecord> samples;
  bool skipping = false;
  std::vector<SkippedInterval> skipped;
  // The samples the skipped intervals hold together.
  int skippedSamples() const;
};

// Result of one ray without records, in the precision it was computed in.
template <class Real>
struct RayValue {
  glm::vec<3, Real> C{0};
  Real A = 0;
  glm::vec<3, Real> pixel{0};
  int segments = 0;
  int samplesTaken = 0;
  bool capped = false;
  bool hitBox = false;
};

// The compiled copies of the march (tracer_march.cpp): one for the build's baseline instruction
// set (plain x86-64: SSE2), one for x86-64-v3 (AVX2 gathers) on x86-64 builds. Both give the
// same bits; the tracer takes the fastest this CPU runs unless VVRT_SIMD=baseline says otherwise.
enum class SimdPath { Baseline, X86_64_V3 };
const char* toString(SimdPath path);
// Whether this build holds that copy and this CPU can run it.
bool simdPathSupported(SimdPath path);
// The path new tracers take: VVRT_SIMD (baseline, x86-64-v3 or auto), read once; auto (or unset)
// picks x86-64-v3 where supported. Throws InputError for another value or an unsupported one.
SimdPath defaultSimdPath();

struct RenderStats {
  double renderMs = 0;
  // The process's CPU time over the same span as renderMs (every thread's: the workers'), ms.
  // On a shared machine it moves less with the load than the wall time does.
  double renderCpuMs = 0;
  std::uint64_t rays = 0;
  std::uint64_t samples = 0;
  std::uint64_t cappedRays = 0;
  int threads = 0;
  std::size_t bytes = 0;  // volume + TF table + image (+ macro cells, gradient table), the memory
                          // this render touched
  double prepareMs = 0;   // building the empty-space structure and the gradient table, when this
                          // render had to
  bool skippedEmptySpace = false;
  SimdPath simdPath = SimdPath::Baseline;  // the copy of the march that ran
};

// Optional per-pixel opaque geometry (hybrid scenes, §4): distance along each pixel's ray in
// world units (+inf: none) and the colour that stands behind the volume there.
struct GeometryLayer {
  const float* distance = nullptr;   // W·H entries
  const glm::vec3* color = nullptr;  // W·H entries
};

struct ImageRenderOptions {
  int threads = 0;  // 0: all cores
  int tileSize = 16;
  // k (1..3): k×k rays per pixel, the pixel their mean P (RENDERING.md §3). A geometry layer
  // stays per pixel: its sub-rays share the pixel's distance and colour.
  int supersample = 1;
  GeometryLayer geometry;
  const std::atomic<bool>* cancel = nullptr;  // stops between tiles
  std::function<void(float)> progress;        // fraction of tiles done (called from workers)
};

// The near cut of RENDERING.md §3 for a ray: it starts no nearer than `distance` along the
// camera's view axis `axis` (unit), t0 ≥ distance/(D·axis). distance 0: no cut.
struct NearCut {
  float distance = 0.0f;
  glm::vec3 axis{0.0f, 0.0f, -1.0f};
};

// Super-sampling's bookkeeping (RENDERING.md §3). A screen traced with k×k rays per pixel holds
// them pixel by pixel: ray [(py·W + px)·k² + j·k + i] passes through (px + (i+0.5)/k, py + (j+0.5)/k).
inline int superSampleCount(int supersample) { return supersample * supersample; }
inline std::size_t superSampleIndex(int width, int px, int py, int supersample, int sub) {
  return (std::size_t(py) * std::size_t(width) + std::size_t(px)) * std::size_t(superSampleCount(supersample)) +
         std::size_t(sub);
}
// The pixel P of a super-sampled pixel: the mean of its k² rays' P, summed in sub-ray order (the
// order the image render sums them in), before any clamping. `first` is its first ray.
glm::vec3 superSampledPixel(const std::vector<RayRecord>& rays, std::size_t first, int supersample);
// The sub-pixel offset of sub-ray index i (or j) within its pixel, from the pixel's corner.
inline float subPixelOffset(int supersample, int i) { return (float(i) + 0.5f) / float(supersample); }

struct MarchPath;
template <class Isa>
const MarchPath& marchPathOf();

class Tracer {
 public:
  // Keeps references to volume; copies the TF table and settings. settings.validate() first.
  Tracer(const Volume& volume, const TransferFunction& tf, const RenderSettings& settings,
         const ModelTransform& model = {});

  // World-space ray through the volume, with every sample recorded.
  RayRecord trace(glm::vec3 origin, glm::vec3 direction, float tGeometry = std::numeric_limits<float>::infinity(),
                  glm::vec3 behind = glm::vec3(-1.0f), NearCut near = {}) const;
  // The same ray without records, in float (the tracer) or double (the precision reference).
  RayValue<float> cast(glm::vec3 origin, glm::vec3 direction, float tGeometry = std::numeric_limits<float>::infinity(),
                       NearCut near = {}) const;
  RayValue<double> castDouble(glm::dvec3 origin, glm::dvec3 direction,
                              double tGeometry = std::numeric_limits<double>::infinity(), NearCut near = {}) const;

  // Records for every pixel of a W×H virtual screen seen from `camera` (rows top to bottom), with
  // the camera's near cut: k² per pixel, pixel by pixel (superSampleIndex), so with k = 1 pixel
  // (px, py)'s ray is [py·W + px].
  std::vector<RayRecord> traceScreen(const Camera& camera, int width, int height, int supersample = 1) const;
  RayRecord tracePixel(const Camera& camera, int width, int height, int px, int py) const;
  // Sub-ray `sub` (0..k²−1, superSampleIndex) of pixel (px, py) under k×k super-sampling.
  RayRecord traceSubPixel(const Camera& camera, int width, int height, int px, int py, int supersample, int sub) const;

  // The image from `camera` (with its near cut), on all cores in tiles. No per-sample records.
  Image render(const Camera& camera, int width, int height, const ImageRenderOptions& options = {},
               RenderStats* stats = nullptr) const;

  // The world ray of pixel (px, py) (§3).
  static void pixelRay(const Camera& camera, int width, int height, int px, int py, glm::vec3& origin,
                       glm::vec3& direction);
  // The world ray of sub-ray `sub` of pixel (px, py) under k×k super-sampling: through
  // (px + (i + 0.5)/k, py + (j + 0.5)/k) with i = sub mod k, j = sub / k (§3). k = 1 is pixelRay.
  static void subPixelRay(const Camera& camera, int width, int height, int px, int py, int supersample, int sub,
                          glm::vec3& origin, glm::vec3& direction);

  // Shares a macro-cell grid built for this volume (the app keeps one per loaded volume);
  // otherwise the first Accumulate image render builds its own.
  void setMacroCells(std::shared_ptr<const MacroCellGrid> cells);

  // Shares a table of central differences built for this volume (GradientTable; the app keeps
  // one per loaded volume); otherwise the first lit march of a uint8 volume builds its own. Lit
  // Accumulate and First marches of a volume that GradientTable::suits take their gradients from
  // it (render, trace and cast alike, so records and images agree); others take the six reads.
  void setGradientTable(std::shared_ptr<const GradientTable> table);
  // Whether this tracer's marches read a gradient table (the settings light, the volume suits).
  bool readsGradientTable() const;

  // Shares a bricked copy of this volume (VoxelBricks; the app keeps one per loaded volume);
  // otherwise the first image render of a uint8 volume on the AVX2 copy of the march builds its
  // own. Only that copy's batched corner fetch reads it (the same bytes as the volume's).
  void setVoxelBricks(std::shared_ptr<const VoxelBricks> bricks);

  const RenderSettings& settings() const { return settings_; }
  const TransferFunction::Table& table() const { return table_; }

  // Runs this tracer's marches on `path` (defaultSimdPath() otherwise); throws InputError when
  // simdPathSupported(path) is false. Lets a test compare the copies in one process.
  void useSimdPath(SimdPath path);
  SimdPath simdPath() const;

 private:
  // The march (tracer.cpp), compiled once per SimdPath. Isa is that copy's tag type
  // (tracer_march.h), so each copy's instantiations are functions of their own.
  template <class Isa>
  friend const MarchPath& marchPathOf();
  template <class Isa, class Real, class Sink, class F>
  decltype(auto) withMarcher(Sink* sink, bool skipEmpty, float nearCut, const VoxelBricks* bricks, F&& f) const;
  template <class Isa, class Real, class Sink>
  auto march(const glm::vec<3, Real>& origin, const glm::vec<3, Real>& direction, Real tGeometry,
             const glm::vec<3, Real>& behind, Sink* sink, const NearCut& near, bool skipEmpty = false) const;
  template <class Isa, class Real>
  RayValue<Real> castIn(const glm::vec<3, Real>& origin, const glm::vec<3, Real>& direction, Real tGeometry,
                        NearCut near) const;
  template <class Isa>
  RayRecord traceIn(glm::vec3 origin, glm::vec3 direction, float tGeometry, glm::vec3 behind, NearCut near) const;
  template <class Isa>
  Image renderIn(const Camera& camera, int width, int height, const ImageRenderOptions& options,
                 RenderStats* stats) const;
  // Builds (once) what empty-space skipping needs; returns false when this render cannot skip.
  bool prepareSkipping(double& prepareMs) const;
  // The gradient table when readsGradientTable() (built once, the time it took in *buildMs, 0
  // when it was there), else null.
  const GradientTable* gradientTable(double* buildMs) const;
  // The bricked copy for image renders (built once, the time it took in *buildMs), or null
  // where the volume does not suit.
  const VoxelBricks* voxelBricks(double* buildMs) const;
  bool hasVoxelBricks() const;  // built or shared already

  const Volume& volume_;
  TransferFunction::Table table_;
  // table_[j].w alone, contiguous: the march gathers a batch of TF alphas from it.
  std::array<float, TransferFunction::kTableSize> tableAlphas_{};
  RenderSettings settings_;
  glm::mat4 model_{1.0f};
  glm::mat4 inverseModel_{1.0f};
  ModelTransform modelTransform_;  // as given (the march's parameters are built from it)
  const MarchPath* path_ = nullptr;
  mutable std::mutex cellsMutex_;
  mutable std::shared_ptr<const MacroCellGrid> cells_;
  // Per macro cell: the empty radius (MacroCellGrid::emptyRadii) for this table; 0 = not empty.
  mutable std::vector<std::uint8_t> emptyFlags_;
  mutable std::mutex gradientsMutex_;
  mutable std::shared_ptr<const GradientTable> gradients_;
  mutable std::mutex bricksMutex_;
  mutable std::shared_ptr<const VoxelBricks> bricks_;
};

}  // namespace vvrt
