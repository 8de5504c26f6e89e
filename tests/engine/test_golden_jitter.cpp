// ctest-labels: golden gl
// GL vs CPU with jitter on (RenderSettings::jitter, RENDERING.md §4 with the grid offset, §8): the
// live GLSL raycaster (exact filter) against the CPU tracer on Marschner–Lobb, Accumulate and
// First, held to the §8 rule with the same knife-edge exemption as test_golden_gl_cpu.cpp (moving
// the eye by 1e-5 may move a ray into another entry voxel, and so change its j: the model's own
// jump). Both paths hash the same entry voxel, so they sample at the same places.
#include <gtest/gtest.h>

#include "vvrt/tests/support/golden_harness.h"

namespace vvrt::engine {
namespace {

using namespace golden;

void checkJittered(Compositing method, bool lighting) {
  GlHarness& gl = GlHarness::get();
  ASSERT_TRUE(gl.ready()) << gl.error();
  const Volume volume = makeBuiltinVolume("marschner-lobb");
  const TransferFunction tf = TransferFunction::preset("ml");
  const Camera camera = goldenCamera();
  RenderSettings s;
  s.compositing = method;
  s.lighting = lighting;
  s.isoValue = 0.5f;
  s.jitter = true;
  const std::string name =
      std::string("marschner-lobb-jitter-") + toString(method) + "-light" + (lighting ? "On" : "Off");
  SCOPED_TRACE(name);
  const Image cpuFloat = renderCpu(volume, tf, s, camera);
  const std::vector<std::uint8_t> cpu = toRgb8(cpuFloat);
  const std::vector<std::uint8_t> glImage = gl.render(volume, tf, s, camera, VolumeFilter::Exact);
  gl.forget(volume);
  ASSERT_EQ(glImage.size(), cpu.size());
  Agreement a = compare(glImage, cpu);
  if (a.over2 > 0) a = compare(glImage, cpu, knifeEdgePixels(volume, tf, s, camera, cpuFloat));
  std::cout << "  " << std::left << std::setw(44) << name << a.toString() << "\n";
  EXPECT_LE(a.maxDeltaNotExempt, 2) << a.toString();
  EXPECT_GE(a.fractionWithin1(), 0.999) << a.toString();
  // And jitter really is on in both: the GL image differs from the unjittered CPU one.
  RenderSettings plain = s;
  plain.jitter = false;
  const std::vector<std::uint8_t> cpuPlain = toRgb8(renderCpu(volume, tf, plain, camera));
  EXPECT_NE(cpuPlain, glImage) << "GL image with jitter on equals the plain-grid image";
}

TEST(GoldenJitter, AccumulateAgrees) {
  checkJittered(Compositing::Accumulate, false);
  checkJittered(Compositing::Accumulate, true);
}

TEST(GoldenJitter, FirstAgrees) {
  checkJittered(Compositing::First, false);
  checkJittered(Compositing::First, true);
}

}  // namespace
}  // namespace vvrt::engine
