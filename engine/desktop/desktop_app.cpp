#include "vvrt/engine/desktop/desktop_app.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <sstream>

#include <glad/gl.h>
// After glad: GLFW must not pull in the system GL header.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "vvrt/engine/gl/framebuffer.h"
#include "vvrt/engine/gl/gl_context.h"
#include "vvrt/engine/gl/glfw_context.h"
#include "vvrt/engine/gl/gl_log.h"
#include "vvrt/engine/input/orbit_controller.h"
#include "vvrt/engine/render/frame_renderer.h"
#include "vvrt/engine/scene/ray_animation.h"
#include "vvrt/engine/scene/teaching_scene.h"
#include "vvrt/engine/desktop/desktop_extension.h"
#include "vvrt/engine/session/live_scene.h"
#include "vvrt/engine/session/teaching_session.h"
#include "vvrt/raycast/error.h"
#include "vvrt/raycast/image.h"

namespace vvrt::engine {

bool parseStereoMode(const std::string& text, StereoMode& out) {
  if (text == "off" || text.empty()) out = StereoMode::Off;
  else if (text == "sbs") out = StereoMode::SideBySide;
  else if (text == "anaglyph") out = StereoMode::Anaglyph;
  else return false;
  return true;
}

// The views of one frame for a target of `size`: one, two side by side, or two full-size for
// anaglyph (the caller masks colour channels per eye).
std::vector<View> desktopViews(const Camera& c, glm::ivec2 size, StereoMode stereo, float separation) {
  if (stereo == StereoMode::Off) return {pinholeView(c.eye, c.target, c.up, c.fovDegrees, size)};
  const float convergence = std::max(0.1f, glm::length(c.target - c.eye));
  if (stereo == StereoMode::SideBySide) {
    const glm::ivec2 half(std::max(1, size.x / 2), size.y);
    std::vector<View> v = stereoViews(c.eye, c.target, c.up, c.fovDegrees, half, separation, convergence);
    v[1].viewport.x = half.x;
    return v;
  }
  return stereoViews(c.eye, c.target, c.up, c.fovDegrees, size, separation, convergence);
}

namespace {

std::vector<std::uint8_t> readBackBuffer(glm::ivec2 size) {
  std::vector<std::uint8_t> rgb(std::size_t(size.x) * std::size_t(size.y) * 3), flipped(rgb.size());
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, size.x, size.y, GL_RGB, GL_UNSIGNED_BYTE, rgb.data());
  const std::size_t row = std::size_t(size.x) * 3;
  for (int y = 0; y < size.y; ++y) std::copy_n(rgb.data() + std::size_t(size.y - 1 - y) * row, row, flipped.data() + std::size_t(y) * row);
  return flipped;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Mouse wheel steps arrive through a callback; the loop reads and clears them.
struct WindowInput {
  double scroll = 0;
};
void onScroll(GLFWwindow* w, double, double dy) {
  if (auto* in = static_cast<WindowInput*>(glfwGetWindowUserPointer(w))) in->scroll += dy;
}

std::string titleFor(const TeachingSession& s, double fps, bool preview) {
  const RenderSettings& r = s.scene().render;
  std::ostringstream t;
  t.precision(3);
  t << "VVRT — " << toString(r.compositing) << " | step " << r.stepVoxels << " voxels | ERT "
    << (r.earlyTermination ? "on" : "off") << " (cutoff " << r.opacityCutoff << ") | lighting "
    << (r.lighting ? "on" : "off") << " | preview " << (preview ? "on" : "off") << " | " << int(fps + 0.5) << " fps";
  return t.str();
}

}  // namespace

DesktopResult runDesktop(const Scene& scene, std::shared_ptr<const Volume> volume, const DesktopOptions& options,
                         const std::vector<DesktopExtension*>& extensions) {
  DesktopResult result;
  gl::ContextOptions co;
  co.kind = gl::ContextKind::Glfw;
  co.size = options.windowSize;
  co.title = "VVRT";
  co.visible = options.visible;
  std::string error;
  std::unique_ptr<gl::GlfwContext> context = gl::GlfwContext::create(co, error);
  if (!context) {
    result.error = error;
    return result;
  }
  result.opened = true;
  GLFWwindow* window = context->window();
  WindowInput input;
  glfwSetWindowUserPointer(window, &input);
  glfwSetScrollCallback(window, onScroll);

  std::vector<double> frameTimes;
  {
    FrameRenderer renderer;
    LiveScene live(scene, std::move(volume));
    live.animation.setSettings({options.animate});
    OrbitController orbit(scene.camera);
    DesktopContext ctx{*context, renderer, live, orbit, options, 0, 0.0, glm::ivec2(0), {}, options.renderScale, glm::ivec4(0), nullptr, false, false};
    // The observer's views in the part of the window the extensions leave uncovered.
    auto observerViews = [&](glm::ivec2 size) {
      glm::ivec4 vp = ctx.sceneViewport;
      vp.x = std::clamp(vp.x, 0, std::max(0, size.x - 1));
      vp.y = std::clamp(vp.y, 0, std::max(0, size.y - 1));
      if (vp.z <= 0 || vp.w <= 0) vp = glm::ivec4(0, 0, size.x, size.y);
      vp.z = std::max(1, std::min(vp.z, size.x - vp.x));
      vp.w = std::max(1, std::min(vp.w, size.y - vp.y));
      // The field of view spans the narrower side: in a tall area (panels either side) the
      // scene keeps its width instead of being cut at the sides.
      Camera camera = orbit.camera();
      const int eyeWidth = options.stereo == StereoMode::SideBySide ? vp.z / 2 : vp.z;
      if (eyeWidth < vp.w && eyeWidth > 0) {
        const float tanHalf = std::tan(glm::radians(camera.fovDegrees) * 0.5f) * float(vp.w) / float(eyeWidth);
        camera.fovDegrees = std::min(150.0f, glm::degrees(2.0f * std::atan(tanHalf)));
      }
      std::vector<View> views = desktopViews(camera, glm::ivec2(vp.z, vp.w), options.stereo, options.eyeSeparation);
      for (View& v : views) {
        v.viewport.x += vp.x;
        v.viewport.y += vp.y;
      }
      return views;
    };
    // The live view reads the volume through the hardware filter (RENDERING.md §8 fast path);
    // headless renders and the golden tests use the exact path.
    renderer.volume().setFilter(VolumeFilter::Hardware);
    for (DesktopExtension* e : extensions) e->attach(ctx);
    double lastX = 0, lastY = 0;
    glfwGetCursorPos(window, &lastX, &lastY);
    auto last = std::chrono::steady_clock::now();
    std::vector<int> previousKeys(GLFW_KEY_LAST + 1, GLFW_RELEASE);
    bool keyboardFree = true;
    auto pressed = [&](int key) {
      const int now = glfwGetKey(window, key);
      const bool edge = now == GLFW_PRESS && previousKeys[std::size_t(key)] != GLFW_PRESS;
      previousKeys[std::size_t(key)] = now;
      return edge && keyboardFree;
    };

    for (int frame = 0; options.frames == 0 || frame < options.frames; ++frame) {
      context->pollEvents();
      if (context->shouldClose()) break;
      const auto now = std::chrono::steady_clock::now();
      const double dt = std::chrono::duration<double>(now - last).count();
      last = now;
      const glm::ivec2 size = context->framebufferSize();
      ctx.frame = frame;
      ctx.dt = dt;
      ctx.framebufferSize = size;
      ctx.views = observerViews(size);
      for (DesktopExtension* e : extensions) e->beginFrame(ctx);
      bool mouseFree = true;
      keyboardFree = true;
      for (DesktopExtension* e : extensions) {
        mouseFree = mouseFree && !e->capturesMouse();
        keyboardFree = keyboardFree && !e->capturesKeyboard();
      }
      ctx.keyboardCaptured = !keyboardFree;

      // Mouse: left (or Ctrl+left) drag orbits, middle or right drag pans, the wheel zooms.
      double x = 0, y = 0;
      glfwGetCursorPos(window, &x, &y);
      const float dx = float(x - lastX), dy = float(y - lastY);
      lastX = x;
      lastY = y;
      if (mouseFree) {
        if (glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS) orbit.orbitDrag(dx, dy, float(size.y));
        if (glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS ||
            glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS) {
          orbit.pan(dx, dy, float(size.y));
        }
        if (input.scroll != 0) orbit.zoom(float(input.scroll));
      }
      input.scroll = 0;
      // Keys: Ctrl+arrows orbit, arrows pan; the main settings on single keys (docs/desktop.md).
      if (keyboardFree) {
        const bool ctrl = glfwGetKey(window, GLFW_KEY_LEFT_CONTROL) == GLFW_PRESS || glfwGetKey(window, GLFW_KEY_RIGHT_CONTROL) == GLFW_PRESS;
        const float keyRate = float(dt) * 1.5f;
        const float ax = float(glfwGetKey(window, GLFW_KEY_RIGHT) == GLFW_PRESS) - float(glfwGetKey(window, GLFW_KEY_LEFT) == GLFW_PRESS);
        const float ay = float(glfwGetKey(window, GLFW_KEY_UP) == GLFW_PRESS) - float(glfwGetKey(window, GLFW_KEY_DOWN) == GLFW_PRESS);
        if (ctrl) orbit.orbit(-ax * keyRate, ay * keyRate);
        else orbit.pan(ax * keyRate * 300.0f, -ay * keyRate * 300.0f, float(size.y));
      }

      RenderSettings r = live.session.scene().render;
      if (pressed(GLFW_KEY_1)) r.compositing = Compositing::Accumulate;
      if (pressed(GLFW_KEY_2)) r.compositing = Compositing::Average;
      if (pressed(GLFW_KEY_3)) r.compositing = Compositing::Maximum;
      if (pressed(GLFW_KEY_4)) r.compositing = Compositing::First;
      if (pressed(GLFW_KEY_EQUAL) || pressed(GLFW_KEY_KP_ADD)) r.stepVoxels = std::min(64.0f, r.stepVoxels * 1.25f);
      if (pressed(GLFW_KEY_MINUS) || pressed(GLFW_KEY_KP_SUBTRACT)) r.stepVoxels = std::max(0.0625f, r.stepVoxels / 1.25f);
      if (pressed(GLFW_KEY_E)) r.earlyTermination = !r.earlyTermination;
      if (pressed(GLFW_KEY_L)) r.lighting = !r.lighting;
      if (pressed(GLFW_KEY_O)) r.opacityCorrection = !r.opacityCorrection;
      if (pressed(GLFW_KEY_LEFT_BRACKET)) r.opacityCutoff = std::max(0.0f, r.opacityCutoff - 0.05f);
      if (pressed(GLFW_KEY_RIGHT_BRACKET)) r.opacityCutoff = std::min(1.0f, r.opacityCutoff + 0.05f);
      if (pressed(GLFW_KEY_COMMA)) r.isoValue = std::max(0.0f, r.isoValue - 0.05f);
      if (pressed(GLFW_KEY_PERIOD)) r.isoValue = std::min(1.0f, r.isoValue + 0.05f);
      if (keyboardFree) live.session.setRenderSettings(r);
      if (pressed(GLFW_KEY_P)) live.sceneOptions.showPreview = !live.sceneOptions.showPreview;
      if (pressed(GLFW_KEY_H)) live.sceneOptions.hideMissedRays = !live.sceneOptions.hideMissedRays;
      RayAnimationSettings anim = live.animation.settings();
      if (pressed(GLFW_KEY_A)) anim.enabled = !anim.enabled;
      if (pressed(GLFW_KEY_S)) anim.mode = anim.mode == RayAnimationMode::Sequential ? RayAnimationMode::AllAtOnce : RayAnimationMode::Sequential;
      if (pressed(GLFW_KEY_R)) live.animation.reset();
      live.animation.setSettings(anim);
      if (pressed(GLFW_KEY_F)) orbit.flyTo(live.session.scene().virtualScreen.camera, 1.2f);
      if (pressed(GLFW_KEY_HOME)) orbit.flyTo(scene.camera, 0.8f);
      if (pressed(GLFW_KEY_9)) ctx.renderScale = std::max(0.25f, ctx.renderScale * 0.5f);
      if (pressed(GLFW_KEY_0)) ctx.renderScale = std::min(1.0f, ctx.renderScale * 2.0f);
      if (pressed(GLFW_KEY_ESCAPE)) break;

      orbit.advance(float(dt));
      live.animation.advance(options.frames > 0 ? 1.0 / 30.0 : dt);
      live.session.setObserverCamera(orbit.camera());
      ctx.views = observerViews(size);

      const auto start = std::chrono::steady_clock::now();
      live.prepare(renderer);
      for (DesktopExtension* e : extensions) e->renderOffscreen(ctx);
      const RenderTarget windowTarget{0, size};
      bool drawn = false;
      for (DesktopExtension* e : extensions) {
        if (!drawn) drawn = e->drawScene(ctx, windowTarget);
      }
      if (!drawn) {
        live.draw(renderer, ctx.views, windowTarget, live.frameInput(true, ctx.renderScale),
                  options.stereo == StereoMode::Anaglyph);
      }
      for (DesktopExtension* e : extensions) e->drawOverlay(ctx, windowTarget);
      glFinish();
      frameTimes.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
      const bool lastFrame = options.frames > 0 && frame + 1 == options.frames;
      if (lastFrame && !options.screenshot.empty()) writePngRgb8(options.screenshot, size.x, size.y, readBackBuffer(size));
      context->swapBuffers();
      for (DesktopExtension* e : extensions) e->endFrame(ctx);
      ++result.framesRendered;
      if (frame % 10 == 0) {
        glfwSetWindowTitle(window, titleFor(live.session, 1000.0 / std::max(1e-3, median(frameTimes)), live.sceneOptions.showPreview).c_str());
      }
      if (ctx.quit) break;
    }
    for (DesktopExtension* e : extensions) e->detach(ctx);
  }
  result.medianFrameMs = median(frameTimes);
  return result;
}

SceneViewImage renderSceneView(const Scene& scene, std::shared_ptr<const Volume> volume, StereoMode stereo,
                               float eyeSeparation, int frames, bool teachingGeometry) {
  const glm::ivec2 size = scene.imageSize;
  std::string error;
  auto context = gl::createContext(gl::ContextKind::OSMesa, size, "vvrt", error);
  if (!context) throw InputError("cannot create an OpenGL context for the scene view (" + error + ")");
  SceneViewImage out;
  {
    FrameRenderer renderer;
    LiveScene live(scene, std::move(volume));
    live.animation.setSettings({false});  // the whole picture
    gl::Framebuffer target(size, gl::DepthFormat::Depth24);
    if (!target.ready()) throw InputError("cannot create the scene view's render target: " + target.error());
    const std::vector<View> views = desktopViews(scene.camera, size, stereo, eyeSeparation);
    std::vector<double> times;
    for (int i = 0; i < std::max(1, frames); ++i) {
      const auto start = std::chrono::steady_clock::now();
      live.prepare(renderer);
      live.draw(renderer, views, {target.id(), size}, live.frameInput(teachingGeometry), stereo == StereoMode::Anaglyph);
      glFinish();
      times.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    }
    out.frameMs = median(times);
    out.width = size.x;
    out.height = size.y;
    out.rgb = target.readPixelsRgb8();
  }
  return out;
}

}  // namespace vvrt::engine
