// ctest-labels: unit
// The core's steps called on their own (raycast_core.glsl through RaycastKernel), and the two
// raycast types that feed it: the camera frame (RENDERING.md §3) and the march parameters built
// from the settings (§1, §4–§7). The near cut of §3 is a parameter no render sets yet, so it is
// checked here: a ray starts at max(t_near, n/(D·F), 0).
#include <gtest/gtest.h>

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "vvrt/raycast/camera_frame.h"
#include "vvrt/raycast/march_params.h"
#include "vvrt/raycast/raycast_kernel.h"
#include "vvrt/raycast/tracer.h"

namespace vvrt {
namespace {

using Core = RaycastKernel<double, NoVoxels, void>;

TEST(CameraFrame, BasisIsOrthonormalAndTheCentrePixelLooksForward) {
  Camera c;
  c.eye = glm::vec3(1.6f, 1.1f, 1.9f);
  c.target = glm::vec3(0.1f, -0.2f, 0.05f);
  c.up = glm::vec3(0.0f, 0.0f, 1.0f);
  c.fovDegrees = 40.0f;
  const CameraFrame f(c);
  EXPECT_NEAR(glm::length(f.F), 1.0f, 1e-6f);
  EXPECT_NEAR(glm::length(f.R), 1.0f, 1e-6f);
  EXPECT_NEAR(glm::length(f.U), 1.0f, 1e-6f);
  EXPECT_NEAR(glm::dot(f.F, f.R), 0.0f, 1e-6f);
  EXPECT_NEAR(glm::dot(f.F, f.U), 0.0f, 1e-6f);
  EXPECT_NEAR(glm::dot(glm::cross(f.R, f.U), -f.F), 1.0f, 1e-6f);  // (R, U, −F) right-handed
  EXPECT_NEAR(f.tanHalfFov, std::tan(glm::radians(20.0)), 1e-6);
  // An odd image has a pixel whose centre is on the axis; the top row looks up, the left column left.
  EXPECT_LT(glm::length(f.pixelDirection(5, 3, 11, 7) - f.F), 1e-6f);
  EXPECT_GT(glm::dot(f.pixelDirection(5, 0, 11, 7), f.U), 0.0f);
  EXPECT_LT(glm::dot(f.pixelDirection(0, 3, 11, 7), f.R), 0.0f);
  // The corner pixel's centre sits at the §3 tangents.
  const glm::vec3 d = f.pixelDirection(0, 0, 11, 7);
  const double x = (2.0 * 0.5 / 11 - 1) * std::tan(glm::radians(20.0)) * 11 / 7;
  const double y = (1 - 2.0 * 0.5 / 7) * std::tan(glm::radians(20.0));
  EXPECT_NEAR(glm::dot(d, f.R) / glm::dot(d, f.F), x, 1e-5);
  EXPECT_NEAR(glm::dot(d, f.U) / glm::dot(d, f.F), y, 1e-5);
  // The tracer's pixel ray is this one.
  glm::vec3 origin, direction;
  Tracer::pixelRay(c, 11, 7, 2, 4, origin, direction);
  EXPECT_EQ(origin, c.eye);
  EXPECT_EQ(direction, f.pixelDirection(2, 4, 11, 7));
}

TEST(MarchParams, StepsScaleWithTheModelAndSkippingIsForAccumulateOnly) {
  VolumeShape shape{glm::ivec3(64, 32, 16), glm::vec3(1.0f, 0.5f, 0.25f), 1.0f / 64.0f};
  RenderSettings s;
  s.stepVoxels = 0.5f;
  s.pointLight = glm::vec3(2.0f, 0.0f, 0.0f);
  ModelTransform model;
  model.scale = 2.0f;
  model.translation = glm::vec3(1.0f, 0.0f, 0.0f);
  const MacroCellGrid* noCells = nullptr;
  const auto P = marchParams<Core::MarchParams>(s, shape, model, noCells);
  EXPECT_DOUBLE_EQ(P.dt0, 2.0 / 64.0);
  EXPECT_DOUBLE_EQ(P.dt, 0.5 * 2.0 / 64.0);
  EXPECT_EQ(P.boxMax, glm::dvec3(0.5, 0.25, 0.125));
  EXPECT_EQ(P.boxMin, -P.boxMax);
  EXPECT_EQ(P.dims, shape.dims);
  // The light at world (2,0,0) is at (2 − 1)/2 = 0.5 along x in box space.
  EXPECT_TRUE(P.pointLight);
  EXPECT_NEAR(P.lightPosition.x, 0.5, 1e-6);
  EXPECT_EQ(P.nearCut, 0.0);
  EXPECT_FALSE(P.skipEmpty);  // no cells to skip with

  Volume v(glm::ivec3(8), DType::UInt8);
  const MacroCellGrid cells(v);
  EXPECT_TRUE(marchParams<Core::MarchParams>(s, VolumeShape::of(v), model, &cells).skipEmpty);
  EXPECT_EQ(marchParams<Core::MarchParams>(s, VolumeShape::of(v), model, &cells).cellDims, cells.cellDims());
  s.compositing = Compositing::Maximum;
  EXPECT_FALSE(marchParams<Core::MarchParams>(s, VolumeShape::of(v), model, &cells).skipEmpty);
}

TEST(CoreSteps, TheNearCutStartsTheRayAtNOverTheCosine) {
  NoVoxels none;
  Core core(none, nullptr);
  RenderSettings s;
  const auto base = marchParams<Core::MarchParams>(s, VolumeShape{glm::ivec3(8), glm::vec3(1.0f), 0.125f}, {});
  // From z = −2 along +z: the box [−½, ½]³ is entered at t = 1.5.
  const auto start = [&](double n, double cosine) {
    Core::MarchParams P = base;
    P.nearCut = n;
    return core.enterBox(core.boxRay(glm::dvec3(0, 0, -2), glm::dvec3(0, 0, 1), cosine, 1e30), P);
  };
  EXPECT_EQ(start(0.0, 1.0).t0, 1.5);
  EXPECT_EQ(start(1.0, 1.0).t0, 1.5);  // the cut lies before the box
  EXPECT_EQ(start(1.8, 1.0).t0, 1.8);  // inside it: the ray starts at the cut
  EXPECT_EQ(start(0.9, 0.5).t0, 1.8);  // an oblique ray meets the plane n farther out
  EXPECT_EQ(start(1.8, 1.0).t1, 2.5);
  EXPECT_TRUE(start(3.0, 1.0).hitBox);  // the box is still met; the span is empty
  EXPECT_FALSE(start(3.0, 1.0).t1 > start(3.0, 1.0).t0);
}

TEST(CoreSteps, SegmentsCoverTheChordWithAPartialLastOne) {
  NoVoxels none;
  Core core(none, nullptr);
  RenderSettings s;
  s.stepVoxels = 3.0f;
  const auto P = marchParams<Core::MarchParams>(s, VolumeShape{glm::ivec3(8), glm::vec3(1.0f), 0.125f}, {});
  const auto ray = core.boxRay(glm::dvec3(0, 0, -2), glm::dvec3(0, 0, 1), 1.0, 1e30);
  const auto S = core.placeSegments(ray, core.enterBox(ray, P), P);
  // A chord of 1 at Δ = 0.375: N = ceil(1/0.375) = 3, the last 0.25 long.
  ASSERT_EQ(S.N, 3);
  EXPECT_DOUBLE_EQ(core.segmentLength(0, S), 0.375);
  EXPECT_DOUBLE_EQ(core.segmentLength(2, S), 0.25);
  EXPECT_DOUBLE_EQ(core.segmentMid(2, S), 0.875);
  EXPECT_FALSE(core.isPartial(1, S));
  EXPECT_TRUE(core.isPartial(2, S));
  EXPECT_DOUBLE_EQ(core.correctionExponent(2, S, P), 0.25 / 0.125);
  EXPECT_EQ(core.sampleVoxelCoordinate(core.segmentMid(0, S), S), glm::dvec3(3.5, 3.5, 1.0));
}

}  // namespace
}  // namespace vvrt
