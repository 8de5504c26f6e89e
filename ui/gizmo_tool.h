// The gizmo in the desktop 3D view (issue 11, issue 12 item 4, issue 14 item 1): it moves, turns
// and scales what it holds — the volume, the virtual camera, a mesh, the clip plane, the clip box —
// by dragging its arrows, rings and handles with the mouse. The math is engine/input/gizmo.h's,
// the drawing engine/scene/gizmo_geometry.h's; this is the choice of mode and target, where the
// gizmo stands on each target, the hover and the drag, and what a drag writes into the one
// settings model (engine::LiveScene's session: model transform, virtual screen, meshes and their
// placements, the clip in RenderSettings), so scene files save the result. A finished drag can
// be undone (the last kUndoDepth). No ImGui and no GL here: DesktopUiExtension feeds the mouse
// and the keys, TeachingUi draws the toolbar.
#pragma once

#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "vvrt/engine/input/gizmo.h"
#include "vvrt/engine/render/geometry_list.h"
#include "vvrt/engine/render/view.h"
#include "vvrt/raycast/mesh_asset.h"
#include "vvrt/raycast/scene.h"

namespace vvrt::engine {
class LiveScene;
}

namespace vvrt::ui {

enum class GizmoTarget { Volume, VirtualCamera, Mesh, ClipPlane, ClipBox };
const char* toString(GizmoTarget target);  // "volume", "virtual camera", "mesh", "clip plane", "clip box"

// The gizmo's keys (the help lists this table; DesktopUiExtension acts on it).
struct GizmoKey {
  int key;  // GLFW_KEY_*
  bool ctrl;
  const char* label;
  const char* action;
};
const std::vector<GizmoKey>& gizmoKeyTable();

class GizmoTool {
 public:
  static constexpr std::size_t kUndoDepth = 32;
  static constexpr float kArrowPixels = 90.0f;  // an arrow's length on the screen
  static constexpr float kPickPixels = 7.0f;    // how near the pointer must come to a handle

  engine::GizmoMode mode() const { return mode_; }
  void setMode(engine::GizmoMode mode);
  GizmoTarget target() const { return target_; }
  void setTarget(GizmoTarget target, int meshIndex = 0);
  int meshIndex() const { return meshIndex_; }
  // The next target that exists (the meshes one by one; the clip plane and box when set).
  void nextTarget(const engine::LiveScene& live);
  // Whether the target exists (a mesh index in range, a clip plane or box set).
  bool targetExists(const engine::LiveScene& live) const;
  std::string targetName() const;

  // Where the gizmo stands on its target for `view` (its size kArrowPixels on the screen); none
  // when the mode is Off or the target does not exist.
  std::optional<engine::GizmoFrame> frame(const engine::LiveScene& live, const engine::View& view) const;

  // The pointer, a world ray through the view: hover() highlights the handle under it; press()
  // starts a drag when it is over a handle (true: the mouse belongs to the gizmo until release());
  // drag() moves the target; release() ends the drag and keeps what it did for undo().
  void hover(const engine::LiveScene& live, const engine::View& view, const engine::GizmoRay& ray);
  bool press(engine::LiveScene& live, const engine::View& view, const engine::GizmoRay& ray);
  void drag(engine::LiveScene& live, const engine::GizmoRay& ray);
  void release();
  void clearHover() { hovered_ = {}; }  // the pointer left the 3D view
  bool dragging() const { return drag_.active(); }
  engine::GizmoHandle hovered() const { return hovered_; }
  // Puts the target of the last finished drag back as it was before it; false when none.
  bool undo(engine::LiveScene& live);
  std::size_t undoCount() const { return undo_.size(); }
  std::uint64_t dragsDone() const { return dragsDone_; }

  // The gizmo for `view` and what it holds outlined (the clip box, the clip plane), for the
  // geometry pass's drawOver; returns false when there is nothing to draw.
  bool geometry(const engine::LiveScene& live, const engine::View& view, engine::GeometryList& out) const;

 private:
  // What a drag changes, as it was when the drag began.
  struct Snapshot {
    GizmoTarget target = GizmoTarget::Volume;
    int meshIndex = 0;
    ModelTransform model;
    VirtualScreen screen;
    std::vector<ClipPlane> clipPlanes;
    std::optional<ClipBox> clipBox;
    std::optional<MeshAsset> mesh;  // the placed mesh (Mesh)
    std::optional<MeshPlacement> placement;
  };
  Snapshot snapshot(const engine::LiveScene& live) const;
  void restore(engine::LiveScene& live, const Snapshot& s) const;
  void apply(engine::LiveScene& live, const engine::GizmoDelta& delta);

  engine::GizmoMode mode_ = engine::GizmoMode::Off;
  GizmoTarget target_ = GizmoTarget::Volume;
  int meshIndex_ = 0;
  engine::GizmoHandle hovered_;
  engine::GizmoDrag drag_;
  engine::GizmoFrame dragFrame_;
  Snapshot start_;
  std::deque<Snapshot> undo_;
  std::uint64_t dragsDone_ = 0;
};

}  // namespace vvrt::ui
