// The geometry pass: one program per primitive family (cylinders, spheres, matrix-placed meshes,
// lines), one instanced draw per family and pass, a per-view back-to-front sort of the few
// transparent instances. GLSL 3.30 so it runs on the 3.3 fallback context as well.
//
// Spheres are ray-cast impostors: one quad per instance that covers the sphere's projection, a
// fragment shader that intersects the eye ray with the sphere, discards misses and writes the
// hit's depth and normal. Sample spheres are most of the teaching scene (10^5 of them), and a
// 12×8 mesh costs 168 triangles each where the impostor costs 2 and is exactly round.
//
// What keeps 10^5 samples interactive on llvmpipe (docs/performance.md has the figures):
//   - cylinders are one quad each too: the ray-cast impostor for thick ones, and for the thin
//     ones (nearly every ray: 1–4 pixels wide) a quad with analytic shading across its width and
//     no per-fragment depth, so that llvmpipe tests depth before shading;
//   - the opaque spheres that nearer spheres hide are found on the CPU per view and left out
//     (conservatively: the picture does not change), and the visible set is kept while the view
//     and the spheres stay;
//   - spheres are drawn before the rays, so what they hide of the rays is never shaded;
//   - an unchanged family is not uploaded again (the teaching scene is rebuilt every frame).
#include "vvrt/engine/render/geometry_pass.h"

#include <glad/gl.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>

#include "vvrt/engine/gl/gl_check.h"
#include "vvrt/engine/gl/gl_log.h"
#include "vvrt/engine/gl/shader.h"
#include "vvrt/engine/render/instance_families.h"
#include "vvrt/engine/render/mesh.h"

namespace vvrt::embedded {
extern const std::string_view geometryShading;
extern const std::string_view geometryMeshFragment;
extern const std::string_view geometryCommonVertex;
extern const std::string_view geometryMeshVertex;
extern const std::string_view geometryLineVertex;
extern const std::string_view geometrySphereMeshVertex;
extern const std::string_view geometryCylinderMeshVertex;
extern const std::string_view geometrySphereImpostorVertex;
extern const std::string_view geometrySphereImpostorFragment;
extern const std::string_view geometryImpostorCommonVertex;
extern const std::string_view geometryCylinderImpostorVertex;
extern const std::string_view geometryCylinderImpostorFragment;
extern const std::string_view geometryThinCylinderVertex;
extern const std::string_view geometryThinCylinderFragment;
}  // namespace vvrt::embedded

