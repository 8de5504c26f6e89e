// ctest-labels: unit
// The two compiled copies of the march (baseline x86-64 and x86-64-v3, tracer_simd.cpp) give the
// same bits: the same scenes rendered, traced and cast through both in one process, compared
// byte for byte. Every compositing method, lit and unlit, each stored type (the uint8 one takes
// the AVX2 gather), jitter, empty-space skipping, a point light, opacity correction off.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "vvrt/raycast/error.h"
#include "vvrt/raycast/tracer.h"
#include "vvrt/tests/support/method_cases.h"

namespace vvrt {
namespace {

// Two blobs, a ramp and fine ripples: every density range and gradient direction occurs.
float field(glm::ivec3 dims, int x, int y, int z) {
  const glm::dvec3 p = (glm::dvec3(x, y, z) + 0.5) / glm::dvec3(dims);
  const glm::dvec3 a = p - glm::dvec3(0.42, 0.47, 0.5), b = p - glm::dvec3(0.7, 0.6, 0.33);
  const double d = 0.85 * std::exp(-glm::dot(a, a) / 0.04) + 0.6 * std::exp(-glm::dot(b, b) / 0.008) + 0.15 * p.x +
                   0.05 * std::sin(40.0 * p.y) * std::sin(31.0 * p.z);
  return float(d);
}

// Odd sizes, so that rays meet every edge case of the last cell, and anisotropic spacing.
Volume volumeOf(DType type) {
  const glm::ivec3 dims(23, 19, 21);
  Volume v(dims, type, glm::vec3(1.0f, 1.2f, 0.9f));
  // int16 and float32 map a value range to [0,1]. The float32 one is narrowed after filling,
  // so that the tracer clamps densities on both ends.
  if (type == DType::Int16) v.setValueRange(-1200.0f, 3100.0f);
  if (type == DType::Float32) v.setValueRange(0.05f, 0.95f);
  for (int z = 0; z < dims.z; ++z)
    for (int y = 0; y < dims.y; ++y)
      for (int x = 0; x < dims.x; ++x) v.setDensity(x, y, z, field(dims, x, y, z));
  if (type == DType::Float32) v.setValueRange(0.1f, 0.85f);
  return v;
}

TransferFunction tf() {
  return TransferFunction({ControlPoint{0.0f, {0.0f, 0.0f, 0.0f, 0.0f}}, ControlPoint{0.25f, {0.0f, 0.0f, 0.0f, 0.0f}},
                           ControlPoint{0.35f, {0.2f, 0.4f, 0.9f, 0.08f}}, ControlPoint{0.6f, {1.0f, 0.7f, 0.2f, 0.4f}},
                           ControlPoint{0.6f, {0.9f, 0.2f, 0.1f, 0.6f}}, ControlPoint{1.0f, {1.0f, 1.0f, 1.0f, 0.9f}}});
}

const Camera kCamera{glm::vec3(0.95f, 0.65f, 1.35f), glm::vec3(0.02f, -0.03f, 0.01f), glm::vec3(0, 1, 0), 38.0f};
constexpr int kWidth = 37, kHeight = 29;

struct Case {
  std::string name;
  RenderSettings settings;
};

std::vector<Case> cases() {
  std::vector<Case> out;
  RenderSettings base;
  base.opacityCutoff = 0.7f;
  base.isoValue = 0.45f;
  base.background = glm::vec3(0.1f, 0.5f, 0.8f);
  for (RenderSettings s : test::everyMethodUnlitAndLit(base)) {
    for (const bool skipAndErt : {false, true}) {
      for (const bool jitter : {false, true}) {
        s.stepVoxels = skipAndErt ? 0.6f : 1.3f;
        s.jitter = jitter;
        s.skipEmptySpace = skipAndErt;  // takes effect for Accumulate only
        s.earlyTermination = skipAndErt;
        out.push_back({std::string(toString(s.compositing)) + (s.lighting ? " lit" : "") + (jitter ? " jitter" : "") +
                           (skipAndErt ? " skip+ERT step 0.6" : " step 1.3"),
                       s});
      }
    }
  }
  RenderSettings point;
  point.lighting = true;
  point.pointLight = glm::vec3(1.5f, 1.0f, -0.5f);
  out.push_back({"accumulate, point light", point});
  RenderSettings perSample;
  perSample.opacityCorrection = false;
  perSample.stepVoxels = 2.5f;
  out.push_back({"accumulate, per-sample alpha", perSample});
  return out;
}

bool sameBytes(const void* a, const void* b, std::size_t n) { return std::memcmp(a, b, n) == 0; }

// The first differing pixel, for the failure message.
std::string firstDifference(const Image& a, const Image& b) {
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    if (!sameBytes(&a.pixels[i], &b.pixels[i], sizeof(glm::vec3))) {
      std::ostringstream text;
      text.precision(9);
      text << "pixel (" << i % std::size_t(a.width) << ", " << i / std::size_t(a.width) << "): baseline "
           << a.pixels[i].x << " " << a.pixels[i].y << " " << a.pixels[i].z << ", x86-64-v3 " << b.pixels[i].x << " "
           << b.pixels[i].y << " " << b.pixels[i].z;
      return text.str();
    }
  }
  return "none";
}

class SimdPaths : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!simdPathSupported(SimdPath::X86_64_V3)) {
      GTEST_SKIP() << "this CPU or build has no x86-64-v3 copy of the march: only the baseline one runs";
    }
  }
};

