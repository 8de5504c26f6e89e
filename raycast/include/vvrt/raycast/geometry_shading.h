// The C++ side of raycast/shaders/geometry_shading_core.glsl: the teaching geometry's shading
// (docs/geometry-shading.md), the same source the GL geometry pass compiles.
#pragma once

#include <glm/glm.hpp>

namespace vvrt {
namespace geometry_shading_detail {
// The shader calls GLSL's built-ins unqualified: glm's versions stand in for them.
using namespace glm;
#include "geometry_shading_core.glsl"
}  // namespace geometry_shading_detail

using geometry_shading_detail::bandRimWeight;
using geometry_shading_detail::outlineRimWeight;
using geometry_shading_detail::quadRimWeight;
using geometry_shading_detail::shadeBand;
using geometry_shading_detail::shadeLambert;
using geometry_shading_detail::sphereRimWeight;
using geometry_shading_detail::withRim;

}  // namespace vvrt
