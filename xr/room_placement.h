// Where the teaching scene stands in the room (issue 12, "upright in the room"): the scene's up
// (up_axis.h) on the room's vertical; the volume's box ~0.4 m tall, its centre ~1.1 m above the
// floor and ~0.6 m in front of the standing user (STAGE) or, seated (LOCAL), ~0.6 m ahead of
// and a little below the head; on a plinth that reaches the floor; the virtual camera and its
// screen beside it at about its height (scaled with it, so the rays still meet the volume, and
// stood on the scene's up like the volume: standingOn); the floor and the plinth (floor.glb and
// plinth.glb placed: appendRoom); and recentring, which brings the volume back in front of the
// head. Pure functions of plain values: tested without a runtime.
//
// One world unit is one metre in the room (worldFromSpace is rigid), so the depth submitted to
// the compositor and the hands' distances are true; the scene is made room-sized by scaling it
// about the volume's centre (fitToHeight), once, when the headset starts.
#pragma once

#include <glm/glm.hpp>

#include "vvrt/engine/render/mesh_pass.h"
#include "vvrt/raycast/scene.h"
#include "vvrt/xr/xr_math.h"

namespace vvrt::xr {

struct RoomLayout {
  float volumeHeight = 0.4f;      // the box's height along up once fitted (0: the scene's own size)
  float standingHeight = 1.1f;    // STAGE: the box's centre above the floor
  float seatedBelowHead = 0.15f;  // LOCAL: the box's centre below the head
  float seatedHeadHeight = 1.2f;  // LOCAL: the floor this far below the head (a seated eye)
  float distance = 0.6f;          // the centre ahead of the head, measured level
  float plinthSide = 0.3f;        // the plinth's square top, metres (at most the box's footprint)
};

// The room's glTF props as registered with the LiveScene (room_meshes.h): their numbers (−1: not
// loaded, not drawn) and the plinth file's bounds, which placing it scales to the room.
struct RoomMeshes {
  int floor = -1, plinth = -1, controller = -1;
  glm::vec3 plinthMin{-0.3f, 0.0f, -0.3f}, plinthMax{0.3f, 0.9f, 0.3f};
};

// Where the volume's centre goes in the tracked space, and the level direction (unit) the user
// looks at it along.
struct RoomAnchor {
  glm::vec3 centre{0.0f, 1.1f, -0.6f};
  glm::vec3 facing{0.0f, 0.0f, -1.0f};
};
// The default user: standing at the stage's origin, or seated with the head at LOCAL's origin,
// looking along −Z.
RoomAnchor defaultAnchor(const RoomLayout& layout, bool stage);
// Recentring: in front of where the head is now and of where it looks (level); both in the
// tracked space.
RoomAnchor anchorAhead(const RoomLayout& layout, bool stage, glm::vec3 headPosition, glm::vec3 headForward);
// The floor's height in the tracked space (STAGE: 0; LOCAL: −seatedHeadHeight).
float floorHeight(const RoomLayout& layout, bool stage);

// The box's extent along `up`: how tall it stands.
float standingHeight(const ModelTransform& model, glm::vec3 extent, glm::vec3 up);
// Scales the scene about the volume's centre so the box stands `height` tall along `up`: the
// model, the virtual camera (eye, target; screen distance), the clip planes and box, a point
// light — the teaching scene keeps its shape. height ≤ 0 changes nothing.
void fitToHeight(Scene& scene, glm::vec3 extent, glm::vec3 up, float height);

// A camera stood on `up` (unit): turned rigidly about `pivot` by the smallest rotation that takes
// its own up onto `up` (by half a turn about its right axis when they are opposite), its up then
// `up`; unchanged when its up is `up` already. A camera keeps its distance from the pivot and its
// angle above or below its own level, so one made beside the volume for another up (the bundled
// Z-up scene's with a Y-up builtin from --volume, the built-in Y-up default with Z-up data)
// stands beside it at about its height, as in the scene it was made for; one made for this up
// (a scene file's, the bundled MRI's) is kept as authored.
Camera standingOn(const Camera& camera, glm::vec3 pivot, glm::vec3 up);

// The level direction (⊥ up, unit) the desktop observer looks along: the user faces the volume
// from the side the desktop shows it from.
glm::vec3 levelFacing(const Camera& observer, glm::vec3 up);
// What the user faces the volume along in the room: levelFacing of the scene's observer stood on
// `up` like its virtual camera (standingOn), so the two keep the layout they were made with (the
// virtual camera beside the user's view of the volume, its screen's face towards the user).
glm::vec3 roomFacing(const Scene& scene, glm::vec3 up);
// The virtual camera stood on `up` about the volume's centre (standingOn), in place.
void standVirtualCamera(Scene& scene, glm::vec3 up);

// The rigid placement of the tracked space: its +Y on `up`, the anchor's facing on
// `facingWorld` (level, unit), the anchor's centre on `centreWorld`.
glm::mat4 worldFromSpace(glm::vec3 centreWorld, glm::vec3 up, glm::vec3 facingWorld, const RoomAnchor& anchor);

// What the headset does when it starts: fits `scene` to the room and stands its virtual camera on
// `up` (when `fit`; the size only when layout.volumeHeight > 0) and returns where the tracked
// space lies — the default user (defaultAnchor) facing the volume along roomFacing.
glm::mat4 placeInRoom(Scene& scene, glm::vec3 extent, glm::vec3 up, const RoomLayout& layout, bool stage, bool fit);

// The floor (floor.glb, level, centred under the volume at the space's floor height) and the
// plinth (plinth.glb scaled to stand from the floor up to the volume box's lowest point, under
// its centre, its top at most layout.plinthSide square): where the mesh pass draws them.
void appendRoom(const glm::mat4& worldFromSpace, float floorY, const ModelTransform& model, glm::vec3 extent,
                const RoomLayout& layout, const RoomMeshes& meshes, std::vector<engine::PropInstance>& out);

}  // namespace vvrt::xr
