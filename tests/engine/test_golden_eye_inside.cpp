// ctest-labels: golden gl
// GL vs CPU with the eye inside the volume (RENDERING.md §3, §8), as in a headset: both paths
// start each ray at the eye (t0 = max(t_near, 0)), so their sample grids are the same; a near cut
// n, when given, is the core's on both (t0 = max(t_near, n/(D·F), 0)). Several eye positions
// inside Bucky, steps 0.37 and 1, every compositing method, lit and unlit, and both eyes of a
// stereo pair (asymmetric frusta: the CPU casts each pixel's ray as the live raycaster forms
// it). Held to the §8 rule with the knife-edge exemption of test_golden_gl_cpu.cpp.
// Negative control: the GL path cutting at a 0.01 near plane (what it did before rays started at
// the eye) against the CPU starting at the eye must break the rule.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "vvrt/tests/support/golden_harness.h"
#include "vvrt/tests/support/method_cases.h"

namespace vvrt::engine {
namespace {

using namespace golden;

struct InsideCamera {
  std::string name;
  Camera camera;
};

// Eyes inside Bucky's box [−0.5, 0.5]³: off centre looking at the far side, near a corner
// looking across, at the very centre, and a wide VR-like field of view.
std::vector<InsideCamera> insideCameras() {
  std::vector<InsideCamera> out;
  Camera a;
  a.eye = glm::vec3(0.08f, 0.05f, 0.22f);
  a.target = glm::vec3(0.0f, 0.0f, -1.0f);
  a.fovDegrees = 60.0f;
  out.push_back({"offcentre", a});
  Camera b;
  b.eye = glm::vec3(-0.31f, -0.27f, 0.33f);
  b.target = glm::vec3(0.4f, 0.3f, -0.6f);
  b.fovDegrees = 75.0f;
  out.push_back({"corner", b});
  Camera c;
  c.eye = glm::vec3(0.0f);
  c.target = glm::vec3(0.3f, -1.0f, 0.2f);
  c.fovDegrees = 90.0f;
  out.push_back({"centre", c});
  return out;
}

std::vector<RenderSettings> insideSettings(float step) {
  RenderSettings base;
  base.stepVoxels = step;
  base.isoValue = 0.5f;
  return test::everyMethodUnlitAndLit(base);
}

std::string settingsName(const RenderSettings& s) {
  return std::string(toString(s.compositing)) + "-step" + std::to_string(s.stepVoxels).substr(0, 4) + "-light" +
         (s.lighting ? "On" : "Off");
}

// GL against CPU, knife-edge pixels found with `cpuOf` (the CPU image of a moved camera).
Agreement judge(const std::vector<std::uint8_t>& glImage, const Image& cpuFloat, const CpuRender& cpuOf,
                const RenderSettings& s, const Camera& camera, const std::string& name) {
  const std::vector<std::uint8_t> cpu = toRgb8(cpuFloat);
  if (glImage.size() != cpu.size()) {
    ADD_FAILURE() << name << ": GL image has " << glImage.size() << " bytes, CPU " << cpu.size();
    return {};
  }
  Agreement a = compare(glImage, cpu);
  if (a.over2 > 0) a = compare(glImage, cpu, knifeEdgePixelsOf(cpuOf, s, camera, cpuFloat));
  std::cout << "  " << std::left << std::setw(52) << name << a.toString() << "\n";
  if (!a.passes()) std::cout << "    diff image: " << writeDiffImage(name, glImage, cpu, kSize, kSize) << "\n";
  return a;
}

bool insideBox(glm::vec3 p, const Volume& volume) {
  const glm::vec3 half = volume.worldExtent() * 0.5f;
  return glm::all(glm::lessThan(glm::abs(p), half));
}

TEST(GoldenEyeInside, MonoViewsAgreeAtEveryMethodAndStep) {
  GlHarness& gl = GlHarness::get();
  ASSERT_TRUE(gl.ready()) << gl.error();
  const Volume volume = makeBuiltinVolume("buckyball");
  const TransferFunction tf = TransferFunction::preset("bucky");
  std::cout << "buckyball, eye inside, " << kSize << "x" << kSize << ", " << gl.info() << "\n";
  for (const InsideCamera& c : insideCameras()) {
    ASSERT_TRUE(insideBox(c.camera.eye, volume)) << c.name;
    for (const float step : {0.37f, 1.0f}) {
      for (const RenderSettings& s : insideSettings(step)) {
        const std::string name = "inside-" + c.name + "-" + settingsName(s);
        SCOPED_TRACE(name);
        const CpuRender cpuOf = [&](const Camera& cam, const RenderSettings& rs) {
          return renderCpu(volume, tf, rs, cam);
        };
        const Agreement a = judge(gl.render(volume, tf, s, c.camera, VolumeFilter::Exact), cpuOf(c.camera, s), cpuOf, s,
                                  c.camera, name);
        EXPECT_LE(a.maxDeltaNotExempt, 2) << a.toString();
        EXPECT_GE(a.fractionWithin1(), 0.999) << a.toString();
      }
    }
  }
  gl.forget(volume);
}

// The two eyes of a desktop stereo pair (render/view.h: parallel axes, asymmetric frusta), the
// cyclopean eye inside the volume, 6.4 cm apart, converging at the target.
TEST(GoldenEyeInside, BothStereoEyesAgree) {
  GlHarness& gl = GlHarness::get();
  ASSERT_TRUE(gl.ready()) << gl.error();
  const Volume volume = makeBuiltinVolume("buckyball");
  const TransferFunction tf = TransferFunction::preset("bucky");
  const Camera camera = insideCameras()[0].camera;
  const float separation = 0.064f, convergence = glm::length(camera.target - camera.eye);
  const auto eyeView = [&](const Camera& c, int eye) {
    return stereoViews(c.eye, c.target, c.up, c.fovDegrees, glm::ivec2(kSize), separation,
                       convergence)[std::size_t(eye)];
  };
  for (int eye = 0; eye < 2; ++eye) {
    ASSERT_TRUE(insideBox(eyeView(camera, eye).eyePosition(), volume));
    for (const float step : {0.37f, 1.0f}) {
      for (const RenderSettings& s : insideSettings(step)) {
        const std::string name = std::string("inside-stereo-") + (eye == 0 ? "left-" : "right-") + settingsName(s);
        SCOPED_TRACE(name);
        const CpuRender cpuOf = [&](const Camera& cam, const RenderSettings& rs) {
          return renderCpuView(volume, tf, rs, eyeView(cam, eye), 0.0f);
        };
        const std::vector<std::uint8_t> glImage =
            gl.renderView(volume, tf, s, eyeView(camera, eye), VolumeFilter::Exact, 0.0f);
        const Agreement a = judge(glImage, cpuOf(camera, s), cpuOf, s, camera, name);
        EXPECT_LE(a.maxDeltaNotExempt, 2) << a.toString();
        EXPECT_GE(a.fractionWithin1(), 0.999) << a.toString();
      }
    }
  }
  gl.forget(volume);
}

// A near cut n (Camera::nearCut, `--near`) is the same cut on both paths, and it is a cut: the
// image differs from the uncut one.
TEST(GoldenEyeInside, NearCutAgreesAndCuts) {
  GlHarness& gl = GlHarness::get();
  ASSERT_TRUE(gl.ready()) << gl.error();
  const Volume volume = makeBuiltinVolume("buckyball");
  const TransferFunction tf = TransferFunction::preset("bucky");
  Camera camera = insideCameras()[1].camera;
  camera.nearCut = 0.15f;
  Camera uncut = camera;
  uncut.nearCut = 0.0f;
  for (const RenderSettings& s : insideSettings(1.0f)) {
    const std::string name = "inside-near0.15-" + settingsName(s);
    SCOPED_TRACE(name);
    const CpuRender cpuOf = [&](const Camera& cam, const RenderSettings& rs) { return renderCpu(volume, tf, rs, cam); };
    const std::vector<std::uint8_t> glImage = gl.render(volume, tf, s, camera, VolumeFilter::Exact);
    const Agreement a = judge(glImage, cpuOf(camera, s), cpuOf, s, camera, name);
    EXPECT_LE(a.maxDeltaNotExempt, 2) << a.toString();
    EXPECT_GE(a.fractionWithin1(), 0.999) << a.toString();
    EXPECT_NE(glImage, toRgb8(cpuOf(uncut, s))) << "the near cut changed nothing";
  }
  gl.forget(volume);
}

// The old behaviour — every ray starting on the 0.01 near plane — against rays from the eye must
// fail the rule at step 1 (the grid shifts by a fraction of a step), so the tests above can fail.
TEST(GoldenEyeInside, RaysFromTheNearPlaneFailTheRule) {
  GlHarness& gl = GlHarness::get();
  ASSERT_TRUE(gl.ready()) << gl.error();
  const Volume volume = makeBuiltinVolume("buckyball");
  const TransferFunction tf = TransferFunction::preset("bucky");
  const Camera camera = insideCameras()[0].camera;
  RenderSettings s;
  s.lighting = true;
  const View view = pinholeView(camera.eye, camera.target, camera.up, camera.fovDegrees, glm::ivec2(kSize));
  const std::vector<std::uint8_t> glImage = gl.renderView(volume, tf, s, view, VolumeFilter::Exact, std::nullopt);
  const CpuRender cpuOf = [&](const Camera& cam, const RenderSettings& rs) { return renderCpu(volume, tf, rs, cam); };
  const Agreement a = judge(glImage, cpuOf(camera, s), cpuOf, s, camera, "inside-near-plane-start-control");
  gl.forget(volume);
  EXPECT_FALSE(a.passes()) << "rays cut at the near plane went unnoticed: " << a.toString();
}

}  // namespace
}  // namespace vvrt::engine
