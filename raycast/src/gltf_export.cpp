// The glTF writer: a tinygltf::Model filled here and serialised by tinygltf's own GLB writer
// (Debian's libtinygltf). Everything goes into one buffer, each array in its own 4-byte aligned
// view, so the file is the GLB's JSON chunk and one BIN chunk.
#include "vvrt/raycast/gltf_export.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <sstream>
#include <tuple>

#include <glm/gtc/matrix_transform.hpp>
#include <stb_image_write.h>
#include <tiny_gltf.h>

#include "vvrt/raycast/error.h"
#include "vvrt/raycast/output_file.h"

namespace vvrt {

namespace {

constexpr int kSphereSlices = 16, kSphereStacks = 8;  // 224 triangles: round enough at a sample's size
constexpr int kCylinderSides = 12;

struct ShapeGeometry {
  std::vector<glm::vec3> positions, normals;
  std::vector<std::uint32_t> indices;
};

ShapeGeometry unitSphere() {
  ShapeGeometry g;
  for (int j = 0; j <= kSphereStacks; ++j) {
    const float theta = float(M_PI) * float(j) / float(kSphereStacks);
    for (int i = 0; i <= kSphereSlices; ++i) {
      const float phi = 2.0f * float(M_PI) * float(i) / float(kSphereSlices);
      const glm::vec3 n(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi));
      g.positions.push_back(n);
      g.normals.push_back(n);
    }
  }
  const auto row = std::uint32_t(kSphereSlices + 1);
  for (std::uint32_t j = 0; j < std::uint32_t(kSphereStacks); ++j) {
    for (std::uint32_t i = 0; i < std::uint32_t(kSphereSlices); ++i) {
      const std::uint32_t a = j * row + i, b = a + row;
      // Counter-clockwise seen from outside (glTF's front face). The poles' degenerate triangles
      // are left out: the validator counts them.
      if (j != 0) g.indices.insert(g.indices.end(), {a, a + 1, b});
      if (j + 1 != std::uint32_t(kSphereStacks)) g.indices.insert(g.indices.end(), {a + 1, b + 1, b});
    }
  }
  return g;
}

ShapeGeometry unitCylinder() {
  ShapeGeometry g;
  for (int i = 0; i <= kCylinderSides; ++i) {
    const float a = 2.0f * float(M_PI) * float(i) / float(kCylinderSides);
    const glm::vec3 n(std::cos(a), std::sin(a), 0.0f);
    g.positions.push_back(n);
    g.positions.push_back(n + glm::vec3(0.0f, 0.0f, 1.0f));
    g.normals.push_back(n);
    g.normals.push_back(n);
  }
  for (std::uint32_t i = 0; i < std::uint32_t(kCylinderSides); ++i) {
    const std::uint32_t a = 2 * i;
    g.indices.insert(g.indices.end(), {a, a + 2, a + 3, a, a + 3, a + 1});
  }
  return g;
}

const ShapeGeometry& shapeGeometry(GltfShape shape) {
  static const ShapeGeometry sphere = unitSphere(), cylinder = unitCylinder();
  return shape == GltfShape::Sphere ? sphere : cylinder;
}

const char* shapeName(GltfShape shape) { return shape == GltfShape::Sphere ? "unit sphere" : "unit cylinder"; }

std::vector<glm::vec3> faceNormals(const std::vector<glm::vec3>& p, const std::vector<std::uint32_t>& idx,
                                   std::vector<glm::vec3>& positions, std::vector<std::uint32_t>& indices) {
  // Flat shading: each triangle gets vertices of its own.
  std::vector<glm::vec3> normals;
  positions.clear();
  indices.clear();
  for (std::size_t t = 0; t + 2 < idx.size(); t += 3) {
    const glm::vec3 a = p[idx[t]], b = p[idx[t + 1]], c = p[idx[t + 2]];
    glm::vec3 n = glm::cross(b - a, c - a);
    const float len = glm::length(n);
    n = len > 0.0f ? n / len : glm::vec3(0.0f, 0.0f, 1.0f);
    for (const glm::vec3& v : {a, b, c}) {
      indices.push_back(std::uint32_t(positions.size()));
      positions.push_back(v);
      normals.push_back(n);
    }
  }
  return normals;
}

void appendPng(void* context, void* data, int size) {
  auto& out = *static_cast<std::vector<unsigned char>*>(context);
  const auto* bytes = static_cast<const unsigned char*>(data);
  out.insert(out.end(), bytes, bytes + size);
}

int wrapCode(TextureWrap w) {
  switch (w) {
    case TextureWrap::ClampToEdge: return TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE;
    case TextureWrap::MirroredRepeat: return TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT;
    case TextureWrap::Repeat: break;
  }
  return TINYGLTF_TEXTURE_WRAP_REPEAT;
}

}  // namespace

