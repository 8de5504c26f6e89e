// ctest-labels: ui unit
// The ray calculation model (ui/model/ray_calculation.h): its table is `vvrt trace` for the same
// pixel, number for number, for every compositing method; the row where the ray stops and why;
// and the trilinear breakdown of a row, whose 8 weights sum to 1 and whose blend is the row's
// density bit for bit, on uint8, uint16 and float32 volumes, with a model transform and jitter.
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands/cli.h"
#include "model/ray_calculation.h"
#include "support/test_volumes.h"
#include "vvrt/raycast/image.h"
#include "vvrt/raycast/procedural.h"
#include "vvrt/raycast/scene.h"
#include "vvrt/raycast/tracer.h"

namespace vvrt {
namespace {

using nlohmann::json;

// A scene on a small procedural volume, looked at by the default virtual camera (3x3 screen).
Scene smallScene(const std::string& builtin, Compositing method) {
  Scene s;
  s.volume.source = "builtin:" + builtin;
  s.volume.builtinDims = glm::ivec3(20, 18, 16);
  s.transferFunction = TransferFunction({ControlPoint{0.0f, {0, 0, 0, 0}}, ControlPoint{0.3f, {0.2f, 0.4f, 1.0f, 0.05f}},
                                         ControlPoint{0.7f, {1.0f, 0.6f, 0.2f, 0.4f}}, ControlPoint{1.0f, {1, 1, 1, 0.8f}}});
  s.render.compositing = method;
  s.render.stepVoxels = 0.7f;
  s.render.isoValue = 0.45f;
  return s;
}

float f(const json& j) { return j.get<float>(); }
glm::vec3 v3(const json& j) { return {f(j[0]), f(j[1]), f(j[2])}; }

// Runs `vvrt trace` in-process on the scene for one pixel; returns that ray's JSON.
json vvrtTrace(const Scene& scene, glm::ivec2 pixel, const test::ScratchDir& dir) {
  const std::string scenePath = dir.file("scene.json"), out = dir.file("trace.json");
  writeFileAtomic(scenePath, sceneToJson(scene));
  const std::vector<std::string> args = {"trace", "--scene", scenePath, "--pixel",
                                         std::to_string(pixel.x) + "," + std::to_string(pixel.y), "--out", out};
  EXPECT_EQ(cli::run(args), 0);
  std::ifstream in(out);
  const json j = json::parse(in);
  EXPECT_EQ(j["rays"].size(), 1u);
  return j["rays"][0];
}

struct Traced {
  Scene scene;
  Volume volume;
  RayRecord record;
};

Traced traceInProcess(const std::string& scenePath, glm::ivec2 pixel) {
  Traced t;
  t.scene = loadScene(scenePath);
  t.volume = loadSceneVolume(t.scene.volume);
  const Tracer tracer(t.volume, t.scene.transferFunction, t.scene.render, t.scene.model);
  const VirtualScreen& vs = t.scene.virtualScreen;
  t.record = tracer.tracePixel(vs.camera, vs.width, vs.height, pixel.x, pixel.y);
  return t;
}

void expectTableEqualsTrace(const ui::RayCalculation& rc, const json& ray, const RenderSettings& s) {
  const json& samples = ray["samples"];
  ASSERT_EQ(rc.rows.size(), samples.size());
  ASSERT_FALSE(rc.rows.empty());
  EXPECT_EQ(rc.segments, ray["segments"].get<int>());
  EXPECT_EQ(rc.t0, f(ray["t0"]));
  EXPECT_EQ(rc.t1, f(ray["t1"]));
  for (std::size_t k = 0; k < rc.rows.size(); ++k) {
    SCOPED_TRACE("row " + std::to_string(k));
    const ui::RayCalculationRow& row = rc.rows[k];
    const json& j = samples[k];
    EXPECT_EQ(row.index, j["k"].get<int>());
    EXPECT_EQ(row.t, f(j["t"]));
    EXPECT_EQ(row.position, v3(j["position"]));
    EXPECT_EQ(row.voxelCoord, v3(j["voxel"]));
    EXPECT_EQ(row.segmentLength, f(j["length"]));
    EXPECT_EQ(row.density, f(j["density"]));
    EXPECT_EQ(row.tfColor, v3(j["tf"]));
    EXPECT_EQ(row.opacity, f(j["tf"][3]));
    EXPECT_EQ(row.color, v3(j["shaded"]));
    EXPECT_EQ(row.alpha, f(j["alpha"]));
    EXPECT_EQ(row.C, v3(j["C"]));
    EXPECT_EQ(row.O, f(j["A"]));
  }
  // Where it stops.
  const int terminatedAt = ray["terminated_at"].get<int>();
  if (terminatedAt >= 0) EXPECT_EQ(rc.terminationRow, terminatedAt);
  else EXPECT_EQ(rc.terminationRow, int(samples.size()) - 1);
  for (const auto& row : rc.rows) EXPECT_EQ(row.terminates, row.index == rc.terminationRow);
  // The result.
  EXPECT_EQ(rc.C, v3(ray["C"]));
  EXPECT_EQ(rc.O, f(ray["A"]));
  EXPECT_EQ(rc.pixelColor, v3(ray["color"]));
  for (int c = 0; c < 3; ++c) EXPECT_EQ(int(rc.rgb8[std::size_t(c)]), ray["rgb8"][std::size_t(c)].get<int>());
  EXPECT_EQ(rc.formula.method, s.compositing);
}

struct MethodCase {
  Compositing method;
  bool earlyTermination;
  bool lighting;
};

TEST(RayCalculation, TableEqualsVvrtTraceForEveryMethod) {
  const MethodCase cases[] = {{Compositing::Accumulate, false, false}, {Compositing::Accumulate, true, true},
                              {Compositing::Maximum, false, false},    {Compositing::Average, false, false},
                              {Compositing::First, false, true}};
  for (const MethodCase& c : cases) {
    SCOPED_TRACE(std::string(toString(c.method)) + (c.earlyTermination ? " ERT" : "") + (c.lighting ? " lit" : ""));
    test::ScratchDir dir;
    Scene scene = smallScene("shells", c.method);
    scene.render.earlyTermination = c.earlyTermination;
    scene.render.opacityCutoff = 0.3f;  // reached inside the shells: the table must end early
    scene.render.lighting = c.lighting;
    const glm::ivec2 pixel(1, 1);
    const json ray = vvrtTrace(scene, pixel, dir);
    const Traced t = traceInProcess(dir.file("scene.json"), pixel);
    const ui::RayCalculation rc = ui::buildRayCalculation(t.record, t.scene.render, t.volume, t.scene.model, pixel);
    expectTableEqualsTrace(rc, ray, t.scene.render);
    EXPECT_EQ(rc.pixel, pixel);
    if (c.earlyTermination) {
      EXPECT_EQ(rc.end, ui::RayEnd::EarlyTermination);
      EXPECT_LT(int(rc.rows.size()), rc.segments);
      EXPECT_GE(rc.rows.back().O, 0.3f);
      EXPECT_NE(rc.endReason.find("≥ cutoff 0.30"), std::string::npos) << rc.endReason;
    } else if (c.method == Compositing::First) {
      EXPECT_EQ(rc.end, ui::RayEnd::FirstHit);
      const auto& hit = rc.rows[std::size_t(rc.terminationRow)];
      EXPECT_GE(hit.density, 0.45f);
      if (rc.terminationRow > 0) EXPECT_LT(rc.rows[std::size_t(rc.terminationRow - 1)].density, 0.45f);
    } else {
      EXPECT_EQ(rc.end, ui::RayEnd::LeftVolume);
      EXPECT_EQ(int(rc.rows.size()), rc.segments);
    }
  }
}

TEST(RayCalculation, EveryPixelOfTheScreenMatchesTrace) {
  // A whole 4x3 screen, including rays that miss the volume (corners of a wide field of view).
  test::ScratchDir dir;
  Scene scene = smallScene("sphere", Compositing::Accumulate);
  scene.virtualScreen.width = 4;
  scene.virtualScreen.height = 3;
  scene.virtualScreen.camera.fovDegrees = 70.0f;
  const std::string scenePath = dir.file("scene.json"), out = dir.file("all.json");
  writeFileAtomic(scenePath, sceneToJson(scene));
  ASSERT_EQ(cli::run({"trace", "--scene", scenePath, "--out", out}), 0);
  std::ifstream in(out);
  const json all = json::parse(in);
  ASSERT_EQ(all["rays"].size(), 12u);
  int misses = 0;
  for (const json& ray : all["rays"]) {
    const glm::ivec2 pixel(ray["pixel"][0].get<int>(), ray["pixel"][1].get<int>());
    SCOPED_TRACE("pixel " + std::to_string(pixel.x) + "," + std::to_string(pixel.y));
    const Traced t = traceInProcess(scenePath, pixel);
    const ui::RayCalculation rc = ui::buildRayCalculation(t.record, t.scene.render, t.volume, t.scene.model, pixel);
    if (!ray["hit"].get<bool>()) {
      ++misses;
      EXPECT_EQ(rc.end, ui::RayEnd::MissedVolume);
      EXPECT_TRUE(rc.rows.empty());
      EXPECT_EQ(rc.terminationRow, -1);
      EXPECT_EQ(rc.pixelColor, v3(ray["color"]));
      continue;
    }
    expectTableEqualsTrace(rc, ray, t.scene.render);
  }
  EXPECT_GT(misses, 0) << "the wide field of view should have rays that miss the box";
}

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
