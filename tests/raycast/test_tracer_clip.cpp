// ctest-labels: unit
// Clipping and the near cut on the CPU tracer, against answers in closed form (RENDERING.md §3,
// §9): a homogeneous box clipped by half-spaces and by a turned clip box transmits exactly
// (1 − a)^L over the kept path length L (in voxels), with and without a model transform; a plane
// parallel to the ray keeps all or none; six planes equal the box they bound; samples start at
// the cut, first-hit hits sample 0 on a cut face through dense material, and the near cut starts
// rays at n/(D·F). Bad clip settings are SceneErrors naming what is wrong.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "vvrt/raycast/camera_frame.h"
#include "vvrt/raycast/error.h"
#include "vvrt/raycast/tracer.h"
#include "vvrt/tests/support/test_volumes.h"

namespace vvrt {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The interval [t0, t1] of a world ray kept by the half-space n·x ≤ c, intersected in double.
void keepHalfSpace(glm::dvec3 o, glm::dvec3 d, const ClipPlane& p, double& t0, double& t1) {
  const glm::dvec3 n(p.normal);
  const double along = glm::dot(n, d), room = double(p.offset) - glm::dot(n, o);
  if (along == 0.0) {
    if (room < 0.0) t1 = -kInf;
    return;
  }
  const double t = room / along;
  if (along > 0.0) t1 = std::min(t1, t);
  else t0 = std::max(t0, t);
}

struct WorldRay {
  const char* name;
  glm::dvec3 origin, dir;  // world, dir unit
};

std::vector<WorldRay> worldRays() {
  return {{"axis x", {-2.0, 0.1, -0.2}, {1.0, 0.0, 0.0}},
          {"diagonal", {-1.0, -1.0, -1.0}, glm::normalize(glm::dvec3(1.0))},
          {"oblique", {-1.3, 0.4, 0.9}, glm::normalize(glm::dvec3(1.0, -0.31, -0.62))},
          {"inside", {0.1, 0.02, -0.05}, glm::normalize(glm::dvec3(0.8, 0.3, -0.2))}};
}

// The world chord of the (model-transformed) volume box, in double: the box-space slab test of
// the ray carried back by the inverse model (t stays the world distance).
bool worldChord(const Volume& volume, const ModelTransform& model, const WorldRay& ray, double& t0, double& t1) {
  const glm::dvec3 e = test::worldExtent(volume.dims(), glm::dvec3(volume.spacing()));
  const glm::dmat4 inv = glm::inverse(glm::dmat4(model.matrix()));
  const glm::dvec3 o = glm::dvec3(inv * glm::dvec4(ray.origin, 1.0)), d = glm::dmat3(inv) * ray.dir;
  return test::chord(o, d, -e * 0.5, e * 0.5, t0, t1);
}

// Accumulate of a constant TF over the kept length L (world) of the chord: A = 1 − (1 − a)^(L/δ).
void expectTransmission(const Tracer& tracer, const WorldRay& ray, double keptWorld, double delta, float a,
                        const std::string& what) {
  const RayValue<float> v = tracer.cast(glm::vec3(ray.origin), glm::vec3(ray.dir));
  const double expected = keptWorld > 0.0 ? 1.0 - std::pow(1.0 - double(a), keptWorld / delta) : 0.0;
  EXPECT_NEAR(v.A, expected, 2e-5) << what << ", ray " << ray.name << ", kept " << keptWorld / delta << " voxels";
}

std::vector<ClipPlane> somePlanes() {
  return {ClipPlane{glm::vec3(1, 0, 0), 0.1f}, ClipPlane{glm::vec3(-0.3f, 0.8f, 0.5f), 0.05f},
          ClipPlane{glm::vec3(0, 0, -2.0f), 0.3f},  // a normal of length 2: the same half-space as (0,0,−1)·x ≤ 0.15
          ClipPlane{glm::vec3(0.2f, -0.4f, 0.9f), 0.12f}};
}

TEST(TracerClip, HalfSpaceOfAHomogeneousBoxTransmitsOverTheKeptLength) {
  const Volume volume = test::constantVolume({24, 20, 16}, 1.0f);
  const float a = 0.07f;
  const double delta = test::voxelSize(volume.dims());
  ModelTransform turned;
  turned.rotationDegrees = glm::vec3(25.0f, -40.0f, 15.0f);
  turned.translation = glm::vec3(0.1f, -0.2f, 0.05f);
  turned.scale = 1.3f;
  for (const ModelTransform& model : {ModelTransform{}, turned}) {
    for (const ClipPlane& plane : somePlanes()) {
      for (const float step : {0.37f, 1.0f, 2.5f}) {
        RenderSettings s = test::settingsFor(Compositing::Accumulate, step);
        s.clipPlanes = {plane};
        const Tracer tracer(volume, test::constantTF(glm::vec3(0.3f, 0.6f, 0.9f), a), s, model);
        for (const WorldRay& ray : worldRays()) {
          double t0 = 0, t1 = 0;
          if (!worldChord(volume, model, ray, t0, t1)) continue;
          keepHalfSpace(ray.origin, ray.dir, plane, t0, t1);
          expectTransmission(tracer, ray, std::max(t1 - t0, 0.0), delta * double(model.scale), a,
                             "plane (" + std::to_string(plane.normal.x) + "," + std::to_string(plane.normal.y) + "," +
                                 std::to_string(plane.normal.z) + ") <= " + std::to_string(plane.offset) + ", step " +
                                 std::to_string(step) + (model.scale != 1.0f ? ", model" : ""));
        }
      }
    }
  }
}

TEST(TracerClip, SeveralPlanesIntersect) {
  const Volume volume = test::constantVolume({16, 16, 16}, 1.0f);
  const float a = 0.05f;
  RenderSettings s = test::settingsFor(Compositing::Accumulate, 0.5f);
  s.clipPlanes = somePlanes();
  const Tracer tracer(volume, test::constantTF(glm::vec3(1.0f), a), s);
  int kept = 0;
  for (const WorldRay& ray : worldRays()) {
    double t0 = 0, t1 = 0;
    ASSERT_TRUE(worldChord(volume, {}, ray, t0, t1));
    for (const ClipPlane& p : s.clipPlanes) keepHalfSpace(ray.origin, ray.dir, p, t0, t1);
    kept += t1 > t0;
    expectTransmission(tracer, ray, std::max(t1 - t0, 0.0), test::voxelSize(volume.dims()), a, "four planes");
  }
  EXPECT_GT(kept, 0) << "no ray keeps anything: the test shows nothing";
}

// The turned clip box: the ray in the box's own frame against its slabs, in double.
TEST(TracerClip, TurnedClipBoxTransmitsOverTheKeptLength) {
  const Volume volume = test::constantVolume({20, 20, 20}, 1.0f);
  const float a = 0.06f;
  ClipBox box;
  box.min = glm::vec3(-0.3f, -0.25f, -0.35f);
  box.max = glm::vec3(0.2f, 0.3f, 0.25f);
  box.rotationDegrees = glm::vec3(30.0f, 20.0f, -45.0f);
  const glm::dmat3 toBox = glm::transpose(glm::dmat3(box.rotation()));
  const glm::dvec3 centre = (glm::dvec3(box.min) + glm::dvec3(box.max)) * 0.5;
  const glm::dvec3 half = (glm::dvec3(box.max) - glm::dvec3(box.min)) * 0.5;
  ModelTransform model;
  model.rotationDegrees = glm::vec3(-10.0f, 35.0f, 5.0f);
  model.scale = 0.9f;
  for (const ModelTransform& m : {ModelTransform{}, model}) {
    for (const float step : {0.3f, 1.0f}) {
      RenderSettings s = test::settingsFor(Compositing::Accumulate, step);
      s.clipBox = box;
      const Tracer tracer(volume, test::constantTF(glm::vec3(1.0f), a), s, m);
      for (const WorldRay& ray : worldRays()) {
        double t0 = 0, t1 = 0;
        if (!worldChord(volume, m, ray, t0, t1)) continue;
        double b0 = 0, b1 = 0;
        if (test::chord(toBox * (ray.origin - centre), toBox * ray.dir, -half, half, b0, b1)) {
          t0 = std::max(t0, b0);
          t1 = std::min(t1, b1);
        } else {
          t1 = t0;
        }
        expectTransmission(tracer, ray, std::max(t1 - t0, 0.0), test::voxelSize(volume.dims()) * double(m.scale), a,
                           "turned box, step " + std::to_string(step));
      }
    }
  }
}

// Six planes bounding an axis-aligned box keep what that clip box keeps.
TEST(TracerClip, SixPlanesEqualTheBoxTheyBound) {
  const Volume volume = test::noiseVolume({12, 10, 14});
  const TransferFunction tf = test::rampTF(glm::vec4(0.1f, 0.2f, 0.3f, 0.0f), glm::vec4(1.0f, 0.8f, 0.6f, 0.4f));
  const glm::vec3 lo(-0.3f, -0.2f, -0.25f), hi(0.25f, 0.3f, 0.2f);
  RenderSettings planes = test::settingsFor(Compositing::Accumulate, 0.7f);
  planes.clipPlanes = {ClipPlane{glm::vec3(1, 0, 0), hi.x}, ClipPlane{glm::vec3(-1, 0, 0), -lo.x},
                       ClipPlane{glm::vec3(0, 1, 0), hi.y}, ClipPlane{glm::vec3(0, -1, 0), -lo.y},
                       ClipPlane{glm::vec3(0, 0, 1), hi.z}, ClipPlane{glm::vec3(0, 0, -1), -lo.z}};
  RenderSettings boxed = test::settingsFor(Compositing::Accumulate, 0.7f);
  boxed.clipBox = ClipBox{lo, hi, glm::vec3(0.0f)};
  const Tracer a(volume, tf, planes), b(volume, tf, boxed);
  Camera camera;
  camera.eye = glm::vec3(1.1f, 0.8f, 1.4f);
  const Image ia = a.render(camera, 40, 40), ib = b.render(camera, 40, 40);
  double worst = 0;
  int visible = 0;
  for (std::size_t i = 0; i < ia.pixels.size(); ++i) {
    worst = std::max(worst, test::maxAbs(glm::dvec3(ia.pixels[i]), glm::dvec3(ib.pixels[i])));
    visible += glm::length(ia.pixels[i] - boxed.background) > 1e-3f;
  }
  EXPECT_LT(worst, 1e-4);
  EXPECT_GT(visible, 100) << "the clipped region shows nothing: the comparison is empty";
}

// A plane parallel to the ray keeps all of the interval (origin on the kept side; on the plane
// counts as kept) or none.
TEST(TracerClip, PlaneParallelToTheRayKeepsAllOrNone) {
  const Volume volume = test::constantVolume({8, 8, 8}, 1.0f);
  const float a = 0.1f;
  const glm::vec3 origin(-2.0f, 0.125f, 0.0f), dir(1.0f, 0.0f, 0.0f);
  const double full = 1.0 / test::voxelSize(volume.dims());
  for (const float offset : {0.2f, 0.125f, 0.1f}) {
    RenderSettings s = test::settingsFor(Compositing::Accumulate, 1.0f);
    s.clipPlanes = {ClipPlane{glm::vec3(0, 1, 0), offset}};  // keeps y ≤ offset; the ray runs at y = 0.125
    const Tracer tracer(volume, test::constantTF(glm::vec3(1.0f), a), s);
    const RayRecord r = tracer.trace(origin, dir);
    EXPECT_TRUE(r.hitBox);
    if (offset >= 0.125f) {
      EXPECT_FALSE(r.clipped) << "offset " << offset;
      EXPECT_NEAR(r.A, 1.0 - std::pow(1.0 - a, full), 1e-5) << "offset " << offset;
    } else {
      EXPECT_TRUE(r.clipped);
      EXPECT_EQ(r.samples.size(), 0u);
      EXPECT_EQ(r.A, 0.0f);
    }
  }
}

// The record shows the cut interval: t0 on the plane, samples placed from it (segment 0's
// midpoint half a step in), and first-hit on a cut face through dense material hits sample 0.
TEST(TracerClip, SamplesStartAtTheCutAndFirstHitShowsTheCutFace) {
  const Volume volume = test::constantVolume({16, 16, 16}, 0.9f);
  RenderSettings s = test::settingsFor(Compositing::First, 1.0f);
  s.isoValue = 0.5f;
  s.clipPlanes = {ClipPlane{glm::vec3(-1, 0, 0), 0.1f}};  // keeps x ≥ −0.1
  const Tracer tracer(volume, test::constantTF(glm::vec3(1.0f), 1.0f), s);
  const RayRecord r = tracer.trace(glm::vec3(-2.0f, 0.03f, 0.01f), glm::vec3(1.0f, 0.0f, 0.0f));
  ASSERT_TRUE(r.hitBox);
  EXPECT_TRUE(r.clipped);
  EXPECT_NEAR(r.t0, 1.9f, 1e-6f);
  EXPECT_NEAR(r.t1, 2.5f, 1e-6f);
  EXPECT_NEAR(r.entry.x, -0.1f, 1e-6f);
  ASSERT_FALSE(r.samples.empty());
  const double dt = test::voxelSize(volume.dims());
  EXPECT_NEAR(r.samples[0].t, 1.9 + 0.5 * dt, 1e-5);
  EXPECT_TRUE(r.surfaceHit);
  EXPECT_EQ(r.terminatedAt, 0);
  EXPECT_NEAR(r.tHit, 1.9 + 0.5 * dt, 1e-5);
}

// The near cut (§3): a ray starts at t0 = max(t_near, n/(D·F), 0); from the eye without one.
TEST(TracerClip, NearCutStartsRaysAtNOverTheCosine) {
  const Volume volume = test::constantVolume({16, 16, 16}, 1.0f);
  const Tracer tracer(volume, test::constantTF(glm::vec3(1.0f), 0.05f), test::settingsFor(Compositing::Accumulate, 1));
  Camera camera;
  camera.eye = glm::vec3(0.05f, -0.02f, 0.3f);
  camera.target = glm::vec3(0.0f, 0.0f, -1.0f);
  camera.fovDegrees = 70.0f;
  const CameraFrame frame(camera);
  for (const float n : {0.0f, 0.1f, 0.25f}) {
    camera.nearCut = n;
    for (const glm::ivec2 px : {glm::ivec2(0, 0), glm::ivec2(3, 5), glm::ivec2(7, 7)}) {
      const RayRecord r = tracer.tracePixel(camera, 8, 8, px.x, px.y);
      const float cosine = glm::dot(r.direction, frame.F);
      EXPECT_NEAR(r.t0, n / cosine, 1e-6f) << "n " << n << " pixel " << px.x << "," << px.y;
      ASSERT_FALSE(r.samples.empty());
      EXPECT_NEAR(r.samples[0].t, r.t0 + 0.5f * (1.0f / 16.0f), 1e-5f);
    }
  }
  camera.nearCut = 5.0f;  // beyond the box: nothing left
  EXPECT_TRUE(tracer.tracePixel(camera, 8, 8, 4, 4).samples.empty());
}

TEST(TracerClip, BadClipSettingsAreSceneErrors) {
  const auto fails = [](const RenderSettings& s, const std::string& part) {
    try {
      s.validate();
      ADD_FAILURE() << "accepted; expected an error mentioning '" << part << "'";
    } catch (const SceneError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  RenderSettings s;
  s.clipPlanes = {ClipPlane{glm::vec3(0.0f), 1.0f}};
  fails(s, "zero");
  s.clipPlanes = {ClipPlane{glm::vec3(std::nanf(""), 0, 1), 0.0f}};
  fails(s, "finite");
  s.clipPlanes = {ClipPlane{glm::vec3(0, 0, 1), std::numeric_limits<float>::infinity()}};
  fails(s, "finite");
  s.clipPlanes.assign(std::size_t(kMaxClipPlanes + 1), ClipPlane{});
  fails(s, "at most 6");
  s.clipPlanes.clear();
  s.clipBox = ClipBox{glm::vec3(0.1f), glm::vec3(-0.1f), glm::vec3(0.0f)};
  fails(s, "below max");
  s.clipBox = ClipBox{glm::vec3(0.0f), glm::vec3(0.0f, 1.0f, 1.0f), glm::vec3(0.0f)};
  fails(s, "below max");
  s.clipBox = ClipBox{glm::vec3(-1.0f), glm::vec3(1.0f), glm::vec3(std::nanf(""), 0, 0)};
  fails(s, "finite");
  Camera c;
  c.nearCut = -0.1f;
  EXPECT_THROW(c.validate(), SceneError);
  c.nearCut = std::nanf("");
  EXPECT_THROW(c.validate(), SceneError);
}

}  // namespace
}  // namespace vvrt
