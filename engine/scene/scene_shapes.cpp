// The teaching scene's geometry in one Embree scene (scene_shapes.h), and how a pixel's ray
// sees it: the geometry pass's layers (engine/render/geometry_pass.cpp) in the pass's order,
// each hit shaded by geometry_shading_core.glsl (docs/geometry-shading.md).
#include "vvrt/engine/scene/scene_shapes.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <functional>
#include <tuple>
#include <utility>

#include "vvrt/engine/render/mesh.h"
#include "vvrt/raycast/geometry_shading.h"
#include "vvrt/raycast/mesh_scene.h"

namespace vvrt::engine {

const char* toString(PickKind kind) {
  switch (kind) {
    case PickKind::Nothing: return "nothing";
    case PickKind::Sample: return "sample";
    case PickKind::Ray: return "ray";
    case PickKind::ScreenPixel: return "screen pixel";
    case PickKind::Mesh: return "mesh";
    case PickKind::Panel: return "panel";
    case PickKind::Geometry: return "geometry";
  }
  return "?";
}

// What a batch's shapes are: which family they came from, and per shape what shading needs.
enum class Source : std::uint8_t { Cylinder, Haze, Sphere, Box, Quad, QuadPick, BoxEdge, Grid, Mesh, Panel, RayHalo };

struct SceneShapes::Batch {
  Source source = Source::Cylinder;
  bool transparent = false;
  std::vector<std::uint32_t> owner;  // shape → instance (boxes: 12 triangles, quads: 2, lines: many)
  std::vector<InstanceTag> tags;     // per instance
  std::vector<glm::vec4> colour;     // per instance
  std::vector<glm::vec4> ends;       // cylinders: floored A, rA, B, rB (2 per instance); spheres: C, r
  std::vector<glm::mat4> transform;  // boxes, quads
  std::vector<std::uint8_t> thin;    // cylinders: under the pass's thin-cylinder threshold
  int mesh = -1, part = -1;
};

namespace {
constexpr unsigned kNoBatch = ~0u;
// The geometry pass's thin-cylinder threshold (geometry_pass.cpp kThinCylinderPixels).
constexpr float kThinPixels = 2.0f;

glm::vec3 quantise(glm::vec3 c) { return glm::floor(glm::clamp(c, 0.0f, 1.0f) * 255.0f + 0.5f) / 255.0f; }
glm::vec3 blend(glm::vec3 under, glm::vec4 src) { return quantise(glm::vec3(src) * src.w + under * (1.0f - src.w)); }
glm::vec3 across(glm::vec3 w, glm::vec3 v) {
  const glm::vec3 s = glm::cross(w, v);
  const float l = glm::length(s);
  return l > 1e-6f ? s / l
                   : glm::normalize(glm::cross(w, std::abs(w.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0)));
}
}  // namespace

SceneShapes::SceneShapes() : scene_(std::make_unique<ShapeScene>()) {}
SceneShapes::~SceneShapes() = default;

const ShapeScene& SceneShapes::shapes() const { return *scene_; }
std::size_t SceneShapes::shapeCount() const { return scene_->shapeCount(); }

void SceneShapes::build(const GeometryList& list, const std::vector<MeshAsset>* meshes, const View& view,
                        const std::vector<PickablePanel>& panels, const SceneShapesOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  scene_->clear(options.build);
  batches_.clear();
  meshes_ = meshes;
  panels_ = panels;
  view_ = view;
  viewSize_ = glm::max(glm::ivec2(view.viewport.z, view.viewport.w), glm::ivec2(1));
  pixelScale_ = 2.0f / (std::abs(view.projection[1][1]) * float(viewSize_.y));
  perspective_ = view.projection[2][3] != 0.0f;
  const glm::mat4 V = view.view;
  // World size of a pixel at a point (geometry_common.vert's worldPerPixel).
  const auto perPixel = [&](glm::vec3 p) {
    return perspective_ ? pixelScale_ * std::max(-(V * glm::vec4(p, 1.0f)).z, 0.0f) : pixelScale_;
  };
  const auto add = [&](unsigned id, Batch b) {
    if (id == kNoBatch) return;
    if (batches_.size() <= id) batches_.resize(id + 1);
    batches_[id] = std::move(b);
  };
  const auto tagOf = [](const std::vector<InstanceTag>& tags, std::size_t i) {
    return i < tags.size() ? tags[i] : InstanceTag{};
  };

  // Rays: cones with the pass's radius floor, opaque or translucent by their colour; haze; and
  // a pick halo around each (picking only).
  std::vector<glm::vec4> haloEnds;
  Batch halo;
  halo.source = Source::RayHalo;
  const auto cylinders = [&](const std::vector<CylinderInstance>& all, const std::vector<InstanceTag>& tags,
                             Source source, bool transparent, unsigned layers) {
    Batch b;
    b.source = source;
    b.transparent = transparent;
    std::vector<glm::vec4> ends;
    for (std::size_t i = 0; i < all.size(); ++i) {
      const CylinderInstance& c = all[i];
      if (source != Source::Haze && (c.colour.w < 1.0f) != transparent) continue;
      const float rA = std::max(c.radius, c.minPixelRadius * perPixel(c.start));
      const float rB = std::max(c.radius, c.minPixelRadius * perPixel(c.end));
      b.owner.push_back(std::uint32_t(b.colour.size()));
      b.tags.push_back(tagOf(tags, i));
      b.colour.push_back(c.colour);
      b.thin.push_back(rA <= kThinPixels * perPixel(c.start) && rB <= kThinPixels * perPixel(c.end) ? 1 : 0);
      b.ends.push_back(glm::vec4(c.start, rA));
      b.ends.push_back(glm::vec4(c.end, rB));
      halo.owner.push_back(std::uint32_t(halo.tags.size()));
      halo.tags.push_back(tagOf(tags, i));
      haloEnds.push_back(glm::vec4(c.start, std::max(rA, options.rayPickRadius)));
      haloEnds.push_back(glm::vec4(c.end, std::max(rB, options.rayPickRadius)));
    }
    ends = b.ends;
    add(scene_->addCones(ends, layers), std::move(b));
  };
  cylinders(list.cylinders, list.cylinderTags, Source::Cylinder, false, kShapeOpaque);
  cylinders(list.cylinders, list.cylinderTags, Source::Cylinder, true, kShapeTransparent);
  cylinders(list.hazeCylinders, list.hazeTags, Source::Haze, true, kShapeHaze);
  // The haze's draw order in this view (GeometryPass draws it near first): each instance's place.
  std::vector<std::uint32_t> order;
  hazeDrawOrder(list.hazeCylinders, view.eyePosition(), order);
  hazeRank_.assign(order.size(), 0);
  for (std::size_t k = 0; k < order.size(); ++k) hazeRank_[order[k]] = std::uint32_t(k);
  add(scene_->addCones(haloEnds, kShapePickable), std::move(halo));

  for (bool transparent : {false, true}) {
    Batch b;
    b.source = Source::Sphere;
    b.transparent = transparent;
    for (std::size_t i = 0; i < list.spheres.size(); ++i) {
      const SphereInstance& s = list.spheres[i];
      if ((s.colour.w < 1.0f) != transparent) continue;
      b.owner.push_back(std::uint32_t(b.colour.size()));
      b.tags.push_back(tagOf(list.sphereTags, i));
      b.colour.push_back(s.colour);
      b.ends.push_back(glm::vec4(s.centre, s.radius));
    }
    const std::vector<glm::vec4> spheres = b.ends;
    add(scene_->addSpheres(spheres, (transparent ? kShapeTransparent : kShapeOpaque) | kShapePickable), std::move(b));
  }

  // Boxes and quads: their unit meshes under each instance's matrix.
  const auto triangles = [&](const std::vector<MeshInstance>& all, const std::vector<InstanceTag>* tags,
                             const MeshData& unit, Source source) {
    for (bool transparent : {false, true}) {
      Batch b;
      b.source = source;
      b.transparent = transparent;
      std::vector<glm::vec3> positions;
      std::vector<unsigned> indices;
      const std::size_t perInstance = unit.indices.size() / 3;
      for (std::size_t i = 0; i < all.size(); ++i) {
        const MeshInstance& m = all[i];
        if ((m.colour.w < 1.0f) != transparent) continue;
        const auto base = unsigned(positions.size());
        for (const glm::vec3& p : unit.positions) {
          const glm::vec4 w = m.transform * glm::vec4(p, 1.0f);
          positions.push_back(glm::vec3(w) / w.w);
        }
        for (std::uint32_t k : unit.indices) indices.push_back(base + k);
        for (std::size_t k = 0; k < perInstance; ++k) b.owner.push_back(std::uint32_t(b.colour.size()));
        b.tags.push_back(tags ? tagOf(*tags, i) : InstanceTag{});
        b.colour.push_back(m.colour);
        b.transform.push_back(m.transform);
      }
      // Quads are picked through their widened copy (QuadPick), boxes as they are.
      const unsigned pickable = source == Source::Quad ? 0u : kShapePickable;
      add(scene_->addTriangles(positions, indices, (transparent ? kShapeTransparent : kShapeOpaque) | pickable),
          std::move(b));
    }
  };
  triangles(list.boxes, nullptr, makeBoxMesh(), Source::Box);
  triangles(list.quads, &list.quadTags, makeQuadMesh(), Source::Quad);
  {
    // The screen's quads for picking only, widened over the gaps between them.
    Batch b;
    b.source = Source::QuadPick;
    const MeshData unit = makeQuadMesh();
    std::vector<glm::vec3> positions;
    std::vector<unsigned> indices;
    for (std::size_t i = 0; i < list.quads.size(); ++i) {
      const auto base = unsigned(positions.size());
      glm::mat4 m = list.quads[i].transform;
      m[0] *= options.quadPickScale;
      m[1] *= options.quadPickScale;
      for (const glm::vec3& p : unit.positions) {
        const glm::vec4 w = m * glm::vec4(p, 1.0f);
        positions.push_back(glm::vec3(w) / w.w);
      }
      for (std::uint32_t k : unit.indices) indices.push_back(base + k);
      for (std::size_t k = 0; k < unit.indices.size() / 3; ++k) b.owner.push_back(std::uint32_t(i));
      b.tags.push_back(tagOf(list.quadTags, i));
    }
    add(scene_->addTriangles(positions, indices, kShapePickable), std::move(b));
  }

  // Lines: ribbons `linePixels` wide; opaque ones hide what is behind, translucent ones are the
  // background layer (the pass draws them first, without depth).
  const auto lines = [&](const std::vector<MeshInstance>& all, const MeshData& unit, Source source) {
    for (bool transparent : {false, true}) {
      Batch b;
      b.source = source;
      b.transparent = transparent;
      std::vector<glm::vec4> ends;
      for (std::size_t i = 0; i < all.size(); ++i) {
        const MeshInstance& m = all[i];
        if ((m.colour.w < 1.0f) != transparent) continue;
        for (std::size_t k = 0; k + 1 < unit.indices.size(); k += 2) {
          const glm::vec4 a = m.transform * glm::vec4(unit.positions[unit.indices[k]], 1.0f);
          const glm::vec4 c = m.transform * glm::vec4(unit.positions[unit.indices[k + 1]], 1.0f);
          if (!(a.w > 0.0f) || !(c.w > 0.0f)) continue;  // through infinity: not a segment we can place
          const glm::vec3 pa = glm::vec3(a) / a.w, pc = glm::vec3(c) / c.w;
          ends.push_back(glm::vec4(pa, 0.5f * options.linePixels * perPixel(pa)));
          ends.push_back(glm::vec4(pc, 0.5f * options.linePixels * perPixel(pc)));
          b.owner.push_back(std::uint32_t(b.colour.size()));
        }
        b.tags.push_back(InstanceTag{});
        b.colour.push_back(m.colour);
      }
      add(scene_->addRibbons(ends, transparent ? kShapeBackground : kShapeOpaque), std::move(b));
    }
  };
  lines(list.boxEdges, makeBoxEdgesMesh(), Source::BoxEdge);
  lines(list.grids, makeGridMesh(GeometryList::kGridCells), Source::Grid);

  if (meshes) {
    for (std::size_t m = 0; m < meshes->size(); ++m) {
      for (std::size_t p = 0; p < (*meshes)[m].parts.size(); ++p) {
        const MeshPart& part = (*meshes)[m].parts[p];
        Batch b;
        b.source = Source::Mesh;
        b.mesh = int(m);
        b.part = int(p);
        std::vector<unsigned> indices(part.indices.begin(),
                                      part.indices.begin() + std::ptrdiff_t(part.triangleCount() * 3));
        add(scene_->addTriangles(part.positions, indices, kShapeOpaque | kShapePickable), std::move(b));
      }
    }
  }
  {
    Batch b;
    b.source = Source::Panel;
    const MeshData unit = makeQuadMesh();
    std::vector<glm::vec3> positions;
    std::vector<unsigned> indices;
    for (std::size_t i = 0; i < panels.size(); ++i) {
      const auto base = unsigned(positions.size());
      for (const glm::vec3& p : unit.positions)
        positions.push_back(glm::vec3(panels[i].transform * glm::vec4(p, 1.0f)));
      for (std::uint32_t k : unit.indices) indices.push_back(base + k);
      for (std::size_t k = 0; k < unit.indices.size() / 3; ++k) b.owner.push_back(std::uint32_t(i));
      b.transform.push_back(panels[i].transform);
    }
    add(scene_->addTriangles(positions, indices, kShapePickable), std::move(b));
  }
  scene_->commit();
  buildMs_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

ScenePick SceneShapes::pick(glm::vec3 origin, glm::vec3 direction, int screenWidth) const {
  ScenePick p;
  const ShapeHit h = scene_->intersect(origin, direction, kShapePickable);
  if (!h.hit || h.batch >= batches_.size()) return p;
  const Batch& b = batches_[h.batch];
  p.distance = h.t;
  p.point = origin + h.t * direction;
  const std::uint32_t instance = h.index < b.owner.size() ? b.owner[h.index] : 0;
  if (instance < b.tags.size()) p.tag = b.tags[instance];
  switch (b.source) {
    case Source::Sphere: p.kind = p.tag.sample >= 0 ? PickKind::Sample : PickKind::Geometry; break;
    case Source::RayHalo: p.kind = p.tag.ray >= 0 ? PickKind::Ray : PickKind::Geometry; break;
    case Source::QuadPick: p.kind = p.tag.pixel >= 0 ? PickKind::ScreenPixel : PickKind::Geometry; break;
    case Source::Mesh:
      p.kind = PickKind::Mesh;
      p.mesh = b.mesh;
      break;
    case Source::Panel: {
      p.kind = PickKind::Panel;
      p.panel = int(instance);
      const glm::vec4 local = glm::inverse(panels_[instance].transform) * glm::vec4(p.point, 1.0f);
      p.panelUv = glm::clamp(glm::vec2(0.5f * (local.x + 1.0f), 0.5f * (1.0f - local.y)), 0.0f, 1.0f);
      break;
    }
    default: p.kind = PickKind::Geometry; break;
  }
  if (p.tag.pixel >= 0 && screenWidth > 0) p.pixel = glm::ivec2(p.tag.pixel % screenWidth, p.tag.pixel / screenWidth);
  return p;
}

bool SceneShapes::drawnByGl(const ShapeHit& h, glm::vec3 origin, glm::vec3 direction) const {
  if (h.batch >= batches_.size()) return false;
  const Batch& b = batches_[h.batch];
  if (b.source != Source::Cylinder && b.source != Source::Haze) return true;
  const std::uint32_t i = b.owner[h.index];
  if (i >= b.thin.size() || !b.thin[i]) return true;
  const glm::vec3 A(b.ends[2 * i]), B(b.ends[2 * i + 1]);
  const float len = glm::length(B - A);
  if (!(len > 0.0f)) return true;
  const glm::vec3 w = (B - A) / len;
  // Along the axis as GL's band covers it: where the ray crosses the band's plane (the axis and
  // S across it, facing the eye; the band's corners are pulled towards the eye along their own
  // line of sight, which moves nothing on screen). Embree's hit point lies on the round tube up
  // to r in front of that plane, and measured there s is off by up to r·|v·w| at an end.
  const glm::vec3 S = across(w, glm::normalize(origin - 0.5f * (A + B))), n = glm::cross(S, w);
  const float dn = glm::dot(direction, n);
  const glm::vec3 P =
      std::abs(dn) > 1e-6f ? origin + (glm::dot(A - origin, n) / dn) * direction : origin + h.t * direction;
  const float s = glm::dot(P - A, w);
  const float capA = b.ends[2 * i].w * std::abs(glm::dot(glm::normalize(origin - A), w));
  const float capB = b.ends[2 * i + 1].w * std::abs(glm::dot(glm::normalize(origin - B), w));
  return s >= -capA && s <= len + capB;
}

ShapeHit SceneShapes::nearestDrawn(glm::vec3 origin, glm::vec3 direction, unsigned layers, float tMin) const {
  float from = tMin;
  for (int k = 0; k < 16; ++k) {
    const ShapeHit h = scene_->intersect(origin, direction, layers, from);
    if (!h.hit || drawnByGl(h, origin, direction)) return h;
    from = std::nextafter(h.t + std::abs(h.t) * 1e-6f, std::numeric_limits<float>::infinity());
  }
  return ShapeHit{};
}

void SceneShapes::drawnHitsAlong(glm::vec3 origin, glm::vec3 direction, unsigned layers, float tMin, float tMax,
                                 std::vector<ShapeHit>& out) const {
  scene_->hitsAlong(origin, direction, layers, tMin, tMax, 64, out);
  out.erase(std::remove_if(out.begin(), out.end(), [&](const ShapeHit& h) { return !drawnByGl(h, origin, direction); }),
            out.end());
}

SceneShapes::RayIdentity SceneShapes::identity(glm::vec3 origin, glm::vec3 direction, float tMin,
                                               bool withBackground) const {
  RayIdentity id;
  const ShapeHit opaque = nearestDrawn(origin, direction, kShapeOpaque, tMin);
  std::vector<ShapeHit> hits;
  drawnHitsAlong(origin, direction,
                 kShapeOpaque | kShapeTransparent | kShapeHaze | (withBackground ? kShapeBackground : 0u), tMin,
                 opaque.hit ? opaque.t : std::numeric_limits<float>::infinity(), hits);
  std::vector<std::pair<std::uint64_t, bool>> keys;
  for (const ShapeHit& h : hits) {
    if (h.batch >= batches_.size()) continue;
    const Batch& b = batches_[h.batch];
    const std::uint32_t i = h.index < b.owner.size() ? b.owner[h.index] : h.index;
    const bool thin = b.source == Source::BoxEdge || b.source == Source::Grid ||
                      ((b.source == Source::Cylinder || b.source == Source::Haze) && i < b.thin.size() && b.thin[i]);
    // Lines: the segment (a grid's lines cross); the rest: the instance.
    const std::uint64_t which = thin && (b.source == Source::BoxEdge || b.source == Source::Grid) ? h.index : i;
    keys.push_back({(std::uint64_t(h.batch) << 40) ^ which, thin});
  }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  for (const auto& [key, thin] : keys) {
    std::uint64_t& h = thin ? id.thin : id.solid;
    h = (h ^ (key + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2))) * 0x100000001b3ull;
  }
  return id;
}

namespace {
struct Shading {
  const GeometryShading& s;
  glm::vec3 L;  // towards the light, world space
};
}  // namespace

// u across a thin ray where the ray (o, d) crosses the band GL draws for it
// (geometry_thin_cylinder.vert: a quad between the silhouette lines, each end's corners across
// the axis and that end's line of sight, moved r towards the eye), interpolated as the
// rasteriser does (a ray's barycentrics in a triangle are the perspective-correct ones). Leaves
// u as it is where the ray misses the band (its outline: a silhouette pixel).
// Also returns the distance to the band there (what GL's depth test and the volume see).
static float thinBandAcross(glm::vec3 A, float rA, glm::vec3 B, float rB, glm::vec3 w, glm::vec3 o, glm::vec3 d,
                            float& u) {
  static const MeshData unit = makeQuadMesh();
  std::array<glm::vec3, 4> corners{};
  for (std::size_t k = 0; k < unit.positions.size() && k < 4; ++k) {
    const bool atB = unit.positions[k].x > 0.0f;
    const glm::vec3 E = atB ? B : A;
    const float r = atB ? rB : rA;
    const glm::vec3 v = glm::normalize(o - E);
    const float cap = r * std::abs(glm::dot(v, w));
    const glm::vec3 corner = E + across(w, v) * (unit.positions[k].y * r) + w * (atB ? cap : -cap);
    corners[k] = corner + glm::normalize(o - corner) * r;
  }
  for (std::size_t t = 0; t + 2 < unit.indices.size(); t += 3) {
    const std::uint32_t i0 = unit.indices[t], i1 = unit.indices[t + 1], i2 = unit.indices[t + 2];
    const glm::vec3 e1 = corners[i1] - corners[i0], e2 = corners[i2] - corners[i0];
    const glm::vec3 p = glm::cross(d, e2);
    const float det = glm::dot(e1, p);
    if (std::abs(det) < 1e-30f) continue;
    const glm::vec3 s = o - corners[i0];
    const float b1 = glm::dot(s, p) / det;
    const glm::vec3 q = glm::cross(s, e1);
    const float b2 = glm::dot(d, q) / det;
    if (b1 < 0.0f || b2 < 0.0f || b1 + b2 > 1.0f) continue;
    const float b0 = 1.0f - b1 - b2;
    u = std::clamp(b0 * unit.positions[i0].y + b1 * unit.positions[i1].y + b2 * unit.positions[i2].y, -1.0f, 1.0f);
    return glm::dot(e2, q) / det;
  }
  return -1.0f;
}

// The colour (rgb, opacity) of shape `index` of batch `b` where the ray meets it.
// `depth` (optional) gets the distance GL's depth buffer holds there: the hit's, or a thin
// ray's band's.
static glm::vec4 shadeHit(const SceneShapes::Batch& b, const ShapeHit& h, const SceneShapes::RayContext& ray,
                          const Shading& sh, const std::function<float(glm::vec3)>& perPixel,
                          const std::vector<MeshAsset>* meshes, const RenderSettings& meshLighting,
                          float* depth = nullptr) {
  if (depth) *depth = h.t;
  const glm::vec3 o = ray.origin, d = ray.direction;
  const glm::vec3 P = o + h.t * d;
  const GeometryShading& s = sh.s;
  const std::uint32_t i = h.index < b.owner.size() ? b.owner[h.index] : 0;
  switch (b.source) {
    case Source::Sphere: {
      const glm::vec3 C(b.ends[i]);
      const float r = b.ends[i].w;
      const glm::vec3 oc = o - C;
      const glm::vec3 closest = oc - glm::dot(oc, d) * d;
      const glm::vec3 N = glm::normalize(P - C);
      const glm::vec3 c = shadeLambert(glm::vec3(b.colour[i]), N, sh.L, s.ambient, s.diffuse);
      return glm::vec4(withRim(c, sphereRimWeight(glm::dot(closest, closest) / (r * r)), s.contrastRim), b.colour[i].w);
    }
    case Source::Cylinder:
    case Source::Haze: {
      const glm::vec3 A(b.ends[2 * i]), B(b.ends[2 * i + 1]);
      const float rA = b.ends[2 * i].w, rB = b.ends[2 * i + 1].w;
      const float pA = std::max(perPixel(A), 1e-12f), pB = std::max(perPixel(B), 1e-12f);
      const glm::vec3 rgb(b.colour[i]);
      const float len = glm::length(B - A);
      const glm::vec3 w = len > 0.0f ? (B - A) / len : glm::vec3(0, 0, 1);
      if (rA <= kThinPixels * pA && rB <= kThinPixels * pB) {
        // geometry_thin_cylinder.vert/.frag: u across the band, S across axis and sight, F = S × w.
        const glm::vec3 mid = 0.5f * (A + B);
        const glm::vec3 S = across(w, glm::normalize(o - mid));
        const glm::vec3 F = glm::cross(S, w);
        const float along = std::clamp(glm::dot(P - A, w), 0.0f, len);
        const float r = len > 0.0f ? rA + (rB - rA) * (along / len) : rA;
        float u = std::clamp(glm::dot(P - (A + along * w), S) / std::max(r, 1e-12f), -1.0f, 1.0f);
        const float band = thinBandAcross(A, rA, B, rB, w, o, d, u);
        if (depth && band > 0.0f) *depth = band;
        const float widthPixels = 2.0f * std::max(rA / pA, rB / pB);
        const glm::vec3 c = shadeBand(rgb, u, glm::dot(S, sh.L), glm::dot(F, sh.L), s.ambient, s.diffuse);
        return glm::vec4(withRim(c, bandRimWeight(u, widthPixels), s.contrastRim), b.colour[i].w);
      }
      glm::vec3 N = glm::normalize(h.normal);
      if (glm::dot(N, d) > 0.0f) N = -N;
      const float facing = std::abs(glm::dot(N, d));
      const float halfPixels = std::max(rA / pA, rB / pB);
      const float fromEdge = (1.0f - std::sqrt(std::max(1.0f - facing * facing, 0.0f))) * halfPixels;
      const glm::vec3 c = shadeLambert(rgb, N, sh.L, s.ambient, s.diffuse);
      return glm::vec4(withRim(c, outlineRimWeight(fromEdge), s.contrastRim), b.colour[i].w);
    }
    case Source::Box: {
      static const MeshData unit = makeBoxMesh();
      const std::size_t k = h.index % (unit.indices.size() / 3);
      glm::vec3 N = glm::mat3(b.transform[i]) * unit.normals[unit.indices[3 * k]];
      N = glm::length(N) > 0.0f ? glm::normalize(N) : glm::vec3(0, 0, 1);
      if (glm::dot(N, d) > 0.0f) N = -N;  // a back face is lit as a front face (geometry_mesh.frag)
      return glm::vec4(shadeLambert(glm::vec3(b.colour[i]), N, sh.L, s.ambient, s.diffuse), b.colour[i].w);
    }
    case Source::Quad: {
      // geometry_mesh.frag's rim: the quad's UV and its change to the next pixel right and down.
      const glm::mat4& M = b.transform[i];
      const glm::mat4 inv = glm::inverse(M);
      const glm::vec3 n = glm::cross(glm::vec3(M[0]), glm::vec3(M[1]));
      const glm::vec3 centre(M[3]);
      const auto uvAlong = [&](glm::vec3 dir) {
        const float facing = glm::dot(dir, n);
        const float t = std::abs(facing) > 1e-20f ? glm::dot(centre - o, n) / facing : h.t;
        return glm::vec2(inv * glm::vec4(o + t * dir, 1.0f));
      };
      const glm::vec2 uv = glm::vec2(inv * glm::vec4(P, 1.0f));
      const glm::vec2 perPixelUv =
          glm::max(glm::abs(uvAlong(ray.dx) - uv) + glm::abs(uvAlong(ray.dy) - uv), glm::vec2(1e-6f));
      const glm::vec2 toEdge = (glm::vec2(1.0f) - glm::abs(uv)) / perPixelUv;
      const float acrossPixels = 2.0f / std::max(perPixelUv.x, perPixelUv.y);
      const glm::vec3 c =
          withRim(glm::vec3(b.colour[i]), quadRimWeight(std::min(toEdge.x, toEdge.y), acrossPixels), s.contrastRim);
      return glm::vec4(c, b.colour[i].w);
    }
    case Source::Mesh: {
      const glm::vec3 g = meshColourAt((*meshes)[std::size_t(b.mesh)], b.part, h.index, h.uv, h.t, o, d, meshLighting);
      return glm::vec4(g, 1.0f);
    }
    default: return b.colour.empty() ? glm::vec4(0) : b.colour[i];  // lines: unlit
  }
}

SceneShapes::Behind SceneShapes::behind(const RayContext& ray, glm::vec3 background, const GeometryShading& shading,
                                        const RenderSettings& meshLighting) const {
  const Shading sh{shading,
                   glm::normalize(glm::transpose(glm::mat3(view_.view)) * glm::normalize(shading.lightDirectionEye))};
  const glm::mat4 V = view_.view;
  const std::function<float(glm::vec3)> perPixel = [&](glm::vec3 p) {
    return perspective_ ? pixelScale_ * std::max(-(V * glm::vec4(p, 1.0f)).z, 0.0f) : pixelScale_;
  };
  Behind out;
  out.colour = quantise(background);
  std::vector<ShapeHit> hits;
  // 1. The background lines, in the pass's order: grids, then box edges, each in list order.
  if (scene_->hitsAlong(ray.origin, ray.direction, kShapeBackground, ray.tMin, std::numeric_limits<float>::infinity(),
                        64, hits) > 0) {
    const auto order = [&](const ShapeHit& h) {
      return std::make_tuple(batches_[h.batch].source == Source::Grid ? 0 : 1, batches_[h.batch].owner[h.index],
                             h.index);
    };
    std::stable_sort(hits.begin(), hits.end(),
                     [&](const ShapeHit& a, const ShapeHit& b) { return order(a) < order(b); });
    for (const ShapeHit& h : hits)
      out.colour = blend(out.colour, batches_[h.batch].colour[batches_[h.batch].owner[h.index]]);
    out.any = true;
  }
  // 2. The nearest opaque thing replaces it, and its distance cuts the volume.
  const ShapeHit h = nearestDrawn(ray.origin, ray.direction, kShapeOpaque, ray.tMin);
  if (h.hit && h.batch < batches_.size()) {
    out.colour =
        quantise(glm::vec3(shadeHit(batches_[h.batch], h, ray, sh, perPixel, meshes_, meshLighting, &out.distance)));
    out.any = true;
  }
  // 3. The haze over it as GeometryPass draws it: the program for the thick rays first, then the
  // thin one's, each near first (hazeDrawOrder); a haze ray's front is blended where it is
  // nearer than what the depth holds (the opaque thing's, or the haze blended before it), and
  // then holds its depth (a thin ray's band's, as GL's depth test sees it).
  drawnHitsAlong(ray.origin, ray.direction, kShapeHaze, ray.tMin, out.distance, hits);
  if (!hits.empty()) {
    const auto instance = [&](const ShapeHit& hit) {
      const Batch& b = batches_[hit.batch];
      return hit.index < b.owner.size() ? b.owner[hit.index] : hit.index;
    };
    const auto drawOrder = [&](const ShapeHit& hit) {
      const Batch& b = batches_[hit.batch];
      const std::uint32_t i = instance(hit);
      const bool thin = i < b.thin.size() && b.thin[i];
      return std::make_pair(thin ? 1 : 0, i < hazeRank_.size() ? hazeRank_[i] : i);
    };
    std::stable_sort(hits.begin(), hits.end(),
                     [&](const ShapeHit& a, const ShapeHit& b) { return drawOrder(a) < drawOrder(b); });
    float held = out.distance;
    for (const ShapeHit& hz : hits) {
      float depth = hz.t;
      const glm::vec4 c = shadeHit(batches_[hz.batch], hz, ray, sh, perPixel, meshes_, meshLighting, &depth);
      if (!(depth < held)) continue;
      out.colour = blend(out.colour, c);
      held = depth;
    }
    out.hazed = true;
    out.any = true;
  }
  return out;
}

glm::vec3 SceneShapes::over(const RayContext& ray, glm::vec3 under, float opaqueDistance,
                            const GeometryShading& shading) const {
  std::vector<ShapeHit> hits;
  drawnHitsAlong(ray.origin, ray.direction, kShapeTransparent, ray.tMin, opaqueDistance, hits);
  if (hits.empty()) return under;
  const Shading sh{shading,
                   glm::normalize(glm::transpose(glm::mat3(view_.view)) * glm::normalize(shading.lightDirectionEye))};
  const glm::mat4 V = view_.view;
  const std::function<float(glm::vec3)> perPixel = [&](glm::vec3 p) {
    return perspective_ ? pixelScale_ * std::max(-(V * glm::vec4(p, 1.0f)).z, 0.0f) : pixelScale_;
  };
  const glm::vec3 eye = view_.eyePosition();
  // The pass's sort: instances by their centre's distance from the eye, far first (cylinders,
  // spheres, boxes, quads among equals); a box's far faces before its near ones.
  struct Item {
    float distance2;
    int family;
    std::uint32_t instance;
    bool nearFace;
    ShapeHit hit;
  };
  std::vector<Item> items;
  const RenderSettings unused;
  for (const ShapeHit& h : hits) {
    const Batch& b = batches_[h.batch];
    const std::uint32_t i = b.owner[h.index];
    glm::vec3 centre(0.0f);
    int family = 0;
    bool nearFace = true;
    switch (b.source) {
      case Source::Cylinder:
        centre = 0.5f * (glm::vec3(b.ends[2 * i]) + glm::vec3(b.ends[2 * i + 1]));
        family = 0;
        break;
      case Source::Sphere:
        centre = glm::vec3(b.ends[i]);
        family = 1;
        break;
      case Source::Box: {
        centre = glm::vec3(b.transform[i][3]) / b.transform[i][3].w;
        family = 2;
        static const MeshData unit = makeBoxMesh();
        const std::size_t k = h.index % (unit.indices.size() / 3);
        const glm::vec3 N = glm::mat3(b.transform[i]) * unit.normals[unit.indices[3 * k]];
        nearFace = glm::dot(N, ray.direction) < 0.0f;
        break;
      }
      case Source::Quad:
        centre = glm::vec3(b.transform[i][3]) / b.transform[i][3].w;
        family = 3;
        break;
      default: continue;
    }
    // A quad is two triangles, a box twelve: each instance's face once (quads: one fragment).
    const bool seen = std::any_of(items.begin(), items.end(), [&](const Item& it) {
      return it.family == family && it.instance == i && it.hit.batch == h.batch && it.nearFace == nearFace;
    });
    if (seen) continue;
    const glm::vec3 dc = centre - eye;
    items.push_back({glm::dot(dc, dc), family, i, nearFace, h});
  }
  std::stable_sort(items.begin(), items.end(), [](const Item& a, const Item& b) {
    if (a.distance2 != b.distance2) return a.distance2 > b.distance2;
    if (a.family != b.family) return a.family < b.family;
    if (a.instance != b.instance) return a.instance < b.instance;
    return !a.nearFace && b.nearFace;
  });
  glm::vec3 colour = under;
  for (const Item& it : items)
    colour = blend(colour, shadeHit(batches_[it.hit.batch], it.hit, ray, sh, perPixel, meshes_, unused));
  return colour;
}

}  // namespace vvrt::engine
