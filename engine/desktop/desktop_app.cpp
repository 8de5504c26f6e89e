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

// The frame budget's reduced still: the scene's pixels at the level it was drawn at, kept until
// the full frame it is compared with.
struct StillCapture {
  std::vector<std::uint8_t> rgb;
  QualityLevel level;
};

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

// One window's frame loop. run() shows a frame's steps in desktop_extension.h's order; each step
// is a member below, and the members hold what lives from one frame to the next (the clocks, the
// GPU times that arrive frames late, the frame budget's reduced still).
class FrameLoop {
 public:
  FrameLoop(DesktopContext& ctx, WindowInput& input, ExtensionList& extensions, const Camera& startCamera,
            std::vector<double>& frameTimes, DesktopResult& result)
      : ctx_(ctx), input_(input), extensions_(extensions), startCamera_(startCamera), frameTimes_(frameTimes),
        result_(result) {}

  // The frames until the window closes, Esc, an extension's quit or options.frames (counted over
  // every window the run made). True when the GL context was reset and the loop must go on in a
  // new one.
  bool run() {
    const DesktopOptions& options = ctx_.options;
    input_.resetCursor();
    loopStart_ = last_ = Clock::now();
    // Frames count on over the windows a context reset made.
    for (int i = result_.framesRendered; options.frames == 0 || i < options.frames; ++i) {
      Frame f = startFrame(i);
      if (!pollWindow()) break;
      beginFrame(f);
      if (!applyInput(f)) break;
      updateState(f);
      gpu().beginFrame(std::uint64_t(i));
      drawScene(f);
      drawUi();
      gpu().endFrame();
      reportLiveView();
      present(f);
      if (options.recordFrames) record(f);
      if (endFrame(f)) return true;
      if (i % 10 == 0) showTitle();
      if (ctx_.quit) break;
    }
    // The last frames' GPU times: one wait at the end of the run, not per frame.
    glFinish();
    collectGpu();
    return false;
  }

 private:
  using Clock = std::chrono::steady_clock;

  // What a frame's early steps hand on to its later ones.
  struct Frame {
    int index = 0;
    Clock::time_point start, workStart;
    double cpuStart = -1.0;  // processCpuMs() at the start (with recordFrames)
    double dt = 0;
    glm::ivec2 size{0};
    bool moved = false;
    const char* phase = "";
    std::optional<QualityError> measured;
    double workMs = 0;
  };

  gl::GpuTimer& gpu() { return ctx_.renderer.gpuTimer(); }

  // The previous frame's record is closed here: what the user waited for it runs to this start.
  Frame startFrame(int index) {
    Frame f;
    f.index = index;
    f.start = Clock::now();
    f.cpuStart = ctx_.options.recordFrames ? processCpuMs() : -1.0;
    if (ctx_.options.recordFrames && !result_.frames.empty()) {
      result_.frames.back().wallMs = msBetween(last_, f.start);
      if (f.cpuStart >= 0 && lastCpu_ >= 0) result_.frames.back().cpuMs = f.cpuStart - lastCpu_;
    }
    lastCpu_ = f.cpuStart;
    return f;
  }

  // False: the window was closed.
  bool pollWindow() {
    ctx_.window.pollEvents();
    input_.beginFrame();
    ctx_.inputEvents = &input_.events();
    return !ctx_.window.shouldClose();
  }

  // The extensions see the frame's size, time and views first: the panels set the scene's part of
  // the window, the headset waits for its frame (that wait is not the frame's work).
  void beginFrame(Frame& f) {
    const auto now = Clock::now();
    f.dt = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    f.size = ctx_.window.framebufferSize();
    ctx_.frame = f.index;
    ctx_.dt = f.dt;
    ctx_.framebufferSize = f.size;
    ctx_.views = observerViews(ctx_, f.size);
    ctx_.moved = false;
    extensions_.beginFrame(ctx_);
    f.workStart = Clock::now();
  }

  // The window's mouse and keys, unless an extension holds them (the pointer over a panel, a text
  // field with focus). False: Esc.
  bool applyInput(const Frame& f) {
    const bool mouseFree = !extensions_.capturesMouse();
    const bool keyboardFree = !extensions_.capturesKeyboard();
    ctx_.keyboardCaptured = !keyboardFree;
    input_.moveCamera(ctx_.orbit, f.size, f.dt, mouseFree, keyboardFree);
    return applyShortcuts(input_, ctx_, startCamera_, keyboardFree);
  }

  // The camera and the animation move first: the frame budget picks this frame's level from
  // whether anything moved.
  void updateState(Frame& f) {
    const DesktopOptions& options = ctx_.options;
    LiveScene& live = ctx_.scene;
    QualityController& quality = *ctx_.quality;
    if (options.orbitDegreesPerFrame != 0.0f) ctx_.orbit.orbit(glm::radians(options.orbitDegreesPerFrame), 0.0f);
    ctx_.orbit.advance(float(f.dt));
    live.animation.advance(options.frames > 0 ? 1.0 / 30.0 : f.dt);
    live.session.setObserverCamera(ctx_.orbit.camera());
    ctx_.views = observerViews(ctx_, f.size);
    // The frame budget: the headset's display period unless one was given.
    quality.setBudget(options.frameBudgetMs      ? *options.frameBudgetMs
                      : ctx_.displayPeriodMs > 0 ? ctx_.displayPeriodMs
                                                 : 33.0);
    f.moved = motion_.changed(ctx_) || ctx_.moved;
    ctx_.qualityLevel = quality.beginFrame(std::chrono::duration<double>(f.workStart - loopStart_).count(), f.moved);
    f.phase = phaseName(quality.phase());
  }

