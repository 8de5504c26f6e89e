// ctest-labels: unit gl
// The frame budget on real frames (OSMesa llvmpipe): GPU timestamps per pass come back without a
// glFinish per frame (engine/gl/gpu_timer.h), and the quality controller's reduced frames while
// moving give way, within a second of stillness, to a frame equal byte for byte to a
// full-quality render of the same view by a fresh renderer (engine/session/quality_controller.h,
// RENDERING.md §8: "equals the full-quality image of the current settings").
#include <gtest/gtest.h>

#include <glad/gl.h>

#include <cstdint>
#include <iostream>
#include <memory>
#include <vector>

#include "vvrt/engine/desktop/scene_view.h"
#include "vvrt/engine/gl/gpu_timer.h"
#include "vvrt/engine/render/frame_renderer.h"
#include "vvrt/engine/render/headless.h"
#include "vvrt/engine/session/live_scene.h"
#include "vvrt/engine/session/quality_controller.h"
#include "vvrt/raycast/procedural.h"
#include "vvrt/tests/support/lsan_mesa.h"

namespace vvrt::engine {
namespace {

constexpr glm::ivec2 kSize(96, 72);

Scene sphereScene() {
  Scene scene;
  scene.volume.source = "builtin:sphere";
  scene.volume.builtinDims = glm::ivec3(32);
  scene.transferFunction = TransferFunction::preset("sphere");
  scene.render.lighting = true;
  scene.camera.eye = glm::vec3(1.2f, 0.8f, 1.6f);
  return scene;
}

std::shared_ptr<const Volume> sphere() {
  return std::make_shared<const Volume>(makeBuiltinVolume("sphere", glm::ivec3(32)));
}

// One frame of the live scene (teaching geometry and volume) at `level`, read back.
std::vector<std::uint8_t> drawFrame(HeadlessTarget& target, FrameRenderer& renderer, LiveScene& live,
                                    const Camera& camera, QualityLevel level) {
  live.session.setObserverCamera(camera);
  const GlImage image = target.render(1, [&] {
    live.prepare(renderer);
    FrameInput in = live.frameInput(true, level.renderScale);
    in.stepFactor = level.stepFactor;
    live.draw(renderer, desktopViews(camera, kSize, StereoMode::Off, 0.064f), target.target(), in);
  });
  return image.rgb;
}

HeadlessFailureText failureText() { return {"no OSMesa context", "no render target"}; }

TEST(FrameBudget, StillnessGivesTheFullQualityImageByteForByte) {
  const Scene scene = sphereScene();
  HeadlessTarget target(kSize, gl::DepthFormat::Depth24, failureText());
  // The reference: a fresh renderer, full quality, the final camera.
  Camera final = scene.camera;
  final.eye = glm::vec3(1.0f, 0.9f, 1.7f);
  std::vector<std::uint8_t> reference;
  {
    FrameRenderer fresh;
    LiveScene live(scene, sphere());
    live.animation.setSettings({false});
    reference = drawFrame(target, fresh, live, final, {});
  }
  FrameRenderer renderer;
  LiveScene live(scene, sphere());
  live.animation.setSettings({false});
  QualityOptions o;
  o.budgetMs = 1.0;  // nothing fits: the controller goes coarse while moving
  o.framesToJudge = 1;
  QualityController quality(o);
  double now = 0.0;
  std::vector<std::uint8_t> last;
  bool sawReduced = false;
  // Moving: the camera walks to its final place over 6 frames, 50 ms apart.
  for (int i = 0; i < 6; ++i) {
    Camera c = scene.camera;
    c.eye = glm::mix(scene.camera.eye, final.eye, float(i + 1) / 6.0f);
    const QualityLevel level = quality.beginFrame(now, true);
    last = drawFrame(target, renderer, live, c, level);
    quality.endFrame(50.0);
    sawReduced = sawReduced || !level.full();
    now += 0.05;
  }
  ASSERT_TRUE(sawReduced) << quality.describe();
  const QualityLevel moving = quality.level();
  EXPECT_NE(last, reference) << "the reduced frame already equals the full one: the test would prove nothing";
  const auto reduced = compareFrames(last, reference, moving);
  ASSERT_TRUE(reduced.has_value());
  std::cout << "reduced (" << moving.renderScale << ", step x" << moving.stepFactor
            << ") against full: " << reduced->describe() << "\n";
  // Still: within one second the frame is the reference, and stays so.
  const double stillSince = now;
  double fullAt = -1;
  while (now - stillSince <= 1.0) {
    const QualityLevel level = quality.beginFrame(now, false);
    last = drawFrame(target, renderer, live, final, level);
    quality.endFrame(50.0);
    if (level.full() && fullAt < 0) fullAt = now;
    now += 0.1;
  }
  ASSERT_GE(fullAt, 0.0) << "no full-quality frame within a second of stillness";
  EXPECT_LE(fullAt - stillSince, 1.0);
  EXPECT_EQ(last, reference) << "the still frame differs from a fresh full-quality render";
}

TEST(FrameBudget, GpuTimestampsPerPassComeBackWithoutWaiting) {
  HeadlessTarget target(kSize, gl::DepthFormat::Depth24, failureText());
  FrameRenderer renderer;
  gl::GpuTimer& timer = renderer.gpuTimer();
  GLint bits = 0;
  glGetQueryiv(GL_TIMESTAMP, GL_QUERY_COUNTER_BITS, &bits);
  std::cout << "GL_TIMESTAMP counter bits: " << bits << " (" << (timer.available() ? "" : "no ") << "timer queries)\n";
  if (!timer.available()) GTEST_SKIP() << "this GL has no timer queries";
  LiveScene live(sphereScene(), sphere());
  live.animation.setSettings({false});
  std::vector<gl::GpuTimer::FrameTimes> got;
  constexpr int kFrames = 8;
  for (int f = 0; f < kFrames; ++f) {
    timer.beginFrame(std::uint64_t(f));
    drawFrame(target, renderer, live, live.session.scene().camera, {});
    timer.endFrame();
    for (const auto& t : timer.collect()) got.push_back(t);
  }
  glFinish();
  for (const auto& t : timer.collect()) got.push_back(t);
  EXPECT_EQ(got.size() + timer.dropped(), std::size_t(kFrames)) << "every frame comes back once or is dropped";
  ASSERT_FALSE(got.empty());
  for (std::size_t i = 1; i < got.size(); ++i) EXPECT_LT(got[i - 1].frame, got[i].frame);
  for (const auto& t : got) {
    const double geometry = t.ms[std::size_t(FramePass::Geometry)], volume = t.ms[std::size_t(FramePass::Volume)];
    std::cout << "frame " << t.frame << ": geometry " << geometry << " ms, volume " << volume << " ms, total "
              << t.totalMs << " ms\n";
    EXPECT_GT(volume, 0.0);
    EXPECT_GT(t.totalMs, 0.0);
    EXPECT_LE(volume, t.totalMs * 1.001 + 0.01);
    EXPECT_EQ(t.ms[std::size_t(FramePass::Mirror)], 0.0) << "no mirror pass ran";
  }
  EXPECT_EQ(glGetError(), GLenum(GL_NO_ERROR));
  // For the record (no timing is asserted): the same passes timed on the CPU with a glFinish
  // after each, against the timestamps. On llvmpipe a pass's timestamps are taken as its
  // rasteriser threads reach them, so the two agree only roughly.
  for (int f = 0; f < 3; ++f) {
    timer.beginFrame(std::uint64_t(100 + f));
    target.render(1, [&] {
      live.prepare(renderer);
      renderer.render(desktopViews(live.session.scene().camera, kSize, StereoMode::Off, 0.064f), target.target(),
                      live.frameInput(true), true);
    });
    timer.endFrame();
    glFinish();
    for (const auto& t : timer.collect()) {
      std::cout << "glFinish-timed: geometry " << renderer.stats().geometryMs << " ms, volume "
                << renderer.stats().volumeMs << " ms; timestamps: geometry " << t.ms[std::size_t(FramePass::Geometry)]
                << " ms, volume " << t.ms[std::size_t(FramePass::Volume)] << " ms\n";
    }
  }
}

TEST(FrameBudget, PassesOutsideABegunFrameAreNotTimed) {
  HeadlessTarget target(kSize, gl::DepthFormat::Depth24, failureText());
  gl::GpuTimer timer;
  EXPECT_EQ(timer.beginPass(0), -1);
  timer.endPass(0);
  timer.endFrame();
  EXPECT_TRUE(timer.collect().empty());
  if (!timer.available()) GTEST_SKIP() << "no timer queries";
  timer.beginFrame(7);
  std::vector<int> pairs;
  for (int i = 0; i < gl::GpuTimer::kMaxPairs + 5; ++i) pairs.push_back(timer.beginPass(1));
  EXPECT_EQ(pairs[std::size_t(gl::GpuTimer::kMaxPairs)], -1) << "pairs beyond the limit are not timed";
  for (int p : pairs) timer.endPass(p);
  EXPECT_EQ(timer.beginPass(gl::GpuTimer::kMaxPasses), -1) << "no such pass";
  timer.endFrame();
  glFinish();
  const auto got = timer.collect();
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].frame, 7u);
  EXPECT_EQ(glGetError(), GLenum(GL_NO_ERROR));
}

}  // namespace
}  // namespace vvrt::engine
