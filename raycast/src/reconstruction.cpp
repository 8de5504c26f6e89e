// The core's reconstruction for code that does not march (reconstruction.h).
#include "vvrt/raycast/reconstruction.h"

#include "vvrt/raycast/raycast_kernel.h"

namespace vvrt {

namespace {
using Core = RaycastKernel<float, NoVoxels, void>;
}  // namespace

TrilinearWeights trilinearCellOf(glm::vec3 g, glm::ivec3 dims) {
  NoVoxels none;
  Core core(none, nullptr);
  const Core::TrilinearCell t = core.trilinearCell(g, dims);
  return TrilinearWeights{t.lo, t.hi, t.w};
}

float trilinearBlendOf(const std::array<float, 8>& v, glm::vec3 w) {
  NoVoxels none;
  Core core(none, nullptr);
  Core::Corners c;
  c.c000 = v[0];
  c.c100 = v[1];
  c.c010 = v[2];
  c.c110 = v[3];
  c.c001 = v[4];
  c.c101 = v[5];
  c.c011 = v[6];
  c.c111 = v[7];
  return core.trilinearBlend(c, w);
}

}  // namespace vvrt
