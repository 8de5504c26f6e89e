// The desktop window's frame loop. The order of one frame is desktop_extension.h's; the window's
// own mouse and keys are in desktop_input.cpp, its shortcuts in desktop_keys.cpp, and the calls
// into the extensions in extension_list.cpp.
#include "vvrt/engine/desktop/desktop_app.h"

#include <glad/gl.h>

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <sstream>
// After glad: GLFW must not pull in the system GL header.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "vvrt/engine/desktop/desktop_input.h"
#include "vvrt/engine/desktop/extension_list.h"
#include "vvrt/engine/gl/gl_check.h"
#include "vvrt/engine/gl/gl_log.h"
#include "vvrt/engine/gl/glfw_context.h"
#include "vvrt/engine/gl/gpu_timer.h"
#include "vvrt/engine/input/orbit_controller.h"
#include "vvrt/engine/render/frame_renderer.h"
#include "vvrt/engine/scene/ray_animation.h"
#include "vvrt/engine/session/live_scene.h"
#include "vvrt/engine/session/teaching_session.h"
#include "vvrt/raycast/image.h"

namespace vvrt::engine {

namespace {

std::vector<std::uint8_t> readBackBuffer(glm::ivec2 size) {
  std::vector<std::uint8_t> rgb(std::size_t(size.x) * std::size_t(size.y) * 3), flipped(rgb.size());
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, size.x, size.y, GL_RGB, GL_UNSIGNED_BYTE, rgb.data());
  const std::size_t row = std::size_t(size.x) * 3;
  for (int y = 0; y < size.y; ++y)
    std::copy_n(rgb.data() + std::size_t(size.y - 1 - y) * row, row, flipped.data() + std::size_t(y) * row);
  return flipped;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

std::string titleFor(const TeachingSession& s, double fps, bool preview, bool liveViewOff,
                     const QualityController& quality) {
  const RenderSettings& r = s.scene().render;
  std::ostringstream t;
  t.precision(3);
  t << "VVRT — " << toString(r.compositing) << " | step " << r.stepVoxels << " voxels | ERT "
    << (r.earlyTermination ? "on" : "off") << " (cutoff " << r.opacityCutoff << ") | lighting "
    << (r.lighting ? "on" : "off") << " | preview " << (preview ? (liveViewOff ? "off (see the log)" : "on") : "off")
    << " | " << int(fps + 0.5) << " fps | " << quality.describe();
  return t.str();
}

// The observer's views in the part of the window the extensions leave uncovered.
std::vector<View> observerViews(const DesktopContext& ctx, glm::ivec2 size) {
  glm::ivec4 vp = ctx.sceneViewport;
  vp.x = std::clamp(vp.x, 0, std::max(0, size.x - 1));
  vp.y = std::clamp(vp.y, 0, std::max(0, size.y - 1));
  if (vp.z <= 0 || vp.w <= 0) vp = glm::ivec4(0, 0, size.x, size.y);
  vp.z = std::max(1, std::min(vp.z, size.x - vp.x));
  vp.w = std::max(1, std::min(vp.w, size.y - vp.y));
  // The field of view spans the narrower side: in a tall area (panels either side) the
  // scene keeps its width instead of being cut at the sides.
  Camera camera = ctx.orbit.camera();
  const int eyeWidth = ctx.options.stereo == StereoMode::SideBySide ? vp.z / 2 : vp.z;
  if (eyeWidth < vp.w && eyeWidth > 0) {
    const float tanHalf = std::tan(glm::radians(camera.fovDegrees) * 0.5f) * float(vp.w) / float(eyeWidth);
    camera.fovDegrees = std::min(150.0f, glm::degrees(2.0f * std::atan(tanHalf)));
  }
  std::vector<View> views = desktopViews(camera, glm::ivec2(vp.z, vp.w), ctx.options.stereo, ctx.options.eyeSeparation);
  for (View& v : views) {
    v.viewport.x += vp.x;
    v.viewport.y += vp.y;
  }
  return views;
}

// The shortcuts of one frame; the settings they change go to the session (while the keyboard is
// free) and to the animation. False: Esc closes the window.
bool applyShortcuts(WindowInput& input, DesktopContext& ctx, const Camera& startCamera, bool keyboardFree) {
  LiveScene& live = ctx.scene;
  RenderSettings render = live.session.scene().render;
  RayAnimationSettings animation = live.animation.settings();
  bool close = false;
  const Camera& home = ctx.homeCamera ? *ctx.homeCamera : startCamera;
  KeyActionTarget target{render, animation, live, ctx.orbit, home, ctx.renderScale, close};
  input.applyShortcuts(target, keyboardFree);
  if (keyboardFree) live.session.setRenderSettings(render);
  live.animation.setSettings(animation);
  return !close;
}

// Whether anything the live volume depends on changed since the last frame: the observer camera,
// the volume, TF, settings and model, the window and the part of it the scene gets, the render
// scale, the preview. (The headset says so for its head through DesktopContext::moved.)
class MotionProbe {
 public:
  bool changed(const DesktopContext& ctx) {
    const Camera c = ctx.orbit.camera();
    const TeachingSession& s = ctx.scene.session;
    const State now{c.eye,
                    c.target,
                    c.up,
                    c.fovDegrees,
                    s.volumeRevision(),
                    s.tfRevision(),
                    s.settingsRevision(),
                    ctx.framebufferSize,
                    ctx.sceneViewport,
                    ctx.renderScale,
                    ctx.scene.sceneOptions.showPreview};
    const bool moved = !first_ && !(now == last_);
    last_ = now;
    first_ = false;
    return moved;
  }

