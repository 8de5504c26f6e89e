#include "vvrt/engine/input/gizmo.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/gtc/constants.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace vvrt::engine {

namespace {

// The two axes of the frame after `axis`, in the order that makes them right-handed with it.
void ringBasis(const GizmoFrame& f, int axis, glm::vec3& u, glm::vec3& v) {
  u = f.axes[(axis + 1) % 3];
  v = f.axes[(axis + 2) % 3];
}

float wrapAngle(float a) {
  const float twoPi = glm::two_pi<float>();
  a = std::fmod(a + glm::pi<float>(), twoPi);
  if (a < 0.0f) a += twoPi;
  return a - glm::pi<float>();
}

}  // namespace

const char* toString(GizmoMode mode) {
  switch (mode) {
    case GizmoMode::Off: return "off";
    case GizmoMode::Move: return "move";
    case GizmoMode::Turn: return "turn";
    case GizmoMode::Scale: return "scale";
  }
  return "?";
}

const std::array<bool, 3>& GizmoFrame::offered(GizmoMode mode) const {
  static const std::array<bool, 3> none{false, false, false};
  switch (mode) {
    case GizmoMode::Move: return move;
    case GizmoMode::Turn: return turn;
    case GizmoMode::Scale: return scale;
    case GizmoMode::Off: break;
  }
  return none;
}

float gizmoWorldPerPixel(const glm::mat4& view, const glm::mat4& projection, float viewportHeight, glm::vec3 p) {
  // A perspective projection's [1][1] is 1/tan(fovy/2): the view is 2·d·tan(fovy/2) tall at depth d.
  const float depth = std::max(1e-4f, -(view * glm::vec4(p, 1.0f)).z);
  const float cot = std::max(1e-6f, std::abs(projection[1][1]));
  return 2.0f * depth / (cot * std::max(1.0f, viewportHeight));
}

std::optional<float> closestOnAxis(const GizmoRay& ray, glm::vec3 axisOrigin, glm::vec3 axisDirection) {
  // Lines P(s) = A + s·a and Q(t) = O + t·d (both unit): the closest points solve
  // s − b·t = a·w, b·s − t = d·w with w = O − A, b = a·d (the normal equations).
  const glm::vec3 w = ray.origin - axisOrigin;
  const float b = glm::dot(axisDirection, ray.direction);
  const float denom = 1.0f - b * b;
  if (denom < 1e-4f) return std::nullopt;  // within ~0.8° of the axis
  const float aw = glm::dot(axisDirection, w), dw = glm::dot(ray.direction, w);
  return (aw - b * dw) / denom;
}

float rayPointDistance(const GizmoRay& ray, glm::vec3 p) {
  const float t = std::max(0.0f, glm::dot(p - ray.origin, ray.direction));
  return glm::length(ray.origin + t * ray.direction - p);
}

float raySegmentDistance(const GizmoRay& ray, glm::vec3 a, glm::vec3 b) {
  const glm::vec3 ab = b - a;
  const float len = glm::length(ab);
  if (len < 1e-8f) return rayPointDistance(ray, a);
  const glm::vec3 dir = ab / len;
  // The segment's point nearest the ray's line, clamped to the segment, then the ray's nearest.
  float s = 0.0f;
  if (const std::optional<float> c = closestOnAxis(ray, a, dir)) s = std::clamp(*c, 0.0f, len);
  else s = std::clamp(glm::dot(ray.origin - a, dir), 0.0f, len);  // parallel: any point; the nearest to the origin
  return rayPointDistance(ray, a + s * dir);
}

std::optional<float> ringAngle(const GizmoRay& ray, glm::vec3 centre, glm::vec3 normal, glm::vec3 u, glm::vec3 v) {
  const float dn = glm::dot(ray.direction, normal);
  if (std::abs(dn) < 1e-3f) return std::nullopt;
  const float t = glm::dot(centre - ray.origin, normal) / dn;
  if (t < 0.0f) return std::nullopt;
  const glm::vec3 h = ray.origin + t * ray.direction - centre;
  const float x = glm::dot(h, u), y = glm::dot(h, v);
  if (x * x + y * y < 1e-12f) return std::nullopt;  // through the centre: no angle
  return std::atan2(y, x);
}

float rayCircleDistance(const GizmoRay& ray, glm::vec3 centre, glm::vec3 normal, float radius) {
  glm::vec3 u = glm::cross(normal, std::abs(normal.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0));
  u = glm::normalize(u);
  const glm::vec3 v = glm::cross(normal, u);
  float best = std::numeric_limits<float>::max();
  glm::vec3 prev = centre + radius * u;
  for (int i = 1; i <= GizmoLayout::kRingSegments; ++i) {
    const float a = glm::two_pi<float>() * float(i) / float(GizmoLayout::kRingSegments);
    const glm::vec3 p = centre + radius * (std::cos(a) * u + std::sin(a) * v);
    best = std::min(best, raySegmentDistance(ray, prev, p));
    prev = p;
  }
  return best;
}

