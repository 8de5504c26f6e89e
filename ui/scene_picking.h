// Picking in the 3D view: the world ray under the mouse. What it points at is one query of the
// teaching geometry's Embree scene (engine::LiveScene::pick, scene_shapes.h), the same scene
// the CPU scene view renders, so what is seen is what is picked.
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

}  // namespace vvrt::ui
