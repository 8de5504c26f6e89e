// How the desktop window's frame loop is extended without it knowing by what: the UI's panels
// (ui/) and the headset mode (xr/) plug in here, so the loop, the window's own mouse and key
// handling, and the one LiveScene stay in engine/desktop (desktop_app.cpp's frame loop,
// desktop_input.cpp and desktop_keys.cpp; extension_list.cpp makes the calls below).
//
// One frame, in order:
//   poll events → beginFrame (each extension) → the window's mouse/keys (unless captured) →
//   animation and observer camera advance → LiveScene::prepare (uploads + geometry, once) →
//   renderOffscreen (each: e.g. the headset's eyes) → the window's scene (the first extension
//   whose drawScene returns true replaces the observer view: e.g. the headset mirror) →
//   drawOverlay (each: e.g. the panels) → screenshot → swap → endFrame (each).
#pragma once

#include <array>
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "vvrt/engine/desktop/desktop_keys.h"
#include "vvrt/engine/render/frame_renderer.h"
#include "vvrt/engine/render/view.h"
#include "vvrt/engine/session/quality_controller.h"

namespace vvrt::gl {
class GlfwContext;
}

namespace vvrt::engine {

class LiveScene;
class OrbitController;
struct DesktopOptions;
struct InputEvent;

// Pointers in the world for panels placed in the scene: the headset's controllers (xr/) offer
// them, the UI's world-space panel (ui/) reads them, and neither knows the other.
struct WorldPointer {
  bool active = false;  // tracked this frame
  glm::vec3 origin{0.0f};
  glm::vec3 direction{0.0f, 0.0f, -1.0f};  // unit
  bool select = false, squeeze = false;
};

class WorldPointerSource {
 public:
  virtual ~WorldPointerSource() = default;
  // Whether the user asked for the panel (the menu button).
  virtual bool panelVisible() const = 0;
  virtual void setPanelVisible(bool visible) = 0;
  // Left hand first.
  virtual std::array<WorldPointer, 2> worldPointers() const = 0;
  // While a hand points at a panel its select belongs to the panel, not to the scene's picking.
  virtual void setPointerBlocked(int hand, bool blocked) = 0;
  // The viewer's head in the world (between the eyes, and where it looks); false before the
  // first located frame.
  virtual bool headPose(glm::vec3& position, glm::vec3& forward) const = 0;
  // How many pixels of the viewer's eye image one radian covers at its centre (the image width ·
  // projection[0][0] / 2), so a panel can be placed where its text is legible; 0 when unknown.
  virtual float eyePixelsPerRadian() const { return 0.0f; }
};

// What an extension sees of the running window. Valid from attach() to detach().
struct DesktopContext {
  gl::GlfwContext& window;
  FrameRenderer& renderer;
  LiveScene& scene;
  OrbitController& orbit;
  const DesktopOptions& options;
  int frame = 0;                  // index of the frame being made
  double dt = 0;                  // seconds since the previous frame
  glm::ivec2 framebufferSize{0};  // the window's framebuffer this frame
  std::vector<View> views{};      // the window's observer views this frame (set before prepare)
  float renderScale = 1.0f;       // the live view's resolution scale (extensions may change it)
  // The frame budget (quality_controller.h): the level this frame is drawn at, set by the loop
  // before renderOffscreen; views an extension draws use it too (frameInput() below).
  QualityController* quality = nullptr;
  QualityLevel qualityLevel{};
  // Set by an extension in beginFrame when its views moved (the head) or it changed the scene
  // in a way the loop cannot see: the frame budget then draws a reduced frame.
  bool moved = false;
  // The headset's predicted display period while it runs (ms; 0: none). The frame budget's
  // target unless --frame-budget set one.
  double displayPeriodMs = 0.0;
  // Where the observer's view goes in the window: x, y (bottom-left, framebuffer pixels), width,
  // height; a zero size means the whole window. An extension that covers parts of the window
  // (the panels) sets it in beginFrame, so the scene is framed in what is left uncovered.
  glm::ivec4 sceneViewport{0};
  // Set by an extension whose pointers can drive world-space panels while it runs (the headset).
  WorldPointerSource* worldPointers = nullptr;
  // The window's keys, characters, mouse buttons and wheel steps since the last frame, in the
  // order they arrived (desktop_input.h): a press shorter than a frame is in here even when the
  // key or button is up again by the time the frame polls it. Null before the first frame.
  const std::vector<InputEvent>* inputEvents = nullptr;
  // Whether an extension held the keyboard last frame (a text field has focus): single-key
  // shortcuts of other extensions stay quiet then.
  bool keyboardCaptured = false;
  // The keys extensions read themselves, for the help (desktop_keys.h's KeyHelp): each appends
  // its table in attach().
  std::vector<KeyHelp> extensionKeys{};
  bool quit = false;  // set by an extension to end the loop after this frame
  // Where the Home key flies the observer: set by an extension that frames the scene itself (the
  // panels frame it in the view they leave free, at the start and after a load); unset, the
  // run's start camera.
  std::optional<Camera> homeCamera{};

  // The live scene's frame input at this frame's quality (the user's render scale times the
  // frame budget's, and its step factor).
  FrameInput frameInput(bool teachingGeometry = true) const;
};

class DesktopExtension {
 public:
  virtual ~DesktopExtension() = default;
  // Once, after the window, its GL context and the renderer exist (the context is current).
  virtual void attach(DesktopContext&) {}
  // Start of each frame, after the window's events were polled.
  virtual void beginFrame(DesktopContext&) {}
  // Whether this extension uses the mouse / keyboard this frame (the pointer is over a panel, a
  // text field has focus): the window's orbit, pan, zoom and keys then leave them alone.
  virtual bool capturesMouse() const { return false; }
  virtual bool capturesKeyboard() const { return false; }
  // After LiveScene::prepare: views drawn into the extension's own targets (the headset's eyes).
  virtual void renderOffscreen(DesktopContext&) {}
  // Draw the window's scene instead of the observer's view (true: drawn; the default is skipped).
  virtual bool drawScene(DesktopContext&, const RenderTarget&) { return false; }
  // Drawn over the scene into the window (the UI's panels).
  virtual void drawOverlay(DesktopContext&, const RenderTarget&) {}
  // After the frame was shown.
  virtual void endFrame(DesktopContext&) {}
  // Once, before the renderer and the context go (free GL objects here).
  virtual void detach(DesktopContext&) {}
};

}  // namespace vvrt::engine