namespace vvrt::engine {

using namespace geometry;  // the instance families: Family, kStride, kLit, centreOf, ...

namespace {

enum Program {
  kCylinderProgram,
  kSphereProgram,
  kMeshProgram,
  kLineProgram,
  kSphereMeshProgram,
  kCylinderMeshProgram,
  kThinCylinderProgram,
  kProgramCount
};

constexpr std::array<Program, kFamilyCount> kProgramOf = {kCylinderProgram, kSphereProgram, kMeshProgram,
                                                          kMeshProgram,     kLineProgram,   kLineProgram};

// Cylinders whose ends' radii are at most this many pixels take the thin program (no per-fragment
// depth; see geometry_thin_cylinder.vert), the rest the ray-cast impostor.
constexpr float kThinCylinderPixels = 2.0f;

// ---- hidden sample spheres ----------------------------------------------------------------------

// Sphere impostors write their depth, so llvmpipe shades every fragment of every quad before the
// depth test: 10^5 samples overlapping ray behind ray are tens of millions of fragments. Most of
// them are hidden behind nearer samples, and those are found on the CPU per view: front to back
// (roughly: the order only decides how many are found), each sphere is tested against a grid of
// 4×4-pixel cells holding, per cell, a distance beyond which everything in the cell is hidden;
// a sphere that can show writes what its own disc hides into the cells inside it.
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
// near the near or far plane, and off-screen ones' absence, are handled apart: the former are
// always drawn and hide nothing, the latter are dropped.
constexpr int kCullCell = 2;
// Tiles of kTileCells² cells hold their cells' largest value: most hidden spheres are found on
// them alone.
constexpr int kTileCells = 4;
// Below this many opaque spheres the pass draws them all (the culling costs ~50 ns a sphere).
constexpr std::size_t kCullFrom = 2048;

struct SphereCulling {
  std::vector<float> cells, tiles;
  std::vector<std::uint8_t> keep;
  struct Candidate {
    float distance, x, y, extentX, extentY;
    std::uint32_t index;
  };
  std::vector<Candidate> candidates, sorted;
  std::vector<std::uint32_t> bucketStart;
};

// Appends to `out`, in their original order, the spheres of `in` that can show in `view`.
void cullHiddenSpheres(const std::vector<SphereInstance>& in, const View& view, SphereCulling& s,
                       std::vector<SphereInstance>& out) {
  const int W = std::max(view.viewport.z, 1), H = std::max(view.viewport.w, 1);
  const glm::mat4& P = view.projection;
  const bool perspective = P[2][3] != 0.0f;
  const float fx = 0.5f * float(W) * std::abs(P[0][0]), fy = 0.5f * float(H) * std::abs(P[1][1]);
  const float f = std::min(fx, fy);
  // Near and far planes and the depth buffer's step (24 bits; NDC step 2^-23) from the projection.
  float nearPlane = 0, farPlane = 0, step = 0;
  if (perspective) {
    nearPlane = P[3][2] / (P[2][2] - 1.0f);
    farPlane = P[3][2] / (P[2][2] + 1.0f);
    step = std::ldexp(1.0f, -23) / std::abs(P[3][2]);  // × depth²
  } else {
    nearPlane = (1.0f + P[3][2]) / P[2][2];
    farPlane = (P[3][2] - 1.0f) / P[2][2];
    step = std::ldexp(1.0f, -23) / std::abs(P[2][2]);
  }
  const bool usable = std::isfinite(nearPlane) && std::isfinite(farPlane) && farPlane > nearPlane && f > 0.0f &&
                      (!perspective || nearPlane > 0.0f);
  if (!usable) {
    out.insert(out.end(), in.begin(), in.end());
    return;
  }
  // 1. Project: always-drawn, dropped (off-screen) or a candidate.
  s.keep.assign(in.size(), 1);
  s.candidates.clear();
  float nearest = INFINITY, farthest = 0.0f;
  for (std::size_t i = 0; i < in.size(); ++i) {
    const SphereInstance& sp = in[i];
    const glm::vec4 C = view.view * glm::vec4(sp.centre, 1.0f);
    const float depth = -C.z, r = sp.radius;
    if (!(r > 0.0f) || !(depth - r > 1.01f * nearPlane) || !(depth + r < 0.99f * farPlane)) continue;
    const glm::vec4 clip = P * C;
    const float x = (clip.x / clip.w * 0.5f + 0.5f) * float(W), y = (clip.y / clip.w * 0.5f + 0.5f) * float(H);
    float ex = fx * r + 1.0f, ey = fy * r + 1.0f, distance = depth;
    if (perspective) {
      ex = fx * r * (1.0f + std::abs(C.x) / depth) / (depth - r) + 1.0f;
      ey = fy * r * (1.0f + std::abs(C.y) / depth) / (depth - r) + 1.0f;
      distance = glm::length(glm::vec3(C));
    }
    if (!(x + ex >= 0.0f && x - ex <= float(W) && y + ey >= 0.0f && y - ey <= float(H))) {
      s.keep[i] = 0;  // off-screen (NaN positions are kept)
      if (std::isnan(x) || std::isnan(y)) s.keep[i] = 1;
      continue;
    }
    s.candidates.push_back({distance, x, y, ex, ey, std::uint32_t(i)});
    nearest = std::min(nearest, distance);
    farthest = std::max(farthest, distance);
  }
  // 2. Roughly front to back: a counting sort on distance.
  const std::size_t n = s.candidates.size();
  const std::size_t buckets = std::clamp<std::size_t>(n / 4, 1, 4096);
  const float scale = farthest > nearest ? float(buckets - 1) / (farthest - nearest) : 0.0f;
  const auto bucketOf = [&](float d) { return std::min(buckets - 1, std::size_t((d - nearest) * scale)); };
  s.bucketStart.assign(buckets + 1, 0);
  for (const auto& c : s.candidates) ++s.bucketStart[bucketOf(c.distance) + 1];
  for (std::size_t b = 0; b < buckets; ++b) s.bucketStart[b + 1] += s.bucketStart[b];
  s.sorted.resize(n);
  for (const auto& c : s.candidates) s.sorted[s.bucketStart[bucketOf(c.distance)]++] = c;
  // 3. Test, then let the visible ones hide.
  const int cw = (W + kCullCell - 1) / kCullCell, ch = (H + kCullCell - 1) / kCullCell;
  const int tw = (cw + kTileCells - 1) / kTileCells, th = (ch + kTileCells - 1) / kTileCells;
  s.cells.assign(std::size_t(cw) * std::size_t(ch), INFINITY);
  s.tiles.assign(std::size_t(tw) * std::size_t(th), INFINITY);
  const auto cellRange = [](float lo, float hi, int count, int& a, int& b) {
    a = std::max(0, int(std::floor(lo / float(kCullCell))));
    b = std::min(count - 1, int(std::floor(hi / float(kCullCell))));
  };
  for (const auto& c : s.sorted) {
    const float r = in[c.index].radius;
    const float depthStep = perspective ? step * c.distance * c.distance : step;
    const float front = c.distance - r - (0.02f * r + 4.0f * depthStep);
    int x0, x1, y0, y1;
    cellRange(c.x - c.extentX, c.x + c.extentX, cw, x0, x1);
    cellRange(c.y - c.extentY, c.y + c.extentY, ch, y0, y1);
    if (!(x0 <= x1 && y0 <= y1)) continue;  // no pixel of the viewport (kept)
    bool tilesHide = true;
    for (int ty = y0 / kTileCells; ty <= y1 / kTileCells && tilesHide; ++ty) {
      const float* row = &s.tiles[std::size_t(ty) * std::size_t(tw)];
      for (int tx = x0 / kTileCells; tx <= x1 / kTileCells; ++tx) {
        if (!(row[tx] < front)) {
          tilesHide = false;
          break;
        }
      }
    }
    if (tilesHide) {
      s.keep[c.index] = 0;
      continue;
    }
    bool hidden = true;
    for (int cy = y0; cy <= y1 && hidden; ++cy) {
      const float* row = &s.cells[std::size_t(cy) * std::size_t(cw)];
      for (int cx = x0; cx <= x1; ++cx) {
        if (!(row[cx] < front)) {
          hidden = false;
          break;
        }
      }
    }
    if (hidden) {
      s.keep[c.index] = 0;
      continue;
    }
    const float inner = perspective ? f * r / c.distance : f * r;  // pixels
    const float toRho2 = perspective ? (c.distance / f) * (c.distance / f) : 1.0f / (f * f);
    const float sphereFront = c.distance - r;  // no cell can get below this from this sphere
    cellRange(c.x - inner, c.x + inner, cw, x0, x1);
    cellRange(c.y - inner, c.y + inner, ch, y0, y1);
    bool lowered = false;
    for (int cy = y0; cy <= y1; ++cy) {
      const float py0 = float(cy * kCullCell) + 0.5f, py1 = float(std::min((cy + 1) * kCullCell, H)) - 0.5f;
      const float dy = std::max(std::abs(py0 - c.y), std::abs(py1 - c.y));
      float* row = &s.cells[std::size_t(cy) * std::size_t(cw)];
      for (int cx = x0; cx <= x1; ++cx) {
        if (row[cx] <= sphereFront) continue;  // already hidden from nearer than this sphere could
        const float px0 = float(cx * kCullCell) + 0.5f, px1 = float(std::min((cx + 1) * kCullCell, W)) - 0.5f;
        const float dx = std::max(std::abs(px0 - c.x), std::abs(px1 - c.x));
        const float rho2 = (dx * dx + dy * dy) * toRho2;
        if (rho2 >= r * r) continue;
        const float hides = c.distance - std::sqrt(r * r - rho2);
        if (hides < row[cx]) {
          row[cx] = hides;
          lowered = true;
        }
      }
    }
    // The tiles those cells lie in: their largest cell again.
    if (!lowered || x0 > x1 || y0 > y1) continue;
    for (int ty = y0 / kTileCells; ty <= y1 / kTileCells; ++ty) {
      for (int tx = x0 / kTileCells; tx <= x1 / kTileCells; ++tx) {
        float largest = 0.0f;
        const int cx1 = std::min(cw, (tx + 1) * kTileCells), cy1 = std::min(ch, (ty + 1) * kTileCells);
        for (int cy = ty * kTileCells; cy < cy1; ++cy) {
          const float* row = &s.cells[std::size_t(cy) * std::size_t(cw)];
          for (int cx = tx * kTileCells; cx < cx1; ++cx) largest = std::max(largest, row[cx]);
        }
        s.tiles[std::size_t(ty) * std::size_t(tw) + std::size_t(tx)] = largest;
      }
    }
  }
  for (std::size_t i = 0; i < in.size(); ++i) {
    if (s.keep[i]) out.push_back(in[i]);
  }
}

}  // namespace

struct GeometryPass::Impl {
  std::array<gl::ShaderProgram, kProgramCount> programs{
      gl::ShaderProgram("geometry-cylinders"), gl::ShaderProgram("geometry-sphere-impostors"),
      gl::ShaderProgram("geometry-meshes"), gl::ShaderProgram("geometry-lines"),
      gl::ShaderProgram("geometry-sphere-meshes"), gl::ShaderProgram("geometry-cylinder-meshes"),
      gl::ShaderProgram("geometry-thin-cylinders")};
  std::array<Mesh, kFamilyCount> meshes;  // spheres: the impostor quad
  Mesh sphereMesh;                        // the mesh path's UV sphere
  Mesh cylinderMesh;                      // the mesh path's 8-sided cylinder
  SphereDrawing sphereDrawing = SphereDrawing::Impostor;
  CylinderDrawing cylinderDrawing = CylinderDrawing::Impostor;
  std::array<GLuint, kFamilyCount> opaqueBuffers{};
  std::array<GLuint, kFamilyCount> transparentBuffers{};
  // Opaque instances are uploaded; transparent ones stay here for each view's sort.
  std::array<std::size_t, kFamilyCount> opaqueCounts{};
  std::vector<CylinderInstance> transparentCylinders;
  std::vector<SphereInstance> transparentSpheres;
  std::array<std::vector<MeshInstance>, kFamilyCount> transparentMeshes;  // boxes, quads, lines
  // Reused per view: the transparent draw order.
  struct Item {
    float distance2;
    Family family;
    std::uint32_t index;
  };
  std::vector<Item> items;

