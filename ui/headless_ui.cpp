#include "vvrt/ui/headless_ui.h"

#include <glad/gl.h>

#include "vvrt/engine/session/live_scene.h"
#include "vvrt/raycast/image.h"

namespace vvrt::ui {

std::unique_ptr<HeadlessUi> HeadlessUi::create(glm::ivec2 size, std::string& error, float uiScale) {
  std::unique_ptr<HeadlessUi> h(new HeadlessUi());
  h->size_ = size;
  h->context_ = gl::createContext(gl::ContextKind::OSMesa, size, "vvrt-ui", error);
  if (!h->context_) return nullptr;
  h->renderer_ = std::make_unique<engine::FrameRenderer>();
  h->target_ = std::make_unique<gl::Framebuffer>(size, gl::DepthFormat::Depth24);
  if (!h->target_->ready()) {
    error = "the UI's render target: " + h->target_->error();
    return nullptr;
  }
  h->layer_ = ImGuiLayer::createHeadless(error, uiScale);
  if (!h->layer_) return nullptr;
  return h;
}

HeadlessUi::~HeadlessUi() {
  layer_.reset();
  target_.reset();
  renderer_.reset();
  context_.reset();
}

void HeadlessUi::frame(TeachingUi& ui, UiFrame& f, const ScriptedInput& input, std::optional<Panel> single,
                       bool drawScene, const Camera* observer) {
  f.displaySize = glm::vec2(size_);
  if (f.liveViewSize == glm::ivec2(0)) f.liveViewSize = size_;
  layer_->newFrame(glm::vec2(size_), f.dt, input);
  if (single) ui.drawSingle(*single, f);
  else ui.draw(f);
  layer_->endFrame();
  target_->bind();
  if (drawScene) {
    f.live.prepare(*renderer_);
    const Camera cam = observer ? *observer : f.live.session.scene().camera;
    const std::vector<engine::View> views{engine::pinholeView(cam.eye, cam.target, cam.up, cam.fovDegrees, size_)};
    f.live.draw(*renderer_, views, {target_->id(), size_}, f.live.frameInput(true));
  } else {
    glClearColor(0.16f, 0.17f, 0.2f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  }
  target_->bind();
  layer_->render();
  glFinish();
}

void HeadlessUi::click(TeachingUi& ui, UiFrame& f, glm::vec2 at, std::optional<Panel> single, bool right) {
  ScriptedInput in;
  in.mouse = at;
  frame(ui, f, in, single);  // hover first: ImGui picks the hovered item from the last position
  if (right) in.right = true;
  else in.left = true;
  frame(ui, f, in, single);
  in.left = in.right = false;
  frame(ui, f, in, single);
}

void HeadlessUi::doubleClick(TeachingUi& ui, UiFrame& f, glm::vec2 at, std::optional<Panel> single) {
  ScriptedInput in;
  in.mouse = at;
  frame(ui, f, in, single);
  for (int i = 0; i < 2; ++i) {
    in.left = true;
    f.dt = 0.02;
    frame(ui, f, in, single);
    in.left = false;
    frame(ui, f, in, single);
  }
}

void HeadlessUi::drag(TeachingUi& ui, UiFrame& f, glm::vec2 from, glm::vec2 to, int steps,
                      std::optional<Panel> single) {
  ScriptedInput in;
  in.mouse = from;
  frame(ui, f, in, single);
  in.left = true;
  frame(ui, f, in, single);
  for (int i = 1; i <= steps; ++i) {
    in.mouse = from + (to - from) * (float(i) / float(steps));
    frame(ui, f, in, single);
  }
  in.left = false;
  frame(ui, f, in, single);
}

std::vector<std::uint8_t> HeadlessUi::readRgb8() const { return target_->readPixelsRgb8(); }

void HeadlessUi::savePng(const std::string& path) const { writePngRgb8(path, size_.x, size_.y, readRgb8()); }

}  // namespace vvrt::ui
