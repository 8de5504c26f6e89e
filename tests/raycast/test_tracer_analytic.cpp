// ctest-labels: unit
// The CPU tracer on scenes whose answer is known in closed form (RENDERING.md §4–§6, §8
// "Convergence"): homogeneous slabs, convergence as the step shrinks, the mean of a linear ramp,
// the maximum of a single voxel and the first hit on a sphere. The volumes are built here.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "vvrt/raycast/tracer.h"
#include "vvrt/tests/support/test_volumes.h"

namespace vvrt {
namespace {

using test::chord;

struct SlabRay {
  const char* name;
  glm::dvec3 origin, dir;  // box space (no model transform)
};

// Rays through a unit cube: axis-aligned (zero direction components), the main diagonal, an
// oblique one, and one starting inside.
std::vector<SlabRay> slabRays() {
  return {{"axis x", {-2.0, 0.1, -0.2}, {1.0, 0.0, 0.0}},
          {"axis -z", {0.05, -0.3, 3.0}, {0.0, 0.0, -1.0}},
          {"diagonal", {-1.0, -1.0, -1.0}, glm::normalize(glm::dvec3(1.0))},
          {"oblique", {-1.3, 0.4, 0.9}, glm::normalize(glm::dvec3(1.0, -0.31, -0.62))},
          {"inside", {0.1, 0.02, -0.05}, glm::normalize(glm::dvec3(0.8, 0.3, -0.2))}};
}

// §8: a homogeneous slab of per-voxel opacity a and length L voxels transmits exactly (1 − a)^L
// at any step when opacity correction is on (the segment opacities multiply to it).
void expectSlab(const Volume& volume, const ModelTransform& model, double boxVoxelSize, float a) {
  const glm::vec3 rgb(0.2f, 0.6f, 1.0f);
  const glm::dvec3 e = test::worldExtent(volume.dims(), glm::dvec3(volume.spacing()));
  const glm::dmat4 M(model.matrix());
  for (const float step : {0.3f, 1.0f, 2.5f, 7.0f}) {
    RenderSettings s = test::settingsFor(Compositing::Accumulate, step);
    const Tracer tracer(volume, test::constantTF(rgb, a), s, model);
    for (const SlabRay& ray : slabRays()) {
      double t0 = 0, t1 = 0;
      ASSERT_TRUE(chord(ray.origin, ray.dir, -e * 0.5, e * 0.5, t0, t1)) << ray.name;
      const double L = (t1 - t0) / boxVoxelSize;
      const double expectedA = 1.0 - std::pow(1.0 - double(a), L);
      // The same ray in world space: the box-space ray carried by the model transform.
      const glm::dvec3 o = glm::dvec3(M * glm::dvec4(ray.origin, 1.0));
      const glm::dvec3 d = glm::dmat3(M) * ray.dir;
      const RayValue<float> v = tracer.cast(glm::vec3(o), glm::vec3(d));
      ASSERT_TRUE(v.hitBox) << ray.name;
      EXPECT_NEAR(v.A, expectedA, 1e-5) << ray.name << ", step " << step << ", L = " << L << " voxels, a = " << a;
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(v.C[c], rgb[c] * expectedA, 1e-5) << ray.name << ", step " << step << ", channel " << c;
      }
    }
  }
}

TEST(TracerAnalytic, HomogeneousSlabTransmitsExactlyAtAnyStep) {
  const Volume cube = test::constantVolume(glm::ivec3(16), 1.0f);
  for (const float a : {0.05f, 0.3f, 0.9f}) expectSlab(cube, ModelTransform{}, 1.0 / 16.0, a);
}

TEST(TracerAnalytic, HomogeneousSlabUsesTheSmallestVoxelSide) {
  // 16×8×4 voxels of spacing 1×2×4: a unit cube whose smallest voxel side is 1/16 (§1: δ = min e_i/n_i).
  const Volume v = test::constantVolume(glm::ivec3(16, 8, 4), 0.7f, glm::vec3(1, 2, 4));
  expectSlab(v, ModelTransform{}, 1.0 / 16.0, 0.3f);
}

TEST(TracerAnalytic, HomogeneousSlabIsIndependentOfTheModelTransform) {
  // §1: δ and Δ scale with the model transform, so L in voxels, and the result, do not change.
  const Volume cube = test::constantVolume(glm::ivec3(16), 1.0f);
  ModelTransform model;
  model.translation = glm::vec3(0.3f, -0.2f, 1.0f);
  model.rotationDegrees = glm::vec3(30.0f, 45.0f, 10.0f);
  model.scale = 2.5f;
  expectSlab(cube, model, 1.0 / 16.0, 0.3f);
}

TEST(TracerAnalytic, PerSampleModeCompositesTheUncorrectedAlphaOncePerSegment) {
  // §5: with opacity correction off, α_k = a, so A = 1 − (1 − a)^N for N segments; it equals the
  // slab only at step 1 and drifts from it at other steps.
  const Volume cube = test::constantVolume(glm::ivec3(16), 1.0f);
  const float a = 0.3f;
  for (const float step : {0.3f, 1.0f, 2.5f, 7.0f}) {
    RenderSettings s = test::settingsFor(Compositing::Accumulate, step);
    s.opacityCorrection = false;
    const Tracer tracer(cube, test::constantTF(glm::vec3(1.0f), a), s);
    const RayRecord r = tracer.trace(glm::vec3(-2.0f, 0.1f, -0.2f), glm::vec3(1, 0, 0));
    ASSERT_TRUE(r.hitBox);
    const int expectedN = int(std::ceil(16.0 / double(step) - 1e-9));
    EXPECT_EQ(r.segments, expectedN) << "step " << step;
    EXPECT_NEAR(r.A, 1.0 - std::pow(1.0 - double(a), double(r.segments)), 1e-5) << "step " << step;
    for (const SampleRecord& sample : r.samples) {
      EXPECT_FLOAT_EQ(sample.alpha, a) << "step " << step;
    }
    const double slab = 1.0 - std::pow(1.0 - double(a), 16.0);
    if (step == 1.0f) {
      EXPECT_NEAR(r.A, slab, 1e-5);
    } else {
      EXPECT_GT(std::abs(double(r.A) - slab), 1e-3) << "per-sample mode should differ from the slab at step " << step;
    }
  }
}

// Least-squares slope of log(err) against log(step).
double convergenceOrder(const std::vector<double>& steps, const std::vector<double>& errors) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = double(steps.size());
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const double x = std::log(steps[i]), y = std::log(errors[i]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

TEST(TracerAnalytic, ConvergesAsTheStepShrinksOnASmoothField) {
  // A smooth non-constant field: the error against a fine reference (float64, step 1/64) must fall
  // at least linearly with the step (midpoint sampling is second order away from kinks).
  const Volume v = test::fieldVolume(glm::ivec3(32), [](int x, int y, int z) {
    return 0.5 + 0.35 * std::sin(0.37 * x + 0.2) * std::cos(0.29 * y - 0.4) * std::sin(0.23 * z + 1.0);
  });
  const TransferFunction tf = test::rampTF(glm::vec4(0.1f, 0.3f, 0.9f, 0.0f), glm::vec4(1.0f, 0.6f, 0.1f, 0.25f));
  const Camera camera;  // the default view: every ray of an 8×8 image meets the box at a slant
  const int W = 8, H = 8;
  std::vector<glm::vec3> dirs;
  for (int py = 0; py < H; ++py)
    for (int px = 0; px < W; ++px) {
      glm::vec3 o, d;
      Tracer::pixelRay(camera, W, H, px, py, o, d);
      dirs.push_back(d);
    }
  const Tracer reference(v, tf, test::settingsFor(Compositing::Accumulate, 1.0f / 64.0f));
  std::vector<RayValue<double>> ref;
  for (const glm::vec3& d : dirs) ref.push_back(reference.castDouble(glm::dvec3(camera.eye), glm::dvec3(d)));

  const std::vector<double> steps = {2.0, 1.0, 0.5, 0.25};
  std::vector<double> errors;
  for (const double step : steps) {
    const Tracer tracer(v, tf, test::settingsFor(Compositing::Accumulate, float(step)));
    double err = 0;
    for (std::size_t i = 0; i < dirs.size(); ++i) {
      const RayValue<float> r = tracer.cast(camera.eye, dirs[i]);
      err = std::max(err, std::abs(double(r.A) - ref[i].A));
      err = std::max(err, test::maxAbs(glm::dvec3(r.C), ref[i].C));
    }
    errors.push_back(err);
  }
  const double order = convergenceOrder(steps, errors);
  std::printf("[ measured ] accumulate convergence: errors %.3g %.3g %.3g %.3g at steps 2 1 0.5 0.25, order %.2f\n",
              errors[0], errors[1], errors[2], errors[3], order);
  EXPECT_GE(order, 0.8);
  EXPECT_LT(errors.back(), errors.front());
  EXPECT_GT(errors.front(), 1e-5) << "the field is too easy to show convergence";
}

TEST(TracerAnalytic, AverageOfALinearRampIsItsMean) {
  // Voxel i holds i/(n−1), so along x the reconstructed density is g/(n−1), clamped to [0,1]
  // beyond the first and last voxel centres (§2). The ray runs along x; Average is the plain mean
  // of the N midpoint samples (§4, §6), zero densities included.
  const int n = 32;
  const glm::ivec3 dims(n, 4, 4);
  const Volume v = test::fieldVolume(dims, [n](int x, int, int) { return double(x) / double(n - 1); });
  const glm::dvec3 e = test::worldExtent(dims);
  const double delta = test::voxelSize(dims);
  auto density = [&](double worldX) {  // the ramp at world x (exact, §2)
    const double g = (worldX + e.x / 2) / e.x * n - 0.5;
    return std::clamp(g / (n - 1), 0.0, 1.0);
  };
  struct Case {
    double startX, endX;  // world; the end is a geometry cut when inside the box
  };
  const Case cases[] = {{-2.0, 2.0},  // the whole chord
                        {test::worldOfVoxel({0, 0, 0}, dims).x, test::worldOfVoxel({n - 1, 0, 0}, dims).x},
                        {test::worldOfVoxel({3.3, 0, 0}, dims).x, test::worldOfVoxel({20.0, 0, 0}, dims).x},
                        {-2.0, test::worldOfVoxel({9.7, 0, 0}, dims).x}};
  for (const float step : {0.3f, 1.0f, 2.5f, 10.0f}) {
    const Tracer tracer(v, test::densityReadoutTF(), test::settingsFor(Compositing::Average, step));
    for (const Case& c : cases) {
      const glm::dvec3 origin(c.startX, 0.01, -0.02);
      const double t0 = std::max(0.0, -e.x / 2 - c.startX);
      const double tExit = e.x / 2 - c.startX;
      const double t1 = std::min(tExit, c.endX - c.startX);
      const double tGeom = c.endX < e.x / 2 ? c.endX - c.startX : std::numeric_limits<double>::infinity();
      // The spec's samples: N = ceil(len/Δ), segment k = [kΔ, min((k+1)Δ, len)], sampled at its midpoint.
      const double len = t1 - t0, dt = double(step) * delta;
      const int N = int(std::ceil(len / dt - 1e-9));
      double sum = 0;
      for (int k = 0; k < N; ++k) {
        const double mid = 0.5 * (k * dt + std::min((k + 1) * dt, len));
        sum += density(origin.x + t0 + mid);
      }
      const double expected = sum / N;
      const RayRecord r = tracer.trace(glm::vec3(origin), glm::vec3(1, 0, 0), float(tGeom));
      ASSERT_TRUE(r.hitBox);
      EXPECT_EQ(r.segments, N) << "step " << step << ", start " << c.startX;
      EXPECT_NEAR(r.C.x, expected, 2e-5) << "step " << step << ", from x = " << c.startX << " to " << c.endX;
      EXPECT_FLOAT_EQ(r.A, 1.0f);
      // Cross-check the samples themselves against the exact ramp.
      for (const SampleRecord& s : r.samples) {
        EXPECT_NEAR(s.density, density(double(s.position.x)), 2e-5);
      }
    }
  }
}

TEST(TracerAnalytic, MaximumFindsASingleBrightVoxel) {
  // One voxel of density 1 at the centre of a 9³ grid. Along x at step 1 the midpoints land on
  // voxel centres, so the ray through it samples density 1: Maximum = TF(1); a ray two voxels away
  // sees only zeros: TF(0). At step 0.3 the nearest midpoint is 0.15 voxels off: d_max = 0.85.
  Volume v(glm::ivec3(9), DType::UInt8);
  v.setDensity(4, 4, 4, 1.0f);
  const glm::vec4 at0(0.1f, 0.2f, 0.3f, 0.05f), at1(0.9f, 0.5f, 0.2f, 0.8f);
  const TransferFunction tf = test::rampTF(at0, at1);
  const Tracer tracer(v, tf, test::settingsFor(Compositing::Maximum, 1.0f));
  const RayValue<float> through = tracer.cast(glm::vec3(-3.0f, 0.0f, 0.0f), glm::vec3(1, 0, 0));
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(through.C[c], at1[c] * at1.w, 1e-6) << "channel " << c;
  }
  EXPECT_NEAR(through.A, at1.w, 1e-6);
  const float away = float(test::worldOfVoxel({4, 2, 4}, v.dims()).y);
  const RayValue<float> far = tracer.cast(glm::vec3(-3.0f, away, 0.0f), glm::vec3(1, 0, 0));
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(far.C[c], at0[c] * at0.w, 1e-6) << "channel " << c;
  }
  EXPECT_NEAR(far.A, at0.w, 1e-6);
  // Along the other axes too.
  for (const glm::vec3 dir : {glm::vec3(0, 1, 0), glm::vec3(0, 0, -1)}) {
    const RayValue<float> r = tracer.cast(-3.0f * dir, dir);
    EXPECT_NEAR(r.A, at1.w, 1e-6) << dir.x << "," << dir.y << "," << dir.z;
  }