  // What each opaque buffer holds, to skip re-uploading an unchanged family (the teaching scene
  // is rebuilt every frame, and mostly the same).
  std::array<std::vector<unsigned char>, kFamilyCount> uploadedOpaque;
  std::array<bool, kFamilyCount> opaqueUploaded{};
  bool cullSpheres = true;
  SphereCulling culling;
  std::vector<SphereInstance> visibleSpheres;
  // The spheres last culled from, and a generation that changes with them; per view (two, for
  // stereo) the visible set found, in its own buffer, reused while view and spheres stay.
  std::vector<SphereInstance> culledFrom;
  std::uint64_t sphereGeneration = 1;
  struct CullSlot {
    glm::mat4 view{0.0f}, projection{0.0f};
    glm::ivec4 viewport{0};
    std::uint64_t generation = 0;
    GLuint buffer = 0;
    std::size_t visible = 0;
    std::uint64_t lastUse = 0;
  };
  std::array<CullSlot, 2> cullSlots;
  std::uint64_t cullUses = 0;

  // The slot holding `view`'s visible spheres, culled now if it has none for this generation.
  CullSlot& culledFor(const View& view, GeometryPassStats& stats) {
    ++cullUses;
    for (CullSlot& slot : cullSlots) {
      if (slot.generation == sphereGeneration && slot.viewport == view.viewport && slot.view == view.view &&
          slot.projection == view.projection) {
        slot.lastUse = cullUses;
        stats.culledSpheres = opaqueCounts[kSpheres] - slot.visible;
        return slot;
      }
    }
    CullSlot& slot = cullSlots[0].lastUse <= cullSlots[1].lastUse ? cullSlots[0] : cullSlots[1];
    visibleSpheres.clear();
    const auto start = std::chrono::steady_clock::now();
    cullHiddenSpheres(opaqueSpheres, view, culling, visibleSpheres);
    stats.cullMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    upload(slot.buffer, visibleSpheres.data(), visibleSpheres.size() * sizeof(SphereInstance));
    slot.view = view.view;
    slot.projection = view.projection;
    slot.viewport = view.viewport;
    slot.generation = sphereGeneration;
    slot.visible = visibleSpheres.size();
    slot.lastUse = cullUses;
    stats.culledSpheres = opaqueCounts[kSpheres] - slot.visible;
    return slot;
  }

