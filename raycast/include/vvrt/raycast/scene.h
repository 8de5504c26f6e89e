// A scene: which volume, its transfer function, the settings model, the camera, the image size,
// the model transform and the virtual screen. Saved and loaded as JSON (docs/scene-format.md);
// loading rejects unknown fields and wrong types with a message naming the field.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "vvrt/raycast/mesh_asset.h"
#include "vvrt/raycast/render_settings.h"
#include "vvrt/raycast/transfer_function.h"
#include "vvrt/raycast/volume.h"
#include "vvrt/raycast/volume_io.h"

namespace vvrt {

// The bounds every scene field is checked against (docs/limits.md).
constexpr int kMaxImageSide = 16384;
constexpr int kMaxVirtualScreenPixels = 64;
constexpr int kMaxSupersample = 3;  // virtual_screen.supersample: k×k rays per pixel, k ≤ 3
// W·H·k² at most: the rays a virtual screen traces with every sample recorded (64×64 at k = 1,
// 32×32 at k = 2, 21×21 at k = 3), so the records stay within memory at a fine step.
constexpr int kMaxVirtualScreenRays = kMaxVirtualScreenPixels * kMaxVirtualScreenPixels;
constexpr int kMaxSegmentsLimit = 1 << 18;      // render.max_segments: samples per ray
constexpr int kMaxVolumeSide = 1 << 16;         // volume.dims, each axis
constexpr int kMaxVolumeFrame = (1 << 30);      // volume.frame (the file's count bounds it further)
constexpr float kMaxCoordinate = 1e6f;          // camera, light and model positions (world units)
constexpr float kMaxLightCoefficient = 100.0f;  // ambient, diffuse, specular
constexpr float kMaxShininess = 1e4f;
constexpr int kMaxSceneMeshes = 256;  // meshes: entries (each file is held to MeshLimits)

// "builtin:NAME" or a file path (relative paths are relative to the scene file's folder).
struct VolumeSource {
  std::string source = "builtin:buckyball";
  VolumeLayoutHints hints;
  glm::ivec3 builtinDims{0};  // 0: the builtin's default
};

// The virtual camera and its small screen: k×k rays per pixel (the teaching view; k = 1: one ray
// through the pixel's centre).
struct VirtualScreen {
  int width = 3;
  int height = 3;
  int supersample = 1;  // k (1..kMaxSupersample): RENDERING.md §3's super-sampling
  Camera camera{glm::vec3(0.0f, 0.25f, 2.2f), glm::vec3(0.0f), glm::vec3(0.0f, 1.0f, 0.0f), 45.0f};
  float screenDistance = 1.0f;  // where the screen quads are drawn, in front of the camera
  void validate() const;
};

struct Scene {
  VolumeSource volume;
  TransferFunction transferFunction = TransferFunction::preset("bucky");
  RenderSettings render;
  Camera camera;
  ModelTransform model;
  glm::ivec2 imageSize{512, 512};
  VirtualScreen virtualScreen;
  // The world's up (scene file `up`; up_axis.h): absent, the volume's orientation decides.
  std::optional<glm::vec3> up;
  // Opaque triangle meshes in world space (RENDERING.md §10), loaded by loadSceneMeshes().
  std::vector<MeshPlacement> meshes;

  void validate() const;  // every part; throws SceneError naming the field
};

// `where` names the source in messages (a path); `baseDir` resolves relative paths.
Scene sceneFromJson(const std::string& text, const std::string& where, const std::string& baseDir = "");
Scene loadScene(const std::string& path);
std::string sceneToJson(const Scene& scene);
void saveScene(const std::string& path, const Scene& scene);  // atomic

// The default scene: what `vvrt render` shows with no flags. The bundled scene
// (assetDir/scenes/default.json, a real MRI), or a builtin volume when the assets are not there
// (a relocated binary), so it never needs a data file.
Scene defaultScene(const std::string& assetDir);

// Loads the scene's volume: a builtin, or a file through loadVolume().
Volume loadSceneVolume(const VolumeSource& source, const VolumeLoadOptions& options = {});

}  // namespace vvrt
