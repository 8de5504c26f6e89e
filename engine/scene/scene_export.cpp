#include "vvrt/engine/scene/scene_export.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <map>

#include "vvrt/engine/render/mesh.h"

namespace vvrt::engine {

namespace {

// Instances of one colour, keyed by its 8-bit values: a family shares one material and one node.
using ColourKey = std::array<int, 4>;
ColourKey keyOf(glm::vec4 c) {
  ColourKey k{};
  for (int i = 0; i < 4; ++i) k[std::size_t(i)] = int(std::lround(glm::clamp(c[i], 0.0f, 1.0f) * 255.0f));
  return k;
}
glm::vec4 colourOf(const ColourKey& k) { return glm::vec4(k[0], k[1], k[2], k[3]) / 255.0f; }

// " r,g,b[,a]" when a kind comes in several colours (appended piece by piece: GCC 12 warns
// -Wrestrict on a chain of operator+ here).
std::string suffix(const ColourKey& k, std::size_t groups) {
  std::string s;
  if (groups < 2) return s;
  for (std::size_t c = 0; c < (k[3] < 255 ? 4u : 3u); ++c) {
    s += c == 0 ? ' ' : ',';
    s += std::to_string(k[c]);
  }
  return s;
}

void addSpheres(const std::vector<SphereInstance>& spheres, const std::string& name, GltfExport& out) {
  std::map<ColourKey, std::vector<GltfTrs>> families;
  for (const SphereInstance& s : spheres) {
    if (!(s.radius > 0.0f)) continue;
    GltfTrs t;
    t.translation = s.centre;
    t.scale = glm::vec3(s.radius);
    families[keyOf(s.colour)].push_back(t);
  }
  for (const auto& [key, trs] : families)
    out.addInstances(name + suffix(key, families.size()), GltfShape::Sphere, trs, colourOf(key), true);
}

void addCylinders(const std::vector<CylinderInstance>& cylinders, const std::string& name, GltfExport& out) {
  std::map<ColourKey, std::vector<GltfTrs>> families;
  for (const CylinderInstance& c : cylinders) {
    const glm::vec3 axis = c.end - c.start;
    const float length = glm::length(axis);
    if (!(length > 0.0f) || !(c.radius > 0.0f)) continue;
    GltfTrs t;
    t.translation = c.start;
    t.rotation = glm::quat(glm::vec3(0.0f, 0.0f, 1.0f), axis / length);  // the unit cylinder's +Z onto the axis
    t.scale = glm::vec3(c.radius, c.radius, length);
    families[keyOf(c.colour)].push_back(t);
  }
  for (const auto& [key, trs] : families)
    out.addInstances(name + suffix(key, families.size()), GltfShape::Cylinder, trs, colourOf(key), true);
}

// Unit meshes under affine transforms, merged per colour into one primitive each.
void addBaked(const std::vector<MeshInstance>& instances, const MeshData& unit, const std::string& name, bool lit,
              GltfExport& out) {
  struct Merged {
    std::vector<glm::vec3> positions, normals;
    std::vector<std::uint32_t> indices;
  };
  std::map<ColourKey, Merged> families;
  for (const MeshInstance& m : instances) {
    Merged& f = families[keyOf(m.colour)];
    const glm::mat3 normalMatrix = glm::transpose(glm::inverse(glm::mat3(m.transform)));
    const auto base = std::uint32_t(f.positions.size());
    for (std::size_t v = 0; v < unit.positions.size(); ++v) {
      f.positions.push_back(glm::vec3(m.transform * glm::vec4(unit.positions[v], 1.0f)));
      const glm::vec3 n = normalMatrix * unit.normals[v];
      f.normals.push_back(glm::length(n) > 0.0f ? glm::normalize(n) : glm::vec3(0.0f, 0.0f, 1.0f));
    }
    for (std::uint32_t i : unit.indices) f.indices.push_back(base + i);
  }
  for (const auto& [key, f] : families)
    out.addTriangles(name + suffix(key, families.size()), f.positions, f.normals, f.indices, colourOf(key), lit);
}

// Line meshes under any transform (the frustum is the box edges under an inverse
// view-projection), divided by w, merged per colour.
void addLineMeshes(const std::vector<MeshInstance>& instances, const MeshData& unit, const std::string& name,
                   GltfExport& out) {
  std::map<ColourKey, std::vector<glm::vec3>> families;
  for (const MeshInstance& m : instances) {
    std::vector<glm::vec3>& ends = families[keyOf(m.colour)];
    for (std::uint32_t i : unit.indices) {
      const glm::vec4 p = m.transform * glm::vec4(unit.positions[i], 1.0f);
      ends.push_back(std::fabs(p.w) > 0.0f ? glm::vec3(p) / p.w : glm::vec3(p));
    }
  }
  for (const auto& [key, ends] : families) out.addLines(name + suffix(key, families.size()), ends, colourOf(key));
}

}  // namespace

void addTeachingScene(const GeometryList& geometry, const std::vector<MeshAsset>& meshes, GltfExport& out) {
  addLineMeshes(geometry.grids, makeGridMesh(GeometryList::kGridCells), "grid", out);
  addLineMeshes(geometry.boxEdges, makeBoxEdgesMesh(), "box edges, frustum and outlines", out);
  addBaked(geometry.boxes, makeBoxMesh(), "boxes (volume box, camera body)", true, out);
  addBaked(geometry.quads, makeQuadMesh(), "screen pixels", false, out);  // unlit: a pixel reads as its colour
  addCylinders(geometry.cylinders, "rays", out);
  addCylinders(geometry.hazeCylinders, "rays (faded)", out);
  addSpheres(geometry.spheres, "samples", out);
  for (std::size_t i = 0; i < meshes.size(); ++i)
    out.addMesh(meshes[i],
                "mesh " + std::to_string(i) + " " + std::filesystem::path(meshes[i].name).filename().string());
}

GltfExportCounts exportTeachingScene(const GeometryList& geometry, const std::vector<MeshAsset>& meshes,
                                     const GltfExportOptions& options, const std::string& path) {
  GltfExport out(options);
  addTeachingScene(geometry, meshes, out);
  out.write(path);
  return out.counts();
}

GltfExportCounts exportTeachingSession(TeachingSession& session, const std::vector<MeshAsset>& meshes,
                                       TeachingSceneOptions options, GltfExportOptions gltf, const std::string& path,
                                       const Camera* observer) {
  options.showPreview = false;
  const TeachingSceneInput input{session.scene(), session.volume().worldExtent(), session.records(), session.up(),
                                 session.volume().dims()};
  const GeometryList geometry = buildTeachingScene(input, options);
  gltf.up = session.up();
  GltfExport out(gltf);
  const Scene& scene = session.scene();
  const Camera& v = scene.virtualScreen.camera;
  out.addCamera("virtual camera", v.eye, v.target, v.up, v.fovDegrees,
                float(scene.virtualScreen.width) / float(scene.virtualScreen.height));
  const Camera& o = observer ? *observer : scene.camera;
  out.addCamera("observer", o.eye, o.target, o.up, o.fovDegrees,
                float(scene.imageSize.x) / float(std::max(1, scene.imageSize.y)));
  addTeachingScene(geometry, meshes, out);
  out.write(path);
  return out.counts();
}

}  // namespace vvrt::engine