  // Spheres are culled per view (and uploaded then) when there are many opaque impostors.
  bool cullingApplies() const { return cullSpheres && impostors() && opaqueCounts[kSpheres] >= kCullFrom; }

  void uploadOpaque(Family family, const void* data, std::size_t bytes) {
    std::vector<unsigned char>& last = uploadedOpaque[family];
    if (opaqueUploaded[family] && last.size() == bytes && (bytes == 0 || std::memcmp(last.data(), data, bytes) == 0)) {
      return;
    }
    upload(opaqueBuffers[family], data, bytes);
    const auto* begin = static_cast<const unsigned char*>(data);
    last.assign(begin, begin + bytes);
    opaqueUploaded[family] = true;
  }

  template <class T>
  void split(Family family, const std::vector<T>& all, std::vector<T>& transparent, std::vector<T>& opaque) {
    transparent.clear();
    opaque.clear();
    for (const T& t : all) (opacityOf(t) < 1.0f ? transparent : opaque).push_back(t);
    opaqueCounts[family] = opaque.size();
    if constexpr (std::is_same_v<T, SphereInstance>) {
      if (cullingApplies()) {  // culled and uploaded per view, in drawOpaque
        if (culledFrom.size() != opaque.size() ||
            std::memcmp(culledFrom.data(), opaque.data(), opaque.size() * sizeof(SphereInstance)) != 0) {
          culledFrom.assign(opaque.begin(), opaque.end());
          ++sphereGeneration;
        }
        return;
      }
    }
    uploadOpaque(family, opaque.data(), opaque.size() * sizeof(T));
  }

