// ctest-labels: unit
// The CPU tracer at the edges of its input space (RENDERING.md §3–§6): tiny and huge steps,
// cutoffs and alphas and densities at 0 and 1, rays along axes, faces, edges and corners,
// cameras inside, on a face and far away, degenerate and very long volumes, extreme spacing.
// Each case must stay finite, keep A in [0,1] and non-decreasing along an Accumulate ray, and
// report the per-ray sample cap (§4) when it is hit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "vvrt/raycast/tracer.h"
#include "vvrt/tests/support/test_volumes.h"

namespace vvrt {
namespace {

struct NamedVolume {
  std::string name;
  Volume volume;
};

std::vector<NamedVolume> extremeVolumes() {
  std::vector<NamedVolume> v;
  v.push_back({"noise 12^3", test::noiseVolume(glm::ivec3(12))});
  v.push_back({"1x1x1 density 1", test::constantVolume(glm::ivec3(1), 1.0f)});
  v.push_back({"4096x1x1 noise", test::noiseVolume(glm::ivec3(4096, 1, 1), 7u)});
  v.push_back({"spacing 1:100", test::noiseVolume(glm::ivec3(8, 8, 8), 3u, glm::vec3(1.0f, 1.0f, 100.0f))});
  v.push_back({"all 0 uint8", Volume(glm::ivec3(6), DType::UInt8)});
  Volume full(glm::ivec3(6), DType::UInt8);
  for (std::size_t i = 0; i < full.voxelCount(); ++i) full.as<std::uint8_t>()[i] = 255;
  v.push_back({"all 1 uint8", std::move(full)});
  v.push_back({"0/1 checker float", test::fieldVolume(glm::ivec3(5, 6, 7), [](int x, int y, int z) {
                 return (x + y + z) % 2 == 0 ? 1.0 : 0.0;
               })});
  return v;
}

struct NamedRay {
  std::string name;
  glm::vec3 origin, dir;
  int expectHit;  // 1: must hit, 0: must miss, -1: either
};

// Rays relative to a box of half extent h.
std::vector<NamedRay> extremeRays(glm::vec3 h) {
  const glm::vec3 diag = glm::normalize(h);
  // The corner-touching ray is an exact miss only where h and h ± 1 are exact in float.
  const int cornerTouch = (h.x == 0.5f && h.y == 0.5f) ? 0 : -1;
  return {
      {"axis +x", {-3.0f, 0.0f, 0.0f}, {1, 0, 0}, 1},
      {"axis -z", {0.0f, 0.0f, 3.0f}, {0, 0, -1}, 1},
      {"axis +y off-centre", {0.3f * h.x, -2.0f, -0.7f * h.z}, {0, 1, 0}, 1},
      {"along the face plane x = max", {h.x, 0.0f, -3.0f}, {0, 0, 1}, 1},
      {"along the face plane y = min", {0.0f, -h.y, 3.0f}, {0, 0, -1}, 1},
      {"along an edge", {h.x, h.y, -3.0f}, {0, 0, 1}, 1},
      {"corner to corner", -2.0f * h, diag, 1},
      {"touching one corner", h + glm::vec3(1.0f, -1.0f, 0.0f), glm::normalize(glm::vec3(-1, 1, 0)), cornerTouch},
      {"origin on a face, inwards", {0.0f, 0.0f, -h.z}, {0, 0, 1}, 1},
      {"origin on a face, outwards", {0.0f, 0.0f, -h.z}, {0, 0, -1}, 0},
      {"origin on an edge, inwards", {h.x, h.y, 0.0f}, glm::normalize(glm::vec3(-1, -1, 0)), 1},
      {"inside", {0.1f * h.x, -0.2f * h.y, 0.05f * h.z}, glm::normalize(glm::vec3(0.3f, 0.8f, -0.5f)), 1},
      // From 1e6 away the float ulp of t is 1/16: a box thinner than that along the ray may vanish.
      {"far, 1e6 away on the axis", {0.0f, 0.0f, 1e6f}, {0, 0, -1}, h.z >= 0.25f ? 1 : -1},
      {"far, 1e6 away oblique", {3e5f, -4e5f, 1e6f}, glm::normalize(-glm::vec3(3e5f, -4e5f, 1e6f)), -1},
      {"miss", {0.0f, 2.0f, -3.0f}, {0, 0, 1}, 0},
  };
}

struct NamedSettings {
  std::string name;
  RenderSettings settings;
  TransferFunction tf;
};

std::vector<NamedSettings> extremeSettings() {
  const TransferFunction ramp = test::rampTF(glm::vec4(0.2f, 0.1f, 0.0f, 0.1f), glm::vec4(1.0f, 0.8f, 0.5f, 0.6f));
  std::vector<NamedSettings> v;
  auto add = [&](const std::string& name, float step, const TransferFunction& tf, auto tweak) {
    RenderSettings s;
    s.stepVoxels = step;
    tweak(s);
    v.push_back({name, s, tf});
  };
  auto none = [](RenderSettings&) {};
  add("step 1", 1.0f, ramp, none);
  add("step 1e-6 (capped)", 1e-6f, ramp, none);
  add("step 1e9", 1e9f, ramp, none);
  add("cutoff 0", 0.7f, ramp, [](RenderSettings& s) {
    s.earlyTermination = true;
    s.opacityCutoff = 0.0f;
  });
  add("cutoff 1", 0.7f, ramp, [](RenderSettings& s) {
    s.earlyTermination = true;
    s.opacityCutoff = 1.0f;
  });
  add("alpha 0", 0.5f, test::constantTF(glm::vec3(0.3f, 0.6f, 0.9f), 0.0f), none);
  add("alpha 1", 0.5f, test::constantTF(glm::vec3(0.3f, 0.6f, 0.9f), 1.0f), none);
  add("alpha 1, cutoff 1", 0.5f, test::constantTF(glm::vec3(0.3f, 0.6f, 0.9f), 1.0f), [](RenderSettings& s) {
    s.earlyTermination = true;
    s.opacityCutoff = 1.0f;
  });
  add("lighting, step 0.3", 0.3f, ramp, [](RenderSettings& s) { s.lighting = true; });
  add("per-sample mode, step 0.01", 0.01f, ramp, [](RenderSettings& s) { s.opacityCorrection = false; });
  add("iso 0", 1.0f, ramp, [](RenderSettings& s) { s.isoValue = 0.0f; });
  add("iso 1", 1.0f, ramp, [](RenderSettings& s) {
    s.isoValue = 1.0f;
    s.lighting = true;
  });
  return v;
}

// The invariants every ray must keep, with the context in the failure message.
void expectSane(const RayRecord& r, const RenderSettings& s, const std::string& what) {
  SCOPED_TRACE(what);
  ASSERT_TRUE(test::finite(r.C)) << r.C.x << "," << r.C.y << "," << r.C.z;
  ASSERT_TRUE(std::isfinite(r.A)) << r.A;
  ASSERT_TRUE(test::finite(r.pixel));
  EXPECT_GE(r.A, 0.0f);
  EXPECT_LE(r.A, 1.0f);
  EXPECT_GE(r.C.x, 0.0f);
  EXPECT_GE(r.C.y, 0.0f);
  EXPECT_GE(r.C.z, 0.0f);
  EXPECT_TRUE(std::isfinite(r.t0) && std::isfinite(r.t1));
  EXPECT_LE(r.segments, s.maxSegments);
  EXPECT_LE(int(r.samples.size()), r.segments);
  if (!r.hitBox) {
    EXPECT_TRUE(r.samples.empty());
    EXPECT_EQ(r.A, 0.0f);
    EXPECT_EQ(r.pixel, s.background);
    return;
  }
  EXPECT_GE(r.t0, 0.0f);
  EXPECT_GT(r.t1, r.t0);
  if (r.terminatedAt < 0) {
    EXPECT_EQ(int(r.samples.size()), r.segments);
  } else {
    EXPECT_EQ(int(r.samples.size()), r.terminatedAt + 1);
  }
  float previousA = 0.0f, previousT = -1.0f;
  for (std::size_t k = 0; k < r.samples.size(); ++k) {
    const SampleRecord& sample = r.samples[k];
    ASSERT_TRUE(std::isfinite(sample.t) && test::finite(sample.position) && test::finite(sample.C) &&
                std::isfinite(sample.A) && std::isfinite(sample.alpha) && test::finite(sample.tfColor) &&
                test::finite(sample.shadedColor) && std::isfinite(sample.density))
        << "sample " << k;
    EXPECT_GE(sample.density, 0.0f) << "sample " << k;
    EXPECT_LE(sample.density, 1.0f) << "sample " << k;
    EXPECT_GE(sample.alpha, 0.0f) << "sample " << k;
    EXPECT_LE(sample.alpha, 1.0f) << "sample " << k;
    EXPECT_GE(sample.A, 0.0f) << "sample " << k;
    EXPECT_LE(sample.A, 1.0f) << "sample " << k;
    EXPECT_GE(sample.segmentLength, 0.0f) << "sample " << k;
    EXPECT_GE(sample.t, previousT) << "sample " << k;
    previousT = sample.t;
    if (s.compositing == Compositing::Accumulate) {
      ASSERT_GE(sample.A, previousA) << "A decreased at sample " << k;
      previousA = sample.A;
      // Early termination: the ray stops at the first sample with A ≥ cutoff, never earlier.
      if (s.earlyTermination && int(k) < r.terminatedAt) {
        EXPECT_LT(sample.A, s.opacityCutoff) << "sample " << k;
      }
    }
  }
  if (s.compositing == Compositing::Accumulate && s.earlyTermination && r.terminatedAt >= 0) {
    EXPECT_GE(r.samples.back().A, s.opacityCutoff);
  }
  if (s.compositing == Compositing::Accumulate && s.earlyTermination && r.terminatedAt < 0 && !r.samples.empty()) {
    EXPECT_LT(r.samples.back().A, s.opacityCutoff);
  }
  // The cap (§4): a ray needs ceil(chord/Δ) segments; beyond maxSegments it is capped, and reported.
  if (!r.samples.empty() && r.terminatedAt < 0) {
    double length = 0;
    for (const SampleRecord& sample : r.samples) length += double(sample.segmentLength);
    EXPECT_NEAR(length, double(r.t1) - double(r.t0), 1e-4 * std::max(1.0, double(r.t1) - double(r.t0)));
  }
}

TEST(TracerExtremes, EveryCaseStaysFiniteBoundedAndMonotone) {
  // The release build traces every volume × settings × method × ray. The sanitizer build
  // (Debug, ASan) is ~20x slower at this (223 s of its CI run for this test alone), so there
  // each volume × settings pair takes one of the four methods in turn: every method still
  // meets every volume and every settings case, at a quarter of the rays.
#if defined(__SANITIZE_ADDRESS__)
  constexpr int methodStride = 4;
#else
  constexpr int methodStride = 1;
#endif
  int traced = 0, capped = 0, pair = 0;
  for (const NamedVolume& nv : extremeVolumes()) {
    const glm::vec3 h = nv.volume.worldExtent() * 0.5f;
    const float delta = nv.volume.voxelSize();
    for (const NamedSettings& ns : extremeSettings()) {
      ++pair;
      int methodIndex = 0;
      for (const Compositing method :
           {Compositing::Accumulate, Compositing::Average, Compositing::Maximum, Compositing::First}) {
        if ((methodIndex++ + pair) % methodStride != 0) continue;
        RenderSettings s = ns.settings;
        s.compositing = method;
        const Tracer tracer(nv.volume, ns.tf, s);
        for (const NamedRay& ray : extremeRays(h)) {
          const std::string what = nv.name + " / " + ns.name + " / " + toString(method) + " / " + ray.name;
          const RayRecord r = tracer.trace(ray.origin, ray.dir);
          ++traced;
          expectSane(r, s, what);
          if (ray.expectHit >= 0) {
            EXPECT_EQ(r.hitBox, ray.expectHit == 1) << what;
          }
          // Capped exactly when the chord needs more than maxSegments segments.
          if (r.hitBox) {
            const double need = (double(r.t1) - double(r.t0)) / (double(s.stepVoxels) * double(delta));
            if (need > 1.01 * s.maxSegments) {
              EXPECT_TRUE(r.capped) << what << ": needs " << need << " segments";
            }
            if (need < 0.99 * s.maxSegments) {
              EXPECT_FALSE(r.capped) << what << ": needs " << need << " segments";
            }
            if (r.capped) {
              ++capped;
              EXPECT_EQ(r.segments, s.maxSegments) << what;
            }
          }
          // The record-free casts agree and stay finite (float and double).
          const RayValue<float> c = tracer.cast(ray.origin, ray.dir);
          EXPECT_EQ(c.hitBox, r.hitBox) << what;
          EXPECT_EQ(c.capped, r.capped) << what;
          EXPECT_NEAR(c.A, r.A, 1e-6) << what;
          EXPECT_LT(test::maxAbs(glm::dvec3(c.pixel), glm::dvec3(r.pixel)), 1e-6) << what;
          const RayValue<double> d = tracer.castDouble(glm::dvec3(ray.origin), glm::dvec3(ray.dir));
          EXPECT_TRUE(test::finite(d.C) && std::isfinite(d.A) && d.A >= 0.0 && d.A <= 1.0) << what;
        }
      }
    }
  }
  std::printf("[ measured ] %d extreme rays traced, %d capped\n", traced, capped);
  EXPECT_GT(capped, 0);
}

TEST(TracerExtremes, SlabStaysExactAtExtremeStepsAndShapes) {
  // The homogeneous-slab law (§8) survives a 1e9-voxel step (one segment covers the chord), the
  // cap (a widened step) and degenerate or stretched boxes.
  const float a = 0.2f;
  const glm::vec3 rgb(1.0f, 0.5f, 0.25f);
  struct Shape {
    const char* name;
    glm::ivec3 dims;
    glm::vec3 spacing;
  };
  const Shape shapes[] = {{"16^3", glm::ivec3(16), glm::vec3(1.0f)},
                          {"1x1x1", glm::ivec3(1), glm::vec3(1.0f)},
                          {"4096x1x1", glm::ivec3(4096, 1, 1), glm::vec3(1.0f)},
                          {"spacing 1:100", glm::ivec3(8), glm::vec3(1.0f, 1.0f, 100.0f)}};
  double worstCapped = 0;
  for (const Shape& shape : shapes) {
    const Volume v = test::constantVolume(shape.dims, 1.0f, shape.spacing);
    const glm::dvec3 e = test::worldExtent(shape.dims, glm::dvec3(shape.spacing));
    const double delta = test::voxelSize(shape.dims, glm::dvec3(shape.spacing));
    for (const float step : {1e-6f, 0.37f, 1e9f}) {
      const Tracer tracer(v, test::constantTF(rgb, a), test::settingsFor(Compositing::Accumulate, step));
      for (int axis = 0; axis < 3; ++axis) {
        glm::vec3 origin(0.0f), dir(0.0f);
        origin[axis] = -3.0f;
        dir[axis] = 1.0f;
        const RayRecord r = tracer.trace(origin, dir);
        const double L = e[axis] / delta;
        const double expected = 1.0 - std::pow(1.0 - double(a), L);
        ASSERT_TRUE(r.hitBox) << shape.name << " axis " << axis;
        // At the cap a segment is ~1e-5 voxels: α = 1 − (1 − a)^(ℓ/Δ0) keeps only a few digits of
        // float32 (cancellation against 1), and 65536 of them accumulate. Bounded at a quarter of
        // an 8-bit level there, and reported; elsewhere the law holds to 2e-5.
        const double tolerance = r.capped ? 1e-3 : 2e-5;
        if (r.capped) worstCapped = std::max(worstCapped, std::abs(double(r.A) - expected));
        EXPECT_NEAR(r.A, expected, tolerance) << shape.name << ", step " << step << ", axis " << axis << ", L = " << L;
        EXPECT_NEAR(r.C.x, expected, tolerance) << shape.name << ", step " << step << ", axis " << axis;
        if (step == 1e9f) {
          EXPECT_EQ(r.segments, 1) << shape.name;
        }
        if (step == 1e-6f) {
          EXPECT_TRUE(r.capped) << shape.name << " axis " << axis;
          EXPECT_EQ(r.segments, tracer.settings().maxSegments);
        }
      }
    }
  }
  std::printf("[ measured ] slab law at the cap (65536 segments): max |A - (1 - (1 - a)^L)| = %.3g\n", worstCapped);
}

TEST(TracerExtremes, SlabErrorAtSmallStepsIsReported) {
  // The float32 cancellation above, as a function of the step (one voxel of a = 0.2): measured and
  // printed, bounded by half an 8-bit level so a real regression still fails.
  const Volume v = test::constantVolume(glm::ivec3(1), 1.0f);
  const double expected = double(0.2f);  // the TF stores a in float
  for (const float step : {1e-1f, 1e-2f, 1e-3f, 1e-4f}) {
    const Tracer tracer(v, test::constantTF(glm::vec3(1.0f), 0.2f), test::settingsFor(Compositing::Accumulate, step));
    const RayValue<float> r = tracer.cast(glm::vec3(-3.0f, 0.0f, 0.0f), glm::vec3(1, 0, 0));
    const RayValue<double> d = tracer.castDouble(glm::dvec3(-3.0, 0.0, 0.0), glm::dvec3(1, 0, 0));
    std::printf("[ measured ] slab L = 1, step %g (%d segments): |A32 - exact| = %.3g, |A64 - exact| = %.3g\n",
                double(step), r.segments, std::abs(double(r.A) - expected), std::abs(d.A - expected));
    EXPECT_NEAR(d.A, expected, 1e-9) << "float64, step " << step;
    EXPECT_NEAR(r.A, expected, 0.5 / 255.0) << "float32, step " << step;
  }
}

TEST(TracerExtremes, CutoffsAndAlphasAtTheirEnds) {
  const Volume v = test::constantVolume(glm::ivec3(8), 0.5f);
  const glm::vec3 o(-3.0f, 0.0f, 0.0f), d(1, 0, 0);
  {  // cutoff 0: every sample has A ≥ 0, so the ray stops after sample 0.
    RenderSettings s = test::settingsFor(Compositing::Accumulate, 1.0f);
    s.earlyTermination = true;
    s.opacityCutoff = 0.0f;
    const RayRecord r = Tracer(v, test::constantTF(glm::vec3(1.0f), 0.3f), s).trace(o, d);
    EXPECT_EQ(r.terminatedAt, 0);
    EXPECT_EQ(r.samples.size(), 1u);
    EXPECT_NEAR(r.A, 0.3f, 1e-6);
  }
  {  // cutoff 1 with a < 1: A never reaches 1 on 8 voxels, the ray runs to the end.
    RenderSettings s = test::settingsFor(Compositing::Accumulate, 1.0f);
    s.earlyTermination = true;
    s.opacityCutoff = 1.0f;
    const RayRecord r = Tracer(v, test::constantTF(glm::vec3(1.0f), 0.3f), s).trace(o, d);
    EXPECT_EQ(r.terminatedAt, -1);
    EXPECT_EQ(int(r.samples.size()), r.segments);
    EXPECT_EQ(r.segments, 8);
  }
  {  // alpha 1: opaque after the first sample; with cutoff 1 the ray stops right there.
    RenderSettings s = test::settingsFor(Compositing::Accumulate, 0.5f);
    s.earlyTermination = true;
    s.opacityCutoff = 1.0f;
    const RayRecord r = Tracer(v, test::constantTF(glm::vec3(0.3f, 0.6f, 0.9f), 1.0f), s).trace(o, d);
    EXPECT_EQ(r.A, 1.0f);
    EXPECT_EQ(r.terminatedAt, 0);
    EXPECT_EQ(r.C, glm::vec3(0.3f, 0.6f, 0.9f));
    EXPECT_EQ(r.pixel, glm::vec3(0.3f, 0.6f, 0.9f));
  }
  for (const Compositing method : {Compositing::Accumulate, Compositing::Average, Compositing::Maximum}) {
    // alpha 0: nothing is composited, the pixel is the background, for every sample count.
    for (const float step : {1e-6f, 1.0f, 1e9f}) {
      RenderSettings s = test::settingsFor(method, step);
      const RayRecord r = Tracer(v, test::constantTF(glm::vec3(0.3f, 0.6f, 0.9f), 0.0f), s).trace(o, d);
      EXPECT_EQ(r.A, 0.0f) << toString(method) << " step " << step;
      EXPECT_EQ(r.C, glm::vec3(0.0f)) << toString(method) << " step " << step;
      EXPECT_EQ(r.pixel, s.background) << toString(method) << " step " << step;
    }
  }
}

TEST(TracerExtremes, DensitiesExactlyZeroAndOneReadTheTableEnds) {
  // Densities 0 and 1 read table entries 0 and 1023 (no interpolation past the end, §5).
  const TransferFunction tf = test::rampTF(glm::vec4(0.1f, 0.2f, 0.3f, 0.4f), glm::vec4(0.9f, 0.8f, 0.7f, 0.6f));
  for (const float density : {0.0f, 1.0f}) {
    for (const DType type : {DType::UInt8, DType::UInt16, DType::Float32}) {
      Volume v(glm::ivec3(4), type);
      for (int z = 0; z < 4; ++z)
        for (int y = 0; y < 4; ++y)
          for (int x = 0; x < 4; ++x) v.setDensity(x, y, z, density);
      const glm::vec4 expected = tf.evaluate(density);
      const Tracer tracer(v, tf, test::settingsFor(Compositing::Maximum, 1.0f));
      const RayValue<float> r = tracer.cast(glm::vec3(-3.0f, 0.1f, 0.1f), glm::vec3(1, 0, 0));
      EXPECT_NEAR(r.A, expected.w, 1e-6) << toString(type) << " density " << density;
      EXPECT_NEAR(r.C.x, expected.x * expected.w, 1e-6) << toString(type) << " density " << density;
    }
  }
}

TEST(TracerExtremes, CameraInsideOnAFaceAndFarAwayRenderFiniteImages) {
  const Volume v = test::noiseVolume(glm::ivec3(16));
  const TransferFunction tf = test::rampTF(glm::vec4(0.2f, 0.1f, 0.0f, 0.0f), glm::vec4(1.0f, 0.8f, 0.5f, 0.3f));
  struct Cam {
    const char* name;
    Camera camera;
  };
  const Cam cams[] = {
      {"inside", Camera{glm::vec3(0.1f, -0.05f, 0.2f), glm::vec3(0.3f, 0.2f, -1.0f), glm::vec3(0, 1, 0), 60.0f}},
      {"on a face", Camera{glm::vec3(0.0f, 0.0f, 0.5f), glm::vec3(0.0f), glm::vec3(0, 1, 0), 90.0f}},
      {"on an edge", Camera{glm::vec3(0.5f, 0.5f, 0.0f), glm::vec3(0.0f), glm::vec3(0, 0, 1), 60.0f}},
      {"on a corner", Camera{glm::vec3(0.5f), glm::vec3(0.0f), glm::vec3(0, 1, 0), 60.0f}},
      {"1e6 away", Camera{glm::vec3(0.0f, 0.0f, 1e6f), glm::vec3(0.0f), glm::vec3(0, 1, 0), 1e-4f}},
      {"1e6 away oblique", Camera{glm::vec3(5e5f, 3e5f, 8e5f), glm::vec3(0.0f), glm::vec3(0, 1, 0), 1e-4f}},
  };
  for (const Cam& cam : cams) {
    for (const Compositing method :
         {Compositing::Accumulate, Compositing::Average, Compositing::Maximum, Compositing::First}) {
      RenderSettings s = test::settingsFor(method, 0.5f);
      s.lighting = method == Compositing::Accumulate || method == Compositing::First;
      const Tracer tracer(v, tf, s);
      RenderStats stats;
      const Image image = tracer.render(cam.camera, 8, 8, {}, &stats);
      int hits = 0;
      for (int py = 0; py < 8; ++py) {
        for (int px = 0; px < 8; ++px) {
          const glm::vec3 p = image.at(px, py);
          ASSERT_TRUE(test::finite(p)) << cam.name << " " << toString(method) << " pixel " << px << "," << py;
          const RayRecord r = tracer.tracePixel(cam.camera, 8, 8, px, py);
          expectSane(r, s, std::string(cam.name) + " / " + toString(method));
          hits += r.hitBox ? 1 : 0;
        }
      }
      EXPECT_GT(hits, 0) << cam.name << ": the camera should see the box";
      EXPECT_EQ(stats.rays, 64u);
      EXPECT_EQ(stats.cappedRays, 0u);
    }
  }
}

TEST(TracerExtremes, FarCameraLosesLittlePrecision) {
  // float32 from 1e6 away: the entry distance t0 ≈ 1e6 has an ulp of 1/16 world unit, so the
  // chord of an oblique ray is only known to about a voxel. Measured against float64, reported,
  // and bounded loosely (the axis ray, whose t0 and t1 are exact in float, must agree closely).
  const Volume v = test::noiseVolume(glm::ivec3(16));
  const TransferFunction tf = test::rampTF(glm::vec4(0.2f, 0.1f, 0.0f, 0.0f), glm::vec4(1.0f, 0.8f, 0.5f, 0.3f));
  const Tracer tracer(v, tf, test::settingsFor(Compositing::Accumulate, 0.5f));
  const glm::vec3 axisEye(0.0f, 0.0f, 1e6f);
  const RayValue<float> f = tracer.cast(axisEye, glm::vec3(0, 0, -1));
  const RayValue<double> d = tracer.castDouble(glm::dvec3(axisEye), glm::dvec3(0, 0, -1));
  EXPECT_NEAR(f.A, d.A, 1e-5);
  const glm::dvec3 eye(5e5, 3e5, 8e5);
  const glm::dvec3 dir = glm::normalize(glm::dvec3(0.05, -0.1, 0.02) - eye);
  const RayValue<float> fo = tracer.cast(glm::vec3(eye), glm::vec3(dir));
  const RayValue<double> dob = tracer.castDouble(glm::dvec3(glm::vec3(eye)), glm::dvec3(glm::vec3(dir)));
  std::printf("[ measured ] camera 1e6 away: |A32 - A64| = %.3g on the axis, %.3g oblique\n", std::abs(f.A - d.A),
              std::abs(fo.A - dob.A));
  EXPECT_TRUE(fo.hitBox && dob.hitBox);
  EXPECT_NEAR(fo.A, dob.A, 0.1);
}

TEST(TracerExtremes, TinyStepsHitTheCapAndRenderReportsIt) {
  // step 1e-6 on an 8×8 image: every ray that meets the box is capped at maxSegments, the stats
  // count them, and the samples stay within the cap.
  const Volume v = test::noiseVolume(glm::ivec3(12));
  const TransferFunction tf = test::rampTF(glm::vec4(0.2f, 0.1f, 0.0f, 0.0f), glm::vec4(1.0f, 0.8f, 0.5f, 0.3f));
  for (const int cap : {65536, 1000}) {
    RenderSettings s = test::settingsFor(Compositing::Accumulate, 1e-6f);
    if (cap != 65536) s.maxSegments = cap;
    EXPECT_EQ(RenderSettings{}.maxSegments, 65536);
    const Tracer tracer(v, tf, s);
    const Camera camera;
    RenderStats stats;
    const Image image = tracer.render(camera, 8, 8, {}, &stats);
    std::uint64_t expectedCapped = 0, expectedSamples = 0;
    for (int py = 0; py < 8; ++py) {
      for (int px = 0; px < 8; ++px) {
        glm::vec3 o, d;
        Tracer::pixelRay(camera, 8, 8, px, py, o, d);
        const RayValue<float> r = tracer.cast(o, d);
        EXPECT_EQ(r.capped, r.hitBox) << "pixel " << px << "," << py;
        if (r.hitBox) {
          EXPECT_EQ(r.segments, cap);
        }
        expectedCapped += r.capped ? 1u : 0u;
        expectedSamples += std::uint64_t(r.samplesTaken);
        EXPECT_TRUE(test::finite(image.at(px, py)));
      }
    }
    EXPECT_GT(expectedCapped, 0u);
    EXPECT_EQ(stats.cappedRays, expectedCapped) << "cap " << cap;
    EXPECT_EQ(stats.samples, expectedSamples) << "cap " << cap;
    EXPECT_LE(stats.samples, std::uint64_t(64) * std::uint64_t(cap));
    const RayRecord r = tracer.tracePixel(camera, 8, 8, 4, 4);
    EXPECT_TRUE(r.capped);
    EXPECT_EQ(int(r.samples.size()), cap);
    expectSane(r, s, "capped record");
  }
}

TEST(TracerExtremes, RayEndingAtTheEntryIsNotAHit) {
  // Geometry exactly at the entry point (t_g = t0) and behind the camera leave no chord (§4).
  const Volume v = test::constantVolume(glm::ivec3(4), 1.0f);
  const Tracer tracer(v, test::constantTF(glm::vec3(1.0f), 0.5f), test::settingsFor(Compositing::Accumulate, 1.0f));
  const RayRecord atEntry = tracer.trace(glm::vec3(-3.0f, 0.0f, 0.0f), glm::vec3(1, 0, 0), 2.5f);
  EXPECT_EQ(atEntry.A, 0.0f);
  EXPECT_TRUE(atEntry.samples.empty());
  const RayRecord behind = tracer.trace(glm::vec3(0.0f), glm::vec3(1, 0, 0), 0.0f);
  EXPECT_EQ(behind.A, 0.0f);
  EXPECT_TRUE(behind.samples.empty());
  for (const RayRecord* r : {&atEntry, &behind}) {
    EXPECT_TRUE(test::finite(r->pixel));
  }
}

}  // namespace
}  // namespace vvrt
