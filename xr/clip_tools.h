// The headset's "scissors" (issue 12, clipping in VR): the geometry of cutting into the volume
// with a controller, as pure functions of plain values, and what the tools look like in the
// eyes. The cuts themselves are the core's (RENDERING.md §9: RenderSettings::clipPlanes and
// clipBox, world space), so what a hand does is seen on both paths, traced by the virtual screen
// and saved in scene files like any other setting; interaction.h decides when a hand holds one.
//
//   plane tool   while squeezed, the first clip plane is the blade at the hand: through the aim
//                pose's origin, facing back along the aim (n = −forward), so what lies between
//                the user and the hand is cut away and the section at the hand faces the user
//   box tool     squeezed at a corner (within a few cm), that corner is dragged and the opposite
//                one stays; squeezed elsewhere, the whole box follows the hand rigidly; the first
//                grab without a clip box makes one on the volume's box (cutting nothing yet)
#pragma once

#include <array>
#include <optional>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "vvrt/engine/render/geometry_list.h"
#include "vvrt/raycast/render_settings.h"
#include "vvrt/xr/xr_math.h"

namespace vvrt::xr {

// What squeeze does with a hand (its tool button cycles Grab → Plane → Box → Grab).
enum class HandTool { Grab, Plane, Box };
const char* toString(HandTool tool);
HandTool nextTool(HandTool tool);

// The blade at a hand: the plane through the aim's origin with normal −forward (keeps what lies
// ahead of the hand).
ClipPlane planeAtHand(const Pose& aim);

// A clip box on the volume's box (its centre, turn and size: model · [−extent/2, extent/2]).
ClipBox boxOnVolume(const ModelTransform& model, glm::vec3 extent);

// A box's frame: centre, half sizes along its own axes, and its rotation.
glm::vec3 boxCentre(const ClipBox& box);
glm::vec3 boxHalfSize(const ClipBox& box);
glm::quat boxRotation(const ClipBox& box);
// Corner k (bit 0: +x, bit 1: +y, bit 2: +z of the box's own axes) in the world.
glm::vec3 boxCorner(const ClipBox& box, int k);
// The corner nearest `point` within `radius`, if any.
std::optional<int> cornerNear(const ClipBox& box, glm::vec3 point, float radius);

// The box carried rigidly by the hand's motion from `from` to `to` (about the hand, as a grabbed
// volume is).
ClipBox carryBox(const ClipBox& start, const Pose& from, const Pose& to);
// Corner k of `start` moved by `offset` (world) with the opposite corner fixed; the box keeps its
// turn, and no side becomes thinner than `minSide` (a flat box keeps nothing).
ClipBox dragCorner(const ClipBox& start, int k, glm::vec3 offset, float minSide);

struct ClipToolLook {
  float bladeHalfSize = 0.07f;  // the plane tool's blade, a square at the hand
  glm::vec4 bladeColour{1.0f, 0.55f, 0.15f, 0.35f};
  glm::vec4 bladeEdgeColour{1.0f, 0.55f, 0.15f, 1.0f};
  glm::vec4 boxColour{0.3f, 0.9f, 0.5f, 1.0f};
  float handleRadius = 0.008f;  // the box's corners, where a squeeze drags them
};

// Appends what the tools show: for each tracked hand with the plane tool, its blade (a square
// outline and a translucent face at the aim pose); while a hand has the box tool (or holds the
// box), the clip box's edges and its corner handles.
void appendClipTools(const std::array<bool, 2>& tracked, const std::array<Pose, 2>& aims,
                     const std::array<HandTool, 2>& tools, const std::optional<ClipBox>& box, engine::GeometryList& out,
                     const ClipToolLook& look = {});

}  // namespace vvrt::xr