 private:
  struct State {
    glm::vec3 eye, target, up;
    float fov;
    std::uint64_t volume, tf, settings;
    glm::ivec2 size;
    glm::ivec4 viewport;
    float scale;
    bool preview;
    bool operator==(const State&) const = default;
  };
  State last_{};
  bool first_ = true;
};

// The window's pixels under the observer's views (the scene's part of the window), row 0 at
// the bottom: what the frame budget compares between a reduced and a full still frame.
std::vector<std::uint8_t> readSceneRect(const std::vector<View>& views) {
  if (views.empty()) return {};
  glm::ivec4 r = views[0].viewport;
  glm::ivec2 lo(r.x, r.y), hi(r.x + r.z, r.y + r.w);
  for (const View& v : views) {
    lo = glm::min(lo, glm::ivec2(v.viewport.x, v.viewport.y));
    hi = glm::max(hi, glm::ivec2(v.viewport.x + v.viewport.z, v.viewport.y + v.viewport.w));
  }
  const glm::ivec2 size = hi - lo;
  if (size.x <= 0 || size.y <= 0) return {};
  std::vector<std::uint8_t> rgb(std::size_t(size.x) * std::size_t(size.y) * 3);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glReadBuffer(GL_BACK);
  glReadPixels(lo.x, lo.y, size.x, size.y, GL_RGB, GL_UNSIGNED_BYTE, rgb.data());
  return rgb;
}

// Draws one frame into the window (not yet shown). When the frame budget asks, the scene's
// pixels are read back (before the panels go over them) to measure what the reduced level cost.
struct StillCapture {
  std::vector<std::uint8_t> rgb;
  QualityLevel level;
};

void drawFrame(DesktopContext& ctx, ExtensionList& extensions, FrameRenderer& renderer, StillCapture& reduced,
               std::optional<QualityError>& measured) {
  LiveScene& live = ctx.scene;
  live.prepare(renderer);
  extensions.renderOffscreen(ctx);
  const RenderTarget windowTarget{0, ctx.framebufferSize};
  if (!extensions.drawScene(ctx, windowTarget)) {
    live.draw(renderer, ctx.views, windowTarget, ctx.frameInput(true), ctx.options.stereo == StereoMode::Anaglyph);
  }
  QualityController& quality = *ctx.quality;
  if (quality.captureReducedNow()) reduced = {readSceneRect(ctx.views), ctx.qualityLevel};
  if (quality.captureFullNow() && !reduced.rgb.empty()) {
    measured = compareFrames(reduced.rgb, readSceneRect(ctx.views), reduced.level);
    if (measured) quality.setMeasuredError(*measured);
    reduced.rgb.clear();
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  gl::GpuPassScope gpu(&renderer.gpuTimer(), int(FramePass::Overlay));
  extensions.drawOverlay(ctx, windowTarget);
}

// The process's CPU time so far (all threads), ms; -1 where getrusage fails.
double processCpuMs() {
  rusage u{};
  if (getrusage(RUSAGE_SELF, &u) != 0) return -1.0;
  const auto ms = [](const timeval& t) { return double(t.tv_sec) * 1000.0 + double(t.tv_usec) / 1000.0; };
  return ms(u.ru_utime) + ms(u.ru_stime);
}

double msBetween(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

const char* phaseName(QualityController::Phase p) {
  switch (p) {
    case QualityController::Phase::Full: return "full";
    case QualityController::Phase::Moving: return "moving";
    case QualityController::Phase::Settling: return "settling";
  }
  return "?";
}

// A message for the user: logged once and kept in the result.
void say(DesktopResult& result, gl::LogLevel level, const std::string& text) {
  VVRT_LOG(level, text);
  result.messages.push_back(text);
}

// The frames until the window closes, Esc, an extension's quit or options.frames (counted over
// every window the run made). True when the GL context was reset and the loop must go on in a
// new one.
bool runFrames(gl::GlfwContext& window, WindowInput& input, DesktopContext& ctx, ExtensionList& extensions,
               FrameRenderer& renderer, const Camera& startCamera, std::vector<double>& frameTimes,
               DesktopResult& result) {
  const DesktopOptions& options = ctx.options;
  LiveScene& live = ctx.scene;
  QualityController& quality = *ctx.quality;
  gl::GpuTimer& gpu = renderer.gpuTimer();
  input.resetCursor();
  std::string liveViewProblem;
  MotionProbe motion;
  StillCapture reducedCapture;
  double lastGpuTotalMs = 0;
  const auto loopStart = std::chrono::steady_clock::now();
  auto last = loopStart;
  double lastCpu = -1.0;  // processCpuMs() at the last frame's start (with recordFrames)
  // The GPU's times arrive frames later: into the frames' records, and the newest total to the
  // controller (with the wall time of the work: whichever is longer is the frame's cost).
  auto collectGpu = [&] {
    for (const gl::GpuTimer::FrameTimes& t : gpu.collect()) {
      lastGpuTotalMs = t.totalMs;
      if (!options.recordFrames || t.frame >= result.frames.size()) continue;
      FrameRecord& r = result.frames[std::size_t(t.frame)];
      for (std::size_t p = 0; p < r.gpuMs.size(); ++p) r.gpuMs[p] = t.ms[p];
      r.gpuTotalMs = t.totalMs;
    }
  };
  // Frames count on over the windows a context reset made.
  for (int frame = result.framesRendered; options.frames == 0 || frame < options.frames; ++frame) {
    const auto frameStart = std::chrono::steady_clock::now();
    const double cpuStart = options.recordFrames ? processCpuMs() : -1.0;
    if (options.recordFrames && !result.frames.empty()) {
      result.frames.back().wallMs = msBetween(last, frameStart);
      if (cpuStart >= 0 && lastCpu >= 0) result.frames.back().cpuMs = cpuStart - lastCpu;
    }
    lastCpu = cpuStart;
    window.pollEvents();
    input.beginFrame();
    ctx.inputEvents = &input.events();
    if (window.shouldClose()) break;
    const auto now = std::chrono::steady_clock::now();
    const double dt = std::chrono::duration<double>(now - last).count();
    last = now;
    const glm::ivec2 size = window.framebufferSize();
    ctx.frame = frame;
    ctx.dt = dt;
    ctx.framebufferSize = size;
    ctx.views = observerViews(ctx, size);
    ctx.moved = false;
    extensions.beginFrame(ctx);
    const auto workStart = std::chrono::steady_clock::now();  // after the headset's xrWaitFrame
    const bool mouseFree = !extensions.capturesMouse();
    const bool keyboardFree = !extensions.capturesKeyboard();
    ctx.keyboardCaptured = !keyboardFree;
    input.moveCamera(ctx.orbit, size, dt, mouseFree, keyboardFree);
    if (!applyShortcuts(input, ctx, startCamera, keyboardFree)) break;

    if (options.orbitDegreesPerFrame != 0.0f) ctx.orbit.orbit(glm::radians(options.orbitDegreesPerFrame), 0.0f);
    ctx.orbit.advance(float(dt));
    live.animation.advance(options.frames > 0 ? 1.0 / 30.0 : dt);
    live.session.setObserverCamera(ctx.orbit.camera());
    ctx.views = observerViews(ctx, size);

    // The frame budget: the headset's display period unless one was given.
    quality.setBudget(options.frameBudgetMs     ? *options.frameBudgetMs
                      : ctx.displayPeriodMs > 0 ? ctx.displayPeriodMs
                                                : 33.0);
    const bool moved = motion.changed(ctx) || ctx.moved;
    ctx.qualityLevel = quality.beginFrame(std::chrono::duration<double>(workStart - loopStart).count(), moved);
    const char* phase = phaseName(quality.phase());

    gpu.beginFrame(std::uint64_t(frame));
    std::optional<QualityError> measured;
    drawFrame(ctx, extensions, renderer, reducedCapture, measured);
    gpu.endFrame();
    if (const std::string problem = renderer.volume().problem(); problem != liveViewProblem) {
      // Said when it starts (and again if the reason changes), not every frame.
      if (!problem.empty())
        say(result, gl::LogLevel::Error,
            "the live view is off: " + problem + "; the rays, samples and the rest of the scene are still drawn");
      liveViewProblem = problem;
    }
    const bool lastFrame = options.frames > 0 && frame + 1 == options.frames;
    if (lastFrame && !options.screenshot.empty())
      writePngRgb8(options.screenshot, size.x, size.y, readBackBuffer(size));
    window.swapBuffers();
    const double workMs = msBetween(workStart, std::chrono::steady_clock::now());
    frameTimes.push_back(workMs);
    if (options.recordFrames) {
      FrameRecord r;
      r.frame = frame;
      r.workMs = workMs;
      r.wallMs = msBetween(frameStart, std::chrono::steady_clock::now());
      if (const double c = processCpuMs(); c >= 0 && cpuStart >= 0) r.cpuMs = c - cpuStart;
      r.gpuMs.fill(-1.0);
      r.level = ctx.qualityLevel;
      r.budgetMs = quality.options().budgetMs;
      r.stepVoxels = live.session.scene().render.stepVoxels * ctx.qualityLevel.stepFactor;
      r.moved = moved;
      r.phase = phase;
      r.error = measured;
      result.frames.push_back(r);
    }
    collectGpu();  // (llvmpipe has this frame's times already: the swap waited for it)
    quality.endFrame(std::max(workMs, lastGpuTotalMs));
    extensions.endFrame(ctx);
    ++result.framesRendered;
    if (const gl::ContextReset reset = gl::contextResetStatus(); reset != gl::ContextReset::None) {
      say(result, gl::LogLevel::Error, "the GL context was lost (" + std::string(gl::toString(reset)) + ")");
      return true;
    }
    if (frame % 10 == 0) {
      const double fps = 1000.0 / std::max(1e-3, median(frameTimes));
      glfwSetWindowTitle(
          window.window(),
          titleFor(live.session, fps, live.sceneOptions.showPreview, !liveViewProblem.empty(), quality).c_str());
    }
    if (ctx.quit) break;
  }
  // The last frames' GPU times: one wait at the end of the run, not per frame.
  glFinish();
  collectGpu();
  return false;
}

}  // namespace

FrameInput DesktopContext::frameInput(bool teachingGeometry) const {
  FrameInput in = scene.frameInput(teachingGeometry, renderScale * qualityLevel.renderScale);
  in.stepFactor = qualityLevel.stepFactor;
  return in;
}

DesktopResult runDesktop(const Scene& scene, std::shared_ptr<const Volume> volume, const DesktopOptions& options,
                         const std::vector<DesktopExtension*>& extensionList) {
  DesktopResult result;
  gl::ContextOptions co;
  co.kind = gl::ContextKind::Glfw;
  co.size = options.windowSize;
  co.title = "VVRT";
  co.visible = options.visible;
  // What outlives a lost context: the scene the user set up, the camera, the frame count.
  ExtensionList extensions(extensionList);
  LiveScene live(scene, std::move(volume));
  live.animation.setSettings({options.animate});
  OrbitController orbit(scene.camera, live.session.up());  // about the data's up (up_axis.h)
  float renderScale = options.renderScale;
  std::vector<double> frameTimes;
  // One controller for the run: it goes on across a context reset.
  QualityOptions qualityOptions;
  qualityOptions.adaptive = options.adaptiveQuality;
  if (options.frameBudgetMs) qualityOptions.budgetMs = *options.frameBudgetMs;
  qualityOptions.startLevel = options.qualityStartLevel;
  QualityController quality(qualityOptions);
  for (;;) {
    std::string error;
    std::unique_ptr<gl::GlfwContext> context = gl::GlfwContext::create(co, error);
    if (!context) {
      if (result.opened) say(result, gl::LogLevel::Error, "after the GL context was lost: " + error);
      result.error = error;
      break;
    }
    result.opened = true;
    WindowInput input(context->window());
    auto renderer = std::make_unique<FrameRenderer>();
    DesktopContext ctx{.window = *context,
                       .renderer = *renderer,
                       .scene = live,
                       .orbit = orbit,
                       .options = options,
                       .renderScale = renderScale};
    ctx.quality = &quality;
    result.gpuTimerAvailable = renderer->gpuTimer().available();
    // The live view reads the volume through the hardware filter (RENDERING.md §8 fast path);
    // headless renders and the golden tests use the exact path.
    renderer->volume().setFilter(VolumeFilter::Hardware);
    extensions.attach(ctx);
    const bool reset = runFrames(*context, input, ctx, extensions, *renderer, scene.camera, frameTimes, result);
    extensions.detach(ctx);
    renderScale = ctx.renderScale;
    // The GL objects go while their (possibly lost) context is still current: deleting in a lost
    // context does nothing, deleting in the next one would delete its objects.
    live.releaseGpuObjects();
    renderer.reset();
    if (!reset) break;
    if (++result.contextResets > kMaxContextResets) {
      say(result, gl::LogLevel::Error,
          "the GL context was lost " + std::to_string(result.contextResets) + " times; closing the window");
      result.error = "the GL context kept being lost";
      break;
    }
    say(result, gl::LogLevel::Info, "making a new window and uploading the scene again");
  }
  result.medianFrameMs = median(frameTimes);
  return result;
}

}  // namespace vvrt::engine
