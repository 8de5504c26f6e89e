#include "vvrt/ui/scene_picking.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vvrt::ui {

std::optional<PickRay> mouseRay(const engine::View& view, glm::vec2 mouse, glm::vec2 windowSize,
                                glm::vec2 framebufferSize) {
  if (windowSize.x <= 0 || windowSize.y <= 0) return std::nullopt;
  const glm::vec2 scale = framebufferSize / windowSize;
  // Framebuffer pixels with a bottom-left origin, as the viewport is given.
  const glm::vec2 p(mouse.x * scale.x, framebufferSize.y - mouse.y * scale.y);
  const glm::vec4 vp(view.viewport);
  if (vp.z <= 0 || vp.w <= 0 || p.x < vp.x || p.y < vp.y || p.x > vp.x + vp.z || p.y > vp.y + vp.w) return std::nullopt;
  const glm::vec2 ndc(2.0f * (p.x - vp.x) / vp.z - 1.0f, 2.0f * (p.y - vp.y) / vp.w - 1.0f);
  const glm::mat4 inverse = glm::inverse(view.projection * view.view);
  glm::vec4 nearPoint = inverse * glm::vec4(ndc, -1.0f, 1.0f);
  glm::vec4 farPoint = inverse * glm::vec4(ndc, 1.0f, 1.0f);
  nearPoint /= nearPoint.w;
  farPoint /= farPoint.w;
  PickRay ray;
  ray.origin = glm::vec3(nearPoint);
  ray.direction = glm::normalize(glm::vec3(farPoint - nearPoint));
  return ray;
}

}  // namespace vvrt::ui
