// The C++ side of raycast/shaders/surface_shading.glsl: the mesh colour G of RENDERING.md §10,
// the same source the GL mesh pass compiles.
#pragma once

#include <glm/glm.hpp>

namespace vvrt {
namespace surface_detail {
// The shader calls GLSL's built-ins unqualified: glm's versions stand in for them.
using namespace glm;
#include "surface_shading.glsl"
}  // namespace surface_detail

using surface_detail::shadeSurface;

}  // namespace vvrt
