// The panels in VR: a world-space quad showing an offscreen ImGui frame (every panel as a tab of
// one window) rendered into a texture, driven by a pointer ray — the controller's aim pose from
// the headset side (xr/) — with select to click and squeeze to grab and place the quad.
//
// The headset's extension calls, per frame: pointer(scene, its entry in the scene's world
// textures, aim origin, aim direction, select, squeeze) for the hand that points, render(ui, frame) (GL current), then
// draws texture() on quadTransform() in each eye (a textured quad; the geometry pass draws colours only). This file
// owns the panel's ImGui context, its render target and its pose; not the XR session.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>

#include <glm/glm.hpp>

#include "vvrt/engine/gl/framebuffer.h"
#include "vvrt/engine/session/live_scene.h"
#include "vvrt/ui/imgui_layer.h"
#include "vvrt/ui/teaching_ui.h"

namespace vvrt::ui {

struct PanelPointerHit {
  bool hit = false;
  glm::vec3 point{0};  // world
  glm::vec2 pixel{0};  // in the panel's texture, from its top-left corner
  float distance = 0;  // along the pointer ray
};

class WorldPanel {
 public:
  // `pixels`: the texture's size; `sizeWorld`: the quad's width and height in world units.
  // Needs a current GL context. Null with `error` on failure.
  static std::unique_ptr<WorldPanel> create(glm::ivec2 pixels, glm::vec2 sizeWorld, std::string& error);
  ~WorldPanel();

  // The quad's pose: column 0 its right, 1 its up, 2 its normal (towards the viewer), 3 its
  // centre; the axes unit length (the size is separate).
  const glm::mat4& pose() const { return pose_; }
  // Places the quad `distance` in front of a viewer at `eye` looking along `forward`: centred on
  // the gaze, facing the viewer, its top edge level under `up` (the room's vertical: the
  // scene's up, up_axis.h); carried by squeeze it stays upright under the same up.
  void placeInFront(glm::vec3 eye, glm::vec3 forward, float distance, glm::vec3 up = glm::vec3(0, 1, 0));

  // Legibility. A glyph is glyphTexels() texels tall (the panel's font); seen from `distance` by
  // an eye with `eyePixelsPerRadian` (its image width · projection[0][0] / 2: the runtime's
  // recommended size and field of view) it covers glyphEyePixels() pixels.
  // readingDistance() is the distance at which it covers `targetPixels`, kept within arm's
  // reach for pointing [minDistance, maxDistance].
  float glyphTexels() const { return glyphTexels_; }
  float glyphEyePixels(float distance, float eyePixelsPerRadian) const;
  float readingDistance(float eyePixelsPerRadian, float targetPixels = 14.0f, float minDistance = 0.4f,
                        float maxDistance = 1.0f) const;
  glm::vec2 sizeWorld() const { return sizeWorld_; }
  glm::ivec2 pixels() const { return pixels_; }
  // [−1,1]² in the XY plane → the quad in the world (the geometry pass's quad convention).
  glm::mat4 quadTransform() const;

  // The pointer of this frame: where its ray meets the quad, fed to the panel as the mouse
  // (select = the left button). Found by the scene's one query (LiveScene::pick: samples, rays,
  // screen pixels, meshes and panels, the nearest first), so a panel behind a sample or a mesh
  // is not hit through it; `index` is this panel's entry in scene.worldTextures, whose transform
  // it keeps at the quad's pose. While squeeze is held after it started on the quad, the quad
  // follows the ray at the distance it was grabbed at and turns to face the pointer.
  PanelPointerHit pointer(engine::LiveScene& scene, std::size_t index, glm::vec3 origin, glm::vec3 direction,
                          bool select, bool squeeze);
  bool grabbed() const { return grabbed_; }

  // Builds this frame's panels (TeachingUi::drawTabbed) from the last pointer and renders them
  // into the texture. Leaves the framebuffer binding at 0.
  void render(TeachingUi& ui, UiFrame& frame);
  unsigned int texture() const { return target_ ? target_->colourTexture() : 0u; }
  const gl::Framebuffer& target() const { return *target_; }
  ImGuiLayer& layer() { return *layer_; }

 private:
  WorldPanel() = default;
  // The pick's hit on this panel as a pointer hit (the texture's pixel from its uv).
  PanelPointerHit hitAt(glm::vec3 point, float distance, glm::vec2 uv) const;

  glm::ivec2 pixels_{0};
  glm::vec2 sizeWorld_{1.0f, 0.75f};
  glm::mat4 pose_{1.0f};
  glm::vec3 up_{0.0f, 1.0f, 0.0f};
  float glyphTexels_ = 15.0f;
  std::unique_ptr<gl::Framebuffer> target_;
  std::unique_ptr<ImGuiLayer> layer_;
  ScriptedInput input_;
  bool pressStartedOnPanel_ = false;
  bool grabbed_ = false;
  float grabDistance_ = 0;
  glm::vec2 grabLocal_{0};  // where on the quad (in world units from its centre) it was grabbed
};

}  // namespace vvrt::ui
