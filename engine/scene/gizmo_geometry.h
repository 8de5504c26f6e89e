// The gizmo's drawing (engine/input/gizmo.h is its math): arrows (a shaft and a ball head) for
// moving, rings for turning, cubes on shafts for scaling, one colour per axis (X red, Y green, Z
// blue), the handle under the pointer lighter and the one being dragged yellow. Plain geometry
// for the geometry pass, no GL; the window draws it over the scene (GeometryPass::drawOver), so
// a gizmo inside the volume stays in sight.
#pragma once

#include <vector>

#include "vvrt/engine/input/gizmo.h"
#include "vvrt/engine/render/geometry_list.h"

namespace vvrt::engine {

struct GizmoDrawing {
  GizmoFrame frame;
  GizmoMode mode = GizmoMode::Move;
  GizmoHandle hovered, active;
  // What the gizmo holds, outlined with it (the clip box, the clip plane's square): line boxes,
  // [−1,1]³ under each matrix.
  std::vector<glm::mat4> outlines;
};

glm::vec4 gizmoAxisColour(int axis, bool hovered, bool active);

// Appends the handles of drawing.mode; `worldPerPixel` at the gizmo's centre keeps its shafts a
// few pixels thick. Returns the number of handles drawn.
int appendGizmo(const GizmoDrawing& drawing, float worldPerPixel, GeometryList& out);

}  // namespace vvrt::engine