  // The scene into the window (not yet shown). When the frame budget asks, the scene's pixels are
  // read back before the panels go over them, to measure what the reduced level cost.
  void drawScene(Frame& f) {
    LiveScene& live = ctx_.scene;
    QualityController& quality = *ctx_.quality;
    live.prepare(ctx_.renderer);
    extensions_.renderOffscreen(ctx_);
    const RenderTarget windowTarget{0, ctx_.framebufferSize};
    if (!extensions_.drawScene(ctx_, windowTarget)) {
      live.draw(ctx_.renderer, ctx_.views, windowTarget, ctx_.frameInput(true),
                ctx_.options.stereo == StereoMode::Anaglyph);
    }
    if (quality.captureReducedNow()) reduced_ = {readSceneRect(ctx_.views), ctx_.qualityLevel};
    if (quality.captureFullNow() && !reduced_.rgb.empty()) {
      f.measured = compareFrames(reduced_.rgb, readSceneRect(ctx_.views), reduced_.level);
      if (f.measured) quality.setMeasuredError(*f.measured);
      reduced_.rgb.clear();
    }
  }

  // The extensions' panels over the scene, timed as a pass of their own.
  void drawUi() {
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    gl::GpuPassScope pass(&gpu(), int(FramePass::Overlay));
    extensions_.drawOverlay(ctx_, RenderTarget{0, ctx_.framebufferSize});
  }

  // Said when the live view goes off (and again if the reason changes), not every frame.
  void reportLiveView() {
    const std::string problem = ctx_.renderer.volume().problem();
    if (problem == liveViewProblem_) return;
    if (!problem.empty())
      say(result_, gl::LogLevel::Error,
          "the live view is off: " + problem + "; the rays, samples and the rest of the scene are still drawn");
    liveViewProblem_ = problem;
  }

  // The screenshot is read before the swap, which leaves the back buffer undefined.
  void present(Frame& f) {
    const DesktopOptions& options = ctx_.options;
    const bool lastFrame = options.frames > 0 && f.index + 1 == options.frames;
    if (lastFrame && !options.screenshot.empty())
      writePngRgb8(options.screenshot, f.size.x, f.size.y, readBackBuffer(f.size));
    ctx_.window.swapBuffers();
    f.workMs = msBetween(f.workStart, Clock::now());
    frameTimes_.push_back(f.workMs);
  }

  // The frame's record; its GPU times come with a later frame (collectGpu).
  void record(const Frame& f) {
    FrameRecord r;
    r.frame = f.index;
    r.workMs = f.workMs;
    r.wallMs = msBetween(f.start, Clock::now());
    if (const double c = processCpuMs(); c >= 0 && f.cpuStart >= 0) r.cpuMs = c - f.cpuStart;
    r.gpuMs.fill(-1.0);
    r.level = ctx_.qualityLevel;
    r.budgetMs = ctx_.quality->options().budgetMs;
    r.stepVoxels = ctx_.scene.session.scene().render.stepVoxels * ctx_.qualityLevel.stepFactor;
    r.moved = f.moved;
    r.phase = f.phase;
    r.error = f.measured;
    result_.frames.push_back(r);
  }

  // The frame's cost to the frame budget is the wall time of its work or the GPU's, whichever is
  // longer. True when the GL context was lost.
  bool endFrame(const Frame& f) {
    collectGpu();  // (llvmpipe has this frame's times already: the swap waited for it)
    ctx_.quality->endFrame(std::max(f.workMs, lastGpuTotalMs_));
    extensions_.endFrame(ctx_);
    ++result_.framesRendered;
    const gl::ContextReset reset = gl::contextResetStatus();
    if (reset == gl::ContextReset::None) return false;
    say(result_, gl::LogLevel::Error, "the GL context was lost (" + std::string(gl::toString(reset)) + ")");
    return true;
  }

  void showTitle() {
    const LiveScene& live = ctx_.scene;
    const double fps = 1000.0 / std::max(1e-3, median(frameTimes_));
    glfwSetWindowTitle(
        ctx_.window.window(),
        titleFor(live.session, fps, live.sceneOptions.showPreview, !liveViewProblem_.empty(), *ctx_.quality).c_str());
  }

  // The GPU's times arrive frames later: into those frames' records, and the newest total to the
  // frame budget.
  void collectGpu() {
    for (const gl::GpuTimer::FrameTimes& t : gpu().collect()) {
      lastGpuTotalMs_ = t.totalMs;
      if (!ctx_.options.recordFrames || t.frame >= result_.frames.size()) continue;
      FrameRecord& r = result_.frames[std::size_t(t.frame)];
      for (std::size_t p = 0; p < r.gpuMs.size(); ++p) r.gpuMs[p] = t.ms[p];
      r.gpuTotalMs = t.totalMs;
    }
  }

  DesktopContext& ctx_;
  WindowInput& input_;
  ExtensionList& extensions_;
  const Camera& startCamera_;
  std::vector<double>& frameTimes_;
  DesktopResult& result_;
  Clock::time_point loopStart_, last_;
  double lastCpu_ = -1.0;  // processCpuMs() at the last frame's start (with recordFrames)
  double lastGpuTotalMs_ = 0;
  std::string liveViewProblem_;
  MotionProbe motion_;
  StillCapture reduced_;
};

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
    const bool reset = FrameLoop(ctx, input, extensions, scene.camera, frameTimes, result).run();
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
