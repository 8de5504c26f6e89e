// Where the observer camera starts: the whole teaching scene (the volume's box, the virtual
// camera and its screen) in view, in the part of the window the panels leave free. The
// direction is engine::observerCameraFor's (across the virtual camera's axis, from above); the
// distance makes the scene's bounding sphere fit the free area's narrower side, which is the
// side the window's field of view spans (engine/desktop/desktop_app.cpp, observerViews).
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "vvrt/raycast/scene.h"
#include "vvrt/raycast/volume.h"

namespace vvrt::ui {

// The points the framing keeps in view (world): the box's 8 corners, the virtual camera's eye
// and its screen's 4 corners.
std::vector<glm::vec3> teachingScenePoints(const Scene& scene, glm::vec3 volumeExtent);

// The largest rectangle of `area` (min x, min y, max x, max y) that none of `covered` overlaps:
// where the 3D view goes among the panels as they are (moved, resized, collapsed to their title
// bars, closed), not as the default layout put them. A rect reaching out of the area counts for
// its part inside. Nothing free: a 1×1 rect at the area's corner.
glm::vec4 largestFreeRect(glm::vec4 area, const std::vector<glm::vec4>& covered);

// The observer camera that frames them with a margin, for a field of view of fovDegrees across
// the narrower side of the view.
Camera frameTeachingScene(const Scene& scene, const Volume& volume, float fovDegrees = 40.0f);

}  // namespace vvrt::ui
