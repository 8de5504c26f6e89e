// Picking in the 3D view: which virtual-screen pixel the mouse points at, through the pixel's
// quad on the virtual screen or through its drawn ray (a cylinder widened to a pick tolerance).
// GL-free geometry on the same placement the teaching scene draws with
// (engine::screenPixelTransform, engine::rayVisible), so what is seen is what is picked.
#pragma once

#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "vvrt/engine/render/view.h"
#include "vvrt/engine/scene/teaching_scene.h"
#include "vvrt/raycast/scene.h"
#include "vvrt/raycast/tracer.h"

namespace vvrt::ui {

struct PickRay {
  glm::vec3 origin{0}, direction{0, 0, -1};  // world, direction normalised
};

// The world ray through window pixel `mouse` (pixels from the top-left corner of a window of
// `windowSize`) for `view`, whose viewport is in the framebuffer's pixels (bottom-left origin)
// of a framebuffer `framebufferSize` (HiDPI: larger than the window). Null outside the viewport.
std::optional<PickRay> mouseRay(const engine::View& view, glm::vec2 mouse, glm::vec2 windowSize,
                                glm::vec2 framebufferSize);

struct PixelPick {
  glm::ivec2 pixel{-1};
  float distance = 0;   // along the pick ray
  bool viaRay = false;  // picked through the ray (else through the screen quad)
};

// The nearest pixel whose quad or visible ray the pick ray meets; `rayTolerance` is the pick
// radius around a ray in world units (a ray is thinner than a pixel from afar).
std::optional<PixelPick> pickPixel(const Scene& scene, glm::vec3 volumeExtent, const std::vector<RayRecord>& rays,
                                   const engine::TeachingSceneOptions& options, const PickRay& ray,
                                   float rayTolerance = 0.012f);

}  // namespace vvrt::ui
