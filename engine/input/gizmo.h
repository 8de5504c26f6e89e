// The 3D view's gizmo, its math only: where the translate arrows, rotate rings and scale handles
// of a gizmo stand, which of them a pointer ray is over, and what a drag along a ray means (a
// distance along an arrow's axis, an angle about a ring's axis, a factor along a scale handle's
// axis). No GL, no GLFW, no ImGui: the drawing is engine/scene/gizmo_geometry.h's, the targets it
// moves (volume, virtual camera, meshes, clip plane and box) and the mouse are ui/gizmo_tool.h's.
//
// Written here rather than taken from a library: Debian packages no gizmo library (ImGuizmo is
// not in Debian 12), and ImGuizmo draws through ImGui's 2-D draw lists, which would put the
// gizmo's 3-D drawing in ui/ and outside the depth-tested geometry passes; what a gizmo needs is
// the closest point between two lines and an angle in a plane, a few lines each.
#pragma once

#include <array>
#include <optional>

#include <glm/glm.hpp>

namespace vvrt::engine {

enum class GizmoMode { Off, Move, Turn, Scale };
const char* toString(GizmoMode mode);  // "off", "move", "turn", "scale"

struct GizmoRay {
  glm::vec3 origin{0.0f};
  glm::vec3 direction{0.0f, 0.0f, -1.0f};  // unit
};

// Where a gizmo stands: its centre, its three axes (unit, orthogonal columns: the world's, or a
// clip box's own) and its size (world length of an arrow, radius of a ring), and which axes offer
// a handle in each mode (a clip plane moves along its normal only).
struct GizmoFrame {
  glm::vec3 origin{0.0f};
  glm::mat3 axes{1.0f};
  float size = 1.0f;
  std::array<bool, 3> move{true, true, true}, turn{true, true, true}, scale{true, true, true};
  const std::array<bool, 3>& offered(GizmoMode mode) const;
};

// The layout both the drawing and the picking use, as fractions of GizmoFrame::size.
struct GizmoLayout {
  static constexpr float kShaftStart = 0.18f;  // the arrow starts off the centre (the centre sphere)
  static constexpr float kHeadRadius = 0.09f;  // the arrow's head, a sphere at its end
  static constexpr float kRingRadius = 0.85f;
  static constexpr float kScaleHandle = 0.07f;  // half the side of a scale handle's cube, at the end
  static constexpr int kRingSegments = 48;
};

struct GizmoHandle {
  GizmoMode mode = GizmoMode::Off;
  int axis = -1;  // 0, 1, 2: the frame's axis
  bool valid() const { return mode != GizmoMode::Off && axis >= 0 && axis < 3; }
  bool operator==(const GizmoHandle&) const = default;
};

// World units per pixel of a viewport `viewportHeight` pixels tall at world point p (a
// perspective `projection`; the gizmo keeps its size on the screen).
float gizmoWorldPerPixel(const glm::mat4& view, const glm::mat4& projection, float viewportHeight, glm::vec3 p);

// The parameter s of the point axisOrigin + s·axisDirection (unit) nearest to the ray (the
// closest points of two lines); none when the ray runs (almost) along the axis, where the
// nearest point is not defined enough to drag by.
std::optional<float> closestOnAxis(const GizmoRay& ray, glm::vec3 axisOrigin, glm::vec3 axisDirection);
// Distance from the ray (t ≥ 0) to a point and to a segment.
float rayPointDistance(const GizmoRay& ray, glm::vec3 p);
float raySegmentDistance(const GizmoRay& ray, glm::vec3 a, glm::vec3 b);
// The angle (radians, (−π, π]) about the unit `normal` of the point where the ray meets the
// plane through `centre`, measured from `u` towards `v` (u, v, normal right-handed); none when
// the ray misses the plane (parallel, or the plane is behind it).
std::optional<float> ringAngle(const GizmoRay& ray, glm::vec3 centre, glm::vec3 normal, glm::vec3 u, glm::vec3 v);
// Distance from the ray to the circle of `radius` about the unit `normal` through `centre`
// (nearest of the ring's segments: exact for the drawn polygon, whatever the angle of view).
float rayCircleDistance(const GizmoRay& ray, glm::vec3 centre, glm::vec3 normal, float radius);

// The handle of `mode` under the ray: the nearest whose drawn shape passes within `tolerance`
// (world units) of it; an invalid handle when none does.
GizmoHandle pickGizmo(const GizmoFrame& frame, GizmoMode mode, const GizmoRay& ray, float tolerance);

// What a drag did since it began: one of these is not the identity, by the handle's mode.
struct GizmoDelta {
  glm::vec3 translation{0.0f};  // Move: world
  glm::vec3 axis{0.0f, 0.0f, 1.0f};
  float angle = 0.0f;  // Turn: radians about `axis` (right-handed), any size (not wrapped)
  float scale = 1.0f;  // Scale: factor along `axis`, kMinScale..kMaxScale
  int frameAxis = -1;  // the handle's axis of the frame
};

class GizmoDrag {
 public:
  static constexpr float kMinScale = 0.05f, kMaxScale = 20.0f;
  // Starts dragging `handle` of `frame` from where `ray` points; false (no drag) when the ray
  // gives no start (along the axis, edge-on to the ring).
  bool begin(const GizmoFrame& frame, GizmoHandle handle, const GizmoRay& ray);
  // The change since begin() for the ray now; the last one when this ray says nothing (it
  // runs along the axis, or misses the ring's plane).
  const GizmoDelta& update(const GizmoRay& ray);
  bool active() const { return handle_.valid(); }
  GizmoHandle handle() const { return handle_; }
  void end() { handle_ = {}; }

 private:
  GizmoFrame frame_;
  GizmoHandle handle_;
  float startParameter_ = 0.0f;  // along the axis (Move, Scale)
  float lastAngle_ = 0.0f;       // Turn: the last angle seen, to unwrap across ±π
  GizmoDelta delta_;
};

// Rotation matrices and the Euler angles the scene uses (ModelTransform, ClipBox: degrees about X,
// then Y, then Z, so R = Rz·Ry·Rx); eulerDegreesXYZ(rotationXYZ(a)) == a for |a.y| < 90°.
glm::mat3 rotationXYZ(glm::vec3 degrees);
glm::vec3 eulerDegreesXYZ(const glm::mat3& rotation);

}  // namespace vvrt::engine
