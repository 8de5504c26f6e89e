// Volumes that need no file: the standard test signals and a few shapes, generated at load time,
// so the app's default scene works on a fresh machine.
#pragma once

#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "vvrt/raycast/volume.h"

namespace vvrt {

struct BuiltinInfo {
  std::string name;         // as in "builtin:NAME"
  std::string description;  // one line, for --help and the dataset menu
  glm::ivec3 defaultDims;
};

const std::vector<BuiltinInfo>& builtinVolumes();

// Generates builtin NAME at dims (0 = its default). Throws InputError naming the unknown NAME and
// listing the known ones.
Volume makeBuiltinVolume(const std::string& name, glm::ivec3 dims = glm::ivec3(0));

}  // namespace vvrt
