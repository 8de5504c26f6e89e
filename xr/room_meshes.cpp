// The headset room's glTF props (room_meshes.h).
#include "vvrt/xr/room_meshes.h"

#include <memory>

#include "vvrt/raycast/mesh_asset.h"

namespace vvrt::xr {

std::string defaultMeshDir() { return VVRT_MESH_DIR; }

RoomMeshes addRoomMeshes(engine::LiveScene& scene, const std::string& dir) {
  // All three loaded before any is registered: a broken one leaves the scene as it was.
  auto load = [&](const char* name) { return std::make_shared<const MeshAsset>(loadMeshAsset(dir + "/" + name)); };
  auto floor = load("floor.glb"), plinth = load("plinth.glb"), controller = load("controller.glb");
  RoomMeshes m;
  m.plinthMin = plinth->boundsMin();
  m.plinthMax = plinth->boundsMax();
  m.floor = scene.addPropMesh(std::move(floor));
  m.plinth = scene.addPropMesh(std::move(plinth));
  m.controller = scene.addPropMesh(std::move(controller));
  return m;
}

}  // namespace vvrt::xr
