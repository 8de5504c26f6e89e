#include "vvrt/ui/scene_framing.h"

#include <algorithm>
#include <cmath>

#include "vvrt/engine/scene/teaching_scene.h"

namespace vvrt::ui {

std::vector<glm::vec3> teachingScenePoints(const Scene& scene, glm::vec3 extent) {
  std::vector<glm::vec3> points;
  const glm::mat4 model = scene.model.matrix();
  for (int i = 0; i < 8; ++i) {
    const glm::vec3 corner(i & 1 ? 0.5f : -0.5f, i & 2 ? 0.5f : -0.5f, i & 4 ? 0.5f : -0.5f);
    points.push_back(glm::vec3(model * glm::vec4(corner * extent, 1.0f)));
  }
  const VirtualScreen& vs = scene.virtualScreen;
  const Camera& c = vs.camera;
  points.push_back(c.eye);
  const glm::vec3 forward = glm::normalize(c.target - c.eye);
  glm::vec3 right = glm::cross(forward, c.up);
  right = glm::length(right) > 1e-6f ? glm::normalize(right) : glm::vec3(1, 0, 0);
  const glm::vec3 up = glm::cross(right, forward);
  const float halfH = std::tan(glm::radians(c.fovDegrees) * 0.5f) * vs.screenDistance;
  const float halfW = halfH * float(vs.width) / float(std::max(1, vs.height));
  const glm::vec3 middle = c.eye + forward * vs.screenDistance;
  for (int i = 0; i < 4; ++i)
    points.push_back(middle + right * (i & 1 ? halfW : -halfW) + up * (i & 2 ? halfH : -halfH));
  return points;
}

glm::vec4 largestFreeRect(glm::vec4 area, const std::vector<glm::vec4>& covered) {
  // Every maximal empty rectangle has its sides on the area's or a panel's edges, so trying each
  // pair of those x and y edges finds the largest (a handful of panels: a few thousand tries).
  std::vector<glm::vec4> rects;
  std::vector<float> xs{area.x, area.z}, ys{area.y, area.w};
  for (const glm::vec4& r : covered) {
    const glm::vec4 c(std::max(r.x, area.x), std::max(r.y, area.y), std::min(r.z, area.z), std::min(r.w, area.w));
    if (!(c.z > c.x && c.w > c.y)) continue;
    rects.push_back(c);
    xs.insert(xs.end(), {c.x, c.z});
    ys.insert(ys.end(), {c.y, c.w});
  }
  for (std::vector<float>* v : {&xs, &ys}) {
    std::sort(v->begin(), v->end());
    v->erase(std::unique(v->begin(), v->end()), v->end());
  }
  glm::vec4 best(area.x, area.y, area.x + 1.0f, area.y + 1.0f);
  float bestArea = 0.0f;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    for (std::size_t j = i + 1; j < xs.size(); ++j) {
      for (std::size_t k = 0; k < ys.size(); ++k) {
        for (std::size_t l = k + 1; l < ys.size(); ++l) {
          const glm::vec4 c(xs[i], ys[k], xs[j], ys[l]);
          const float a = (c.z - c.x) * (c.w - c.y);
          if (a <= bestArea) continue;
          const bool free = std::none_of(rects.begin(), rects.end(), [&](const glm::vec4& r) {
            return r.x < c.z && r.z > c.x && r.y < c.w && r.w > c.y;
          });
          if (free) {
            best = c;
            bestArea = a;
          }
        }
      }
    }
  }
  return best;
}

Camera frameTeachingScene(const Scene& scene, const Volume& volume, float fovDegrees) {
  const std::vector<glm::vec3> points = teachingScenePoints(scene, volume.worldExtent());
  glm::vec3 lo(points.front()), hi(points.front());
  for (const glm::vec3& p : points) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  const glm::vec3 centre = 0.5f * (lo + hi);
  float radius = 0.0f;
  for (const glm::vec3& p : points) radius = std::max(radius, glm::length(p - centre));
  const Camera side = engine::observerCameraFor(scene, volume);
  glm::vec3 dir = side.eye - side.target;
  dir = glm::length(dir) > 1e-6f ? glm::normalize(dir) : glm::vec3(0, 0, 1);
  Camera c;
  c.fovDegrees = fovDegrees;
  c.up = side.up;
  c.target = centre;
  // The sphere fits the cone of half-angle fov/2 with a 6 % margin on each side.
  c.eye = centre + dir * (1.06f * radius / std::sin(glm::radians(fovDegrees) * 0.5f));
  return c;
}

}  // namespace vvrt::ui
