// ctest-labels: unit
// The teaching scene of a super-sampled virtual screen (k² rays per pixel, drawn grouped by
// pixel; the screen quad the mean of its rays), the session's re-trace when k changes, the voxel
// grid along a ray (engine/scene/voxel_grid.h) against a brute-force walk, and the window's key
// and pointer tables the help lists. CPU only.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>
#include <vector>

#include "vvrt/engine/desktop/desktop_keys.h"
#include "vvrt/engine/scene/teaching_scene.h"
#include "vvrt/engine/scene/voxel_grid.h"
#include "vvrt/engine/session/teaching_session.h"
#include "vvrt/raycast/procedural.h"
#include "vvrt/raycast/scene.h"
#include "vvrt/raycast/tracer.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

namespace vvrt::engine {
namespace {

Scene sceneWith(int k) {
  Scene s;
  s.transferFunction = TransferFunction::preset("bucky");
  s.render.stepVoxels = 2.0f;
  s.virtualScreen.width = 4;
  s.virtualScreen.height = 3;
  s.virtualScreen.supersample = k;
  return s;
}

std::shared_ptr<const Volume> sphere() {
  return std::make_shared<const Volume>(makeBuiltinVolume("sphere", glm::ivec3(24)));
}

TEST(SupersampleScene, TheSessionTracesKSquaredRaysPerPixelAndRetracesWhenKChanges) {
  TeachingSession session(sceneWith(1), sphere());
  EXPECT_EQ(session.records().size(), 12u);
  const std::uint64_t traces = session.traceCount();
  VirtualScreen vs = session.scene().virtualScreen;
  vs.supersample = 3;
  session.setVirtualScreen(vs);
  EXPECT_EQ(session.records().size(), 12u * 9u);
  EXPECT_EQ(session.traceCount(), traces + 1);
  session.setVirtualScreen(vs);  // the same: no re-trace
  (void)session.records();
  EXPECT_EQ(session.traceCount(), traces + 1);
  // Pixel (2, 1)'s rays are together, in sub-ray order, and are the tracer's sub-rays.
  const Tracer& tracer = session.tracer();
  for (int sub = 0; sub < 9; ++sub) {
    const RayRecord& r = session.records()[superSampleIndex(4, 2, 1, 3, sub)];
    const RayRecord expected = tracer.traceSubPixel(vs.camera, 4, 3, 2, 1, 3, sub);
    EXPECT_EQ(r.direction, expected.direction) << sub;
    EXPECT_EQ(r.pixel, expected.pixel) << sub;
  }
}

TEST(SupersampleScene, RaysAreDrawnGroupedByPixelAndTheQuadIsTheirMean) {
  TeachingSession one(sceneWith(1), sphere()), two(sceneWith(2), sphere());
  TeachingSceneOptions options;
  options.showGrid = options.showVirtualCamera = options.showBoxEdges = false;
  options.maxGhostRays = 0;
  const TeachingSceneInput in1{one.scene(), one.volume().worldExtent(), one.records()};
  const TeachingSceneInput in2{two.scene(), two.volume().worldExtent(), two.records()};
  const GeometryList g1 = buildTeachingScene(in1, options), g2 = buildTeachingScene(in2, options);
  ASSERT_EQ(g1.quads.size(), 12u);
  ASSERT_EQ(g2.quads.size(), 12u);                          // one quad per pixel, not per ray
  EXPECT_GT(g2.cylinders.size(), 3 * g1.cylinders.size());  // four rays per pixel
  for (int py = 0; py < 3; ++py) {
    for (int px = 0; px < 4; ++px) {
      const std::size_t q = std::size_t(py * 4 + px);
      const glm::vec3 mean = superSampledPixel(two.records(), superSampleIndex(4, px, py, 2, 0), 2);
      EXPECT_LT(glm::length(glm::vec3(g2.quads[q].colour) - glm::clamp(mean, 0.0f, 1.0f)), 1e-6f);
    }
  }
  // A selected pixel: its four rays only, the samples on the one the table shows, and its 2×2
  // sub-pixels outlined after its own outline.
  options.selectedPixel = glm::ivec2(1, 1);
  options.selectedSubRay = 3;
  std::size_t visible = 0;
  for (std::size_t i = 0; i < two.records().size(); ++i) {
    const bool shown = rayVisible(in2, options, i);
    visible += shown ? 1 : 0;
    EXPECT_EQ(shown, pixelOfRay(in2, i) == 5u) << i;
  }
  EXPECT_EQ(visible, 4u);
  const GeometryList sel = buildTeachingScene(in2, options);
  std::size_t opaqueSamples = 0;
  for (const RayRecord& r : std::vector<RayRecord>{two.records()[superSampleIndex(4, 1, 1, 2, 3)]})
    for (const SampleRecord& s : r.samples) opaqueSamples += s.tfColor.w > 0.0f ? 1 : 0;
  EXPECT_EQ(sel.spheres.size(), opaqueSamples);
  EXPECT_EQ(sel.boxEdges.size(), 1u + 4u);
}

TEST(VoxelGrid, WithTheGridShownTheSelectedRayAndItsSamplesAreSmallerThanAVoxel) {
  TeachingSession session(sceneWith(1), sphere());
  const TeachingSceneInput in{session.scene(), session.volume().worldExtent(), session.records()};
  TeachingSceneOptions options;
  options.selectedPixel = glm::ivec2(1, 1);
  const float voxel = 1.0f / 24.0f;
  options.selectedSampleRadius = 0.3f * voxel;
  const GeometryList g = buildTeachingScene(in, options);
  ASSERT_FALSE(g.cylinders.empty());
  for (const CylinderInstance& c : g.cylinders) {
    if (c.radius > 0.017f) continue;  // the virtual camera's lens
    EXPECT_LE(c.radius, 0.25f * options.selectedSampleRadius + 1e-7f);
  }
  std::size_t samples = 0;
  for (const SphereInstance& s : g.spheres) {
    EXPECT_FLOAT_EQ(s.radius, options.selectedSampleRadius *
                                  (s.colour == options.emptySampleColour ? options.emptySampleScale : 1.0f));
    ++samples;
  }
  EXPECT_GT(samples, 3u);
}

TEST(VoxelGrid, CellsAlongASegmentAreTheCellsItCrossesInOrder) {
  const glm::ivec3 dims(9, 7, 11);
  const glm::vec3 extent(0.9f, 0.7f, 1.1f);
  ModelTransform model;
  model.rotationDegrees = glm::vec3(20, -35, 10);
  model.translation = glm::vec3(0.1f, -0.2f, 0.05f);
  model.scale = 1.3f;
  const glm::mat4 m = model.matrix();
  const glm::vec3 a = voxelCentreWorld(glm::vec3(0.3f, 0.8f, 0.2f), dims, extent, m);
  const glm::vec3 b = voxelCentreWorld(glm::vec3(7.6f, 5.1f, 9.7f), dims, extent, m);
  bool truncated = true;
  const std::vector<glm::ivec3> cells = cellsAlongSegment(a, b, dims, extent, m, 1000, &truncated);
  EXPECT_FALSE(truncated);
  // Brute force: the cell under each of many points along the segment (g-space is affine in the
  // world point), in order, without repeats.
  std::vector<glm::ivec3> walked;
  const glm::vec3 ga(0.3f, 0.8f, 0.2f), gb(7.6f, 5.1f, 9.7f);
  for (int i = 0; i <= 20000; ++i) {
    const glm::ivec3 c(glm::floor(glm::mix(ga, gb, float(i) / 20000.0f)));
    if (walked.empty() || walked.back() != c) walked.push_back(c);
  }
  std::set<std::tuple<int, int, int>> fromWalk, fromDda;
  for (const glm::ivec3& c : walked) fromWalk.insert({c.x, c.y, c.z});
  for (const glm::ivec3& c : cells) fromDda.insert({c.x, c.y, c.z});
  EXPECT_EQ(fromDda.size(), cells.size()) << "a cell listed twice";
  // The fine walk can step over a corner the segment only grazes; every cell it finds is listed.
  for (const auto& c : fromWalk)
    EXPECT_TRUE(fromDda.count(c)) << std::get<0>(c) << "," << std::get<1>(c) << "," << std::get<2>(c);
  EXPECT_LE(fromDda.size(), fromWalk.size() + 4);
  for (std::size_t i = 1; i < cells.size(); ++i) {
    const glm::ivec3 step = glm::abs(cells[i] - cells[i - 1]);
    EXPECT_EQ(step.x + step.y + step.z, 1) << "cells " << i - 1 << " and " << i << " are not face neighbours";
  }
  const std::vector<glm::ivec3> few = cellsAlongSegment(a, b, dims, extent, m, 5, &truncated);
  EXPECT_EQ(few.size(), 5u);
  EXPECT_TRUE(truncated);
}

TEST(VoxelGrid, EverySampleOfATracedRayLiesInADrawnCellBetweenItsVoxelCentres) {
  TeachingSession session(sceneWith(1), sphere());
  const RayRecord& ray = session.records()[superSampleIndex(4, 1, 1, 1, 0)];
  ASSERT_TRUE(ray.hitBox);
  GeometryList out;
  const glm::ivec3 dims = session.volume().dims();
  const int cells =
      addVoxelGrid(ray, dims, session.volume().worldExtent(), session.scene().model.matrix(), VoxelGridOptions{}, out);
  EXPECT_GT(cells, 0);
  EXPECT_EQ(out.boxEdges.size(), std::size_t(cells));
  EXPECT_GE(out.spheres.size(), std::size_t(cells));  // their voxel centres, each once
  const std::vector<glm::ivec3> listed = cellsAlongSegment(ray.entry, ray.exit, dims, session.volume().worldExtent(),
                                                           session.scene().model.matrix(), 4096);
  int inside = 0;
  for (const SampleRecord& s : ray.samples) {
    const glm::ivec3 c(glm::floor(s.voxelCoord));
    if (glm::any(glm::lessThan(c, glm::ivec3(0))) || glm::any(glm::greaterThan(c, dims - 2))) continue;  // the rim
    EXPECT_NE(std::find(listed.begin(), listed.end(), c), listed.end()) << "sample at t " << s.t;
    ++inside;
  }
  EXPECT_GT(inside, 3);
  // A ray that misses draws nothing.
  RayRecord miss;
  EXPECT_EQ(addVoxelGrid(miss, dims, session.volume().worldExtent(), glm::mat4(1.0f), VoxelGridOptions{}, out), 0);
}

TEST(HelpTables, TheKeyTableHasHelpAndHomeAndThePointerTableTheMouse) {
  bool f1 = false, home = false;
  for (const KeyBinding& b : desktopKeyTable()) {
    EXPECT_NE(std::string(b.label), "");
    EXPECT_NE(std::string(b.action), "");
    f1 = f1 || b.key == GLFW_KEY_F1;
    home = home || b.key == GLFW_KEY_HOME;
  }
  EXPECT_TRUE(f1);
  EXPECT_TRUE(home);
  EXPECT_GE(desktopPointerTable().size(), 4u);
}

}  // namespace
}  // namespace vvrt::engine
