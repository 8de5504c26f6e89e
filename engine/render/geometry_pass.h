// The geometry half of a frame: instanced cylinders, spheres, boxes, quads and lines from plain
// CPU structs (GeometryList, geometry_list.h), shaded with ambient + Lambert from a light that
// moves with the viewer. This file owns the pass; the instance layouts are instance_families.h's,
// what to draw (the teaching scene) is engine/scene's, binding and clearing the render target is
// the caller's.
//
// Order within a frame, so that the live volume raycast can composite against our depth:
//   drawOpaque(view)       translucent lines first (the floor grid: blended, no depth write, a
//                          background layer), then every instance with opacity 1, depth written;
//   <the volume pass>      reads that depth;
//   drawTransparent(view)  instances with opacity < 1 (the virtual screen, the grey box), sorted
//                          back to front by centre, depth tested, never written.
// draw(list, view) = upload(list) + drawOpaque + drawTransparent. For several views of one list
// (stereo), upload once and call the two draws per view.
//
// Spheres and cylinders are ray-cast impostors (a quad each; the fragment shader finds the true
// surface and writes its depth), so they are exactly round and cost two triangles each; cylinders
// only a few pixels wide (the rays) take a cheaper quad whose depth is the surface's to within
// the radius. Opaque spheres hidden behind nearer ones are left out per view (sphere_culling.h;
// the picture is the same to the bit, tests/engine/test_teaching_scene.cpp checks it).
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include <glm/glm.hpp>

#include "vvrt/engine/render/geometry_list.h"
#include "vvrt/engine/render/view.h"

namespace vvrt::engine {

// Shading shared by the lit families: c' = c·(ambient + diffuse·max(N·L, 0)) with L fixed in eye
// space (a headlight a little above and left of the eye, so spheres read as spheres and their
// brightest point is not a flat disc in the middle).
struct GeometryShading {
  float ambient = 0.3f;
  float diffuse = 0.7f;
  glm::vec3 lightDirectionEye{-0.3f, 0.45f, 1.0f};  // towards the light, normalised by the pass
  // The rays' and samples' contrasting rim (geometry_shading.glsl): 1 on, 0 off (the analytic
  // shading tests compare the plain shading).
  float contrastRim = 1.0f;
};

// How spheres are drawn: ray-cast impostors (the default), or 12×8 UV meshes (168 triangles
// each; kept for comparison and as the fallback where the impostor program fails to build).
enum class SphereDrawing { Impostor, Mesh };

// How cylinders are drawn: ray-cast impostors (the default: one screen-aligned quad each, the
// fragment shader intersects the true cylinder and writes its depth), or 8-sided meshes (the
// fallback where the impostor program fails to build, and the reference in the tests).
enum class CylinderDrawing { Impostor, Mesh };

struct GeometryPassStats {
  std::size_t opaqueInstances = 0;
  std::size_t transparentInstances = 0;
  int drawCalls = 0;
  std::size_t culledSpheres = 0;  // opaque spheres the last drawOpaque found hidden (or off-screen)
  double cullMs = 0;              // CPU time it took to find them
  // The last drawOpaque drew the haze near first, depth tested among itself (mostly one layer a
  // pixel); false: every haze fragment blended (a target that does not allow it), or no haze.
  bool hazeNearFirst = false;
};

class GeometryPass {
 public:
  // Builds the programs and meshes; needs a current context. A program that fails to build is
  // logged and its family is skipped (ready() false), the rest still draws.
  GeometryPass();
  ~GeometryPass();
  GeometryPass(const GeometryPass&) = delete;
  GeometryPass& operator=(const GeometryPass&) = delete;

  // Copies the list into instance buffers (opaque) and keeps the transparent instances for the
  // per-view sort.
  void upload(const GeometryList& list);
  // Draw into the currently bound framebuffer with view.viewport. They leave GL's defaults for
  // what they change: depth test, blending and culling off, depth writes on, vertex array 0.
  void drawOpaque(const View& view);
  void drawTransparent(const View& view);
  void draw(const GeometryList& list, const View& view);
  // Draws `list` over whatever the bound framebuffer already holds in view.viewport (its depth
  // there cleared first): the 3D view's gizmo, which must stay in sight inside the volume.
  void drawOver(const GeometryList& list, const View& view);

  void setSphereDrawing(SphereDrawing drawing);
  // Opaque sample spheres hidden behind nearer ones are left out per view, when there are many
  // (sphere_culling.h: the bounds are conservative, the picture does not change). On by
  // default; off draws them all.
  void setSphereCulling(bool on);
  void setCylinderDrawing(CylinderDrawing drawing);
  CylinderDrawing cylinderDrawing() const;

  bool ready() const;  // every program built
  // Whether the last upload had a haze (GeometryList::hazeCylinders): drawn without depth, the
  // volume must take the geometry's colour where there is no depth.
  bool hasHaze() const;
  GeometryShading& shading() { return shading_; }
  const GeometryPassStats& stats() const { return stats_; }  // of the last upload and draws

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  GeometryShading shading_;
  GeometryPassStats stats_;
};

}  // namespace vvrt::engine
