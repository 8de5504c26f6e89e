// The headset's scissors: clip plane and box geometry, and how the tools look (clip_tools.h).
#include "vvrt/xr/clip_tools.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>
#define GLM_ENABLE_EXPERIMENTAL
#include <glm/gtx/euler_angles.hpp>

namespace vvrt::xr {

const char* toString(HandTool tool) {
  switch (tool) {
    case HandTool::Grab: return "grab";
    case HandTool::Plane: return "clip plane";
    case HandTool::Box: return "clip box";
  }
  return "?";
}

HandTool nextTool(HandTool tool) {
  switch (tool) {
    case HandTool::Grab: return HandTool::Plane;
    case HandTool::Plane: return HandTool::Box;
    case HandTool::Box: return HandTool::Grab;
  }
  return HandTool::Grab;
}

ClipPlane planeAtHand(const Pose& aim) {
  const glm::vec3 n = -glm::normalize(aim.forward());
  return ClipPlane{n, glm::dot(n, aim.position)};
}

namespace {
// ClipBox's turn (X, then Y, then Z: R = Rz·Ry·Rx, ClipBox::rotation) in degrees, from a rotation.
glm::vec3 degreesOf(const glm::quat& rotation) {
  float z = 0, y = 0, x = 0;
  glm::extractEulerAngleZYX(glm::mat4_cast(glm::normalize(rotation)), z, y, x);
  return glm::degrees(glm::vec3(x, y, z));
}
ClipBox boxFrom(glm::vec3 centre, glm::vec3 half, const glm::quat& rotation) {
  ClipBox b;
  b.min = centre - half;
  b.max = centre + half;
  b.rotationDegrees = degreesOf(rotation);
  return b;
}
glm::vec3 cornerSigns(int k) {
  return glm::vec3((k & 1) ? 1.0f : -1.0f, (k & 2) ? 1.0f : -1.0f, (k & 4) ? 1.0f : -1.0f);
}
}  // namespace

ClipBox boxOnVolume(const ModelTransform& model, glm::vec3 extent) {
  const glm::vec3 centre(model.matrix() * glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
  const glm::vec3 r = glm::radians(model.rotationDegrees);
  const glm::quat rotation = glm::quat_cast(glm::eulerAngleZYX(r.z, r.y, r.x));
  return boxFrom(centre, 0.5f * extent * model.scale, rotation);
}

glm::vec3 boxCentre(const ClipBox& box) { return 0.5f * (box.min + box.max); }
glm::vec3 boxHalfSize(const ClipBox& box) { return 0.5f * (box.max - box.min); }
glm::quat boxRotation(const ClipBox& box) { return glm::normalize(glm::quat_cast(box.rotation())); }

glm::vec3 boxCorner(const ClipBox& box, int k) {
  return boxCentre(box) + box.rotation() * (cornerSigns(k) * boxHalfSize(box));
}

std::optional<int> cornerNear(const ClipBox& box, glm::vec3 point, float radius) {
  std::optional<int> best;
  float bestDistance = radius;
  for (int k = 0; k < 8; ++k) {
    const float d = glm::distance(boxCorner(box, k), point);
    if (d < bestDistance) {
      bestDistance = d;
      best = k;
    }
  }
  return best;
}

ClipBox carryBox(const ClipBox& start, const Pose& from, const Pose& to) {
  const glm::quat turn = to.orientation * glm::inverse(from.orientation);
  const glm::vec3 centre = to.position + turn * (boxCentre(start) - from.position);
  return boxFrom(centre, boxHalfSize(start), turn * boxRotation(start));
}

ClipBox dragCorner(const ClipBox& start, int k, glm::vec3 offset, float minSide) {
  // In the box's own frame with its origin at the opposite (fixed) corner: the dragged corner at
  // d spans [min(0, d), max(0, d)] on each axis.
  const glm::mat3 R = start.rotation();
  const glm::vec3 s = cornerSigns(k), half = boxHalfSize(start);
  const glm::vec3 fixed = boxCentre(start) - R * (s * half);
  glm::vec3 d = glm::transpose(R) * (boxCorner(start, k) + offset - fixed);
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < minSide) d[i] = (d[i] == 0.0f ? s[i] : (d[i] > 0.0f ? 1.0f : -1.0f)) * minSide;
  }
  return boxFrom(fixed + R * (0.5f * d), 0.5f * glm::abs(d), boxRotation(start));
}

void appendClipTools(const std::array<bool, 2>& tracked, const std::array<Pose, 2>& aims,
                     const std::array<HandTool, 2>& tools, const std::optional<ClipBox>& box, engine::GeometryList& out,
                     const ClipToolLook& look) {
  bool showBox = false;
  for (std::size_t h = 0; h < 2; ++h) {
    if (!tracked[h]) continue;
    showBox = showBox || tools[h] == HandTool::Box;
    if (tools[h] != HandTool::Plane) continue;
    // The blade: a square in the aim pose's XY plane (the plane the hand cuts with).
    const glm::mat4 at = aims[h].matrix();
    const float r = look.bladeHalfSize;
    out.quads.push_back({at * glm::scale(glm::mat4(1.0f), glm::vec3(r, r, 1.0f)), look.bladeColour});
    out.boxEdges.push_back({at * glm::scale(glm::mat4(1.0f), glm::vec3(r, r, 0.0005f)), look.bladeEdgeColour});
  }
  if (!showBox || !box) return;
  glm::mat4 m = glm::translate(glm::mat4(1.0f), boxCentre(*box)) * glm::mat4(box->rotation());
  out.boxEdges.push_back({m * glm::scale(glm::mat4(1.0f), boxHalfSize(*box)), look.boxColour});
  for (int k = 0; k < 8; ++k) out.spheres.push_back({boxCorner(*box, k), look.handleRadius, look.boxColour});
}

}  // namespace vvrt::xr