  const Tracer readout(v, test::densityReadoutTF(), test::settingsFor(Compositing::Maximum, 0.3f));
  const RayValue<float> off = readout.cast(glm::vec3(-3.0f, 0.0f, 0.0f), glm::vec3(1, 0, 0));
  EXPECT_NEAR(off.C.x, 0.85, 1e-5);
}

TEST(TracerAnalytic, FirstHitLandsOnTheIsoSphere) {
  // density = clamp(1 − r/R0) in float32; iso v puts the surface on the sphere r = R0(1 − v). The
  // refined hit must lie within a quarter voxel of the analytic ray–sphere intersection.
  const int n = 64;
  const glm::ivec3 dims(n);
  const double R0 = 0.45, iso = 0.5, radius = R0 * (1.0 - iso);
  const Volume v = test::fieldVolume(
      dims, [&](int x, int y, int z) { return 1.0 - glm::length(test::worldOfVoxel(glm::dvec3(x, y, z), dims)) / R0; });
  const double delta = test::voxelSize(dims);
  const TransferFunction tf = test::rampTF(glm::vec4(0.2f, 0.4f, 0.6f, 0.1f), glm::vec4(0.8f, 0.6f, 0.4f, 0.9f));
  const glm::vec4 tfIso = tf.evaluate(float(iso));

  struct Ray {
    glm::dvec3 origin, dir;
  };
  std::vector<Ray> rays;
  for (const double b : {0.0, 0.05, 0.1, 0.15}) rays.push_back({{b, 0.5 * b, 2.0}, {0, 0, -1}});
  for (const glm::dvec3 aim : {glm::dvec3(0.0), glm::dvec3(0.07, -0.05, 0.02), glm::dvec3(-0.1, 0.08, 0.0)}) {
    const glm::dvec3 eye(1.6, 1.1, 1.9);
    rays.push_back({eye, glm::normalize(aim - eye)});
  }
  for (const float step : {0.5f, 1.0f, 2.0f}) {
    RenderSettings s = test::settingsFor(Compositing::First, step);
    s.isoValue = float(iso);
    const Tracer tracer(v, tf, s);
    for (const Ray& ray : rays) {
      // |o + t·d|² = radius², first root.
      const double bq = glm::dot(ray.origin, ray.dir);
      const double cq = glm::dot(ray.origin, ray.origin) - radius * radius;
      const double expected = -bq - std::sqrt(bq * bq - cq);
      const RayRecord r = tracer.trace(glm::vec3(ray.origin), glm::vec3(ray.dir));
      ASSERT_TRUE(r.surfaceHit) << "step " << step;
      EXPECT_NEAR(r.tHit, expected, 0.25 * delta)
          << "step " << step << ", origin " << ray.origin.x << "," << ray.origin.y << "," << ray.origin.z;
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(r.C[c], tfIso[c], 1e-5);
      }
      EXPECT_EQ(r.A, 1.0f);
      EXPECT_EQ(r.pixel, r.C);
    }
    // A ray that passes the sphere by: no crossing, background.
    const RayRecord miss = tracer.trace(glm::vec3(0.3f, 0.0f, 2.0f), glm::vec3(0, 0, -1));
    EXPECT_TRUE(miss.hitBox);
    EXPECT_FALSE(miss.surfaceHit);
    EXPECT_EQ(miss.A, 0.0f);
    EXPECT_EQ(miss.pixel, s.background);
    // Starting inside the surface: d_0 ≥ v, the hit is sample 0's midpoint (§6).
    const RayRecord inside = tracer.trace(glm::vec3(0.0f), glm::vec3(0, 0, 1));
    ASSERT_TRUE(inside.surfaceHit);
    EXPECT_EQ(inside.terminatedAt, 0);
    EXPECT_NEAR(inside.tHit, 0.5 * step * delta, 1e-6);
  }
}