  static void upload(GLuint buffer, const void* data, std::size_t bytes) {
    glBindBuffer(GL_ARRAY_BUFFER, buffer);
    // Orphan, then fill: the driver need not wait for last frame's draws from this buffer.
    VVRT_GL_CHECK(glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(bytes), nullptr, GL_STREAM_DRAW));
    if (bytes > 0) glBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(bytes), data);
  }

  // Spheres as impostors unless switched off or their program failed to build.
  bool impostors() const {
    return sphereDrawing == SphereDrawing::Impostor && programs[kSphereProgram].state() == gl::ProgramState::Ready;
  }
  // Cylinders likewise.
  bool cylinderImpostors() const {
    return cylinderDrawing == CylinderDrawing::Impostor &&
           programs[kCylinderProgram].state() == gl::ProgramState::Ready &&
           programs[kThinCylinderProgram].state() == gl::ProgramState::Ready;
  }
  Program programIdFor(Family f) const {
    if (f == kSpheres && !impostors()) return kSphereMeshProgram;
    if (f == kCylinders && !cylinderImpostors()) return kCylinderMeshProgram;
    return kProgramOf[f];
  }
  gl::ShaderProgram& programFor(Family f) { return programs[programIdFor(f)]; }
  const Mesh& meshFor(Family f) const {
    if (f == kSpheres && !impostors()) return sphereMesh;
    if (f == kCylinders && !cylinderImpostors()) return cylinderMesh;
    return meshes[f];
  }
  // Closed meshes hide their back faces; quads, lines and impostors (a quad facing the eye) are
  // drawn from both sides.
  bool cullBackFaces(Family f) const {
    return f == kBoxes || (f == kSpheres && !impostors()) || (f == kCylinders && !cylinderImpostors());
  }

  // Scratch for the opaque halves (kept to reuse their capacity).
  std::vector<CylinderInstance> opaqueCylinders;
  std::vector<SphereInstance> opaqueSpheres;
  std::vector<MeshInstance> opaqueMeshes;
};