struct GltfExport::Impl {
  GltfExportOptions options;
  tinygltf::Model model;
  std::vector<unsigned char> bin;
  // A material per (colour as 8-bit display values, lit, texture): samples of one colour share one.
  std::map<std::tuple<std::array<float, 4>, bool, int>, int> materials;
  std::array<int, 2> shapeMesh{-1, -1};  // the unit shapes' POSITION, NORMAL, indices accessors (first)
  std::array<std::array<int, 3>, 2> shapeAccessors{};
  bool unlitUsed = false, instancingUsed = false;
  int root = -1;

  void checkSize(std::size_t more, const std::string& what) const {
    if (bin.size() + more > options.maxBufferBytes) {
      throw InputError("glTF export: " + what + " would make the file's buffer " +
                       std::to_string((bin.size() + more) >> 20) + " MiB, over the limit of " +
                       std::to_string(options.maxBufferBytes >> 20) + " MiB" +
                       (options.instancing ? std::string()
                                           : std::string(" (instancing off bakes every sample and ray into "
                                                         "triangles; with instancing on it is far smaller)")));
    }
  }

  int view(const void* data, std::size_t bytes, int target) {
    while (bin.size() % 4) bin.push_back(0);
    tinygltf::BufferView v;
    v.buffer = 0;
    v.byteOffset = bin.size();
    v.byteLength = bytes;
    v.target = target;
    const auto* p = static_cast<const unsigned char*>(data);
    bin.insert(bin.end(), p, p + bytes);
    model.bufferViews.push_back(v);
    return int(model.bufferViews.size() - 1);
  }

