// The headset room's glTF props: the floor, the plinth and the controller model the project
// makes (scripts/make_mesh_assets.py writes assets/meshes/*.glb, committed with the script),
// loaded through the --mesh path (raycast/mesh_asset.h) and registered once with the LiveScene
// as props (LiveScene::addPropMesh), which the mesh pass draws where room_placement.h and
// controller_models.h place them each frame. No OpenXR.
#pragma once

#include <string>

#include "vvrt/engine/session/live_scene.h"
#include "vvrt/xr/room_placement.h"

namespace vvrt::xr {

// The folder the assets are read from when XrOptions names none: the source tree's (the app
// passes the installed one, app/commands/asset_dir.h).
std::string defaultMeshDir();

// Loads floor.glb, plinth.glb and controller.glb from `dir` and registers them with `scene`
// (RoomMeshes: room_placement.h).
// Throws MeshError naming the file and the problem (a missing or broken asset).
RoomMeshes addRoomMeshes(engine::LiveScene& scene, const std::string& dir);

}  // namespace vvrt::xr
