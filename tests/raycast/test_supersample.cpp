// ctest-labels: unit
// Super-sampling k×k per pixel (RENDERING.md §3): k = 1 is the one centre ray per pixel, bit for
// bit; k = 2 and 3 make each pixel the mean of k² rays through (px + (i+0.5)/k, py + (j+0.5)/k),
// here recomputed from §3's formula and single rays, independently of the tracer's pixel loop.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "vvrt/raycast/error.h"
#include "vvrt/raycast/scene.h"
#include "vvrt/raycast/tracer.h"
#include "vvrt/tests/support/test_volumes.h"

namespace vvrt {
namespace {

// Sharp-edged structure (a ball and a slab), so neighbouring sub-rays see different things and
// the mean differs from the centre ray.
Volume edgeVolume() {
  const glm::ivec3 dims(24, 20, 22);
  return test::fieldVolume(dims, [dims](int x, int y, int z) {
    const glm::dvec3 p = (glm::dvec3(x, y, z) + 0.5) / glm::dvec3(dims);
    const glm::dvec3 a = p - glm::dvec3(0.45, 0.5, 0.5);
    return (glm::dot(a, a) < 0.06 ? 0.8 : 0.0) + (p.y > 0.75 ? 0.4 : 0.0);
  });
}

TransferFunction edgeTF() {
  return TransferFunction({ControlPoint{0.0f, {0.0f, 0.0f, 0.0f, 0.0f}}, ControlPoint{0.3f, {0.2f, 0.5f, 0.9f, 0.2f}},
                           ControlPoint{0.7f, {1.0f, 0.6f, 0.2f, 0.6f}}, ControlPoint{1.0f, {1.0f, 1.0f, 1.0f, 0.9f}}});
}

const Camera kCamera{glm::vec3(0.8f, 0.6f, 1.4f), glm::vec3(0.0f), glm::vec3(0, 1, 0), 38.0f};
constexpr int kW = 11, kH = 8;

// Empty-space skipping off, and on in a test of its own: the pixel is the mean either way.
RenderSettings settingsFor(Compositing c, bool skipEmpty = false) {
  RenderSettings s = test::settingsFor(c, 0.9f);
  s.background = glm::vec3(0.1f, 0.3f, 0.6f);
  s.skipEmptySpace = skipEmpty;
  return s;
}

bool sameBits(glm::vec3 a, glm::vec3 b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// §3 written out here, not through CameraFrame or the core: the direction through image point
// (x, y) (pixel corners at integers, y down).
glm::vec3 directionThrough(const Camera& c, double x, double y, int W, int H) {
  const glm::dvec3 F = glm::normalize(glm::dvec3(c.target - c.eye));
  const glm::dvec3 R = glm::normalize(glm::cross(F, glm::dvec3(c.up)));
  const glm::dvec3 U = glm::cross(R, F);
  const double t = std::tan(glm::radians(double(c.fovDegrees)) / 2.0);
  const double sx = (2.0 * x / W - 1.0) * t * W / H, sy = (1.0 - 2.0 * y / H) * t;
  return glm::vec3(glm::normalize(sx * R + sy * U + F));
}

TEST(Supersample, OneRayPerPixelIsTheRenderAsItWasToTheBit) {
  const Volume volume = edgeVolume();
  for (const Compositing c : {Compositing::Accumulate, Compositing::Maximum, Compositing::First}) {
    const Tracer tracer(volume, edgeTF(), settingsFor(c));
    ImageRenderOptions plain, one;
    one.supersample = 1;
    const Image a = tracer.render(kCamera, kW, kH, plain), b = tracer.render(kCamera, kW, kH, one);
    const std::vector<RayRecord> records = tracer.traceScreen(kCamera, kW, kH, 1);
    ASSERT_EQ(records.size(), std::size_t(kW * kH));
    for (int py = 0; py < kH; ++py) {
      for (int px = 0; px < kW; ++px) {
        const std::size_t i = std::size_t(py * kW + px);
        glm::vec3 o, d;
        Tracer::pixelRay(kCamera, kW, kH, px, py, o, d);
        const glm::vec3 centre = tracer.cast(o, d).pixel;
        // k = 1 is the render as it was, to the bit; and the centre ray (the render's batched march
        // and cast() agree to a few ulp of the colour).
        EXPECT_TRUE(sameBits(b.pixels[i], a.pixels[i])) << toString(c) << " pixel " << px << "," << py;
        EXPECT_LT(glm::length(a.pixels[i] - centre), 2e-5f) << toString(c) << " pixel " << px << "," << py;
        EXPECT_TRUE(sameBits(records[i].pixel, tracer.tracePixel(kCamera, kW, kH, px, py).pixel));
        EXPECT_TRUE(sameBits(superSampledPixel(records, i, 1), records[i].pixel));
        glm::vec3 so, sd;
        Tracer::subPixelRay(kCamera, kW, kH, px, py, 1, 0, so, sd);
        EXPECT_TRUE(sameBits(sd, d));
      }
    }
  }
}

TEST(Supersample, APixelIsTheMeanOfItsSubRaysComputedIndependently) {
  const Volume volume = edgeVolume();
  for (const int k : {2, 3}) {
    const Tracer tracer(volume, edgeTF(), settingsFor(Compositing::Accumulate));
    ImageRenderOptions options;
    options.supersample = k;
    RenderStats stats;
    const Image image = tracer.render(kCamera, kW, kH, options, &stats);
    EXPECT_EQ(stats.rays, std::uint64_t(kW * kH * k * k));
    const Image centre = tracer.render(kCamera, kW, kH);
    const std::vector<RayRecord> records = tracer.traceScreen(kCamera, kW, kH, k);
    ASSERT_EQ(records.size(), std::size_t(kW * kH * k * k));
    int differFromCentre = 0;
    for (int py = 0; py < kH; ++py) {
      for (int px = 0; px < kW; ++px) {
        glm::dvec3 sum(0.0);
        for (int j = 0; j < k; ++j) {
          for (int i = 0; i < k; ++i) {
            const glm::vec3 d = directionThrough(kCamera, px + (i + 0.5) / k, py + (j + 0.5) / k, kW, kH);
            sum += glm::dvec3(tracer.cast(kCamera.eye, d).pixel);
            // The record of that sub-ray points the same way.
            const RayRecord& r = records[superSampleIndex(kW, px, py, k, j * k + i)];
            EXPECT_LT(glm::length(r.direction - d), 1e-5f) << "k " << k << " pixel " << px << "," << py;
          }
        }
        const glm::vec3 mean(sum / double(k * k));
        const std::size_t p = std::size_t(py * kW + px);
        EXPECT_LT(glm::length(image.pixels[p] - mean), 2e-4f)
            << "k " << k << " pixel " << px << "," << py << ": " << image.pixels[p].x << " vs " << mean.x;
        // The screen's records and the image agree as the records and the render always did.
        EXPECT_LT(glm::length(superSampledPixel(records, superSampleIndex(kW, px, py, k, 0), k) - image.pixels[p]),
                  2e-6f)
            << "k " << k << " pixel " << px << "," << py;
        if (glm::length(image.pixels[p] - centre.pixels[p]) > 1e-3f) ++differFromCentre;
      }
    }
    // Not a test that cannot fail: on these edges super-sampling changes pixels.
    EXPECT_GT(differFromCentre, kW * kH / 10) << "k " << k;
  }
}

TEST(Supersample, WithEmptySpaceSkippingThePixelIsStillTheMean) {
  const Volume volume = edgeVolume();
  const Tracer tracer(volume, edgeTF(), settingsFor(Compositing::Accumulate, true));
  ImageRenderOptions options;
  options.supersample = 2;
  const Image image = tracer.render(kCamera, kW, kH, options);
  const std::vector<RayRecord> records = tracer.traceScreen(kCamera, kW, kH, 2);
  for (int py = 0; py < kH; ++py)
    for (int px = 0; px < kW; ++px)
      EXPECT_LT(glm::length(image.pixels[std::size_t(py * kW + px)] -
                            superSampledPixel(records, superSampleIndex(kW, px, py, 2, 0), 2)),
                2e-6f)
          << px << "," << py;
}

TEST(Supersample, SubRaysCrossTheirPixelOnAKByKGrid) {
  // Sub-ray (i, j) of pixel (px, py) passes through (px + (i+0.5)/k, py + (j+0.5)/k): with k = 2
  // the four rays of pixel (1, 1) of a 2×2 screen are those through the centres of a 4×4
  // screen's pixels (2, 2), (3, 2), (2, 3), (3, 3).
  const Camera c{glm::vec3(0, 0, 3), glm::vec3(0), glm::vec3(0, 1, 0), 50.0f};
  for (int sub = 0; sub < 4; ++sub) {
    glm::vec3 o, d, o4, d4;
    Tracer::subPixelRay(c, 2, 2, 1, 1, 2, sub, o, d);
    Tracer::pixelRay(c, 4, 4, 2 + sub % 2, 2 + sub / 2, o4, d4);
    EXPECT_LT(glm::length(d - d4), 1e-6f) << "sub " << sub;
  }
}

TEST(Supersample, OutOfRangeIsRefusedWithItsName) {
  const Volume volume = edgeVolume();
  const Tracer tracer(volume, edgeTF(), settingsFor(Compositing::Accumulate));
  for (const int k : {0, 4, -1}) {
    ImageRenderOptions options;
    options.supersample = k;
    try {
      (void)tracer.render(kCamera, 4, 4, options);
      ADD_FAILURE() << "accepted supersample " << k;
    } catch (const SceneError& e) {
      EXPECT_NE(std::string(e.what()).find("supersample"), std::string::npos) << e.what();
    }
  }
  VirtualScreen screen;
  screen.supersample = 4;
  EXPECT_THROW(screen.validate(), SceneError);
}

TEST(Supersample, SceneFilesCarryIt) {
  Scene s;
  s.virtualScreen.supersample = 3;
  EXPECT_EQ(sceneFromJson(sceneToJson(s), "memory").virtualScreen.supersample, 3);
  EXPECT_EQ(sceneFromJson(R"({"virtual_screen": {"supersample": 2}})", "x.json").virtualScreen.supersample, 2);
  EXPECT_EQ(sceneFromJson(R"({"virtual_screen": {"width": 4}})", "x.json").virtualScreen.supersample, 1);
  for (const char* bad : {R"({"virtual_screen": {"supersample": 4}})", R"({"virtual_screen": {"supersample": 0}})",
                          R"({"virtual_screen": {"supersample": 1.5}})"}) {
    try {
      (void)sceneFromJson(bad, "bad.json");
      ADD_FAILURE() << "accepted " << bad;
    } catch (const SceneError& e) {
      EXPECT_NE(std::string(e.what()).find("virtual_screen.supersample"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace vvrt
