// Which opaque spheres of a list can show in a view, found on the CPU (no GL: testable alone).
//
// Sphere impostors write their depth, so llvmpipe shades every fragment of every quad before the
// depth test: 10^5 samples overlapping ray behind ray are tens of millions of fragments. Most of
// them are hidden behind nearer samples. Front to back (roughly: the order only decides how many
// are found), each sphere is tested against a grid of 2×2-pixel cells holding, per cell, a
// distance beyond which everything in the cell is hidden; a sphere that can show writes what its
// own disc hides into the cells inside it. Tiles of 4×4 cells hold their cells' largest value, so
// most hidden spheres are found on the tiles alone.
//
// Both bounds are conservative, so a culled sphere could not have changed a pixel: a sphere at
// distance D from the eye (perspective; orthographic: its depth, rays parallel) with radius r
//   - covers no pixel centre outside its projected centre ± (r·f·(1 + |x|/z)/(z − r) + 1) pixels
//     (f pixels per unit on the image plane, x its eye-space offset, z its depth), and no ray
//     reaches it before D − r;
//   - hides, in a cell whose pixel centres are all within δ pixels of its projected centre, all
//     beyond D − √(r² − ρ²) on every ray there, ρ = D·δ/f (two rays δ pixels apart on the image
//     plane differ by at most δ/f radians, so the ray passes within ρ of the centre).
// A sphere is culled when every cell its bounding box touches hides from nearer than its D − r,
// less a margin of 2 % of r and a few depth-buffer steps (so equal depths never decide). Spheres
// near the near or far plane are always kept and hide nothing; off-screen ones are dropped.
#pragma once

#include <cstdint>
#include <vector>

#include "vvrt/engine/render/geometry_list.h"
#include "vvrt/engine/render/view.h"

namespace vvrt::engine {

class SphereCulling {
 public:
  // Appends to `out`, in their original order, the spheres of `in` (all opaque) that can show in
  // `view` (a 24-bit depth buffer of view.viewport's size). The scratch buffers are kept between
  // calls, so culling every frame allocates nothing once it has run.
  void cull(const std::vector<SphereInstance>& in, const View& view, std::vector<SphereInstance>& out);

 private:
  // A sphere that touches the viewport: its eye distance, projected centre and half-extent, in
  // pixels.
  struct Candidate {
    float distance, x, y, extentX, extentY;
    std::uint32_t index;
  };
  // The view's projection as the bounds need it: viewport and grid sizes in pixels, cells and
  // tiles; pixels per unit on the image plane; the near and far planes and the depth buffer's
  // step. Not usable (nothing culled) for a degenerate projection.
  struct Frame {
    int width = 1, height = 1, cellsX = 0, cellsY = 0, tilesX = 0, tilesY = 0;
    bool perspective = false, usable = false;
    float fx = 0, fy = 0, f = 0, nearPlane = 0, farPlane = 0, depthStep = 0;
  };
  static Frame frameOf(const View& view);

  // The steps take the Frame by value: a copy of their own, which the stores into the grids
  // cannot alias, so its fields stay in registers (by reference the culling was ~5 % slower).
  void project(const std::vector<SphereInstance>& in, const View& view, Frame frame);
  void sortFrontToBack();
  void testAndHide(const std::vector<SphereInstance>& in, Frame frame);
  // Lowers the cells inside the candidate's disc to what it hides there, and their tiles.
  void hideBehind(const Candidate& c, float radius, Frame frame);

  std::vector<float> cells_, tiles_;
  std::vector<std::uint8_t> keep_;
  std::vector<Candidate> candidates_, sorted_;
  std::vector<std::uint32_t> bucketStart_;
  float nearest_ = 0.0f, farthest_ = 0.0f;
};

}  // namespace vvrt::engine
