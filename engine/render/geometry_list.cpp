// GeometryList's bookkeeping (geometry_list.h).
#include "vvrt/engine/render/geometry_list.h"

#include <algorithm>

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

void hazeDrawOrder(const std::vector<CylinderInstance>& haze, glm::vec3 eye, std::vector<std::uint32_t>& order) {
  std::vector<float> distance2(haze.size());
  order.resize(haze.size());
  for (std::size_t i = 0; i < haze.size(); ++i) {
    const glm::vec3 d = 0.5f * (haze[i].start + haze[i].end) - eye;
    distance2[i] = glm::dot(d, d);
    order[i] = std::uint32_t(i);
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return distance2[a] < distance2[b]; });
}

}  // namespace vvrt::engine
