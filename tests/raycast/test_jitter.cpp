// ctest-labels: unit
// Jitter anchored to the volume (RenderSettings::jitter, RENDERING.md §4 with the grid offset): the
// first segment is [t0, t0 + jΔ], then full steps, j a hash of the entry voxel. The slab still
// transmits exactly (1 − a)^L, j depends on the entry voxel alone (the same for both eyes), differs
// across voxels, and the image changes while staying a valid accumulation.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

#include "vvrt/raycast/procedural.h"
#include "vvrt/raycast/tracer.h"
#include "vvrt/tests/support/test_volumes.h"

namespace vvrt {
namespace {

RenderSettings jittered(float step) {
  RenderSettings s = test::settingsFor(Compositing::Accumulate, step);
  s.jitter = true;
  return s;
}

// j of a traced ray from its records: the first segment is jΔ long when j > 0 (and the ray is
// longer than it); a full first segment means j = 0.
double jitterOf(const RayRecord& r, double dt) {
  if (r.samples.size() < 2) return -1.0;
  const double first = double(r.samples[0].segmentLength) / dt;
  return first >= 1.0 - 1e-5 ? 0.0 : first;
}

TEST(Jitter, SlabStillTransmitsExactly) {
  const Volume cube = test::constantVolume(glm::ivec3(16), 1.0f);
  const double voxel = 1.0 / 16.0;
  const glm::dvec3 e = test::worldExtent(cube.dims());
  const glm::dvec3 origins[] = {{-2.0, 0.1, -0.2}, {-1.0, -1.0, -1.0}, {-1.3, 0.4, 0.9}, {0.1, 0.02, -0.05}};
  const glm::dvec3 dirs[] = {{1, 0, 0},
                             glm::normalize(glm::dvec3(1)),
                             glm::normalize(glm::dvec3(1, -0.31, -0.62)),
                             glm::normalize(glm::dvec3(0.8, 0.3, -0.2))};
  int partialFirst = 0;
  for (const float a : {0.05f, 0.3f, 0.9f}) {
    for (const float step : {0.3f, 1.0f, 2.5f, 7.0f}) {
      const Tracer tracer(cube, test::constantTF(glm::vec3(1.0f), a), jittered(step));
      for (int i = 0; i < 4; ++i) {
        double t0 = 0, t1 = 0;
        ASSERT_TRUE(test::chord(origins[i], dirs[i], -e * 0.5, e * 0.5, t0, t1));
        const double L = (t1 - t0) / voxel;
        const double expectedA = 1.0 - std::pow(1.0 - double(a), L);
        const RayValue<float> v = tracer.cast(glm::vec3(origins[i]), glm::vec3(dirs[i]));
        EXPECT_NEAR(v.A, expectedA, 1e-5) << "ray " << i << " step " << step << " a " << a;
        const RayRecord r = tracer.trace(glm::vec3(origins[i]), glm::vec3(dirs[i]));
        double sum = 0;
        for (const SampleRecord& s : r.samples) sum += double(s.segmentLength);
        EXPECT_NEAR(sum, t1 - t0, 1e-5) << "segment lengths must sum to the chord";
        if (jitterOf(r, double(step) * voxel) > 0.0) ++partialFirst;
      }
    }
  }
  EXPECT_GT(partialFirst, 0) << "no ray was jittered";
}

TEST(Jitter, SameEntryVoxelSameOffsetFromBothEyes) {
  // Two eyes 6 cm apart (the volume is 1 unit = 1 m wide here), aimed at the same entry points:
  // the rays enter through the same voxels from different origins and directions.
  const Volume cube = test::constantVolume(glm::ivec3(32), 0.5f);
  const Tracer tracer(cube, test::constantTF(glm::vec3(1.0f), 0.1f), jittered(1.0f));
  const double dt = 1.0 / 32.0;
  const glm::vec3 left(-0.03f, 0.2f, 2.0f), right(0.03f, 0.2f, 2.0f);
  int compared = 0;
  for (int y = 0; y < 8; ++y) {
    for (int x = 0; x < 8; ++x) {
      // A point well inside entry voxel (x, y) of the z = +0.5 face (voxel centres at (i + ½)/32 − ½).
      const glm::vec3 target((float(4 * x) + 0.5f) / 32.0f - 0.5f + 0.003f,
                             (float(4 * y) + 0.5f) / 32.0f - 0.5f - 0.002f, 0.5f);
      const RayRecord a = tracer.trace(left, glm::normalize(target - left));
      const RayRecord b = tracer.trace(right, glm::normalize(target - right));
      ASSERT_TRUE(a.hitBox && b.hitBox);
      ASSERT_GE(a.samples.size(), 2u);
      EXPECT_NEAR(jitterOf(a, dt), jitterOf(b, dt), 1e-4) << "entry voxel " << 4 * x << "," << 4 * y;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 64);
}

TEST(Jitter, OffsetDiffersAcrossVoxels) {
  const Volume cube = test::constantVolume(glm::ivec3(32), 0.5f);
  const Tracer tracer(cube, test::constantTF(glm::vec3(1.0f), 0.1f), jittered(1.0f));
  const double dt = 1.0 / 32.0;
  std::set<long> seen;
  for (int y = 0; y < 16; ++y) {
    for (int x = 0; x < 16; ++x) {
      const glm::vec3 origin((float(x) + 0.5f) / 32.0f - 0.5f, (float(y) + 0.5f) / 32.0f - 0.5f, 2.0f);
      const RayRecord r = tracer.trace(origin, glm::vec3(0, 0, -1));
      const double j = jitterOf(r, dt);
      ASSERT_GE(j, 0.0);
      ASSERT_LT(j, 1.0);
      seen.insert(std::lround(j * 1000.0));
    }
  }
  EXPECT_GT(seen.size(), 200u) << "j should look random across 256 entry voxels";
}

TEST(Jitter, AccumulationStaysValidAndTheImageChanges) {
  const Volume volume = makeBuiltinVolume("marschner-lobb");
  const TransferFunction tf = TransferFunction::preset("ml");
  Camera camera;
  RenderSettings off;
  RenderSettings on = off;
  on.jitter = true;
  // Records: A in [0,1], non-decreasing, on a few pixels.
  const Tracer tracer(volume, tf, on);
  for (int p = 0; p < 16; ++p) {
    const RayRecord r = tracer.tracePixel(camera, 16, 16, p, (p * 7) % 16);
    float previous = 0.0f;
    for (const SampleRecord& s : r.samples) {
      EXPECT_GE(s.A, 0.0f);
      EXPECT_LE(s.A, 1.0f);
      EXPECT_GE(s.A, previous);
      previous = s.A;
    }
  }
  const Image a = Tracer(volume, tf, off).render(camera, 64, 64);
  const Image b = tracer.render(camera, 64, 64);
  ASSERT_EQ(a.pixels.size(), b.pixels.size());
  int differ = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    if (glm::any(glm::notEqual(a.pixels[i], b.pixels[i]))) ++differ;
  }
  EXPECT_GT(differ, 100) << "jitter on should change the image";
  // Empty-space skipping still changes nothing with the grid offset.
  RenderSettings noSkip = on;
  noSkip.skipEmptySpace = false;
  const Image c = Tracer(volume, tf, noSkip).render(camera, 64, 64);
  for (std::size_t i = 0; i < b.pixels.size(); ++i) ASSERT_EQ(b.pixels[i], c.pixels[i]) << "pixel " << i;
}

TEST(Jitter, OffIsTheDefault) { EXPECT_FALSE(RenderSettings{}.jitter); }

}  // namespace
}  // namespace vvrt
