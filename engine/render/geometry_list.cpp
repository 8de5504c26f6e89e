// GeometryList's bookkeeping (geometry_list.h).
#include "vvrt/engine/render/geometry_list.h"

namespace vvrt::engine {

void GeometryList::clear() {
  cylinders.clear();
  spheres.clear();
  boxes.clear();
  quads.clear();
  boxEdges.clear();
  grids.clear();
  hazeCylinders.clear();
  cylinderTags.clear();
  sphereTags.clear();
  quadTags.clear();
  hazeTags.clear();
}

std::size_t GeometryList::instanceCount() const {
  return cylinders.size() + spheres.size() + boxes.size() + quads.size() + boxEdges.size() + grids.size() +
         hazeCylinders.size();
}

}  // namespace vvrt::engine