TEST(TracerAnalytic, LightingOfAPlanarGradientIsBlinnPhong) {
  // d = 0.01·x + 0.02·y (voxel indices) is reproduced exactly by trilinear reconstruction, so the
  // central-difference gradient is (0.01, 0.02, 0) per voxel everywhere inside. The voxels are
  // 1/32 × 1/16 × 1/32 world units (spacing 1×2×1 on 32×16×24), so per world unit it is
  // (0.32, 0.32, 0) and N = −(1, 1, 0)/√2 (§7: divided by the world size of a voxel per axis).
  const glm::ivec3 dims(32, 16, 24);
  const Volume v = test::fieldVolume(
      dims, [](int x, int y, int) { return 0.01 * x + 0.02 * y; }, glm::vec3(1, 2, 1));
  const glm::vec3 c(0.4f, 0.5f, 0.6f);
  const glm::dvec3 N = -glm::normalize(glm::dvec3(1, 1, 0));
  const double ka = 0.25, kd = 0.75, ks = 0.25, shininess = 32;
  struct Case {
    const char* name;
    glm::dvec3 dir;
    bool pointLight;
  };
  const Case cases[] = {{"facing the normal", glm::normalize(glm::dvec3(1, 1, 0)), false},
                        {"from the other side (two-sided)", glm::normalize(glm::dvec3(-1, -1, 0)), false},
                        {"from the other side, point light", glm::normalize(glm::dvec3(-1, -0.4, 0.2)), true},
                        {"along x", {1, 0, 0}, false},
                        {"oblique", glm::normalize(glm::dvec3(0.3, 0.9, -0.4)), false},
                        {"point light", glm::normalize(glm::dvec3(1, 0.2, 0.1)), true}};
  int checked = 0;
  for (const Case& k : cases) {
    RenderSettings s = test::settingsFor(Compositing::Accumulate, 0.5f);
    s.lighting = true;
    const glm::dvec3 light(0.9, -1.2, 0.4);
    if (k.pointLight) s.pointLight = glm::vec3(light);
    const Tracer tracer(v, test::constantTF(c, 0.1f), s);
    const glm::dvec3 origin = -2.0 * k.dir;
    const RayRecord r = tracer.trace(glm::vec3(origin), glm::vec3(k.dir));
    ASSERT_TRUE(r.hitBox) << k.name;
    for (const SampleRecord& x : r.samples) {
      const glm::vec3 g = x.voxelCoord;
      // Central differences read one voxel either side: stay clear of the clamped border.
      bool inside = true;
      for (int i = 0; i < 3; ++i) inside = inside && g[i] > 1.5f && g[i] < float(dims[i]) - 2.5f;
      if (!inside) continue;
      const glm::dvec3 V = -k.dir;
      const glm::dvec3 L = k.pointLight ? glm::normalize(light - glm::dvec3(x.position)) : V;
      const glm::dvec3 H = glm::normalize(L + V);
      const double diffuse = std::abs(glm::dot(N, L)), specular = std::pow(std::abs(glm::dot(N, H)), shininess);
      for (int ch = 0; ch < 3; ++ch) {
        const double expected = double(c[ch]) * (ka + kd * diffuse) + ks * specular;
        EXPECT_NEAR(x.shadedColor[ch], expected, 1e-4) << k.name << ", t = " << x.t << ", channel " << ch;
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 40);
}

}  // namespace
}  // namespace vvrt