GizmoHandle pickGizmo(const GizmoFrame& f, GizmoMode mode, const GizmoRay& ray, float tolerance) {
  GizmoHandle best;
  float bestDistance = std::numeric_limits<float>::max();
  const std::array<bool, 3>& offered = f.offered(mode);
  for (int axis = 0; axis < 3; ++axis) {
    if (!offered[std::size_t(axis)]) continue;
    const glm::vec3 a = f.axes[axis];
    float d = std::numeric_limits<float>::max();
    float reach = tolerance;  // how near counts: the handle's own thickness plus the tolerance
    switch (mode) {
      case GizmoMode::Move:
        d = std::min(raySegmentDistance(ray, f.origin + GizmoLayout::kShaftStart * f.size * a, f.origin + f.size * a),
                     rayPointDistance(ray, f.origin + f.size * a) - GizmoLayout::kHeadRadius * f.size);
        break;
      case GizmoMode::Turn: d = rayCircleDistance(ray, f.origin, a, GizmoLayout::kRingRadius * f.size); break;
      case GizmoMode::Scale:
        d = std::min(raySegmentDistance(ray, f.origin + GizmoLayout::kShaftStart * f.size * a, f.origin + f.size * a),
                     rayPointDistance(ray, f.origin + f.size * a) - 1.7f * GizmoLayout::kScaleHandle * f.size);
        break;
      case GizmoMode::Off: break;
    }
    if (d <= reach && d < bestDistance) {
      bestDistance = d;
      best = {mode, axis};
    }
  }
  return best;
}

bool GizmoDrag::begin(const GizmoFrame& frame, GizmoHandle handle, const GizmoRay& ray) {
  handle_ = {};
  if (!handle.valid()) return false;
  frame_ = frame;
  delta_ = {};
  delta_.frameAxis = handle.axis;
  delta_.axis = frame.axes[handle.axis];
  if (handle.mode == GizmoMode::Turn) {
    glm::vec3 u, v;
    ringBasis(frame, handle.axis, u, v);
    const std::optional<float> a = ringAngle(ray, frame.origin, delta_.axis, u, v);
    if (!a) return false;
    lastAngle_ = *a;
  } else {
    const std::optional<float> s = closestOnAxis(ray, frame.origin, delta_.axis);
    if (!s) return false;
    // Scale by the ratio of distances from the centre: a start too near it would jump.
    if (handle.mode == GizmoMode::Scale && std::abs(*s) < 0.05f * frame.size) return false;
    startParameter_ = *s;
  }
  handle_ = handle;
  return true;
}

const GizmoDelta& GizmoDrag::update(const GizmoRay& ray) {
  if (!active()) return delta_;
  switch (handle_.mode) {
    case GizmoMode::Move:
      if (const std::optional<float> s = closestOnAxis(ray, frame_.origin, delta_.axis))
        delta_.translation = (*s - startParameter_) * delta_.axis;
      break;
    case GizmoMode::Turn: {
      glm::vec3 u, v;
      ringBasis(frame_, handle_.axis, u, v);
      if (const std::optional<float> a = ringAngle(ray, frame_.origin, delta_.axis, u, v)) {
        delta_.angle += wrapAngle(*a - lastAngle_);  // the short way since the last update
        lastAngle_ = *a;
      }
      break;
    }
    case GizmoMode::Scale:
      if (const std::optional<float> s = closestOnAxis(ray, frame_.origin, delta_.axis))
        delta_.scale = std::clamp(*s / startParameter_, kMinScale, kMaxScale);
      break;
    case GizmoMode::Off: break;
  }
  return delta_;
}

glm::mat3 rotationXYZ(glm::vec3 degrees) {
  glm::mat4 m(1.0f);
  m = glm::rotate(m, glm::radians(degrees.z), glm::vec3(0, 0, 1));
  m = glm::rotate(m, glm::radians(degrees.y), glm::vec3(0, 1, 0));
  m = glm::rotate(m, glm::radians(degrees.x), glm::vec3(1, 0, 0));
  return glm::mat3(m);
}

glm::vec3 eulerDegreesXYZ(const glm::mat3& r) {
  // R = Rz(c)·Ry(b)·Rx(a); glm is column-major, r[col][row]. Row 2 is (−sin b, cos b sin a,
  // cos b cos a), column 0 is cos b (cos c, sin c, ·).
  const float sinB = std::clamp(-r[0][2], -1.0f, 1.0f);
  const float b = std::asin(sinB);
  float a = 0.0f, c = 0.0f;
  if (std::abs(sinB) < 0.99999f) {
    a = std::atan2(r[1][2], r[2][2]);
    c = std::atan2(r[0][1], r[0][0]);
  } else {
    // Gimbal lock (b = ±90°): only a ∓ c is defined; take c = 0, so R = Ry·Rx and a comes from
    // its second column, (0, cos a, sin a) scaled: r[1][1] = cos a, r[2][1] = −sin a.
    a = std::atan2(-r[2][1], r[1][1]);
  }
  return glm::degrees(glm::vec3(a, b, c));
}

}  // namespace vvrt::engine
