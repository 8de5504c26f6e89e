#include "vvrt/engine/scene/gizmo_geometry.h"

#include <cmath>

#include <glm/gtc/constants.hpp>

namespace vvrt::engine {

glm::vec4 gizmoAxisColour(int axis, bool hovered, bool active) {
  if (active) return {1.0f, 0.86f, 0.1f, 1.0f};
  static const glm::vec3 base[3] = {{0.9f, 0.2f, 0.2f}, {0.25f, 0.8f, 0.25f}, {0.25f, 0.45f, 0.95f}};
  const glm::vec3 c = base[axis < 0 || axis > 2 ? 0 : axis];
  return glm::vec4(hovered ? glm::mix(c, glm::vec3(1.0f), 0.55f) : c, 1.0f);
}

int appendGizmo(const GizmoDrawing& d, float worldPerPixel, GeometryList& out) {
  const GizmoFrame& f = d.frame;
  const float shaft = 2.0f * worldPerPixel;  // radius: 4 pixels across
  for (const glm::mat4& m : d.outlines) out.boxEdges.push_back({m, {1.0f, 0.86f, 0.1f, 1.0f}});
  if (d.mode == GizmoMode::Off) return 0;
  int drawn = 0;
  const std::array<bool, 3>& offered = f.offered(d.mode);
  out.spheres.push_back({f.origin, 0.06f * f.size, {0.92f, 0.92f, 0.92f, 1.0f}});
  for (int axis = 0; axis < 3; ++axis) {
    if (!offered[std::size_t(axis)]) continue;
    const GizmoHandle h{d.mode, axis};
    const glm::vec4 colour = gizmoAxisColour(axis, d.hovered == h, d.active == h);
    const glm::vec3 a = f.axes[axis];
    const glm::vec3 start = f.origin + GizmoLayout::kShaftStart * f.size * a, end = f.origin + f.size * a;
    switch (d.mode) {
      case GizmoMode::Move:
        out.cylinders.push_back({start, shaft, end, 2.0f, colour});
        out.spheres.push_back({end, GizmoLayout::kHeadRadius * f.size, colour});
        break;
      case GizmoMode::Scale: {
        out.cylinders.push_back({start, shaft, end, 2.0f, colour});
        const float half = GizmoLayout::kScaleHandle * f.size;
        glm::mat4 m(1.0f);  // the cube turned with the frame
        m[0] = glm::vec4(half * f.axes[0], 0.0f);
        m[1] = glm::vec4(half * f.axes[1], 0.0f);
        m[2] = glm::vec4(half * f.axes[2], 0.0f);
        m[3] = glm::vec4(end, 1.0f);
        out.boxes.push_back({m, colour});
        break;
      }
      case GizmoMode::Turn: {
        const glm::vec3 u = f.axes[(axis + 1) % 3], v = f.axes[(axis + 2) % 3];
        const float r = GizmoLayout::kRingRadius * f.size;
        glm::vec3 prev = f.origin + r * u;
        for (int i = 1; i <= GizmoLayout::kRingSegments; ++i) {
          const float t = glm::two_pi<float>() * float(i) / float(GizmoLayout::kRingSegments);
          const glm::vec3 p = f.origin + r * (std::cos(t) * u + std::sin(t) * v);
          out.cylinders.push_back({prev, shaft, p, 2.0f, colour});
          prev = p;
        }
        break;
      }
      case GizmoMode::Off: break;
    }
    ++drawn;
  }
  return drawn;
}

}  // namespace vvrt::engine
