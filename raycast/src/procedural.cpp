// Placeholder until the procedural volumes land.
#include "vvrt/raycast/procedural.h"
#include "vvrt/raycast/error.h"
namespace vvrt {
const std::vector<BuiltinInfo>& builtinVolumes() { static std::vector<BuiltinInfo> v; return v; }
Volume makeBuiltinVolume(const std::string& name, glm::ivec3) { throw InputError("unknown builtin volume '" + name + "'"); }
}  // namespace vvrt
