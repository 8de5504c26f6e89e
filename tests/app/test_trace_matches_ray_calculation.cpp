// ctest-labels: unit
// `vvrt trace` and the ray calculation panel's model agree number for number: the table the
// panel shows for a pixel is the JSON `vvrt trace` writes for it, for every compositing method,
// and for every pixel of a screen (rays that miss included). An app-level property: it holds
// the command line (app/commands/trace.cpp) to the model (ui/model/ray_calculation.cpp).
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "vvrt/app/commands/cli.h"
#include "vvrt/raycast/image.h"
#include "vvrt/raycast/procedural.h"
#include "vvrt/raycast/scene.h"
#include "vvrt/raycast/tracer.h"
#include "vvrt/tests/support/test_volumes.h"
#include "vvrt/ui/model/ray_calculation.h"

namespace vvrt {
namespace {

using nlohmann::json;

// A scene on a small procedural volume, looked at by the default virtual camera (3x3 screen).
Scene smallScene(const std::string& builtin, Compositing method) {
  Scene s;
  s.volume.source = "builtin:" + builtin;
  s.volume.builtinDims = glm::ivec3(20, 18, 16);
  s.transferFunction =
      TransferFunction({ControlPoint{0.0f, {0, 0, 0, 0}}, ControlPoint{0.3f, {0.2f, 0.4f, 1.0f, 0.05f}},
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
  const std::vector<std::string> args = {
      "trace", "--scene", scenePath, "--pixel", std::to_string(pixel.x) + "," + std::to_string(pixel.y), "--out", out};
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
  const MethodCase cases[] = {{Compositing::Accumulate, false, false},
                              {Compositing::Accumulate, true, true},
                              {Compositing::Maximum, false, false},
                              {Compositing::Average, false, false},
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
      if (rc.terminationRow > 0) {
        EXPECT_LT(rc.rows[std::size_t(rc.terminationRow - 1)].density, 0.45f);
      }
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

}  // namespace
}  // namespace vvrt
