#include "ui/desktop_ui_extension.h"

#include <iostream>

#include <glad/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include "gl/glfw_context.h"
#include "session/live_scene.h"
#include "ui/scene_picking.h"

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
}

void DesktopUiExtension::beginFrame(engine::DesktopContext& ctx) {
  if (!layer_) return;
  layer_->newFrame(ctx.dt);
  const ImGuiIO& io = ImGui::GetIO();
  UiFrame frame{ctx.scene, &ctx.orbit, glm::vec2(io.DisplaySize.x, io.DisplaySize.y), ctx.dt, &ctx.renderScale,
                ctx.framebufferSize, &ctx.quit};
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

  // A click in the 3D view (pressed and released within a few pixels, not over a panel) picks.
  GLFWwindow* w = ctx.window.window();
  const bool down = glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
  double x = 0, y = 0;
  glfwGetCursorPos(w, &x, &y);
  const glm::vec2 mouse{static_cast<float>(x), static_cast<float>(y)};
  if (down && !wasDown_) {
    pressAt_ = mouse;
    pressOverUi_ = io.WantCaptureMouse;
  }
  if (!down && wasDown_ && !pressOverUi_ && glm::length(mouse - pressAt_) < 4.0f && !ctx.views.empty()) {
    int ww = 0, wh = 0;
    glfwGetWindowSize(w, &ww, &wh);
    if (auto ray = mouseRay(ctx.views[0], mouse, glm::vec2(ww, wh), glm::vec2(ctx.framebufferSize))) ui_->clickScene(frame, *ray);
  }
  wasDown_ = down;
  layer_->endFrame();
}

bool DesktopUiExtension::capturesMouse() const { return capturesMouse_; }
bool DesktopUiExtension::capturesKeyboard() const { return capturesKeyboard_; }

void DesktopUiExtension::drawOverlay(engine::DesktopContext&, const engine::RenderTarget& target) {
  if (!layer_) return;
  glBindFramebuffer(GL_FRAMEBUFFER, target.framebuffer);
  glViewport(0, 0, target.size.x, target.size.y);
  layer_->render();
}

void DesktopUiExtension::detach(engine::DesktopContext&) {
  ui_.reset();  // its texture goes while the context is current
  layer_.reset();
}

}  // namespace vvrt::ui
