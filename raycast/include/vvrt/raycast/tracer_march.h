// The copies of the march a build holds. tracer.cpp is compiled once per SimdPath, each time
// with VVRT_SIMD_NS naming the namespace of its tag type Isa: the Tracer's march templates are
// instantiated on that tag, so no function of one copy can stand in for the other's at link
// time. Each copy hands out its entry points as one MarchPath; tracer_simd.cpp picks one.
#pragma once

#include <glm/glm.hpp>

#include "vvrt/raycast/image.h"
#include "vvrt/raycast/render_settings.h"
#include "vvrt/raycast/tracer.h"

namespace vvrt {

struct MarchPath {
  SimdPath id;
  RayRecord (Tracer::*trace)(glm::vec3 origin, glm::vec3 direction, float tGeometry, glm::vec3 behind,
                             NearCut near) const;
  RayValue<float> (Tracer::*cast)(const glm::vec3& origin, const glm::vec3& direction, float tGeometry,
                                  NearCut near) const;
  RayValue<double> (Tracer::*castDouble)(const glm::dvec3& origin, const glm::dvec3& direction, double tGeometry,
                                         NearCut near) const;
  Image (Tracer::*render)(const Camera& camera, int width, int height, const ImageRenderOptions& options,
                          RenderStats* stats) const;
};

namespace simd_baseline {
struct Isa;
}
template <>
const MarchPath& marchPathOf<simd_baseline::Isa>();

#if defined(VVRT_SIMD_X86_64_V3)
namespace simd_x86_64_v3 {
struct Isa;
}
template <>
const MarchPath& marchPathOf<simd_x86_64_v3::Isa>();
#endif

// The copy for `path`, or null when this build has none.
const MarchPath* marchPathFor(SimdPath path);

}  // namespace vvrt