TEST_F(SimdPaths, ImagesAreByteIdentical) {
  int compared = 0;
  for (const DType type : {DType::UInt8, DType::UInt16, DType::Int16, DType::Float32}) {
    const Volume volume = volumeOf(type);
    for (const Case& c : cases()) {
      SCOPED_TRACE(std::string(toString(type)) + ", " + c.name);
      Tracer baseline(volume, tf(), c.settings), v3(volume, tf(), c.settings);
      baseline.useSimdPath(SimdPath::Baseline);
      v3.useSimdPath(SimdPath::X86_64_V3);
      ImageRenderOptions options;
      options.threads = 2;
      options.tileSize = 8;
      RenderStats statsBaseline, statsV3;
      const Image a = baseline.render(kCamera, kWidth, kHeight, options, &statsBaseline);
      const Image b = v3.render(kCamera, kWidth, kHeight, options, &statsV3);
      ASSERT_EQ(a.pixels.size(), b.pixels.size());
      EXPECT_TRUE(sameBytes(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(glm::vec3)))
          << "first difference: " << firstDifference(a, b);
      EXPECT_EQ(statsBaseline.samples, statsV3.samples);
      EXPECT_EQ(statsBaseline.simdPath, SimdPath::Baseline);
      EXPECT_EQ(statsV3.simdPath, SimdPath::X86_64_V3);
      ++compared;
    }
  }
  EXPECT_EQ(compared, 4 * 34);
}

// The per-sample records (the path the virtual screen and the ray panel use) and the double
// precision reference, ray by ray.
TEST_F(SimdPaths, RecordsAndDoubleCastsAreByteIdentical) {
  std::size_t samples = 0;
  for (const DType type : {DType::UInt8, DType::Float32}) {
    const Volume volume = volumeOf(type);
    for (const Case& c : cases()) {
      SCOPED_TRACE(std::string(toString(type)) + ", " + c.name);
      Tracer baseline(volume, tf(), c.settings), v3(volume, tf(), c.settings);
      baseline.useSimdPath(SimdPath::Baseline);
      v3.useSimdPath(SimdPath::X86_64_V3);
      for (const glm::ivec2 px : {glm::ivec2(18, 14), glm::ivec2(5, 20), glm::ivec2(30, 9)}) {
        const RayRecord a = baseline.tracePixel(kCamera, kWidth, kHeight, px.x, px.y);
        const RayRecord b = v3.tracePixel(kCamera, kWidth, kHeight, px.x, px.y);
        ASSERT_EQ(a.samples.size(), b.samples.size());
        samples += a.samples.size();
        for (std::size_t k = 0; k < a.samples.size(); ++k) {
          EXPECT_TRUE(sameBytes(&a.samples[k], &b.samples[k], sizeof(SampleRecord))) << "sample " << k;
        }
        EXPECT_TRUE(sameBytes(&a.pixel, &b.pixel, sizeof(glm::vec3)));
        const glm::dvec3 direction = glm::dvec3(a.direction);
        const RayValue<double> da = baseline.castDouble(glm::dvec3(a.origin), direction);
        const RayValue<double> db = v3.castDouble(glm::dvec3(a.origin), direction);
        EXPECT_TRUE(sameBytes(&da.pixel, &db.pixel, sizeof(glm::dvec3)));
        EXPECT_EQ(da.samplesTaken, db.samplesTaken);
      }
    }
  }
  EXPECT_GT(samples, 2000u);  // the rays cross the volume
}

// A tracer takes the default path; useSimdPath changes it and the stats say which ran.
TEST(SimdPath, TracerReportsThePathThatRan) {
  const Volume volume = volumeOf(DType::UInt8);
  Tracer tracer(volume, tf(), RenderSettings{});
  EXPECT_EQ(tracer.simdPath(), defaultSimdPath());
  tracer.useSimdPath(SimdPath::Baseline);
  RenderStats stats;
  stats.simdPath = SimdPath::X86_64_V3;
  tracer.render(kCamera, 8, 8, {}, &stats);
  EXPECT_EQ(stats.simdPath, SimdPath::Baseline);
  EXPECT_STREQ(toString(SimdPath::Baseline), "baseline");
  EXPECT_STREQ(toString(SimdPath::X86_64_V3), "x86-64-v3");
  if (!simdPathSupported(SimdPath::X86_64_V3)) {
    EXPECT_THROW(tracer.useSimdPath(SimdPath::X86_64_V3), InputError);
  }
}

}  // namespace
}  // namespace vvrt