  // An accessor over `values` (floats `components` at a time, or uint32 indices).
  int floats(const float* values, std::size_t count, int type, int components, int target, bool minMax) {
    tinygltf::Accessor a;
    a.bufferView = view(values, count * std::size_t(components) * sizeof(float), target);
    a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    a.count = count;
    a.type = type;
    if (minMax && count > 0) {
      a.minValues.assign(std::size_t(components), std::numeric_limits<double>::max());
      a.maxValues.assign(std::size_t(components), std::numeric_limits<double>::lowest());
      for (std::size_t i = 0; i < count; ++i) {
        for (int c = 0; c < components; ++c) {
          const double v = values[i * std::size_t(components) + std::size_t(c)];
          a.minValues[std::size_t(c)] = std::min(a.minValues[std::size_t(c)], v);
          a.maxValues[std::size_t(c)] = std::max(a.maxValues[std::size_t(c)], v);
        }
      }
    }
    model.accessors.push_back(a);
    return int(model.accessors.size() - 1);
  }
  int vec3s(const std::vector<glm::vec3>& v, bool minMax, int target = TINYGLTF_TARGET_ARRAY_BUFFER) {
    return floats(v.empty() ? nullptr : &v[0].x, v.size(), TINYGLTF_TYPE_VEC3, 3, target, minMax);
  }
  int indices(const std::vector<std::uint32_t>& idx) {
    tinygltf::Accessor a;
    a.bufferView = view(idx.data(), idx.size() * sizeof(std::uint32_t), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    a.count = idx.size();
    a.type = TINYGLTF_TYPE_SCALAR;
    model.accessors.push_back(a);
    return int(model.accessors.size() - 1);
  }

  // `display`: the colour is one our renderer draws, rounded to 8 bits (as the screen shows it;
  // samples of one colour then share one material) and stored linear. Otherwise it is a glTF
  // file's own factor, written back exactly as it was read.
  int material(glm::vec4 colour, bool lit, int texture = -1, bool display = true) {
    std::array<float, 4> stored{};
    for (int c = 0; c < 4; ++c) {
      const float v = std::clamp(colour[c], 0.0f, 1.0f);
      stored[std::size_t(c)] = display ? float(std::lround(v * 255.0f)) / 255.0f : v;
      if (display && c < 3) stored[std::size_t(c)] = linearFromDisplay(stored[std::size_t(c)]);
    }
    const auto k = std::make_tuple(stored, lit, texture);
    if (auto it = materials.find(k); it != materials.end()) return it->second;
    tinygltf::Material m;
    auto& pbr = m.pbrMetallicRoughness;
    pbr.baseColorFactor = {stored[0], stored[1], stored[2], stored[3]};
    pbr.metallicFactor = 0.0;
    pbr.roughnessFactor = 0.6;
    if (texture >= 0) pbr.baseColorTexture.index = texture;
    m.alphaMode = stored[3] < 1.0f ? "BLEND" : "OPAQUE";
    m.doubleSided = true;  // quads and open cylinders are seen from both sides
    if (!lit) {
      m.extensions["KHR_materials_unlit"] = tinygltf::Value(tinygltf::Value::Object());
      unlitUsed = true;
    }
    m.name = lit ? "lit" : "unlit";
    model.materials.push_back(m);
    materials.emplace(k, int(model.materials.size() - 1));
    return int(model.materials.size() - 1);
  }

  int mesh(const std::string& name, tinygltf::Primitive prim) {
    tinygltf::Mesh m;
    m.name = name;
    m.primitives.push_back(std::move(prim));
    model.meshes.push_back(std::move(m));
    return int(model.meshes.size() - 1);
  }

  int node(tinygltf::Node n) {
    model.nodes.push_back(std::move(n));
    const int i = int(model.nodes.size() - 1);
    model.nodes[std::size_t(root)].children.push_back(i);
    return i;
  }

  // How every part but a camera ends: its mesh shown by a node of the part's name under the root.
  // `placed` brings the node's own placement, where it has one (a single instance, or the
  // instancing extension).
  void meshNode(const std::string& name, int meshIndex, tinygltf::Node placed = {}) {
    placed.name = name;
    placed.mesh = meshIndex;
    node(std::move(placed));
  }

  const std::array<int, 3>& shape(GltfShape s) {
    const std::size_t i = s == GltfShape::Sphere ? 0 : 1;
    if (shapeMesh[i] < 0) {
      const ShapeGeometry& g = shapeGeometry(s);
      shapeAccessors[i] = {vec3s(g.positions, true), vec3s(g.normals, false), indices(g.indices)};
      shapeMesh[i] = 1;
    }
    return shapeAccessors[i];
  }
};

float GltfExport::linearFromDisplay(float c) {
  c = std::clamp(c, 0.0f, 1.0f);
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

GltfExport::GltfExport(GltfExportOptions options) : impl_(std::make_unique<Impl>()) {
  impl_->options = options;
  auto& m = impl_->model;
  m.asset.version = "2.0";
  m.asset.generator = "vvrt export";
  tinygltf::Node root;
  root.name = "vvrt teaching scene";
  // The scene's up onto glTF's +Y (the identity for a Y-up scene).
  const glm::vec3 up = glm::length(options.up) > 0.0f ? glm::normalize(options.up) : glm::vec3(0.0f, 1.0f, 0.0f);
  const glm::quat q(up, glm::vec3(0.0f, 1.0f, 0.0f));  // the shortest rotation from up to +Y
  if (glm::length(up - glm::vec3(0.0f, 1.0f, 0.0f)) > 1e-6f) root.rotation = {q.x, q.y, q.z, q.w};
  m.nodes.push_back(root);
  impl_->root = 0;
  m.scenes.push_back(tinygltf::Scene());
  m.scenes[0].nodes.push_back(0);
  m.defaultScene = 0;
}

GltfExport::~GltfExport() = default;
GltfExport::GltfExport(GltfExport&&) noexcept = default;
GltfExport& GltfExport::operator=(GltfExport&&) noexcept = default;

void GltfExport::addInstances(const std::string& name, GltfShape shape, const std::vector<GltfTrs>& instances,
                              glm::vec4 colour, bool lit) {
  if (instances.empty()) return;
  Impl& d = *impl_;
  const ShapeGeometry& g = shapeGeometry(shape);
  const int mat = d.material(colour, lit);
  counts_.instances += instances.size();
  if (d.options.instancing) {
    d.checkSize(
        instances.size() * 10 * sizeof(float) +
            (d.shapeMesh[shape == GltfShape::Sphere ? 0 : 1] < 0 ? g.positions.size() * 24 + g.indices.size() * 4 : 0),
        name);
    const auto& acc = d.shape(shape);
    tinygltf::Primitive prim;
    prim.attributes["POSITION"] = acc[0];
    prim.attributes["NORMAL"] = acc[1];
    prim.indices = acc[2];
    prim.material = mat;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    const int mesh = d.mesh(name + " (" + shapeName(shape) + ")", prim);
    tinygltf::Node n;
    if (instances.size() == 1) {
      // One instance needs no extension: the node's own TRS.
      const GltfTrs& t = instances[0];
      n.translation = {t.translation.x, t.translation.y, t.translation.z};
      n.rotation = {t.rotation.x, t.rotation.y, t.rotation.z, t.rotation.w};
      n.scale = {t.scale.x, t.scale.y, t.scale.z};
    } else {
      std::vector<float> tr, ro, sc;
      tr.reserve(instances.size() * 3);
      ro.reserve(instances.size() * 4);
      sc.reserve(instances.size() * 3);
      for (const GltfTrs& t : instances) {
        const glm::quat q = glm::normalize(t.rotation);
        tr.insert(tr.end(), {t.translation.x, t.translation.y, t.translation.z});
        ro.insert(ro.end(), {q.x, q.y, q.z, q.w});
        sc.insert(sc.end(), {t.scale.x, t.scale.y, t.scale.z});
      }
      // Instance attributes are no vertex data: their views name no target.
      tinygltf::Value::Object attrs;
      attrs["TRANSLATION"] = tinygltf::Value(d.floats(tr.data(), instances.size(), TINYGLTF_TYPE_VEC3, 3, 0, false));
      attrs["ROTATION"] = tinygltf::Value(d.floats(ro.data(), instances.size(), TINYGLTF_TYPE_VEC4, 4, 0, false));
      attrs["SCALE"] = tinygltf::Value(d.floats(sc.data(), instances.size(), TINYGLTF_TYPE_VEC3, 3, 0, false));
      tinygltf::Value::Object ext;
      ext["attributes"] = tinygltf::Value(attrs);
      n.extensions["EXT_mesh_gpu_instancing"] = tinygltf::Value(ext);
      d.instancingUsed = true;
      ++counts_.instancedNodes;
    }
    d.meshNode(name, mesh, std::move(n));
    counts_.triangles += g.indices.size() / 3;
    return;
  }
  // Baked: every instance's copy of the unit shape in one primitive.
  d.checkSize(instances.size() * (g.positions.size() * 24 + g.indices.size() * 4), name);
  std::vector<glm::vec3> pos, nrm;
  std::vector<std::uint32_t> idx;
  pos.reserve(instances.size() * g.positions.size());
  nrm.reserve(pos.capacity());
  idx.reserve(instances.size() * g.indices.size());
  for (const GltfTrs& t : instances) {
    const glm::mat3 R = glm::mat3_cast(glm::normalize(t.rotation));
    const glm::mat3 normalMatrix = R * glm::mat3(glm::scale(glm::mat4(1.0f), 1.0f / t.scale));
    const auto base = std::uint32_t(pos.size());
    for (std::size_t v = 0; v < g.positions.size(); ++v) {
      pos.push_back(t.translation + R * (t.scale * g.positions[v]));
      nrm.push_back(glm::normalize(normalMatrix * g.normals[v]));
    }
    for (std::uint32_t i : g.indices) idx.push_back(base + i);
  }
  addTriangles(name, pos, nrm, idx, colour, lit);
}

void GltfExport::addTriangles(const std::string& name, const std::vector<glm::vec3>& positions,
                              const std::vector<glm::vec3>& normals, const std::vector<std::uint32_t>& indices,
                              glm::vec4 colour, bool lit) {
  if (indices.size() < 3) return;
  Impl& d = *impl_;
  std::vector<glm::vec3> flatPos, flatNrm;
  std::vector<std::uint32_t> flatIdx;
  const bool flat = normals.size() != positions.size();
  if (flat) flatNrm = faceNormals(positions, indices, flatPos, flatIdx);
  const auto& P = flat ? flatPos : positions;
  const auto& N = flat ? flatNrm : normals;
  const auto& I = flat ? flatIdx : indices;
  d.checkSize(P.size() * 24 + I.size() * 4, name);
  tinygltf::Primitive prim;
  prim.attributes["POSITION"] = d.vec3s(P, true);
  prim.attributes["NORMAL"] = d.vec3s(N, false);
  prim.indices = d.indices(I);
  prim.material = d.material(colour, lit);
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  d.meshNode(name, d.mesh(name, prim));
  counts_.triangles += I.size() / 3;
}

void GltfExport::addLines(const std::string& name, const std::vector<glm::vec3>& segmentEnds, glm::vec4 colour) {
  if (segmentEnds.size() < 2) return;
  Impl& d = *impl_;
  d.checkSize(segmentEnds.size() * 12, name);
  std::vector<glm::vec3> ends(segmentEnds.begin(), segmentEnds.begin() + std::ptrdiff_t(segmentEnds.size() & ~1u));
  tinygltf::Primitive prim;
  prim.attributes["POSITION"] = d.vec3s(ends, true);
  prim.material = d.material(colour, false);
  prim.mode = TINYGLTF_MODE_LINE;
  d.meshNode(name, d.mesh(name, prim));
  counts_.lineSegments += ends.size() / 2;
}

void GltfExport::addCamera(const std::string& name, glm::vec3 eye, glm::vec3 target, glm::vec3 up, float fovYDegrees,
                           float aspect) {
  Impl& d = *impl_;
  const glm::vec3 forward = target - eye;
  if (!(glm::length(forward) > 0.0f) || !(glm::length(glm::cross(forward, up)) > 0.0f)) return;
  tinygltf::Camera c;
  c.name = name;
  c.type = "perspective";
  c.perspective.yfov = double(glm::radians(std::clamp(fovYDegrees, 1.0f, 179.0f)));
  c.perspective.aspectRatio = double(aspect > 0.0f ? aspect : 1.0f);
  c.perspective.znear = 0.01;
  c.perspective.zfar = 1000.0;  // tinygltf writes 0 (invalid) for an infinite projection
  d.model.cameras.push_back(c);
  // A glTF camera looks down its node's −Z with +Y up: the node's rotation is the inverse of
  // the view matrix's.
  const glm::quat q = glm::quat_cast(glm::inverse(glm::mat3(glm::lookAt(eye, target, up))));
  tinygltf::Node n;
  n.name = name;
  n.camera = int(d.model.cameras.size() - 1);
  n.translation = {eye.x, eye.y, eye.z};
  n.rotation = {q.x, q.y, q.z, q.w};
  d.node(std::move(n));
}

void GltfExport::addMesh(const MeshAsset& mesh, const std::string& name) {
  Impl& d = *impl_;
  // The mesh's textures, each as a PNG in the buffer, on first use.
  std::vector<int> textureOf(mesh.textures.size(), -1);
  tinygltf::Mesh m;
  m.name = name;
  for (const MeshPart& part : mesh.parts) {
    if (part.indices.size() < 3) continue;
    d.checkSize(part.positions.size() * 32 + part.indices.size() * 4, name);
    tinygltf::Primitive prim;
    prim.attributes["POSITION"] = d.vec3s(part.positions, true);
    if (part.normals.size() == part.positions.size()) prim.attributes["NORMAL"] = d.vec3s(part.normals, false);
    int texture = -1;
    if (part.texture >= 0 && std::size_t(part.texture) < mesh.textures.size() &&
        part.uvs.size() == part.positions.size()) {
      const MeshTexture& t = mesh.textures[std::size_t(part.texture)];
      int& tex = textureOf[std::size_t(part.texture)];
      if (tex < 0 && t.width > 0 && t.height > 0 && t.rgba.size() == std::size_t(t.width) * std::size_t(t.height) * 4) {
        std::vector<unsigned char> png;
        if (stbi_write_png_to_func(appendPng, &png, t.width, t.height, 4, t.rgba.data(), t.width * 4) == 0)
          throw InputError("glTF export: cannot encode texture " + std::to_string(part.texture) + " of " + name);
        d.checkSize(png.size(), name);
        tinygltf::Image image;
        image.bufferView = d.view(png.data(), png.size(), 0);
        image.mimeType = "image/png";
        d.model.images.push_back(image);
        tinygltf::Sampler sampler;
        sampler.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
        sampler.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;  // §10: bilinear on level 0, no mipmaps
        sampler.wrapS = wrapCode(t.wrapS);
        sampler.wrapT = wrapCode(t.wrapT);
        d.model.samplers.push_back(sampler);
        tinygltf::Texture gt;
        gt.source = int(d.model.images.size() - 1);
        gt.sampler = int(d.model.samplers.size() - 1);
        d.model.textures.push_back(gt);
        tex = int(d.model.textures.size() - 1);
      }
      if (tex >= 0) {
        texture = tex;
        prim.attributes["TEXCOORD_0"] =
            d.floats(&part.uvs[0].x, part.uvs.size(), TINYGLTF_TYPE_VEC2, 2, TINYGLTF_TARGET_ARRAY_BUFFER, false);
      }
    }
    prim.indices = d.indices(part.indices);
    prim.material = d.material(part.baseColour, true, texture, false);
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    m.primitives.push_back(std::move(prim));
    counts_.triangles += part.triangleCount();
  }
  if (m.primitives.empty()) return;
  d.model.meshes.push_back(std::move(m));
  d.meshNode(name, int(d.model.meshes.size() - 1));
}

GltfExportCounts GltfExport::counts() const {
  // What the model holds is counted from it; counts_ keeps what it cannot tell (instances,
  // triangles, segments).
  GltfExportCounts c = counts_;
  c.nodes = impl_->model.nodes.size();
  c.meshes = impl_->model.meshes.size();
  c.cameras = impl_->model.cameras.size();
  c.materials = impl_->model.materials.size();
  c.bufferBytes = impl_->bin.size();
  return c;
}

std::string GltfExport::glb() const {
  tinygltf::Model model = impl_->model;  // a copy: the buffer and the extension lists are the file's
  std::vector<unsigned char> bin = impl_->bin;
  while (bin.size() % 4) bin.push_back(0);
  if (!bin.empty()) {
    tinygltf::Buffer buffer;
    buffer.data = std::move(bin);
    model.buffers.push_back(std::move(buffer));
  }
  if (impl_->unlitUsed) model.extensionsUsed.push_back("KHR_materials_unlit");
  if (impl_->instancingUsed) {
    model.extensionsUsed.push_back("EXT_mesh_gpu_instancing");
    model.extensionsRequired.push_back("EXT_mesh_gpu_instancing");
  }
  std::ostringstream out;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&model, out, false, true))
    throw InputError("glTF export: tinygltf could not serialise the scene");
  return out.str();
}

void GltfExport::write(const std::string& path) const { replaceFile(path, glb()); }

}  // namespace vvrt
