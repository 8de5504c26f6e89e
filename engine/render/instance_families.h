// The geometry pass's instance families: one per GeometryList vector, each drawn from its own
// instance buffer with its instance struct as the vertex format (attributes 2 and up; the unit
// mesh's position and normal are 0 and 1, mesh.h). What a family is on the CPU (its centre and
// opacity, for the transparent sort and the opaque split) lives here too, so the pass holds
// only the drawing.
#pragma once

#include <array>
#include <cstddef>

#include <glm/glm.hpp>

#include "vvrt/engine/render/geometry_list.h"

namespace vvrt::engine::geometry {

enum Family { kCylinders, kSpheres, kBoxes, kQuads, kBoxEdges, kGrids, kFamilyCount };

static_assert(sizeof(CylinderInstance) == 48 && sizeof(SphereInstance) == 32 && sizeof(MeshInstance) == 80,
              "instance structs must be tightly packed floats (their layout is the vertex format)");

constexpr std::array<std::size_t, kFamilyCount> kStride = {sizeof(CylinderInstance), sizeof(SphereInstance),
                                                           sizeof(MeshInstance),     sizeof(MeshInstance),
                                                           sizeof(MeshInstance),     sizeof(MeshInstance)};
// Shaded by GeometryShading (the rest show their colour as it is).
constexpr std::array<bool, kFamilyCount> kLit = {true, true, true, false, false, false};

// Points the instance attributes of `family` at `buffer`, starting at instance `first` (an
// attribute offset stands in for GL 4.2's base instance), on the bound vertex array.
void pointInstanceAttributes(Family family, unsigned int buffer, std::size_t first);

// Where an instance is, for the back-to-front sort of the transparent ones.
inline glm::vec3 centreOf(const CylinderInstance& c) { return 0.5f * (c.start + c.end); }
inline glm::vec3 centreOf(const SphereInstance& s) { return s.centre; }
inline glm::vec3 centreOf(const MeshInstance& m) {
  const glm::vec4 c = m.transform[3];
  return c.w != 0.0f ? glm::vec3(c) / c.w : glm::vec3(c);
}
inline float opacityOf(const CylinderInstance& c) { return c.colour.w; }
inline float opacityOf(const SphereInstance& s) { return s.colour.w; }
inline float opacityOf(const MeshInstance& m) { return m.colour.w; }

}  // namespace vvrt::engine::geometry
