// The volume's part of the march's inputs (march_params.h).
#include "vvrt/raycast/march_params.h"

namespace vvrt {

VolumeShape VolumeShape::of(const Volume& volume) {
  return VolumeShape{volume.dims(), volume.worldExtent(), volume.voxelSize()};
}

}  // namespace vvrt
