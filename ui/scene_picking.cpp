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

namespace {

// Distance along the pick ray to the quad [−1,1]² placed by `transform` (columns: half right,
// half up, normal, centre), or −1 when it misses.
float hitQuad(const glm::mat4& transform, const PickRay& ray) {
  const glm::vec3 right(transform[0]), up(transform[1]), centre(transform[3]);
  const glm::vec3 normal = glm::cross(right, up);
  const float denom = glm::dot(normal, ray.direction);
  if (std::abs(denom) < 1e-9f) return -1.0f;
  const float t = glm::dot(normal, centre - ray.origin) / denom;
  if (t <= 0) return -1.0f;
  const glm::vec3 local = ray.origin + t * ray.direction - centre;
  const float u = glm::dot(local, right) / glm::dot(right, right);
  const float v = glm::dot(local, up) / glm::dot(up, up);
  return std::abs(u) <= 1.0f && std::abs(v) <= 1.0f ? t : -1.0f;
}

// Closest approach of the pick ray to segment [a, b]: the distance between them and the pick
// ray's parameter there (t < 0: behind the eye).
void closestToSegment(const PickRay& ray, glm::vec3 a, glm::vec3 b, float& gap, float& t) {
  const glm::vec3 d = b - a;
  const float len2 = glm::dot(d, d);
  if (len2 < 1e-12f) {
    t = glm::dot(a - ray.origin, ray.direction);
    gap = glm::length(ray.origin + t * ray.direction - a);
    return;
  }
  // Minimise |o + t·r − (a + s·d)| over t ≥ 0, s ∈ [0,1], sampled on s then refined.
  const glm::vec3 w = ray.origin - a;
  const float rd = glm::dot(ray.direction, d), wd = glm::dot(w, d), wr = glm::dot(w, ray.direction);
  const float denom = len2 - rd * rd;
  float s = denom > 1e-12f ? (wd - rd * wr) / denom : 0.0f;
  s = std::clamp(s, 0.0f, 1.0f);
  const glm::vec3 q = a + s * d;
  t = glm::dot(q - ray.origin, ray.direction);
  gap = glm::length(ray.origin + t * ray.direction - q);
}

}  // namespace

std::optional<PixelPick> pickPixel(const Scene& scene, glm::vec3 volumeExtent, const std::vector<RayRecord>& rays,
                                   const engine::TeachingSceneOptions& options, const PickRay& ray,
                                   float rayTolerance) {
  const VirtualScreen& screen = scene.virtualScreen;
  std::optional<PixelPick> best;
  auto consider = [&](glm::ivec2 p, float t, bool viaRay) {
    if (t <= 0) return;
    if (!best || t < best->distance) best = PixelPick{p, t, viaRay};
  };
  if (options.showScreen) {
    for (int py = 0; py < screen.height; ++py) {
      for (int px = 0; px < screen.width; ++px) {
        consider({px, py}, hitQuad(engine::screenPixelTransform(screen, px, py, 0.0f), ray), false);
      }
    }
  }
  const engine::TeachingSceneInput input{scene, volumeExtent, rays};
  if (engine::raysComplete(input)) {
    const float tolerance = rayTolerance * scene.model.scale;
    for (std::size_t i = 0; i < rays.size(); ++i) {
      if (!engine::rayVisible(input, options, i)) continue;
      const RayRecord& r = rays[i];
      // The drawn ray: from the camera through the volume to its exit, or a miss's length.
      const float end = r.hitBox && r.t1 > r.t0 ? r.t1 : options.missLength;
      float gap = 0, t = 0;
      closestToSegment(ray, r.origin, r.origin + end * r.direction, gap, t);
      if (gap <= tolerance) {
        const int W = screen.width, pixel = int(engine::pixelOfRay(input, i));
        consider({pixel % W, pixel / W}, t, true);
      }
    }
  }
  return best;
}

}  // namespace vvrt::ui
