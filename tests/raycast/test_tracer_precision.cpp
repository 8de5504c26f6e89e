// ctest-labels: unit
// float32 against float64 (RENDERING.md: everything is float32 unless a test says otherwise): the
// tracer's `cast` and the double instantiation of the same core (`castDouble`) on long rays, where
// thousands of samples give rounding the most room to accumulate.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "vvrt/raycast/tracer.h"
#include "vvrt/tests/support/test_volumes.h"

namespace vvrt {
namespace {

struct Ray {
  glm::vec3 origin, dir;
};

// Rays along the long (x) axis at a few (y, z) offsets, both ways, the box diagonals, a shallow
// slant, and rays that start inside.
std::vector<Ray> longRays(glm::vec3 h) {
  std::vector<Ray> rays;
  for (const float fy : {-0.8f, -0.31f, 0.0f, 0.45f, 0.77f}) {
    for (const float fz : {-0.6f, 0.0f, 0.52f}) {
      rays.push_back({{-2.0f, fy * h.y, fz * h.z}, {1, 0, 0}});
      rays.push_back({{2.0f, fz * h.y, fy * h.z}, {-1, 0, 0}});
    }
  }
  for (const glm::vec3 corner :
       {glm::vec3(-1, -1, -1), glm::vec3(-1, 1, -1), glm::vec3(-1, -1, 1), glm::vec3(-1, 1, 1)}) {
    const glm::vec3 from = corner * h * 1.5f;
    rays.push_back({from, glm::normalize(-from)});
  }
  rays.push_back({{-2.0f, -0.9f * h.y, 0.1f * h.z}, glm::normalize(glm::vec3(1.0f, 1.6f * h.y / 2.5f, 0.0f))});
  rays.push_back({{-0.4f, 0.2f * h.y, -0.3f * h.z}, {1, 0, 0}});
  rays.push_back({{0.45f, 0.0f, 0.0f}, {-1, 0, 0}});
  return rays;
}

TEST(TracerPrecision, Float32AgreesWithFloat64OnLongRays) {
  const Volume v = test::noiseVolume(glm::ivec3(1024, 8, 8), 2024u);
  const glm::vec3 h = v.worldExtent() * 0.5f;
  // A faint TF: over ~1000 voxels A stays well below 1, so the rounding is not hidden by saturation.
  const TransferFunction tf = test::rampTF(glm::vec4(0.0f, 0.1f, 0.2f, 0.0f), glm::vec4(1.0f, 0.7f, 0.3f, 0.002f));
  // Average, Maximum and First composite once: a TF of full range shows their rounding.
  const TransferFunction full = test::rampTF(glm::vec4(0.0f, 0.1f, 0.2f, 0.0f), glm::vec4(1.0f, 0.7f, 0.3f, 1.0f));
  struct Case {
    std::string name;
    Compositing method;
    bool lighting;
  };
  const Case cases[] = {{"accumulate", Compositing::Accumulate, false},
                        {"accumulate, lit", Compositing::Accumulate, true},
                        {"average", Compositing::Average, false},
                        {"maximum", Compositing::Maximum, false},
                        {"first", Compositing::First, false}};
  const std::vector<Ray> rays = longRays(h);
  for (const Case& c : cases) {
    RenderSettings s = test::settingsFor(c.method, 0.25f);
    s.lighting = c.lighting;
    s.isoValue = 0.9f;
    const Tracer tracer(v, c.method == Compositing::Accumulate ? tf : full, s);
    double maxC = 0, maxA = 0, minA = 1, maxAOverall = 0;
    int longest = 0;
    for (const Ray& ray : rays) {
      const RayValue<float> f = tracer.cast(ray.origin, ray.dir);
      const RayValue<double> d = tracer.castDouble(glm::dvec3(ray.origin), glm::dvec3(ray.dir));
      ASSERT_TRUE(f.hitBox && d.hitBox);
      EXPECT_NEAR(f.segments, d.segments, 1) << c.name;
      longest = std::max(longest, f.segments);
      maxC = std::max(maxC, test::maxAbs(glm::dvec3(f.C), d.C));
      maxA = std::max(maxA, std::abs(double(f.A) - d.A));
      minA = std::min(minA, d.A);
      maxAOverall = std::max(maxAOverall, d.A);
    }
    std::printf(
        "[ measured ] float32 vs float64, %s, %zu rays up to %d samples: max |dC| = %.3g, max |dA| = %.3g "
        "(A in [%.3f, %.3f])\n",
        c.name.c_str(), rays.size(), longest, maxC, maxA, minA, maxAOverall);
    EXPECT_GE(longest, 4000) << "the rays should be long";
    EXPECT_LT(maxC, 1e-4) << c.name;
    EXPECT_LT(maxA, 1e-4) << c.name;
    if (c.method == Compositing::Accumulate) {
      EXPECT_GT(minA, 0.05) << "the TF should make every long ray visibly opaque";
      EXPECT_LT(maxAOverall, 0.95) << "saturation would hide rounding";
    }
  }
}

TEST(TracerPrecision, Float32AgreesWithFloat64ThroughAModelTransform) {
  // The same comparison with the volume rotated, scaled and moved away from the origin: the box
  // space transform must not cost float precision either.
  const Volume v = test::noiseVolume(glm::ivec3(256, 16, 16), 99u);
  const TransferFunction tf = test::rampTF(glm::vec4(0.0f, 0.1f, 0.2f, 0.0f), glm::vec4(1.0f, 0.7f, 0.3f, 0.01f));
  ModelTransform model;
  model.translation = glm::vec3(10.0f, -5.0f, 3.0f);
  model.rotationDegrees = glm::vec3(20.0f, -35.0f, 50.0f);
  model.scale = 3.0f;
  const glm::mat4 M = model.matrix();
  const Tracer tracer(v, tf, test::settingsFor(Compositing::Accumulate, 0.25f), model);
  const glm::vec3 h = v.worldExtent() * 0.5f;
  double maxC = 0, maxA = 0;
  for (const Ray& ray : longRays(h)) {
    const glm::vec3 o = glm::vec3(M * glm::vec4(ray.origin, 1.0f));
    const glm::vec3 d = glm::normalize(glm::mat3(M) * ray.dir);
    const RayValue<float> f = tracer.cast(o, d);
    const RayValue<double> r = tracer.castDouble(glm::dvec3(o), glm::dvec3(d));
    ASSERT_TRUE(f.hitBox && r.hitBox);
    maxC = std::max(maxC, test::maxAbs(glm::dvec3(f.C), r.C));
    maxA = std::max(maxA, std::abs(double(f.A) - r.A));
  }
  std::printf("[ measured ] float32 vs float64 through a model transform: max |dC| = %.3g, max |dA| = %.3g\n", maxC,
              maxA);
  EXPECT_LT(maxC, 1e-4);
  EXPECT_LT(maxA, 1e-4);
}

}  // namespace
}  // namespace vvrt
