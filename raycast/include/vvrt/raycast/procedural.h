// Volumes that need no file: the standard test signals and a few shapes, generated at load time,
// so the app's default scene works on a fresh machine.
#pragma once

#include <string>
#include <utility>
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

// Generates builtin NAME (or "builtin:NAME") at dims; a component 0 takes that component of the
// default dims. Throws InputError naming the unknown NAME and listing the known ones, VolumeError
// for negative or too large dims. Deterministic; spacing 1; name "builtin:NAME"; histogram set.
Volume makeBuiltinVolume(const std::string& name, glm::ivec3 dims = glm::ivec3(0));

// The 60 vertices of a truncated icosahedron with edge length 2, centred at the origin: the even
// (cyclic) permutations of (0, ±1, ±3φ), (±1, ±(2+φ), ±2φ), (±φ, ±2, ±φ³). The atoms of "buckyball".
std::vector<glm::dvec3> truncatedIcosahedronVertices();
// Its 90 edges (the vertex pairs at distance 2), as indices into the list above.
std::vector<std::pair<int, int>> truncatedIcosahedronEdges(const std::vector<glm::dvec3>& vertices);

}  // namespace vvrt
