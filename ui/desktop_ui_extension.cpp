#include "vvrt/ui/desktop_ui_extension.h"

#include <glad/gl.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <vector>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include "vvrt/engine/desktop/desktop_input.h"
#include "vvrt/engine/gl/glfw_context.h"
#include "vvrt/engine/session/live_scene.h"
#include "vvrt/ui/model/teaching_defaults.h"
#include "vvrt/ui/scene_framing.h"
#include "vvrt/ui/scene_picking.h"

namespace vvrt::ui {

DesktopUiExtension::DesktopUiExtension(UiOptions options) : options_(std::move(options)) {}
DesktopUiExtension::~DesktopUiExtension() = default;

void DesktopUiExtension::attach(engine::DesktopContext& ctx) {
  layer_ = ImGuiLayer::createForWindow(ctx.window.window(), error_, options_.uiScale);
  if (!layer_) {
    // The window runs on without panels; the reason is printed once.
    std::cerr << "vvrt: the UI is off: " << error_ << "\n";
    return;
  }
  options_.unicode = layer_->unicodeFont();
  ui_ = std::make_unique<TeachingUi>(options_);
  restoreLayout(ctx);
  if (options_.teachingStart) {
    engine::TeachingSession& s = ctx.scene.session;
    RenderSettings r = s.scene().render;
    r.stepVoxels = teachingStepVoxels(s.volume().dims());
    s.setRenderSettings(r);
    ctx.scene.pictureStepVoxels = finePictureStep(r.stepVoxels);
  }
  if (options_.frameAtStart) {
    const engine::TeachingSession& s = ctx.scene.session;
    ctx.orbit.setCamera(frameTeachingScene(s.scene(), s.volume()));
    ctx.homeCamera = ctx.orbit.camera();  // Home comes back here
  }
}

void DesktopUiExtension::beginFrame(engine::DesktopContext& ctx) {
  if (!layer_) return;
  // Keys that went down and up again since the last frame: ImGui 1.86's backend keeps only
  // their state (up by now), so the layer shows them down for this one frame.
  std::vector<int> taps;
  if (ctx.inputEvents) {
    for (const engine::InputEvent& e : *ctx.inputEvents) {
      if (e.kind == engine::InputEvent::Kind::Key && e.action == GLFW_PRESS) taps.push_back(e.code);
    }
  }
  layer_->newFrame(ctx.dt, taps);
  const ImGuiIO& io = ImGui::GetIO();
  UiFrame frame{ctx.scene, &ctx.orbit,       glm::vec2(io.DisplaySize.x, io.DisplaySize.y),
                ctx.dt,    &ctx.renderScale, ctx.framebufferSize,
                &ctx.quit};
  frame.quality = ctx.quality;
  frame.homeCamera = &ctx.homeCamera;
  frame.liveViewProblem = ctx.renderer.volume().problem();
  frame.extensionKeys = &ctx.extensionKeys;
  ui_->draw(frame);
  // Frame the 3D view in what the panels leave (display pixels from the top → framebuffer
  // pixels from the bottom).
  if (io.DisplaySize.x > 0 && io.DisplaySize.y > 0) {
    const glm::vec2 scale = glm::vec2(ctx.framebufferSize) / glm::vec2(io.DisplaySize.x, io.DisplaySize.y);
    const glm::vec4 r = ui_->freeRect();
    const int x0 = int(r.x * scale.x + 0.5f), x1 = int(r.z * scale.x + 0.5f);
    const int yTop = int(r.y * scale.y + 0.5f), yBottom = int(r.w * scale.y + 0.5f);
    ctx.sceneViewport = glm::ivec4(x0, ctx.framebufferSize.y - yBottom, x1 - x0, yBottom - yTop);
  }
  capturesKeyboard_ = io.WantTextInput;
  static const std::vector<engine::InputEvent> none;
  const std::vector<engine::InputEvent>& events = ctx.inputEvents ? *ctx.inputEvents : none;
  GizmoTool& gizmo = ui_->gizmo();
  engine::LiveScene& live = ctx.scene;

  // The gizmo's keys (gizmo_tool.h's table), from the frame's events as the window's own keys.
  if (!ctx.keyboardCaptured && !io.WantTextInput) {
    for (const engine::InputEvent& e : events) {
      if (e.kind != engine::InputEvent::Kind::Key || e.action != GLFW_PRESS) continue;
      const bool ctrl = (e.mods & GLFW_MOD_CONTROL) != 0;
      for (const GizmoKey& k : gizmoKeyTable()) {
        if (k.key != e.code || k.ctrl != ctrl) continue;
        const auto toggle = [&](engine::GizmoMode m) { gizmo.setMode(gizmo.mode() == m ? engine::GizmoMode::Off : m); };
        if (ctrl) gizmo.undo(live);
        else if (k.key == GLFW_KEY_G) toggle(engine::GizmoMode::Move);
        else if (k.key == GLFW_KEY_T) toggle(engine::GizmoMode::Turn);
        else if (k.key == GLFW_KEY_Z) toggle(engine::GizmoMode::Scale);
        else if (k.key == GLFW_KEY_V) gizmo.nextTarget(live);
      }
    }
  }

  // The mouse in the 3D view, as a world ray through the observer's view (last frame's views:
  // this frame's are made after the extensions' beginFrame).
  GLFWwindow* w = ctx.window.window();
  int ww = 0, wh = 0;
  glfwGetWindowSize(w, &ww, &wh);
  const auto rayAt = [&](glm::vec2 mouse) -> std::optional<engine::GizmoRay> {
    if (ctx.views.empty()) return std::nullopt;
    const std::optional<PickRay> r = mouseRay(ctx.views[0], mouse, glm::vec2(ww, wh), glm::vec2(ctx.framebufferSize));
    if (!r) return std::nullopt;
    return engine::GizmoRay{r->origin, r->direction};
  };

  // A press on a gizmo handle drags it until the release; any other click in the 3D view
  // (pressed and released within a few pixels, not over a panel) picks. Both from the frame's
  // events, so a click shorter than a frame counts too.
  for (const engine::InputEvent& e : events) {
    if (e.kind != engine::InputEvent::Kind::MouseButton || e.code != GLFW_MOUSE_BUTTON_LEFT) continue;
    const glm::vec2 mouse(e.value);
    if (e.action == GLFW_PRESS) {
      pressAt_ = mouse;
      pressOverUi_ = io.WantCaptureMouse;
      pressed_ = true;
      pressOnGizmo_ = false;
      if (!pressOverUi_ && gizmo.mode() != engine::GizmoMode::Off && !ctx.views.empty()) {
        if (const auto ray = rayAt(mouse)) pressOnGizmo_ = gizmo.press(live, ctx.views[0], *ray);
      }
    } else if (e.action == GLFW_RELEASE && pressed_) {
      pressed_ = false;
      if (pressOnGizmo_) {
        if (const auto ray = rayAt(mouse)) gizmo.drag(live, *ray);
        gizmo.release();
        pressOnGizmo_ = false;
        continue;
      }
      if (pressOverUi_ || glm::length(mouse - pressAt_) >= 4.0f || ctx.views.empty()) continue;
      if (auto ray = mouseRay(ctx.views[0], mouse, glm::vec2(ww, wh), glm::vec2(ctx.framebufferSize)))
        ui_->clickScene(frame, *ray);
    }
  }
  // While the button is held the gizmo follows the cursor; otherwise its handle under the
  // cursor is highlighted (none over a panel).
  double cx = 0, cy = 0;
  glfwGetCursorPos(w, &cx, &cy);
  const glm::vec2 cursor{float(cx), float(cy)};
  if (gizmo.dragging()) {
    if (const auto ray = rayAt(cursor)) gizmo.drag(live, *ray);
    ctx.moved = true;  // the frame budget draws a reduced frame while it moves
  } else {
    const std::optional<engine::GizmoRay> ray = io.WantCaptureMouse ? std::nullopt : rayAt(cursor);
    if (ray) gizmo.hover(live, ctx.views[0], *ray);
    else gizmo.clearHover();
  }
  capturesMouse_ = io.WantCaptureMouse || gizmo.dragging();
  layer_->endFrame();
  updateWorldPanel(ctx);
}

void DesktopUiExtension::updateWorldPanel(engine::DesktopContext& ctx) {
  std::vector<engine::WorldTexture>& quads = ctx.scene.worldTextures;
  const unsigned int ours = worldPanel_ ? worldPanel_->texture() : 0u;
  std::erase_if(quads, [&](const engine::WorldTexture& q) { return ours != 0 && q.texture == ours; });
  engine::WorldPointerSource* source = ctx.worldPointers;
  const std::array<engine::WorldPointer, 2> pointers =
      source ? source->worldPointers() : std::array<engine::WorldPointer, 2>{};
  const bool tracked = pointers[0].active || pointers[1].active;
  if (!source || !source->panelVisible() || !tracked || worldPanelFailed_) {
    if (source && worldPanelShown_) {
      source->setPointerBlocked(0, false);
      source->setPointerBlocked(1, false);
    }
    worldPanelShown_ = false;
    return;
  }
  if (!worldPanel_) {
    std::string error;
    worldPanel_ = WorldPanel::create(glm::ivec2(960, 720), glm::vec2(0.64f, 0.48f), error);
    if (!worldPanel_) {
      std::cerr << "vvrt: the VR panel is off: " << error << "\n";
      worldPanelFailed_ = true;
      return;
    }
    UiOptions o = options_;
    o.unicode = worldPanel_->layer().unicodeFont();
    worldUi_ = std::make_unique<TeachingUi>(o);
  }
  if (!worldPanelShown_) {
    // Shown again: in front of the gaze, upright in the room (the scene's up), at the distance
    // where its glyphs cover ~14 pixels of the eye's image (within arm's reach: 0.4–1 m).
    glm::vec3 head{0.0f}, forward{0.0f, 0.0f, -1.0f};
    const float perRadian = source->eyePixelsPerRadian();
    const float distance = worldPanel_->readingDistance(perRadian);
    if (source->headPose(head, forward)) worldPanel_->placeInFront(head, forward, distance, ctx.scene.session.up());
    if (perRadian > 0.0f && !glyphSizeSaid_) {
      glyphSizeSaid_ = true;
      std::cerr << "vvrt: the VR panel " << distance << " m ahead: its glyphs (" << worldPanel_->glyphTexels()
                << " texels) cover " << worldPanel_->glyphEyePixels(distance, perRadian) << " pixels of the eye's "
                << perRadian << " per radian\n";
    }
    worldPanelShown_ = true;
  }
  // The pointing hand: the right one when it is tracked, else the left; its select and squeeze
  // belong to the panel while it points at it (or carries it).
  const int hand = pointers[1].active ? 1 : 0;
  const engine::WorldPointer& p = pointers[std::size_t(hand)];
  // The quad among the scene's world textures first: the pointer finds it through the scene's
  // one query (LiveScene::pick), and the eyes draw it there.
  quads.push_back({worldPanel_->texture(), worldPanel_->quadTransform()});
  const PanelPointerHit hit =
      worldPanel_->pointer(ctx.scene, quads.size() - 1, p.origin, p.direction, p.select, p.squeeze);
  source->setPointerBlocked(hand, hit.hit || worldPanel_->grabbed());
  source->setPointerBlocked(1 - hand, false);
  UiFrame frame{ctx.scene,           &ctx.orbit, glm::vec2(worldPanel_->pixels()), ctx.dt, &ctx.renderScale,
                ctx.framebufferSize, &ctx.quit};
  frame.quality = ctx.quality;
  worldPanel_->render(*worldUi_, frame);
  quads.back().texture = worldPanel_->texture();
}

bool DesktopUiExtension::capturesMouse() const { return capturesMouse_; }
bool DesktopUiExtension::capturesKeyboard() const { return capturesKeyboard_; }

void DesktopUiExtension::drawOverlay(engine::DesktopContext& ctx, const engine::RenderTarget& target) {
  if (!layer_) return;
  glBindFramebuffer(GL_FRAMEBUFFER, target.framebuffer);
  // The gizmo over the observer's view (not over a headset's mirror, not in stereo), under the
  // panels.
  if (ctx.views.size() == 1 && ctx.displayPeriodMs <= 0.0) {
    engine::GeometryList gizmo;
    if (ui_->gizmo().geometry(ctx.scene, ctx.views[0], gizmo)) ctx.renderer.geometry().drawOver(gizmo, ctx.views[0]);
  }
  glViewport(0, 0, target.size.x, target.size.y);
  layer_->render();
}

namespace {
glm::vec2 windowSize(engine::DesktopContext& ctx) {
  int w = 0, h = 0;
  glfwGetWindowSize(ctx.window.window(), &w, &h);
  return glm::vec2(float(w), float(h));
}
}  // namespace

void DesktopUiExtension::restoreLayout(engine::DesktopContext& ctx) {
  if (options_.layoutFile.empty()) return;
  std::ifstream in(options_.layoutFile);
  if (!in) return;  // none kept yet
  std::stringstream text;
  text << in.rdbuf();
  layer_->makeCurrent();
  std::string why;
  if (!ui_->restoreLayoutState(text.str(), windowSize(ctx), why))
    std::cerr << "vvrt: the panel layout in " << options_.layoutFile << " is not used: " << why << "\n";
}

void DesktopUiExtension::saveLayout(engine::DesktopContext& ctx) {
  if (options_.layoutFile.empty() || !ui_ || !layer_) return;
  layer_->makeCurrent();
  const std::string text = ui_->layoutState(windowSize(ctx));
  // Atomic: a run killed while writing leaves the last layout, not half of one.
  std::error_code ec;
  const std::filesystem::path path(options_.layoutFile);
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << text;
    if (!out) {
      std::cerr << "vvrt: the panel layout could not be written to " << tmp.string() << "\n";
      return;
    }
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) std::cerr << "vvrt: the panel layout could not be saved as " << path.string() << ": " << ec.message() << "\n";
}

void DesktopUiExtension::detach(engine::DesktopContext& ctx) {
  saveLayout(ctx);
  ctx.scene.worldTextures.clear();
  worldUi_.reset();
  worldPanel_.reset();
  ui_.reset();  // its texture goes while the context is current
  layer_.reset();
}

}  // namespace vvrt::ui
