#include "vvrt/ui/desktop_ui_extension.h"

#include <glad/gl.h>

#include <array>
#include <iostream>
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
  layer_ = ImGuiLayer::createForWindow(ctx.window.window(), error_);
  if (!layer_) {
    // The window runs on without panels; the reason is printed once.
    std::cerr << "vvrt: the UI is off: " << error_ << "\n";
    return;
  }
  options_.unicode = layer_->unicodeFont();
  ui_ = std::make_unique<TeachingUi>(options_);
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
  capturesMouse_ = io.WantCaptureMouse;
  capturesKeyboard_ = io.WantTextInput;

  // A click in the 3D view (pressed and released within a few pixels, not over a panel) picks;
  // taken from the frame's events, so a click shorter than a frame counts too.
  GLFWwindow* w = ctx.window.window();
  static const std::vector<engine::InputEvent> none;
  for (const engine::InputEvent& e : ctx.inputEvents ? *ctx.inputEvents : none) {
    if (e.kind != engine::InputEvent::Kind::MouseButton || e.code != GLFW_MOUSE_BUTTON_LEFT) continue;
    const glm::vec2 mouse(e.value);
    if (e.action == GLFW_PRESS) {
      pressAt_ = mouse;
      pressOverUi_ = io.WantCaptureMouse;
      pressed_ = true;
    } else if (e.action == GLFW_RELEASE && pressed_) {
      pressed_ = false;
      if (pressOverUi_ || glm::length(mouse - pressAt_) >= 4.0f || ctx.views.empty()) continue;
      int ww = 0, wh = 0;
      glfwGetWindowSize(w, &ww, &wh);
      if (auto ray = mouseRay(ctx.views[0], mouse, glm::vec2(ww, wh), glm::vec2(ctx.framebufferSize)))
        ui_->clickScene(frame, *ray);
    }
  }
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
  const PanelPointerHit hit = worldPanel_->pointer(p.origin, p.direction, p.select, p.squeeze);
  source->setPointerBlocked(hand, hit.hit || worldPanel_->grabbed());
  source->setPointerBlocked(1 - hand, false);
  UiFrame frame{ctx.scene,           &ctx.orbit, glm::vec2(worldPanel_->pixels()), ctx.dt, &ctx.renderScale,
                ctx.framebufferSize, &ctx.quit};
  frame.quality = ctx.quality;
  worldPanel_->render(*worldUi_, frame);
  quads.push_back({worldPanel_->texture(), worldPanel_->quadTransform()});
}

bool DesktopUiExtension::capturesMouse() const { return capturesMouse_; }
bool DesktopUiExtension::capturesKeyboard() const { return capturesKeyboard_; }

void DesktopUiExtension::drawOverlay(engine::DesktopContext&, const engine::RenderTarget& target) {
  if (!layer_) return;
  glBindFramebuffer(GL_FRAMEBUFFER, target.framebuffer);
  glViewport(0, 0, target.size.x, target.size.y);
  layer_->render();
}

void DesktopUiExtension::detach(engine::DesktopContext& ctx) {
  ctx.scene.worldTextures.clear();
  worldUi_.reset();
  worldPanel_.reset();
  ui_.reset();  // its texture goes while the context is current
  layer_.reset();
}

}  // namespace vvrt::ui
