// The scene file tab's state: the file it saves to and loads from, the glTF export's file, and
// the meshes opened in the window (File ▸ Open mesh…).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "vvrt/raycast/mesh_asset.h"

namespace vvrt::ui {

// A mesh of the scene as the tab lists it: where it stands and its colour override, and the
// file's triangles as read (placed again when the override changes, without reading the file).
struct OpenedMesh {
  MeshPlacement placement;
  MeshAsset file;  // in the file's own space
};

// The meshes as the scene draws them: each file placed and coloured as its placement says.
std::vector<MeshAsset> placedMeshes(const std::vector<OpenedMesh>& meshes);

struct SceneFilePanelState {
  std::string path = "vvrt_scene.json";
  std::string gltfPath;  // empty: kDefaultGltfPath
  bool gltfInstancing = true;
  std::string meshPath;  // the Open mesh path field
  // Empty until the tab first runs: then the scene's meshes (scene file, --mesh) are read in.
  std::optional<std::vector<OpenedMesh>> meshes;
  static constexpr const char* kDefaultGltfPath = "vvrt_scene.glb";
};

}  // namespace vvrt::ui