GeometryPass::GeometryPass() : impl_(std::make_unique<Impl>()) {
  // Each program: a shared vertex prelude and its own vertex body; shade() and its own fragment
  // body (engine/shaders/geometry_*, in Program's order).
  struct Sources {
    std::string_view common, vertex, fragment;
  };
  const std::string_view rasterised = embedded::geometryCommonVertex, impostor = embedded::geometryImpostorCommonVertex;
  const std::array<Sources, kProgramCount> sources = {{
      {impostor, embedded::geometryCylinderImpostorVertex, embedded::geometryCylinderImpostorFragment},
      {rasterised, embedded::geometrySphereImpostorVertex, embedded::geometrySphereImpostorFragment},
      {rasterised, embedded::geometryMeshVertex, embedded::geometryMeshFragment},
      {rasterised, embedded::geometryLineVertex, embedded::geometryMeshFragment},
      {rasterised, embedded::geometrySphereMeshVertex, embedded::geometryMeshFragment},
      {rasterised, embedded::geometryCylinderMeshVertex, embedded::geometryMeshFragment},
      {impostor, embedded::geometryThinCylinderVertex, embedded::geometryThinCylinderFragment},
  }};
  const std::string version = "#version 330 core";
  const std::string thinPixelsDefine = "#define THIN_PIXELS " + std::to_string(kThinCylinderPixels) + "\n";
  for (std::size_t p = 0; p < sources.size(); ++p) {
    const Sources& s = sources[p];
    impl_->programs[p].build(
        gl::ShaderStageSource{version, {thinPixelsDefine, std::string(s.common), std::string(s.vertex)}},
        gl::ShaderStageSource{version, {std::string(embedded::geometryShading), std::string(s.fragment)}});
  }
  // Cylinder impostors are quads; the mesh fallback has 8 sides (rays are a few pixels wide:
  // they look as round as 16 there, at half the triangles).
  impl_->meshes[kCylinders] = Mesh(makeQuadMesh());
  impl_->cylinderMesh = Mesh(makeCylinderMesh(8));
  impl_->meshes[kSpheres] = Mesh(makeQuadMesh());
  impl_->sphereMesh = Mesh(makeSphereMesh(12, 8));
  impl_->meshes[kBoxes] = Mesh(makeBoxMesh());
  impl_->meshes[kQuads] = Mesh(makeQuadMesh());
  impl_->meshes[kBoxEdges] = Mesh(makeBoxEdgesMesh());
  impl_->meshes[kGrids] = Mesh(makeGridMesh(GeometryList::kGridCells));
  glGenBuffers(kFamilyCount, impl_->opaqueBuffers.data());
  glGenBuffers(kFamilyCount, impl_->transparentBuffers.data());
  for (Impl::CullSlot& slot : impl_->cullSlots) glGenBuffers(1, &slot.buffer);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
}

GeometryPass::~GeometryPass() {
  if (!impl_) return;
  glDeleteBuffers(kFamilyCount, impl_->opaqueBuffers.data());
  glDeleteBuffers(kFamilyCount, impl_->transparentBuffers.data());
  for (Impl::CullSlot& slot : impl_->cullSlots) glDeleteBuffers(1, &slot.buffer);
}

bool GeometryPass::ready() const {
  return std::all_of(impl_->programs.begin(), impl_->programs.end(),
                     [](const gl::ShaderProgram& p) { return p.state() == gl::ProgramState::Ready; });
}

void GeometryPass::setSphereDrawing(SphereDrawing drawing) { impl_->sphereDrawing = drawing; }
void GeometryPass::setSphereCulling(bool on) { impl_->cullSpheres = on; }
bool GeometryPass::sphereCulling() const { return impl_->cullSpheres; }
SphereDrawing GeometryPass::sphereDrawing() const { return impl_->sphereDrawing; }
void GeometryPass::setCylinderDrawing(CylinderDrawing drawing) { impl_->cylinderDrawing = drawing; }
CylinderDrawing GeometryPass::cylinderDrawing() const { return impl_->cylinderDrawing; }

void GeometryPass::upload(const GeometryList& list) {
  Impl& m = *impl_;
  m.split(kCylinders, list.cylinders, m.transparentCylinders, m.opaqueCylinders);
  m.split(kSpheres, list.spheres, m.transparentSpheres, m.opaqueSpheres);
  m.split(kBoxes, list.boxes, m.transparentMeshes[kBoxes], m.opaqueMeshes);
  m.split(kQuads, list.quads, m.transparentMeshes[kQuads], m.opaqueMeshes);
  m.split(kBoxEdges, list.boxEdges, m.transparentMeshes[kBoxEdges], m.opaqueMeshes);
  m.split(kGrids, list.grids, m.transparentMeshes[kGrids], m.opaqueMeshes);
  // Translucent lines are the background layer: uploaded now, drawn first in drawOpaque.
  for (Family f : {kBoxEdges, kGrids}) {
    Impl::upload(m.transparentBuffers[f], m.transparentMeshes[f].data(),
                 m.transparentMeshes[f].size() * sizeof(MeshInstance));
  }
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  stats_ = {};
  for (std::size_t count : m.opaqueCounts) stats_.opaqueInstances += count;
  stats_.transparentInstances = m.transparentCylinders.size() + m.transparentSpheres.size();
  for (const auto& v : m.transparentMeshes) stats_.transparentInstances += v.size();
}

