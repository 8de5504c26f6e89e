// The ray calculation view's model: for one pixel of the virtual screen, the current
// compositing method's formula with every symbol explained, the termination rule in words, and
// the table — one row per sample, straight from the tracer's RayRecord (the same records
// `vvrt trace` writes) — with the row where the ray stops and why. For a selected row, the
// trilinear interpolation that produced its density: the 8 voxels, their values and weights.
//
// Owns no rendering and no GL: plain values a panel prints. Does not recompute the compositing;
// every number in the table is the tracer's. The trilinear breakdown reads the voxels around the
// voxel coordinate the tracer recorded and blends them with the core's own reconstruction
// (vvrt/raycast/reconstruction.h), so that its weighted sum is the row's density.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "vvrt/raycast/render_settings.h"
#include "vvrt/raycast/tracer.h"
#include "vvrt/raycast/volume.h"

namespace vvrt::ui {

// One symbol of a formula and what it stands for, e.g. {"α", "alpha", "opacity of this sample
// after opacity correction"}.
struct FormulaSymbol {
  std::string pretty;   // UTF-8, as in the pretty formula ("α")
  std::string plain;    // ASCII, as in the plain formula ("alpha")
  std::string meaning;  // one sentence
};

// The formula of one compositing method (RENDERING.md §5–§7), as text a panel shows.
struct CompositingFormula {
  Compositing method = Compositing::Accumulate;
  std::string name;                      // "Accumulate", "Maximum", "Average", "First hit"
  std::string summary;                   // one sentence: what the method does
  std::vector<std::string> prettyLines;  // UTF-8, one update per line ("C ← C + (1 − O)·α·c")
  std::vector<std::string> plainLines;   // ASCII ("C <- C + (1 - O)*alpha*c")
  std::string pretty;                    // prettyLines joined with "; "
  std::string plain;                     // plainLines joined with "; "
  std::vector<FormulaSymbol> symbols;    // each symbol of the lines above (and the final pixel)
};

// The formula of settings.compositing, with the opacity correction and lighting as set
// (e.g. "α = 1 − (1 − o)^(ℓ/δ)" when correction is on, "α = o" in the per-sample mode).
CompositingFormula compositingFormula(const RenderSettings& settings);

// The termination rule in words with its numbers, e.g. "stops after the first sample with
// O ≥ 0.99 (early ray termination on)" or "runs through the whole volume: early ray termination
// is off". Average and Maximum always use every sample; First stops at the first crossing.
std::string terminationRule(const RenderSettings& settings);

// Why the ray ended where it did.
enum class RayEnd {
  MissedVolume,      // the ray does not meet the volume's box: no samples, the pixel is the background
  NoSamples,         // the ray meets the box but opaque geometry (or the near cut) cuts it before the entry
  ClippedAway,       // the ray meets the box but the clip planes / clip box keep none of it (RENDERING.md §9)
  LeftVolume,        // ran through every sample and left the volume at t1
  EarlyTermination,  // Accumulate with early termination: O reached the cutoff
  FirstHit,          // First: the density crossed the matching value
  SampleCap,         // the ray needed more than RenderSettings::maxSegments samples: the step was
                     // widened to cover the chord with maxSegments samples (it still left the volume)
};
const char* toString(RayEnd end);
// How the recorded ray ended (what buildRayCalculation reports as `end`), for callers that only
// need that (e.g. to fill TutorialState::selectedRayEnd).
RayEnd rayEnd(const RayRecord& record, Compositing method);

// One row of the table: one sample, the numbers exactly as the tracer recorded them.
struct RayCalculationRow {
  int index = 0;             // k, 0-based along the ray
  float t = 0;               // world distance of the sample (segment midpoint) from the camera
  glm::vec3 position{0};     // world position of the sample
  glm::vec3 voxelCoord{0};   // continuous voxel coordinate g (cell-centred, RENDERING.md §2)
  float segmentLength = 0;   // ℓ_k in world units
  float segmentVoxels = 0;   // ℓ_k/δ: the segment's length in voxels (the correction's exponent)
  float density = 0;         // d_k
  glm::vec3 tfColor{0};      // TF(d_k).rgb before lighting
  glm::vec3 color{0};        // c_k: the colour composited (after lighting when it is on)
  float opacity = 0;         // o_k = TF(d_k).a, the opacity of a one-voxel slab
  float alpha = 0;           // α_k: the sample's opacity after opacity correction (Accumulate);
                             // Average/Maximum/First record o_k here (no correction applies)
  glm::vec3 C{0};            // composited colour after this sample (premultiplied)
  float O = 0;               // composited opacity after this sample (the tracer's A)
  bool terminates = false;   // the ray ends at this row (see RayCalculation::end)
  bool contributes = false;  // Accumulate: α_k > 0 (the sample changed C and O)
  bool skipped = false;      // an image render never computes it: empty-space skipping jumps it
};

// The whole view for one pixel.
struct RayCalculation {
  glm::ivec2 pixel{-1, -1};  // the virtual-screen pixel, when known (−1: not given)
  CompositingFormula formula;
  std::string terminationRule;    // terminationRule(settings)
  std::string opacityCorrection;  // how α_k comes from o_k, in words with the numbers
  bool hitVolume = false;
  float t0 = 0, t1 = 0;  // entry and exit distance along the ray (world)
  int segments = 0;      // N (RENDERING.md §4)
  float stepWorld = 0;   // Δ in world units (the widened step when capped)
  float voxelSize = 0;   // δ in world units (model scale included)
  std::vector<RayCalculationRow> rows;
  int terminationRow = -1;  // index into rows of the last sample used, −1 when there are none
  // The rows before the first sample that matters: each adds nothing (density 0, or with
  // Accumulate α = 0, so C and O stay 0); the table folds them into one row. Never reaches the
  // termination row; 0 or at least 2 (a single empty row is shown as it is).
  int leadingEmptyRows = 0;
  RayEnd end = RayEnd::MissedVolume;
  // Empty-space skipping (RayRecord::skipped): the samples an image render of this ray jumps
  // over, in how many intervals, and the line the table shows ("skipped: N samples in M
  // intervals", or why nothing is skipped).
  int skippedSamples = 0;
  int skippedIntervals = 0;
  std::string skippingText;
  std::string endReason;  // a sentence with the numbers: why the ray ended there
  float tHit = 0;         // First: refined hit distance, when end == FirstHit
  glm::vec3 C{0};         // the ray's result (premultiplied colour and opacity)
  float O = 0;
  glm::vec3 background{0};                    // B: settings.background (resultText uses it; a ray cut by opaque
                                              // geometry has that colour behind it instead, pixelColor is the tracer's)
  glm::vec3 pixelColor{0};                    // P = C + (1 − O)·B, unclamped
  std::array<std::uint8_t, 3> rgb8{0, 0, 0};  // P as the PNG stores it
  std::string resultText;                     // "P = C + (1 − O)·B = (…)" with the numbers (UTF-8)
};

// Builds the view from the tracer's record of one ray. `settings` must be the settings the
// record was traced with (the session's RenderSettings), `volume` the traced volume and `model`
// its model transform (for δ). Copies every number from the record.
RayCalculation buildRayCalculation(const RayRecord& record, const RenderSettings& settings, const Volume& volume,
                                   const ModelTransform& model = {}, glm::ivec2 pixel = glm::ivec2(-1));

// One of the 8 voxels around a sample.
struct TrilinearCorner {
  glm::ivec3 voxel{0};  // voxel index (x, y, z), clamped to the grid as the reconstruction clamps it
  float value = 0;      // its density, normalised as the tracer normalises it (uint8: v/255, ...)
  float weight = 0;     // its trilinear weight: product of (1 − f) or f per axis
};

// The trilinear interpolation of one sample (RENDERING.md §2).
struct TrilinearBreakdown {
  int row = -1;             // the row it explains
  glm::vec3 voxelCoord{0};  // g, as the march computed it for this sample
  glm::ivec3 base{0};       // floor(g) (before clamping)
  glm::vec3 fraction{0};    // f = g − floor(g), the weights along x, y, z
  // Corner order: c000, c100, c010, c110, c001, c101, c011, c111 (bit 0 = x, bit 1 = y, bit 2 = z
  // takes the upper neighbour).
  std::array<TrilinearCorner, 8> corners{};
  float weightSum = 0;         // Σ weights (1 up to rounding)
  float weightedSum = 0;       // Σ weight·value (the density up to rounding)
  float reconstructed = 0;     // the core's lerp chain over the same 8 values: bit for bit
                               // what the tracer computes
  float recordedDensity = 0;   // the row's density, from the record
  bool matchesRecord = false;  // |reconstructed − recordedDensity| ≤ 1e−6
  std::string text;            // the sum written out: "d = 0.125·0.2 + … = 0.4137"
};

// The trilinear interpolation of `row` of the record (an index into record.samples), at the
// voxel coordinate the march recorded for it: the core's cell and weights there, the 8 voxels
// from `volume` and the core's blend of them. Throws std::out_of_range for a row that is not in
// the record. `settings` and `model` are those the record was traced with; the record already
// holds what they decide (kept so that callers pass the same arguments as buildRayCalculation).
TrilinearBreakdown trilinearBreakdown(const RayRecord& record, int row, const RenderSettings& settings,
                                      const Volume& volume, const ModelTransform& model = {});

// The density of voxel (x, y, z) exactly as the tracer's voxel fetch computes it (uint8: the
// correctly rounded v/255; uint16: v·(1/65535); int16/float32: the value range map, clamped).
// Indices must be inside the grid.
float tracerVoxelDensity(const Volume& volume, int x, int y, int z);

}  // namespace vvrt::ui
