// ctest-labels: golden gl
// GL vs CPU golden images (RENDERING.md §8): the live GLSL raycaster (VolumePass, exact filter)
// against the CPU reference tracer, for every compositing method × lighting × early termination,
// on every bundled dataset. Agreement: max |Δ| ≤ 2/255 per channel outside knife-edge pixels and
// ≥ 99.9 % of pixels within 1/255. Knife-edge pixels are found honestly: the CPU image is rendered
// again with an input moved by 1e-5 (eye; iso value for First; cutoff with early termination), and
// a pixel whose CPU value itself moves by more than 1/255 is exempt from the max rule (counted
// and printed). The hardware-filtered fast path is measured and printed, with a loose sanity
// bound only. A negative control (the GL table built from a TF shifted by half a table entry)
// must fail the rule, so the test can fail. Failing cases write GL | CPU | diff PNGs.
//
// One OSMesa context and one VolumePass serve a whole test program (renderVolumeHeadless would
// make a context per image).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "vvrt/tests/support/golden_harness.h"
#include "vvrt/tests/support/method_cases.h"
#include "vvrt/tests/support/test_volumes.h"

namespace vvrt::engine {
namespace {

using namespace golden;

// The worst pixel outside the exempt set, explained: both 8-bit values, the CPU ray's entry and
// exit, its segment count, and the double-precision reference of the same ray.
std::string explainWorstPixel(const Volume& volume, const TransferFunction& tf, const RenderSettings& settings,
                              const Camera& camera, const std::vector<std::uint8_t>& gl,
                              const std::vector<std::uint8_t>& cpu, const std::vector<bool>& exempt) {
  std::size_t worst = 0;
  int worstDelta = -1;
  for (std::size_t i = 0; i < cpu.size() / 3; ++i) {
    if (!exempt.empty() && exempt[i]) continue;
    const int d = channelDelta(gl, cpu, i);
    if (d > worstDelta) worstDelta = d, worst = i;
  }
  const int px = int(worst % kSize), py = int(worst / kSize);
  const Tracer tracer(volume, tf, settings);
  glm::vec3 origin, direction;
  Tracer::pixelRay(camera, kSize, kSize, px, py, origin, direction);
  const RayRecord r = tracer.trace(origin, direction);
  const RayValue<double> ref = tracer.castDouble(glm::dvec3(origin), glm::dvec3(direction));
  std::ostringstream s;
  s << "pixel (" << px << "," << py << "): GL " << int(gl[3 * worst]) << "," << int(gl[3 * worst + 1]) << ","
    << int(gl[3 * worst + 2]) << " CPU " << int(cpu[3 * worst]) << "," << int(cpu[3 * worst + 1]) << ","
    << int(cpu[3 * worst + 2]) << std::setprecision(9) << "; CPU ray t0 " << r.t0 << " t1 " << r.t1 << " segments "
    << r.segments << " (chord/dt " << (r.t1 - r.t0) / (settings.stepVoxels * volume.voxelSize()) << ") surfaceHit "
    << r.surfaceHit << " tHit " << r.tHit << "; double reference pixel " << ref.pixel.x * 255 << ","
    << ref.pixel.y * 255 << "," << ref.pixel.z * 255 << " (x255), segments " << ref.segments;
  return s.str();
}

// ---- the case matrix --------------------------------------------------------------------------

struct Dataset {
  std::string name;
  std::string preset;
  float isoValue;
};

std::string caseName(const std::string& dataset, const RenderSettings& s) {
  return dataset + "-" + toString(s.compositing) + "-light" + (s.lighting ? "On" : "Off") + "-ert" +
         (s.earlyTermination ? "On" : "Off");
}

std::vector<RenderSettings> allSettings(float isoValue) {
  RenderSettings base;
  base.isoValue = isoValue;
  std::vector<RenderSettings> out;
  for (RenderSettings s : test::everyMethodUnlitAndLit(base)) {
    for (const bool ert : {false, true}) {
      s.earlyTermination = ert;
      out.push_back(s);
    }
  }
  return out;
}

struct HardwareSummary {
  int worstMax = 0;
  double worstWithin1 = 1.0;
};

// Every method × lighting × ERT on one volume, exact filter against the rule, then the hardware
// filter measured.
void checkDataset(const Volume& volume, const Dataset& d) {
  GlHarness& gl = GlHarness::get();
  ASSERT_TRUE(gl.ready()) << gl.error();
  const TransferFunction tf = TransferFunction::preset(d.preset);
  const Camera camera = goldenCamera();
  const std::vector<RenderSettings> cases = allSettings(d.isoValue);
  std::vector<std::vector<std::uint8_t>> cpuImages;
  std::size_t exemptTotal = 0;
  std::cout << d.name << " " << volume.dims().x << "x" << volume.dims().y << "x" << volume.dims().z << " "
            << toString(volume.dtype()) << ", preset " << d.preset << ", " << kSize << "x" << kSize << ", " << gl.info()
            << "\n";
  for (const RenderSettings& s : cases) {
    const std::string name = caseName(d.name, s);
    SCOPED_TRACE(name);
    const Image cpuFloat = renderCpu(volume, tf, s, camera);
    const std::vector<std::uint8_t> cpu = toRgb8(cpuFloat);
    cpuImages.push_back(cpu);
    const std::vector<std::uint8_t> glImage = gl.render(volume, tf, s, camera, VolumeFilter::Exact);
    ASSERT_EQ(glImage.size(), cpu.size());
    Agreement a = compare(glImage, cpu);
    // Only pixels that break the max rule need the (costly) knife-edge test.
    std::vector<bool> exempt;
    if (a.over2 > 0) {
      exempt = knifeEdgePixels(volume, tf, s, camera, cpuFloat);
      a = compare(glImage, cpu, exempt);
    }
    exemptTotal += a.exempt;
    std::cout << "  " << std::left << std::setw(44) << name << a.toString() << "\n";
    EXPECT_LE(a.maxDeltaNotExempt, 2) << a.toString();
    EXPECT_GE(a.fractionWithin1(), 0.999) << a.toString();
    if (!a.passes()) {
      std::cout << "    " << explainWorstPixel(volume, tf, s, camera, glImage, cpu, exempt) << "\n"
                << "    diff image: " << writeDiffImage(name, glImage, cpu, kSize, kSize) << "\n";
    }
  }
  std::cout << "  knife-edge pixels exempted on " << d.name << ": " << exemptTotal << "\n";

  // The hardware-filtered path (RENDERING.md §8: measured and reported, not held to the rule).
  HardwareSummary hw;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const RenderSettings& s = cases[i];
    const std::string name = caseName(d.name, s);
    SCOPED_TRACE(name + " (hardware filter)");
    const std::vector<std::uint8_t> glImage = gl.render(volume, tf, s, camera, VolumeFilter::Hardware);
    ASSERT_EQ(glImage.size(), cpuImages[i].size());
    const Agreement a = compare(glImage, cpuImages[i]);
    hw.worstMax = std::max(hw.worstMax, a.maxDelta);
    hw.worstWithin1 = std::min(hw.worstWithin1, a.fractionWithin1());
    std::cout << "  hw " << std::left << std::setw(41) << name << a.toString() << "\n";
    // Loose sanity bound: the fast path is a different filter, not a different picture.
    EXPECT_GE(a.fractionWithin1(), 0.95) << a.toString();
  }
  std::cout << "  hardware filter on " << d.name << ": worst max |Δ| " << hw.worstMax << "/255, worst " << std::fixed
            << std::setprecision(3) << 100.0 * hw.worstWithin1 << " % within 1/255\n";
  gl.forget(volume);
}

std::string mniPath() { return std::string(VVRT_SOURCE_DIR "/assets/volumes/mni152_t1_197x233x189_uint8.nii.gz"); }

TEST(GoldenGlCpu, MarschnerLobbAgrees) {
  checkDataset(makeBuiltinVolume("marschner-lobb"), {"marschner-lobb", "ml", 0.5f});
}

TEST(GoldenGlCpu, SphereAgrees) { checkDataset(makeBuiltinVolume("sphere"), {"sphere", "sphere", 0.5f}); }

TEST(GoldenGlCpu, BuckyballAgrees) { checkDataset(makeBuiltinVolume("buckyball"), {"buckyball", "bucky", 0.5f}); }

TEST(GoldenGlCpu, MniBrainAgrees) {
  if (!std::filesystem::exists(mniPath())) GTEST_SKIP() << "bundled MNI T1 missing: " << mniPath();
  checkDataset(loadVolume(mniPath()), {"mni152-t1", "mri", 0.3f});
}

TEST(GoldenGlCpu, SharedBuckyAgrees) {
  const std::string path = std::string(VVRT_SHARED_DATA "/bucky32x32x32.raw");
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "shared Bucky not found at " << path << " (shared data absent)";
  checkDataset(loadVolume(path), {"bucky32", "bucky", 0.5f});
}

// GL drawn with `glTf` against the CPU with `cpuTf`, judged with the knife-edge exemption.
Agreement judge(const Volume& volume, const TransferFunction& glTf, const TransferFunction& cpuTf,
                const RenderSettings& s, const std::string& name) {
  const Camera camera = goldenCamera();
  const Image cpuFloat = renderCpu(volume, cpuTf, s, camera);
  const std::vector<std::uint8_t> cpu = toRgb8(cpuFloat);
  const std::vector<std::uint8_t> glImage = GlHarness::get().render(volume, glTf, s, camera, VolumeFilter::Exact);
  if (glImage.size() != cpu.size()) return {};
  Agreement a = compare(glImage, cpu);
  if (a.over2 > 0) a = compare(glImage, cpu, knifeEdgePixels(volume, cpuTf, s, camera, cpuFloat));
  std::cout << "  " << std::left << std::setw(44) << name << a.toString() << "\n";
  if (!a.passes()) std::cout << "    diff image: " << writeDiffImage(name, glImage, cpu, kSize, kSize) << "\n";
  return a;
}

// A steep TF on Marschner–Lobb: opacity 0 -> 0.8 and blue -> yellow over 8 table entries at
// density 0.5, where half a table entry matters (on the presets' gentle slopes it moves a pixel
// by less than 1/255).
TransferFunction steepTf(float shift = 0.0f) {
  const float edge = 0.5f + shift, width = 8.0f / 1023.0f;
  return TransferFunction({ControlPoint{0.0f, glm::vec4(0.0f)}, ControlPoint{edge, glm::vec4(0.1f, 0.2f, 0.9f, 0.0f)},
                           ControlPoint{edge + width, glm::vec4(1.0f, 0.9f, 0.2f, 0.8f)},
                           ControlPoint{1.0f, glm::vec4(1.0f, 0.9f, 0.2f, 0.8f)}});
}

// Negative control: the GL table built from the TF with its points half a table entry higher
// (0.5/1023 in density), the classic half-texel bug, must fail the rule where the correct table
// passes. Maximum compositing: the TF is applied once per ray to the largest density, a quantity
// that hardly moves with where exactly the ray runs, so the correct table agrees and the shifted
// one shows wherever the maximum lies on the ramp.
TEST(GoldenGlCpu, HalfTexelTfShiftFailsTheRule) {
  ASSERT_TRUE(GlHarness::get().ready()) << GlHarness::get().error();
  const Volume volume = makeBuiltinVolume("marschner-lobb");
  RenderSettings s;
  s.compositing = Compositing::Maximum;
  const Agreement correct = judge(volume, steepTf(), steepTf(), s, "steep-tf-maximum-correct-table");
  const Agreement shifted = judge(volume, steepTf(0.5f / 1023.0f), steepTf(), s, "steep-tf-maximum-half-texel-shift");
  GlHarness::get().forget(volume);
  EXPECT_TRUE(correct.passes()) << correct.toString();
  EXPECT_GT(shifted.maxDeltaNotExempt, 2) << "a half-texel TF shift went unnoticed: " << shifted.toString();
  EXPECT_FALSE(shifted.passes()) << shifted.toString();
}

// §8 also holds on steep TFs (that is why the TF lookup interpolates in float). Accumulate on the
// steep TF: every sample on the ramp amplifies any difference in where the GL path samples.
TEST(GoldenGlCpu, SteepTfAccumulateAgrees) {
  ASSERT_TRUE(GlHarness::get().ready()) << GlHarness::get().error();
  const Volume volume = makeBuiltinVolume("marschner-lobb");
  for (const bool lighting : {false, true}) {
    RenderSettings s;
    s.lighting = lighting;
    const std::string name = std::string("steep-tf-accumulate-light") + (lighting ? "On" : "Off");
    SCOPED_TRACE(name);
    const Agreement a = judge(volume, steepTf(), steepTf(), s, name);
    EXPECT_LE(a.maxDeltaNotExempt, 2) << a.toString();
    EXPECT_GE(a.fractionWithin1(), 0.999) << a.toString();
  }
  GlHarness::get().forget(volume);
}

// The lit exact path against the CPU on noise (no flat border, unlike the bundled volumes' empty
// surroundings) at low opacity: each case's settings on the same volume and TF.
void expectLitNoiseAgrees(const std::vector<std::pair<std::string, RenderSettings>>& cases) {
  ASSERT_TRUE(GlHarness::get().ready()) << GlHarness::get().error();
  const Volume volume = test::noiseVolume({23, 19, 14});
  const TransferFunction tf = test::rampTF(glm::vec4(0.9f, 0.8f, 0.7f, 0.0f), glm::vec4(1.0f, 0.6f, 0.3f, 0.08f));
  for (const auto& [name, s] : cases) {
    SCOPED_TRACE(name);
    const Agreement a = judge(volume, tf, tf, s, name);
    EXPECT_LE(a.maxDeltaNotExempt, 2) << a.toString();
    EXPECT_GE(a.fractionWithin1(), 0.999) << a.toString();
  }
  GlHarness::get().forget(volume);
}

// The lit exact path's x-lines (uint8: gradientDensityFromLines) clamp at the grid's edges as §7's
// six reads do: the samples of the box's outer half voxel, seen through every face, take the
// clamped rows; an odd width puts the last row's line in a partial brick.
TEST(GoldenGlCpu, LitExactNoiseAgreesAtTheGridsEdges) {
  std::vector<std::pair<std::string, RenderSettings>> cases;
  for (const bool ert : {false, true}) {
    RenderSettings s;
    s.lighting = true;
    s.earlyTermination = ert;
    cases.emplace_back(std::string("noise-accumulate-lightOn-ert") + (ert ? "On" : "Off"), s);
  }
  expectLitNoiseAgrees(cases);
}

// The lit exact path's shading compiles the light and the shininess in (VolumePass: the headlight's
// terms once per ray, a whole shininess as the CPU's binary power): a point light, an odd whole
// shininess (every bit of its power) and a fractional one (pow) on the same noise.
TEST(GoldenGlCpu, LitExactNoiseAgreesUnderEveryLight) {
  struct Light {
    std::string name;
    std::optional<glm::vec3> position;
    float shininess;
  };
  std::vector<std::pair<std::string, RenderSettings>> cases;
  for (const Light& l : {Light{"point", glm::vec3(20.0f, -30.0f, 25.0f), 32.0f}, Light{"shininess7", {}, 7.0f},
                         Light{"shininess20.5", {}, 20.5f}}) {
    RenderSettings s;
    s.lighting = true;
    s.pointLight = l.position;
    s.shininess = l.shininess;
    cases.emplace_back("noise-accumulate-lightOn-" + l.name, s);
  }
  expectLitNoiseAgrees(cases);
}

// Empty-space skipping on the GL path: the live raycaster skips with the CPU's macro cells (the
// empty radii uploaded as a texture, the core's macroCellStep), and its image must be the one it
// draws without skipping, byte for byte, on both filters, lit and unlit, with early termination
// and jitter. On the same cases the CPU tracer takes fewer samples with skipping (the grid and
// TF are the ones GL uploads), so these are cases where skipping happens.
TEST(GoldenGlCpu, EmptySpaceSkippingLeavesTheGlImageByteForByte) {
  ASSERT_TRUE(GlHarness::get().ready()) << GlHarness::get().error();
  const Camera camera = goldenCamera();
  struct Case {
    std::string name;
    Volume volume;
    TransferFunction tf;
  };
  std::vector<Case> cases;
  cases.push_back({"buckyball", makeBuiltinVolume("buckyball"), TransferFunction::preset("bucky")});
  cases.push_back({"marschner-lobb-steep", makeBuiltinVolume("marschner-lobb"), steepTf()});
  for (const Case& c : cases) {
    for (int variant = 0; variant < 4; ++variant) {
      RenderSettings on;
      on.lighting = variant & 1;
      on.earlyTermination = variant == 2;
      on.opacityCutoff = 0.6f;
      on.jitter = variant == 3;
      on.stepVoxels = variant == 3 ? 0.7f : 1.0f;
      on.skipEmptySpace = true;
      RenderSettings off = on;
      off.skipEmptySpace = false;
      const VolumeFilter filter = variant >= 2 ? VolumeFilter::Hardware : VolumeFilter::Exact;
      const std::string name = c.name + " lighting " + std::to_string(int(on.lighting)) + " ERT " +
                               std::to_string(int(on.earlyTermination)) + " jitter " + std::to_string(int(on.jitter)) +
                               (filter == VolumeFilter::Hardware ? " hardware" : " exact");
      SCOPED_TRACE(name);
      const std::vector<std::uint8_t> a = GlHarness::get().render(c.volume, c.tf, on, camera, filter);
      const std::vector<std::uint8_t> b = GlHarness::get().render(c.volume, c.tf, off, camera, filter);
      ASSERT_EQ(a.size(), b.size());
      std::size_t differing = 0;
      for (std::size_t i = 0; i < a.size(); ++i) differing += a[i] != b[i] ? 1 : 0;
      EXPECT_EQ(differing, 0u) << "bytes differ with skipping on and off";
      RenderStats withSkips, without;
      Tracer(c.volume, c.tf, on).render(camera, kSize, kSize, {}, &withSkips);
      Tracer(c.volume, c.tf, off).render(camera, kSize, kSize, {}, &without);
      EXPECT_LT(withSkips.samples, without.samples);
      std::cout << "  " << std::left << std::setw(56) << name << " identical; CPU samples with skipping "
                << withSkips.samples << " of " << without.samples << "\n";
    }
    GlHarness::get().forget(c.volume);
  }
}

}  // namespace
}  // namespace vvrt::engine
