// ctest-labels: golden gl
// GL vs CPU with clipping (RENDERING.md §9, §8): clip planes and a clip box cut each ray's
// interval in the shared core on both paths. An oblique plane, three planes cutting out a
// corner, a turned clip box, a plane and a box under a model transform (rotation, translation,
// scale: the world-space clip carried into box space), and a plane with the eye inside the
// volume; every compositing method, lit and unlit. Held to the §8 rule with the knife-edge
// exemption of test_golden_gl_cpu.cpp; each clip must change the CPU image (it really cuts)
// wherever the unclipped image shows anything.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "vvrt/tests/support/background_pixels.h"
#include "vvrt/tests/support/golden_harness.h"
#include "vvrt/tests/support/method_cases.h"

namespace vvrt::engine {
namespace {

using namespace golden;

struct ClipCase {
  std::string name;
  std::vector<ClipPlane> planes;
  std::optional<ClipBox> box;
  ModelTransform model;
  Camera camera = goldenCamera();
};

std::vector<ClipCase> clipCases() {
  std::vector<ClipCase> out;
  out.push_back({"oblique-plane", {ClipPlane{glm::vec3(0.6f, 0.3f, 0.75f), 0.05f}}, std::nullopt, {}});
  out.push_back({"corner-3-planes",
                 {ClipPlane{glm::vec3(-1, 0, 0), 0.0f}, ClipPlane{glm::vec3(0, -1, 0), -0.02f},
                  ClipPlane{glm::vec3(0, 0, -1), 0.1f}},
                 std::nullopt,
                 {}});
  ClipBox turned;
  turned.min = glm::vec3(-0.35f, -0.3f, -0.25f);
  turned.max = glm::vec3(0.3f, 0.25f, 0.4f);
  turned.rotationDegrees = glm::vec3(20.0f, -35.0f, 10.0f);
  out.push_back({"turned-box", {}, turned, {}});
  ModelTransform model;
  model.rotationDegrees = glm::vec3(15.0f, 40.0f, -10.0f);
  model.translation = glm::vec3(0.1f, -0.05f, 0.08f);
  model.scale = 1.2f;
  ClipBox aligned;
  aligned.min = glm::vec3(-0.2f, -0.6f, -0.6f);
  aligned.max = glm::vec3(0.6f, 0.35f, 0.6f);
  out.push_back({"model-plane-and-box", {ClipPlane{glm::vec3(0.2f, 1.0f, -0.4f), 0.1f}}, aligned, model});
  ClipCase inside{"eye-inside-plane", {ClipPlane{glm::vec3(0.0f, 0.3f, -1.0f), 0.05f}}, std::nullopt, {}};
  inside.camera.eye = glm::vec3(0.08f, 0.05f, 0.22f);
  inside.camera.target = glm::vec3(0.0f, 0.0f, -1.0f);
  inside.camera.fovDegrees = 60.0f;
  out.push_back(inside);
  return out;
}

void checkClipCases(const std::string& dataset, const std::string& preset, float iso) {
  GlHarness& gl = GlHarness::get();
  ASSERT_TRUE(gl.ready()) << gl.error();
  const Volume volume = makeBuiltinVolume(dataset);
  const TransferFunction tf = TransferFunction::preset(preset);
  std::cout << dataset << ", clipped, " << kSize << "x" << kSize << ", " << gl.info() << "\n";
  for (const ClipCase& c : clipCases()) {
    int changed = 0;
    RenderSettings clipped;
    clipped.isoValue = iso;
    clipped.clipPlanes = c.planes;
    clipped.clipBox = c.box;
    for (const RenderSettings& s : test::everyMethodUnlitAndLit(clipped)) {
      const std::string name =
          dataset + "-clip-" + c.name + "-" + toString(s.compositing) + "-light" + (s.lighting ? "On" : "Off");
      SCOPED_TRACE(name);
      const Image cpuFloat = renderCpu(volume, tf, s, c.camera, c.model);
      const std::vector<std::uint8_t> cpu = toRgb8(cpuFloat);
      const std::vector<std::uint8_t> glImage = gl.render(volume, tf, s, c.camera, VolumeFilter::Exact, c.model);
      ASSERT_EQ(glImage.size(), cpu.size());
      Agreement a = compare(glImage, cpu);
      if (a.over2 > 0) a = compare(glImage, cpu, knifeEdgePixels(volume, tf, s, c.camera, cpuFloat, c.model));
      std::cout << "  " << std::left << std::setw(60) << name << a.toString() << "\n";
      EXPECT_LE(a.maxDeltaNotExempt, 2) << a.toString();
      EXPECT_GE(a.fractionWithin1(), 0.999) << a.toString();
      if (!a.passes()) std::cout << "    diff image: " << writeDiffImage(name, glImage, cpu, kSize, kSize) << "\n";
      RenderSettings unclipped = s;
      unclipped.clipPlanes.clear();
      unclipped.clipBox.reset();
      const std::vector<std::uint8_t> whole = toRgb8(renderCpu(volume, tf, unclipped, c.camera, c.model));
      // (An image of background alone, as Average from inside Bucky, has nothing to cut.)
      if (test::nonBackgroundPixels(whole) > 0) {
        EXPECT_NE(whole, cpu) << "the clip changed nothing";
      }
      changed += whole != cpu;
    }
    EXPECT_GT(changed, 0) << c.name << ": the clip changed no image";
  }
  gl.forget(volume);
}

TEST(GoldenClip, BuckyballAgrees) { checkClipCases("buckyball", "bucky", 0.5f); }

TEST(GoldenClip, MarschnerLobbAgrees) { checkClipCases("marschner-lobb", "ml", 0.5f); }

}  // namespace
}  // namespace vvrt::engine
