// The scene flags every command shares (`--scene` and the flags that override it), parsed into a
// Scene. Values are checked here so a bad flag is reported by its name.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "vvrt/raycast/scene.h"

namespace vvrt::cli {

struct SceneFlags {
  std::string scene;
  std::string volume, dims, dtype, endian, spacing, tf, compositing, ert, lighting, opacityCorrection, jitter,
      skipEmpty;
  std::string eye, target, up, size, background;
  std::optional<float> step, cutoff, iso, fov, nearCut;
  std::optional<int> frame;             // --frame: which volume of a 4-D file
  std::string series;                   // --series: which DICOM series of a folder
  std::optional<int> supersample;       // --supersample: k×k rays per pixel (virtual_screen.supersample)
  std::vector<std::string> clipPlanes;  // --clip-plane, repeatable
  std::string clipBox;
  std::vector<std::string> meshes;  // --mesh, repeatable: glTF files added to the scene's meshes
  bool allowDataOutside = false;    // --allow-data-outside (VolumeLoadOptions)
};

// Adds the flags to `command`. `cameraHelp` says which camera --eye/--target/--up/--fov move.
void addSceneFlags(CLI::App& command, SceneFlags& flags, const std::string& cameraHelp);
// The scene file (or the default scene) with the flags applied; throws UsageError naming a bad
// flag, InputError for a bad file.
Scene buildScene(const SceneFlags& flags, bool flagsMoveVirtualCamera = false);

// The scene's volume, loaded with the flags' load options; prints the warnings about it (NaN
// voxels replaced, a value range too narrow to show anything) on stderr.
Volume loadFlagVolume(const Scene& scene, const SceneFlags& flags);

// Parsers for "X,Y,Z" and "WxH"; throw UsageError naming `flag`.
glm::vec3 parseVec3(const std::string& text, const std::string& flag);
glm::ivec3 parseIVec3(const std::string& text, const std::string& flag);
glm::ivec2 parseSize(const std::string& text, const std::string& flag);
bool parseOnOff(const std::string& text, const std::string& flag);

}  // namespace vvrt::cli
