// Placeholder until the loaders land (owned by the loader work).
#include "vvrt/raycast/volume_io.h"
#include "vvrt/raycast/error.h"
namespace vvrt {
Volume loadVolume(const std::string& path, const VolumeLoadOptions&) {
  throw VolumeError(path + ": loading files is not implemented yet");
}
bool layoutFromFileName(const std::string&, glm::ivec3&, std::optional<DType>&) { return false; }
}  // namespace vvrt
