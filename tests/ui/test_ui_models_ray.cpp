// ctest-labels: ui unit
// The ray calculation model (ui/model/ray_calculation.h): the row where the ray stops and why
// (that its table is `vvrt trace` number for number is tests/app/test_trace_matches_ray_calculation);
// and the trilinear breakdown of a row, whose 8 weights sum to 1 and whose blend is the row's
// density bit for bit, on uint8, uint16 and float32 volumes, with a model transform and jitter.
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "vvrt/raycast/image.h"
#include "vvrt/raycast/procedural.h"
#include "vvrt/raycast/scene.h"
#include "vvrt/raycast/tracer.h"
#include "vvrt/tests/support/test_volumes.h"
#include "vvrt/ui/model/ray_calculation.h"

namespace vvrt {
namespace {

TEST(RayCalculation, SampleCapIsTheReasonWhenTheRayWasCapped) {
  const Volume volume = makeBuiltinVolume("sphere", glm::ivec3(16));
  RenderSettings s;
  s.maxSegments = 5;
  const Tracer tracer(volume, TransferFunction::preset("sphere"), s);
  const RayRecord rec = tracer.trace(glm::vec3(0, 0, 2), glm::vec3(0, 0, -1));
  ASSERT_TRUE(rec.capped);
  const ui::RayCalculation rc = ui::buildRayCalculation(rec, s, volume);
  EXPECT_EQ(rc.end, ui::RayEnd::SampleCap);
  EXPECT_EQ(rc.rows.size(), 5u);
  EXPECT_EQ(rc.terminationRow, 4);
  EXPECT_TRUE(rc.rows.back().terminates);
  EXPECT_NEAR(rc.stepWorld, (rec.t1 - rec.t0) / 5.0f, 1e-6f);
  EXPECT_NE(rc.endReason.find("more than 5 samples"), std::string::npos) << rc.endReason;
}

// Clipping (RENDERING.md §9): a ray the clip plane keeps nothing of is "clipped away", not
// "geometry in front"; a ray it shortens leaves the clipped region at the cut's t1.
TEST(RayCalculation, ClippedRaysSayTheClipCutThem) {
  const Volume volume = makeBuiltinVolume("sphere", glm::ivec3(16));
  RenderSettings s;
  s.clipPlanes = {ClipPlane{glm::vec3(0, 0, 1), 0.1f}};  // keeps z <= 0.1
  const Tracer tracer(volume, TransferFunction::preset("sphere"), s);
  const RayRecord shortened = tracer.trace(glm::vec3(0, 0, 2), glm::vec3(0, 0, -1));
  ASSERT_TRUE(shortened.clipped);
  const ui::RayCalculation cut = ui::buildRayCalculation(shortened, s, volume);
  EXPECT_EQ(cut.end, ui::RayEnd::LeftVolume);
  EXPECT_NEAR(cut.t0, 1.9f, 1e-5f);
  EXPECT_NE(cut.endReason.find("leaves the clipped region"), std::string::npos) << cut.endReason;
  // Along the plane, on its far side: nothing kept.
  const RayRecord away = tracer.trace(glm::vec3(-2, 0, 0.3f), glm::vec3(1, 0, 0));
  ASSERT_TRUE(away.hitBox);
  EXPECT_TRUE(away.samples.empty());
  const ui::RayCalculation none = ui::buildRayCalculation(away, s, volume);
  EXPECT_EQ(none.end, ui::RayEnd::ClippedAway);
  EXPECT_NE(none.endReason.find("clip"), std::string::npos) << none.endReason;
}

// Empty-space skipping in the table: the line "skipped: N samples in M intervals" with the
// record's numbers, the skipped rows flagged (and only those), and why nothing is skipped when
// skipping is off or the method is not Accumulate.
TEST(RayCalculation, TheTableSaysWhatSkippingJumpsOver) {
  const Volume volume = makeBuiltinVolume("shells", glm::ivec3(32));
  // Nothing shows below density 0.2: the space around and between the shells is empty.
  const TransferFunction tf({ControlPoint{0.0f, {0, 0, 0, 0}}, ControlPoint{0.2f, {0, 0, 0, 0}},
                             ControlPoint{0.3f, {0.9f, 0.3f, 0.2f, 0.2f}}, ControlPoint{1.0f, {1, 1, 1, 0.8f}}});
  RenderSettings s;
  s.stepVoxels = 0.5f;
  const Tracer tracer(volume, tf, s);
  // Off the centre: the ray crosses the outer shell only, with empty space before and after it.
  const RayRecord rec = tracer.trace(glm::vec3(0.3f, 0.25f, 2), glm::vec3(0, 0, -1));
  ASSERT_TRUE(rec.skipping);
  ASSERT_GE(rec.skipped.size(), 1u);
  const ui::RayCalculation rc = ui::buildRayCalculation(rec, s, volume);
  EXPECT_EQ(rc.skippedIntervals, int(rec.skipped.size()));
  EXPECT_EQ(rc.skippedSamples, rec.skippedSamples());
  EXPECT_GT(rc.skippedSamples, 0);
  const auto counted = [](std::size_t n, const std::string& noun) {
    return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
  };
  const std::string line = "skipped: " + counted(std::size_t(rec.skippedSamples()), "sample") + " in " +
                           counted(rec.skipped.size(), "interval");
  EXPECT_EQ(rc.skippingText.rfind(line, 0), 0u) << rc.skippingText;
  int flagged = 0;
  for (const ui::RayCalculationRow& row : rc.rows) {
    if (!row.skipped) continue;
    ++flagged;
    EXPECT_EQ(row.opacity, 0.0f) << "row " << row.index;
    EXPECT_FALSE(row.contributes);
  }
  EXPECT_EQ(flagged, rc.skippedSamples);

  RenderSettings off = s;
  off.skipEmptySpace = false;
  const ui::RayCalculation none = ui::buildRayCalculation(
      Tracer(volume, tf, off).trace(glm::vec3(0.3f, 0.25f, 2), glm::vec3(0, 0, -1)), off, volume);
  EXPECT_EQ(none.skippedSamples, 0);
  EXPECT_NE(none.skippingText.find("off"), std::string::npos) << none.skippingText;
  RenderSettings maximum = s;
  maximum.compositing = Compositing::Maximum;
  const ui::RayCalculation mip = ui::buildRayCalculation(
      Tracer(volume, tf, maximum).trace(glm::vec3(0.3f, 0.25f, 2), glm::vec3(0, 0, -1)), maximum, volume);
  EXPECT_NE(mip.skippingText.find("Accumulate only"), std::string::npos) << mip.skippingText;
}

TEST(RayCalculation, FirstWithoutCrossingLeavesTheVolume) {
  const Volume volume = makeBuiltinVolume("sphere", glm::ivec3(16));
  RenderSettings s;
  s.compositing = Compositing::First;
  s.isoValue = 0.5f;
  const Tracer tracer(volume, TransferFunction::preset("sphere"), s);
  // Through a corner of the box, outside the sphere (radius 0.4 of the box).
  const RayRecord rec = tracer.trace(glm::vec3(0.45f, 0.45f, 2), glm::vec3(0, 0, -1));
  ASSERT_TRUE(rec.hitBox);
  const ui::RayCalculation rc = ui::buildRayCalculation(rec, s, volume);
  EXPECT_EQ(rc.end, ui::RayEnd::LeftVolume);
  EXPECT_EQ(rc.O, 0.0f);
  EXPECT_NE(rc.endReason.find("no sample reached v = 0.500"), std::string::npos) << rc.endReason;
}

TEST(RayCalculation, FormulaAndTerminationRuleFollowTheSettings) {
  RenderSettings s;
  s.earlyTermination = true;
  s.opacityCutoff = 0.99f;
  const ui::CompositingFormula acc = ui::compositingFormula(s);
  EXPECT_NE(acc.pretty.find("C ← C + (1 − O)·α·c"), std::string::npos) << acc.pretty;
  EXPECT_NE(acc.pretty.find("O ← O + (1 − O)·α"), std::string::npos) << acc.pretty;
  EXPECT_NE(acc.pretty.find("α = 1 − (1 − o)^(ℓ/δ)"), std::string::npos) << acc.pretty;
  EXPECT_NE(acc.plain.find("C <- C + (1 - O)*alpha*c"), std::string::npos) << acc.plain;
  EXPECT_EQ(acc.prettyLines.size(), acc.plainLines.size());
  EXPECT_NE(ui::terminationRule(s).find("O ≥ 0.99 (early ray termination on)"), std::string::npos);
  // Every symbol in the formula is explained.
  for (const char* symbol : {"c", "o", "α", "ℓ", "δ", "C", "O", "B", "P"}) {
    bool found = false;
    for (const auto& sym : acc.symbols) found = found || sym.pretty == symbol;
    EXPECT_TRUE(found) << symbol;
  }
  s.opacityCorrection = false;
  EXPECT_NE(ui::compositingFormula(s).pretty.find("α = o"), std::string::npos);
  s.earlyTermination = false;
  EXPECT_NE(ui::terminationRule(s).find("early ray termination off"), std::string::npos);

  s.compositing = Compositing::Maximum;
  EXPECT_NE(ui::compositingFormula(s).pretty.find("d_max ← max(d_max, d)"), std::string::npos);
  s.compositing = Compositing::Average;
  EXPECT_NE(ui::compositingFormula(s).plain.find("/ N"), std::string::npos);
  s.compositing = Compositing::First;
  s.isoValue = 0.25f;
  EXPECT_NE(ui::compositingFormula(s).pretty.find("d_(k−1) < v ≤ d_k"), std::string::npos);
  EXPECT_NE(ui::terminationRule(s).find("v = 0.250"), std::string::npos) << ui::terminationRule(s);
}

// The breakdown of every row: weights sum to 1, the weighted sum is the density, the core's
// blend reproduces the tracer's density exactly, and the voxels are the neighbours of g.
void expectBreakdownsReproduce(const Volume& volume, const RenderSettings& s, const ModelTransform& model,
                               glm::vec3 origin, glm::vec3 direction) {
  const Tracer tracer(volume, TransferFunction::preset("grey"), s, model);
  const RayRecord rec = tracer.trace(origin, direction);
  ASSERT_GT(rec.samples.size(), 3u);
  int nonTrivial = 0;
  for (int k = 0; k < int(rec.samples.size()); ++k) {
    SCOPED_TRACE("row " + std::to_string(k));
    const ui::TrilinearBreakdown b = ui::trilinearBreakdown(rec, k, s, volume, model);
    EXPECT_NEAR(b.weightSum, 1.0f, 1e-6f);
    EXPECT_NEAR(b.weightedSum, rec.samples[std::size_t(k)].density, 2e-6f);
    EXPECT_EQ(b.reconstructed, rec.samples[std::size_t(k)].density);
    EXPECT_TRUE(b.matchesRecord);
    EXPECT_NEAR(glm::length(b.voxelCoord - rec.samples[std::size_t(k)].voxelCoord), 0.0f, 1e-3f);
    float valueSum = 0;
    for (int i = 0; i < 8; ++i) {
      const ui::TrilinearCorner& c = b.corners[std::size_t(i)];
      for (int a = 0; a < 3; ++a) {
        EXPECT_GE(c.voxel[a], 0);
        EXPECT_LT(c.voxel[a], volume.dims()[a]);
        // Bit a of the corner index picks the upper neighbour along axis a (clamped at the edge).
        const int want = std::clamp(b.base[a] + ((i >> a) & 1), 0, volume.dims()[a] - 1);
        EXPECT_EQ(c.voxel[a], want);
      }
      EXPECT_EQ(c.value, ui::tracerVoxelDensity(volume, c.voxel.x, c.voxel.y, c.voxel.z));
      EXPECT_GE(c.weight, 0.0f);
      valueSum += c.value;
    }
    if (valueSum > 0.0f) ++nonTrivial;
  }
  EXPECT_GT(nonTrivial, 2) << "the ray should cross voxels with density";
  EXPECT_THROW(ui::trilinearBreakdown(rec, int(rec.samples.size()), s, volume, model), std::out_of_range);
  EXPECT_THROW(ui::trilinearBreakdown(rec, -1, s, volume, model), std::out_of_range);
}

TEST(TrilinearBreakdown, ReproducesTheDensityOnEveryStoredType) {
  RenderSettings s;
  s.stepVoxels = 0.61f;
  const glm::vec3 origin(0.13f, 0.21f, 1.7f), dir = glm::normalize(glm::vec3(-0.1f, -0.15f, -1.0f));
  {
    SCOPED_TRACE("uint8 shells");
    expectBreakdownsReproduce(makeBuiltinVolume("shells", glm::ivec3(17, 19, 13)), s, {}, origin, dir);
  }
  {
    SCOPED_TRACE("uint16 head phantom");
    expectBreakdownsReproduce(makeBuiltinVolume("head-phantom", glm::ivec3(24)), s, {}, origin, dir);
  }
  {
    SCOPED_TRACE("float32 Marschner-Lobb");
    expectBreakdownsReproduce(makeBuiltinVolume("marschner-lobb", glm::ivec3(21)), s, {}, origin, dir);
  }
  {
    SCOPED_TRACE("uint8 noise, anisotropic spacing");
    expectBreakdownsReproduce(test::noiseVolume(glm::ivec3(9, 11, 7), 7u, glm::vec3(1.0f, 0.8f, 1.6f)), s, {}, origin,
                              dir);
  }
}

TEST(TrilinearBreakdown, FollowsModelTransformJitterAndTheCap) {
  const Volume volume = makeBuiltinVolume("shells", glm::ivec3(16));
  ModelTransform model;
  model.translation = glm::vec3(0.1f, -0.05f, 0.2f);
  model.rotationDegrees = glm::vec3(20.0f, -35.0f, 10.0f);
  model.scale = 1.3f;
  RenderSettings s;
  s.stepVoxels = 0.83f;
  s.jitter = true;
  const glm::vec3 origin(0.3f, 0.4f, 2.5f);
  const glm::vec3 dir = glm::normalize(model.translation - origin + glm::vec3(0.05f, 0.02f, 0.0f));
  {
    SCOPED_TRACE("model + jitter");
    expectBreakdownsReproduce(volume, s, model, origin, dir);
  }
  {
    SCOPED_TRACE("capped");
    s.maxSegments = 7;
    expectBreakdownsReproduce(volume, s, model, origin, dir);
  }
}

TEST(TrilinearBreakdown, WeightsAreThoseOfTheFractionalPosition) {
  // A ray along x through a known voxel row: the fractions are g − floor(g) and the weights their
  // products; an interpolation between two voxel values 0 and 1 gives the fraction along x back.
  const Volume volume = test::fieldVolume(glm::ivec3(8, 8, 8), [](int x, int, int) { return x >= 4 ? 1.0f : 0.0f; });
  RenderSettings s;
  s.stepVoxels = 0.37f;
  const Tracer tracer(volume, TransferFunction::preset("grey"), s);
  const glm::vec3 origin(-2.0f, 0.03f, -0.02f);
  const RayRecord rec = tracer.trace(origin, glm::vec3(1, 0, 0));
  ASSERT_FALSE(rec.samples.empty());
  int between = 0;
  for (int k = 0; k < int(rec.samples.size()); ++k) {
    const ui::TrilinearBreakdown b = ui::trilinearBreakdown(rec, k, s, volume);
    const glm::vec3 fr = b.fraction;
    EXPECT_NEAR(b.corners[0].weight, (1 - fr.x) * (1 - fr.y) * (1 - fr.z), 1e-6f);
    EXPECT_NEAR(b.corners[7].weight, fr.x * fr.y * fr.z, 1e-6f);
    if (b.base.x == 3) {
      ++between;
      EXPECT_NEAR(b.reconstructed, fr.x, 1e-6f);
    }
  }
  EXPECT_GT(between, 0);
}

}  // namespace
}  // namespace vvrt
