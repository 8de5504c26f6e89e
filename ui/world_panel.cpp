#include "vvrt/ui/world_panel.h"

#include <glad/gl.h>

#include <algorithm>
#include <cmath>

#include <imgui.h>

namespace vvrt::ui {

std::unique_ptr<WorldPanel> WorldPanel::create(glm::ivec2 pixels, glm::vec2 sizeWorld, std::string& error) {
  std::unique_ptr<WorldPanel> p(new WorldPanel());
  p->pixels_ = pixels;
  p->sizeWorld_ = sizeWorld;
  p->target_ = std::make_unique<gl::Framebuffer>(pixels, gl::DepthFormat::Depth24);
  if (!p->target_->ready()) {
    error = "the VR panel's render target: " + p->target_->error();
    return nullptr;
  }
  p->layer_ = ImGuiLayer::createHeadless(error);
  if (!p->layer_) return nullptr;
  p->layer_->makeCurrent();
  ImGuiIO& io = ImGui::GetIO();
  // A cursor drawn into the texture where the pointer meets the quad: in a headset there is no
  // system cursor, and the aim ray alone does not say which widget it is on.
  io.MouseDrawCursor = true;
  // The font's size as loaded (ImFont::FontSize is set only once the atlas is built).
  if (io.Fonts->ConfigData.Size > 0 && io.Fonts->ConfigData[0].SizePixels > 0.0f)
    p->glyphTexels_ = io.Fonts->ConfigData[0].SizePixels;
  return p;
}

WorldPanel::~WorldPanel() = default;

float WorldPanel::glyphEyePixels(float distance, float eyePixelsPerRadian) const {
  const float texel = sizeWorld_.x / float(std::max(1, pixels_.x));  // metres
  return glyphTexels_ * texel / std::max(distance, 1e-3f) * eyePixelsPerRadian;
}

float WorldPanel::readingDistance(float eyePixelsPerRadian, float targetPixels, float minDistance,
                                  float maxDistance) const {
  if (!(eyePixelsPerRadian > 0.0f)) return 0.75f;  // no eye known: arm's length
  const float texel = sizeWorld_.x / float(std::max(1, pixels_.x));
  return std::clamp(glyphTexels_ * texel * eyePixelsPerRadian / targetPixels, minDistance, maxDistance);
}

void WorldPanel::placeInFront(glm::vec3 eye, glm::vec3 forward, float distance, glm::vec3 worldUp) {
  // Centred where the viewer looks, facing them, its top edge level (no roll).
  up_ = glm::length(worldUp) > 1e-6f ? glm::normalize(worldUp) : glm::vec3(0, 1, 0);
  glm::vec3 f = glm::length(forward) > 1e-6f ? glm::normalize(forward) : glm::vec3(0, 0, -1);
  const glm::vec3 centre = eye + f * distance;
  const glm::vec3 normal = -f;
  glm::vec3 right = glm::cross(up_, normal);
  if (glm::length(right) < 1e-4f) right = glm::cross(up_, glm::vec3(pose_[2]));  // looking straight up or down
  if (glm::length(right) < 1e-4f) right = glm::vec3(1, 0, 0);
  right = glm::normalize(right);
  const glm::vec3 up = glm::cross(normal, right);
  pose_ = glm::mat4(glm::vec4(right, 0), glm::vec4(up, 0), glm::vec4(normal, 0), glm::vec4(centre, 1));
}

glm::mat4 WorldPanel::quadTransform() const {
  glm::mat4 m = pose_;
  m[0] *= 0.5f * sizeWorld_.x;
  m[1] *= 0.5f * sizeWorld_.y;
  return m;
}

PanelPointerHit WorldPanel::hitAt(glm::vec3 point, float distance, glm::vec2 uv) const {
  PanelPointerHit hit;
  hit.hit = true;
  hit.point = point;
  hit.distance = distance;
  hit.pixel = uv * glm::vec2(pixels_);
  return hit;
}

PanelPointerHit WorldPanel::pointer(engine::LiveScene& scene, std::size_t index, glm::vec3 origin, glm::vec3 direction,
                                    bool select, bool squeeze) {
  if (glm::length(direction) < 1e-9f || index >= scene.worldTextures.size()) return {};
  direction = glm::normalize(direction);
  // 1. What the ray meets first, by the one query, this quad where it stands now.
  scene.worldTextures[index].transform = quadTransform();
  const engine::ScenePick pick = scene.pick(origin, direction);
  std::optional<PanelPointerHit> hit;
  if (pick.kind == engine::PickKind::Panel && pick.panel == int(index))
    hit = hitAt(pick.point, pick.distance, pick.panelUv);
  // 2. Squeeze: grab where the ray meets the quad, then carry it along the ray.
  if (squeeze && !grabbed_ && hit) {
    grabbed_ = true;
    grabDistance_ = hit->distance;
    const glm::vec3 d = hit->point - glm::vec3(pose_[3]);
    grabLocal_ = glm::vec2(glm::dot(d, glm::vec3(pose_[0])), glm::dot(d, glm::vec3(pose_[1])));
  }
  if (!squeeze) grabbed_ = false;
  if (grabbed_) {
    const glm::vec3 held = origin + grabDistance_ * direction;
    glm::vec3 normal = origin - held;
    normal -= glm::dot(normal, up_) * up_;  // level: it turns about the room's vertical only
    normal = glm::length(normal) > 1e-6f ? glm::normalize(normal) : glm::vec3(pose_[2]);
    const glm::vec3 up = up_, right = glm::normalize(glm::cross(up, normal));
    const glm::vec3 centre = held - grabLocal_.x * right - grabLocal_.y * up;
    pose_ = glm::mat4(glm::vec4(right, 0), glm::vec4(up, 0), glm::vec4(normal, 0), glm::vec4(centre, 1));
    scene.worldTextures[index].transform = quadTransform();
    // The ray holds the quad where it was grabbed: that point, by construction (no query).
    const glm::vec2 uv(grabLocal_.x / sizeWorld_.x + 0.5f, 0.5f - grabLocal_.y / sizeWorld_.y);
    hit = hitAt(held, grabDistance_, uv);
  }
  // 3. Select is the left button; a press that began on the panel keeps dragging off it.
  if (select && !input_.left) pressStartedOnPanel_ = hit.has_value() && !grabbed_;
  input_.left = select && pressStartedOnPanel_;
  if (!select) pressStartedOnPanel_ = false;
  input_.mouse = hit && !grabbed_ ? hit->pixel : (input_.left ? input_.mouse : glm::vec2(-1e6f));
  return hit.value_or(PanelPointerHit{});
}

void WorldPanel::render(TeachingUi& ui, UiFrame& frame) {
  frame.displaySize = glm::vec2(pixels_);
  layer_->newFrame(glm::vec2(pixels_), frame.dt, input_);
  ui.drawTabbed(frame);
  layer_->endFrame();
  target_->bind();
  glClearColor(0.1f, 0.1f, 0.12f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  layer_->render();
  gl::Framebuffer::bindDefault();
}

}  // namespace vvrt::ui
