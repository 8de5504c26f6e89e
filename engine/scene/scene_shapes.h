// The teaching scene as one Embree scene (raycast/shape_scene.h): every instance of a
// GeometryList — samples as spheres, rays as cones (round linear curves, with the pixel floor
// of their radius measured in one view), screen pixels, boxes and the meshes as triangles,
// lines as ribbons a pixel wide — plus pickable panels (the headset's UI quad). One BVH serves
// the CPU scene view (cpu_scene_view.h: what each pixel's ray meets, shaded by
// geometry_shading_core.glsl, docs/geometry-shading.md) and picking (the mouse and the
// controllers: which sample, ray, screen pixel, mesh or panel a ray points at). Rebuild it when
// the geometry changes (the virtual screen, the rays, the meshes); it copies what it needs, so
// the list may change after build(). No GL.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <vector>

#include <glm/glm.hpp>

#include "vvrt/engine/render/geometry_list.h"
#include "vvrt/engine/render/geometry_pass.h"
#include "vvrt/engine/render/view.h"
#include "vvrt/raycast/mesh_asset.h"
#include "vvrt/raycast/render_settings.h"
#include "vvrt/raycast/shape_scene.h"

namespace vvrt::engine {

// A quad that picking sees and the CPU view does not draw (the headset's panel): [−1,1]² in XY
// under `transform` (affine).
struct PickablePanel {
  glm::mat4 transform{1.0f};
};

enum class PickKind { Nothing, Sample, Ray, ScreenPixel, Mesh, Panel, Geometry };
const char* toString(PickKind kind);

struct ScenePick {
  PickKind kind = PickKind::Nothing;
  float distance = std::numeric_limits<float>::infinity();  // along the pick ray
  glm::vec3 point{0.0f};
  InstanceTag tag;       // Sample, Ray, ScreenPixel: the pixel, ray and sample
  glm::ivec2 pixel{-1};  // tag.pixel as (x, y), when the screen width was given
  int mesh = -1;         // Mesh: index into the meshes
  int panel = -1;        // Panel: index into the panels
  glm::vec2 panelUv{0};  // Panel: where, [0,1]² from the top-left corner
};

struct SceneShapesOptions {
  // A ray (cylinder, haze) is picked within this world distance of its axis, or its drawn
  // radius where that is larger: from afar a ray is thinner than a pixel.
  float rayPickRadius = 0.012f;
  // Line width in pixels (GL draws lines 1 pixel wide).
  float linePixels = 1.0f;
  // Screen-pixel quads are picked this much larger (1/(1 − gap): the gap between them too).
  float quadPickScale = 1.0f;
  // The BVH's build (shape_scene.h): Medium for a rendered view, Fast for picking (rebuilt when
  // the virtual screen changes, then queried by a pointer or two a frame).
  ShapeBuild build = ShapeBuild::Medium;
};

class SceneShapes {
 public:
  SceneShapes();
  ~SceneShapes();

  // Builds the BVH over `list`, `meshes` (may be null) and `panels` as `view` (its viewport's
  // size) sees them: the rays' pixel floors and the lines' width are that view's pixels.
  void build(const GeometryList& list, const std::vector<MeshAsset>* meshes, const View& view,
             const std::vector<PickablePanel>& panels = {}, const SceneShapesOptions& options = {});

  // The nearest pickable thing along the ray (unit direction); screenWidth turns a pixel index
  // into (x, y).
  ScenePick pick(glm::vec3 origin, glm::vec3 direction, int screenWidth = 0) const;

  // What the CPU scene view needs from a pixel's ray (cpu_scene_view.cpp): the colour of the
  // layers behind the volume (background lines, the nearest opaque thing, the haze) over
  // `background`, the opaque thing's distance (+inf: none), and the translucent things in
  // front of it blended over `over` (after the volume). dx and dy are the rays through the
  // next pixel right and down (the quads' rim is measured in pixels).
  struct RayContext {
    glm::vec3 origin, direction, dx, dy;
    float tMin = 0.0f;  // the near cut
  };
  struct Behind {
    glm::vec3 colour{0.0f};
    float distance = std::numeric_limits<float>::infinity();
    bool any = false;    // anything at all drawn on this ray
    bool hazed = false;  // a haze cylinder crossed it
  };
  Behind behind(const RayContext& ray, glm::vec3 background, const GeometryShading& shading,
                const RenderSettings& meshLighting) const;
  glm::vec3 over(const RayContext& ray, glm::vec3 under, float opaqueDistance, const GeometryShading& shading) const;

  // Which instances a ray meets, up to and with the nearest opaque one, as two hashes: of the
  // thin ones (lines, rays under 2 pixels wide, drawn as bands by GL) and of the rest. Rays
  // whose identity differs a little way apart straddle an outline (silhouette pixels: the
  // golden test exempts them from §8's max rule, docs/geometry-shading.md).
  struct RayIdentity {
    std::uint64_t thin = 0, solid = 0;
  };
  // withBackground false: the background lines are left out (hidden by the volume pass).
  RayIdentity identity(glm::vec3 origin, glm::vec3 direction, float tMin, bool withBackground = true) const;

  const ShapeScene& shapes() const;
  std::size_t shapeCount() const;
  double buildMs() const { return buildMs_; }  // the whole build: conversion and BVH

  struct Batch;

 private:
  // The nearest hit in `layers` that GL draws too: a thin ray's round end cap reaches past its
  // band (which GL lengthens by only r·|v·w|), and the part beyond is passed through.
  ShapeHit nearestDrawn(glm::vec3 origin, glm::vec3 direction, unsigned layers, float tMin) const;
  bool drawnByGl(const ShapeHit& h, glm::vec3 origin, glm::vec3 direction) const;
  void drawnHitsAlong(glm::vec3 origin, glm::vec3 direction, unsigned layers, float tMin, float tMax,
                      std::vector<ShapeHit>& out) const;

  std::unique_ptr<ShapeScene> scene_;
  std::vector<Batch> batches_;           // by batch id
  std::vector<std::uint32_t> hazeRank_;  // each haze instance's place in the view's draw order
  const std::vector<MeshAsset>* meshes_ = nullptr;
  View view_;
  glm::vec3 lightWorld_{0.0f, 0.0f, 1.0f};
  glm::ivec2 viewSize_{1};
  float pixelScale_ = 0.0f;
  bool perspective_ = true;
  std::vector<PickablePanel> panels_;
  double buildMs_ = 0;
};

}  // namespace vvrt::engine
