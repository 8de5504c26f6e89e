// The CPU side of RENDERING.md §10: a scene's placed meshes in one Embree BVH (Embree 3, Debian's
// libembree), nearest-hit queries, the mesh colour G at a hit, and the per-pixel geometry layer
// (t_g and G) the tracer cuts each ray with (tracer.h's GeometryLayer, §4). Rebuild it when the
// meshes change. Does not own the march or the meshes' loading (mesh_asset.h). No GL.
#pragma once

#include <cstddef>
#include <limits>
#include <memory>
#include <vector>

#include <glm/glm.hpp>

#include "vvrt/raycast/mesh_asset.h"
#include "vvrt/raycast/render_settings.h"
#include "vvrt/raycast/tracer.h"

namespace vvrt {

struct MeshHit {
  bool hit = false;
  float t = std::numeric_limits<float>::infinity();  // world distance along the (unit) ray
  int mesh = -1, part = -1;                          // into the meshes and their parts
  unsigned int triangle = 0;
  glm::vec2 barycentric{0.0f};  // Embree's (u, v): P = (1−u−v)·v0 + u·v1 + v·v2
};

// G at a hit on triangle `triangle` of mesh.parts[part] (Embree's barycentrics, distance t along
// the unit ray (origin, direction)): base colour × texture, shaded by §7's two-sided Blinn–Phong
// with the interpolated vertex normal and the settings' light. MeshScene::colourAt and the
// teaching scene's CPU view (engine/scene/scene_shapes.h) both light a mesh with it.
glm::vec3 meshColourAt(const MeshAsset& mesh, int part, unsigned int triangle, glm::vec2 barycentric, float t,
                       glm::vec3 origin, glm::vec3 direction, const RenderSettings& settings);

// t_g and G per pixel of an image (row 0 at the top): what ImageRenderOptions::geometry takes.
struct MeshLayer {
  std::vector<float> distance;  // +inf: no mesh on that pixel's ray
  // G where distance is finite, as the GL path's colour buffer holds it: clamped to [0,1] and
  // rounded to 8 bits (colourAt gives the unclamped value).
  std::vector<glm::vec3> colour;
  std::size_t hits = 0;
  GeometryLayer view() const { return GeometryLayer{distance.data(), colour.data()}; }
};

class MeshScene {
 public:
  // Builds the BVH over every triangle of `meshes` (world space; kept by reference: they must
  // outlive this scene). Throws InputError when Embree cannot start or build.
  explicit MeshScene(const std::vector<MeshAsset>& meshes);
  ~MeshScene();
  MeshScene(const MeshScene&) = delete;
  MeshScene& operator=(const MeshScene&) = delete;

  // The nearest triangle (front or back face) with tMin ≤ t, along a unit direction.
  MeshHit intersect(glm::vec3 origin, glm::vec3 direction, float tMin = 0.0f) const;

  // G at a hit of the ray (origin, unit direction): base colour × texture, shaded by §7's
  // two-sided Blinn–Phong with the interpolated vertex normal and the settings' light.
  glm::vec3 colourAt(const MeshHit& hit, glm::vec3 origin, glm::vec3 direction, const RenderSettings& settings) const;

  // The layer for camera's image: each pixel's ray from the eye (RENDERING.md §3), cut at the
  // camera's near cut (t ≥ n/(D·F), §10), on `threads` threads (0: all cores).
  // G as the GL path holds it, in an RGBA8 colour buffer: colourAt clamped and rounded to 8 bits.
  glm::vec3 storedColourAt(const MeshHit& hit, glm::vec3 origin, glm::vec3 direction,
                           const RenderSettings& settings) const;
  MeshLayer layer(const Camera& camera, int width, int height, const RenderSettings& settings, int threads = 0) const;

  std::size_t triangleCount() const { return triangles_; }
  double buildMs() const { return buildMs_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  const std::vector<MeshAsset>& meshes_;
  std::vector<std::pair<int, int>> geometryParts_;  // Embree geometry id → (mesh, part)
  std::size_t triangles_ = 0;
  double buildMs_ = 0;
};

}  // namespace vvrt