namespace {

// Per-view uniforms of one program; returns false when the program is unusable. Each program
// gets only the uniforms it reads (the others are compiled out, and setting them would warn):
// the pixel size for the cylinders' radius floor, uPerspective for them and the impostors, the
// inverse projection and viewport size for the cylinder impostors' screen-space quads.
bool useProgram(gl::ShaderProgram& program, Program id, const View& view, const GeometryShading& shading, bool lit,
                bool thickOnly = false) {
  if (!program.use()) return false;
  const bool pixelSized = id == kCylinderProgram || id == kCylinderMeshProgram || id == kThinCylinderProgram;
  const bool readsPerspective = pixelSized || id == kSphereProgram;
  program.setUniform("uView", view.view);
  program.setUniform("uProjection", view.projection);
  if (pixelSized) {
    const float height = float(std::max(view.viewport.w, 1));
    program.setUniform("uPixelScale", 2.0f / (std::abs(view.projection[1][1]) * height));
  }
  if (readsPerspective) program.setUniform("uPerspective", view.projection[2][3] != 0.0f ? 1 : 0);
  if (id == kCylinderProgram) {
    program.setUniform("uInverseProjection", glm::inverse(view.projection));
    program.setUniform("uViewportSize", glm::vec2(std::max(view.viewport.z, 1), std::max(view.viewport.w, 1)));
    program.setUniform("uThickOnly", thickOnly ? 1 : 0);
  }
  program.setUniform("uLit", lit ? 1 : 0);
  if (lit) {
    program.setUniform("uLightEye", glm::normalize(shading.lightDirectionEye));
    program.setUniform("uAmbient", shading.ambient);
    program.setUniform("uDiffuse", shading.diffuse);
  }
  return true;
}

void setCulling(bool cullBack) {
  if (cullBack) {
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
  } else {
    glDisable(GL_CULL_FACE);
  }
}

void restoreDefaults() {
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  glDisable(GL_DEPTH_TEST);
  glDepthMask(GL_TRUE);
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glUseProgram(0);
}

}  // namespace

void GeometryPass::drawOpaque(const View& view) {
  Impl& m = *impl_;
  stats_.drawCalls = 0;
  glViewport(view.viewport.x, view.viewport.y, view.viewport.z, view.viewport.w);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);

  // 1. Background lines (the floor grid): blended over the clear colour, no depth, so they never
  // hide an object or cut the volume's rays.
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  glDepthMask(GL_FALSE);
  for (Family f : {kGrids, kBoxEdges}) {
    const std::size_t n = m.transparentMeshes[f].size();
    if (n == 0 || !useProgram(m.programs[kLineProgram], kLineProgram, view, shading_, false)) continue;
    glBindVertexArray(m.meshes[f].vertexArray());
    pointInstanceAttributes(f, m.transparentBuffers[f], 0);
    m.meshes[f].drawInstanced(int(n));
    ++stats_.drawCalls;
  }

  // 2. Opaque instances, depth written: this is the depth the volume pass composites against.
  glDisable(GL_BLEND);
  glDepthMask(GL_TRUE);
  // Spheres first: the thin rays test depth before shading, so whatever the samples hide of them
  // costs no shading.
  stats_.culledSpheres = 0;
  stats_.cullMs = 0;
  for (Family f : {kSpheres, kBoxes, kQuads, kCylinders, kBoxEdges, kGrids}) {
    std::size_t n = m.opaqueCounts[f];
    GLuint buffer = m.opaqueBuffers[f];
    if (f == kSpheres && n > 0 && m.cullingApplies()) {
      const Impl::CullSlot& slot = m.culledFor(view, stats_);
      buffer = slot.buffer;
      n = slot.visible;
    }
    // Cylinder impostors: two programs over the same instances, the ray-cast one for the thick
    // cylinders and the thin one for the rest (each drops the other's in its vertex shader).
    const bool twoCylinderPrograms = f == kCylinders && m.cylinderImpostors();
    if (n == 0 || !useProgram(m.programFor(f), m.programIdFor(f), view, shading_, kLit[f], twoCylinderPrograms)) {
      continue;
    }
    setCulling(m.cullBackFaces(f));
    glBindVertexArray(m.meshFor(f).vertexArray());
    pointInstanceAttributes(f, buffer, 0);
    if (twoCylinderPrograms) {
      m.meshFor(f).drawInstanced(int(n));
      if (useProgram(m.programs[kThinCylinderProgram], kThinCylinderProgram, view, shading_, kLit[f])) {
        m.meshFor(f).drawInstanced(int(n));
        ++stats_.drawCalls;
      }
    } else {
      m.meshFor(f).drawInstanced(int(n));
    }
    ++stats_.drawCalls;
  }
  restoreDefaults();
}

