// One Embree 3 scene of simple shapes: spheres, cones (round linear curves: a cone between two
// radii with round joints), ribbons (flat linear curves: a band facing each ray, for lines a
// pixel wide) and triangles. Each batch of shapes is one Embree geometry in one of a few layers
// (a ray mask), so one BVH answers the opaque, the translucent and the picking queries alike.
// What the shapes mean (a sample, a ray, a screen pixel) is the caller's: a hit names the batch
// and the shape's index in it. The teaching scene's CPU view and its picking both use this
// (engine/scene/scene_shapes.h). No GL.
#pragma once

#include <cstddef>
#include <limits>
#include <memory>
#include <vector>

#include <glm/glm.hpp>

namespace vvrt {

// Ray-mask layers a batch belongs to (any combination); a query names the layers it sees.
enum ShapeLayer : unsigned {
  kShapeOpaque = 1u,       // depth-tested, hides what lies behind
  kShapeTransparent = 2u,  // blended over what lies behind, sorted
  kShapeBackground = 4u,   // blended under everything, no depth (grid, translucent lines)
  kShapeHaze = 8u,         // blended under the volume, unsorted, no depth
  kShapePickable = 16u,    // seen by picking queries
};

struct ShapeHit {
  bool hit = false;
  float t = std::numeric_limits<float>::infinity();  // along the query's (unit) direction
  unsigned batch = 0;                                // addSpheres'... return value
  unsigned index = 0;                                // the shape's index in its batch
  glm::vec3 normal{0.0f};                            // Embree's geometric normal (not unit, not flipped to the ray)
  glm::vec2 uv{0.0f};                                // Embree's hit parameters (curves: u along the segment)
};

// How the BVH is built: Medium for scenes queried by many rays (a rendered view); Fast for
// scenes rebuilt often and queried by few (picking after the virtual screen changed): Embree's
// low-quality (Morton) builder with its dynamic-scene flag, quicker to build, slower to query.
enum class ShapeBuild { Medium, Fast };

class ShapeScene {
 public:
  ShapeScene();  // throws InputError when Embree cannot start
  ~ShapeScene();
  ShapeScene(const ShapeScene&) = delete;
  ShapeScene& operator=(const ShapeScene&) = delete;

  // Each returns the batch's id (hits name it). Batches of no shapes are not attached and get
  // an id that nothing hits. Shapes are copied into Embree's buffers.
  unsigned addSpheres(const std::vector<glm::vec4>& centreRadius, unsigned layers);
  // Cone i runs from ends[2i] to ends[2i+1] (xyz, radius in w).
  unsigned addCones(const std::vector<glm::vec4>& ends, unsigned layers);
  unsigned addRibbons(const std::vector<glm::vec4>& ends, unsigned layers);
  // Triangle i is indices[3i..3i+2]; a hit's index is the triangle's.
  unsigned addTriangles(const std::vector<glm::vec3>& positions, const std::vector<unsigned>& indices, unsigned layers);

  // Builds the BVH over every batch added (call before querying; again after adding more).
  void commit();
  // Drops every batch (the ids start again from 0); the next scene is built as `build` says.
  void clear(ShapeBuild build = ShapeBuild::Medium);

  // The nearest shape in `layers` with tMin ≤ t ≤ tMax along a unit direction.
  ShapeHit intersect(glm::vec3 origin, glm::vec3 direction, unsigned layers, float tMin = 0.0f,
                     float tMax = std::numeric_limits<float>::infinity()) const;
  // Every shape in `layers` the ray meets in [tMin, tMax], each once (its nearest hit), nearest
  // first, at most maxHits of them (the rest are left out). Returns how many were found.
  std::size_t hitsAlong(glm::vec3 origin, glm::vec3 direction, unsigned layers, float tMin, float tMax,
                        std::size_t maxHits, std::vector<ShapeHit>& out) const;

  std::size_t shapeCount() const { return shapes_; }
  double buildMs() const { return buildMs_; }  // of the last commit()

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::size_t shapes_ = 0;
  double buildMs_ = 0;
};

}  // namespace vvrt
