// What the geometry pass draws, as plain CPU structs: instanced cylinders, spheres, boxes, quads
// and lines (see mesh.h for each unit shape). No GL here: the teaching scene builds a list, the
// sphere culling reads one, tests inspect one without a context. The instance structs are
// tightly packed floats because their layout is the pass's vertex format (instance_families.h).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace vvrt::engine {

// A cylinder between two points (the unit cylinder stretched along end − start). The drawn
// radius is at least `minPixelRadius` pixels wherever it lies, so a thin ray never breaks up
// into dashes when it is smaller than a pixel.
struct CylinderInstance {
  glm::vec3 start{0.0f};
  float radius = 0.01f;
  glm::vec3 end{0.0f, 0.0f, 1.0f};
  float minPixelRadius = 0.0f;
  glm::vec4 colour{1.0f};  // rgb, opacity
};

struct SphereInstance {
  glm::vec3 centre{0.0f};
  float radius = 0.01f;
  glm::vec4 colour{1.0f};
};

// A unit mesh placed by a matrix (affine for boxes and quads; any for lines, so the box edges
// under an inverse view-projection are a frustum).
struct MeshInstance {
  glm::mat4 transform{1.0f};
  glm::vec4 colour{1.0f};
};

// What an instance stands for, for picking (engine/scene/scene_shapes.h): the teaching scene
// tags its rays, samples and screen quads; an instance past the end of its family's tags (what
// others append) is picked as itself, standing for nothing in the screen.
struct InstanceTag {
  std::int32_t pixel = -1;   // py·W + px on the virtual screen; −1: none
  std::int32_t ray = -1;     // index into the traced rays (RayRecord)
  std::int32_t sample = -1;  // index into that ray's samples; −1: not a sample
};

// Everything the pass draws, by primitive. Opacity 1 is opaque; below 1 the instance is drawn in
// the transparent pass (lines: in the background).
struct GeometryList {
  std::vector<CylinderInstance> cylinders;  // lit
  std::vector<SphereInstance> spheres;      // lit
  std::vector<MeshInstance> boxes;          // lit, the solid [−1,1]³ box
  std::vector<MeshInstance> quads;          // unlit (a pixel's colour reads as itself), [−1,1]² XY
  std::vector<MeshInstance> boxEdges;       // unlit lines, [−1,1]³'s 12 edges
  std::vector<MeshInstance> grids;          // unlit lines, [−1,1]² XZ grid of kGridCells cells
  // Translucent cylinders drawn in one batch under the volume (blended into the picture the
  // volume composites over, the target's depth not written): a dense screen's thousands of
  // faded rays cost one draw, and the volume stays in front of them where it is in front. Drawn
  // near first (hazeDrawOrder), each depth tested against the opaque things and the haze drawn
  // before it, so a pixel is mostly one layer (GeometryPass). Lit.
  std::vector<CylinderInstance> hazeCylinders;
  // Tags of the first instances of their family (InstanceTag); the pass draws without them.
  std::vector<InstanceTag> cylinderTags, sphereTags, quadTags, hazeTags;

  static constexpr int kGridCells = 40;

  void clear();
  std::size_t instanceCount() const;
};

// The order the haze is drawn in for an eye at `eye`: the instances' indices by the distance of
// their centre from the eye, near first (equal distances in list order). The GL pass draws in
// it, and the CPU scene view blends in it (engine/scene/scene_shapes.cpp), so the two agree.
void hazeDrawOrder(const std::vector<CylinderInstance>& haze, glm::vec3 eye, std::vector<std::uint32_t>& order);

}  // namespace vvrt::engine