void GeometryPass::drawTransparent(const View& view) {
  Impl& m = *impl_;
  // 1. Order: every transparent instance by its centre's distance from the eye, far first.
  const glm::vec3 eye = view.eyePosition();
  m.items.clear();
  const auto add = [&](Family f, std::size_t i, glm::vec3 centre) {
    const glm::vec3 d = centre - eye;
    m.items.push_back({glm::dot(d, d), f, std::uint32_t(i)});
  };
  for (std::size_t i = 0; i < m.transparentCylinders.size(); ++i) add(kCylinders, i, centreOf(m.transparentCylinders[i]));
  for (std::size_t i = 0; i < m.transparentSpheres.size(); ++i) add(kSpheres, i, centreOf(m.transparentSpheres[i]));
  for (Family f : {kBoxes, kQuads}) {
    for (std::size_t i = 0; i < m.transparentMeshes[f].size(); ++i) add(f, i, centreOf(m.transparentMeshes[f][i]));
  }
  if (m.items.empty()) return;
  std::stable_sort(m.items.begin(), m.items.end(),
                   [](const Impl::Item& a, const Impl::Item& b) { return a.distance2 > b.distance2; });

  // 2. Each family's instances uploaded in that order, so a run of consecutive items of one
  // family is a contiguous range of its buffer.
  std::array<std::size_t, kFamilyCount> position{};
  std::vector<std::uint32_t> slot(m.items.size());
  {
    std::vector<CylinderInstance> cylinders;
    std::vector<SphereInstance> spheres;
    std::array<std::vector<MeshInstance>, kFamilyCount> meshes;
    for (std::size_t k = 0; k < m.items.size(); ++k) {
      const Impl::Item& item = m.items[k];
      slot[k] = std::uint32_t(position[item.family]++);
      switch (item.family) {
        case kCylinders: cylinders.push_back(m.transparentCylinders[item.index]); break;
        case kSpheres: spheres.push_back(m.transparentSpheres[item.index]); break;
        default: meshes[item.family].push_back(m.transparentMeshes[item.family][item.index]); break;
      }
    }
    Impl::upload(m.transparentBuffers[kCylinders], cylinders.data(), cylinders.size() * sizeof(CylinderInstance));
    Impl::upload(m.transparentBuffers[kSpheres], spheres.data(), spheres.size() * sizeof(SphereInstance));
    for (Family f : {kBoxes, kQuads}) {
      Impl::upload(m.transparentBuffers[f], meshes[f].data(), meshes[f].size() * sizeof(MeshInstance));
    }
  }

  // 3. Draw the runs: blended, depth tested against the opaque pass, not written (the grey box
  // must not hide the rays inside it, nor the screen the rays behind it).
  glViewport(view.viewport.x, view.viewport.y, view.viewport.z, view.viewport.w);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_FALSE);
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  for (std::size_t k = 0; k < m.items.size();) {
    const Family f = m.items[k].family;
    std::size_t end = k + 1;
    while (end < m.items.size() && m.items[end].family == f) ++end;
    if (useProgram(m.programFor(f), m.programIdFor(f), view, shading_, kLit[f])) {
      glBindVertexArray(m.meshFor(f).vertexArray());
      pointInstanceAttributes(f, m.transparentBuffers[f], slot[k]);
      const int count = int(end - k);
      if (f == kBoxes) {
        // A box seen through itself: its far faces first, then its near ones.
        glEnable(GL_CULL_FACE);
        glCullFace(GL_FRONT);
        m.meshes[f].drawInstanced(count);
        glCullFace(GL_BACK);
        m.meshes[f].drawInstanced(count);
        stats_.drawCalls += 2;
      } else {
        setCulling(m.cullBackFaces(f));
        m.meshFor(f).drawInstanced(count);
        ++stats_.drawCalls;
      }
    }
    k = end;
  }
  restoreDefaults();
}

void GeometryPass::draw(const GeometryList& list, const View& view) {
  upload(list);
  drawOpaque(view);
  drawTransparent(view);
}

}  // namespace vvrt::engine
