// glTF 2.0 files made by the tests (no binary assets in the repository): primitives with
// positions, optional normals, uvs and indices, a material (base colour factor, optional RGBA8
// texture as PNG or JPEG), nodes with TRS or a matrix, written as .gltf (buffer in a .bin beside it or as
// a data: URI) or as .glb. JSON by hand (nlohmann), so a test can also break any field on purpose.
// Header-only; the PNG and JPEG encoders are stb_image_write's (implemented in vvrt_raycast).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/constants.hpp>
#include <nlohmann/json.hpp>
#include <stb_image_write.h>

namespace vvrt::test {

struct GltfPrimitive {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;      // empty: none in the file
  std::vector<glm::vec2> uvs;          // empty: none
  std::vector<std::uint32_t> indices;  // empty: unindexed
  glm::vec4 baseColour{1.0f};
  int texture = -1;  // into GltfFile::textures
};

struct GltfTextureImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;
  int wrap = 10497;   // REPEAT; 33071 CLAMP_TO_EDGE, 33648 MIRRORED_REPEAT
  bool jpeg = false;  // stored as image/jpeg (quality 100, alpha dropped) instead of image/png
};

struct GltfNode {
  int mesh = -1;
  std::vector<int> children;
  std::optional<glm::vec3> translation;
  std::optional<glm::vec4> rotation;  // x, y, z, w
  std::optional<glm::vec3> scale;
  std::optional<glm::mat4> matrix;
};

class GltfFile {
 public:
  std::vector<std::vector<GltfPrimitive>> meshes;  // each mesh: its primitives
  std::vector<GltfTextureImage> textures;
  std::vector<GltfNode> nodes;
  std::vector<int> sceneRoots;  // empty: every node is a root

  // The JSON and the binary buffer (the caller picks how the buffer travels).
  nlohmann::json json(std::vector<std::uint8_t>& bin) const {
    using nlohmann::json;
    json j{{"asset", {{"version", "2.0"}, {"generator", "vvrt tests"}}}};
    json accessors = json::array(), views = json::array(), jmeshes = json::array(), materials = json::array();
    auto align = [&] {
      while (bin.size() % 4) bin.push_back(0);
    };
    auto addView = [&](const void* data, std::size_t bytes, int target) {
      align();
      const std::size_t offset = bin.size();
      const auto* p = static_cast<const std::uint8_t*>(data);
      bin.insert(bin.end(), p, p + bytes);
      json v{{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes}};
      if (target) v["target"] = target;
      views.push_back(v);
      return int(views.size() - 1);
    };
    auto addAccessor = [&](const void* data, std::size_t count, int components, int componentType, const char* type,
                           int target, bool minMax = false, const float* values = nullptr) {
      const std::size_t size = componentType == 5126 || componentType == 5125 ? 4 : (componentType == 5123 ? 2 : 1);
      const int view = addView(data, count * std::size_t(components) * size, target);
      json a{{"bufferView", view}, {"componentType", componentType}, {"count", count}, {"type", type}};
      if (minMax && values && count > 0) {
        json lo = json::array(), hi = json::array();
        for (int c = 0; c < components; ++c) {
          float mn = values[c], mx = values[c];
          for (std::size_t i = 0; i < count; ++i) {
            mn = std::min(mn, values[i * std::size_t(components) + std::size_t(c)]);
            mx = std::max(mx, values[i * std::size_t(components) + std::size_t(c)]);
          }
          lo.push_back(mn);
          hi.push_back(mx);
        }
        a["min"] = lo;
        a["max"] = hi;
      }
      accessors.push_back(a);
      return int(accessors.size() - 1);
    };
    for (const auto& mesh : meshes) {
      json prims = json::array();
      for (const GltfPrimitive& p : mesh) {
        json attributes;
        attributes["POSITION"] =
            addAccessor(p.positions.data(), p.positions.size(), 3, 5126, "VEC3", 34962, true, &p.positions[0].x);
        if (!p.normals.empty())
          attributes["NORMAL"] = addAccessor(p.normals.data(), p.normals.size(), 3, 5126, "VEC3", 34962);
        if (!p.uvs.empty()) attributes["TEXCOORD_0"] = addAccessor(p.uvs.data(), p.uvs.size(), 2, 5126, "VEC2", 34962);
        json prim{{"attributes", attributes}, {"mode", 4}};
        if (!p.indices.empty())
          prim["indices"] = addAccessor(p.indices.data(), p.indices.size(), 1, 5125, "SCALAR", 34963);
        json pbr{{"baseColorFactor", {p.baseColour.x, p.baseColour.y, p.baseColour.z, p.baseColour.w}},
                 {"metallicFactor", 0.0}};
        if (p.texture >= 0) pbr["baseColorTexture"] = {{"index", p.texture}};
        materials.push_back({{"pbrMetallicRoughness", pbr}});
        prim["material"] = int(materials.size() - 1);
        prims.push_back(prim);
      }
      jmeshes.push_back({{"primitives", prims}});
    }
    json images = json::array(), jtextures = json::array(), samplers = json::array();
    for (const GltfTextureImage& t : textures) {
      std::vector<std::uint8_t> encoded;
      const auto append = [](void* context, void* data, int size) {
        auto* out = static_cast<std::vector<std::uint8_t>*>(context);
        const auto* p = static_cast<const std::uint8_t*>(data);
        out->insert(out->end(), p, p + size);
      };
      if (t.jpeg) stbi_write_jpg_to_func(append, &encoded, t.width, t.height, 4, t.rgba.data(), 100);
      else stbi_write_png_to_func(append, &encoded, t.width, t.height, 4, t.rgba.data(), t.width * 4);
      const int view = addView(encoded.data(), encoded.size(), 0);
      images.push_back({{"bufferView", view}, {"mimeType", t.jpeg ? "image/jpeg" : "image/png"}});
      samplers.push_back({{"magFilter", 9729}, {"minFilter", 9729}, {"wrapS", t.wrap}, {"wrapT", t.wrap}});
      jtextures.push_back({{"source", int(images.size() - 1)}, {"sampler", int(samplers.size() - 1)}});
    }
    json jnodes = json::array();
    for (const GltfNode& n : nodes) {
      json node = json::object();
      if (n.mesh >= 0) node["mesh"] = n.mesh;
      if (!n.children.empty()) node["children"] = n.children;
      if (n.translation) node["translation"] = {n.translation->x, n.translation->y, n.translation->z};
      if (n.rotation) node["rotation"] = {n.rotation->x, n.rotation->y, n.rotation->z, n.rotation->w};
      if (n.scale) node["scale"] = {n.scale->x, n.scale->y, n.scale->z};
      if (n.matrix) {
        json m = json::array();
        for (int c = 0; c < 4; ++c)
          for (int r = 0; r < 4; ++r) m.push_back((*n.matrix)[c][r]);
        node["matrix"] = m;
      }
      jnodes.push_back(node);
    }
    std::vector<int> roots = sceneRoots;
    if (roots.empty())
      for (std::size_t i = 0; i < nodes.size(); ++i) roots.push_back(int(i));
    align();
    j["buffers"] = json::array({{{"byteLength", bin.size()}}});
    j["bufferViews"] = views;
    j["accessors"] = accessors;
    j["meshes"] = jmeshes;
    j["materials"] = materials;
    if (!images.empty()) {
      j["images"] = images;
      j["textures"] = jtextures;
      j["samplers"] = samplers;
    }
    j["nodes"] = jnodes;
    j["scenes"] = json::array({{{"nodes", roots}}});
    j["scene"] = 0;
    return j;
  }

  // .gltf with the buffer in `path` + ".bin" beside it (external), or inline as a data: URI.
  void writeGltf(const std::string& path, bool externalBuffer = true) const {
    std::vector<std::uint8_t> bin;
    nlohmann::json j = json(bin);
    if (externalBuffer) {
      const std::string binName = std::filesystem::path(path).filename().string() + ".bin";
      j["buffers"][0]["uri"] = binName;
      std::ofstream(std::filesystem::path(path).parent_path() / binName, std::ios::binary)
          .write(reinterpret_cast<const char*>(bin.data()), std::streamsize(bin.size()));
    } else {
      j["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64(bin);
    }
    std::ofstream(path, std::ios::binary) << j.dump(1);
  }

  std::vector<std::uint8_t> glb() const {
    std::vector<std::uint8_t> bin;
    std::string text = json(bin).dump();
    while (text.size() % 4) text.push_back(' ');
    std::vector<std::uint8_t> out;
    auto u32 = [&](std::uint32_t v) {
      for (int i = 0; i < 4; ++i) out.push_back(std::uint8_t(v >> (8 * i)));
    };
    const std::uint32_t total = std::uint32_t(12 + 8 + text.size() + 8 + bin.size());
    u32(0x46546C67);  // "glTF"
    u32(2);
    u32(total);
    u32(std::uint32_t(text.size()));
    u32(0x4E4F534A);  // "JSON"
    out.insert(out.end(), text.begin(), text.end());
    u32(std::uint32_t(bin.size()));
    u32(0x004E4942);  // "BIN\0"
    out.insert(out.end(), bin.begin(), bin.end());
    return out;
  }
  void writeGlb(const std::string& path) const {
    const std::vector<std::uint8_t> bytes = glb();
    std::ofstream(path, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  }

  static std::string base64(const std::vector<std::uint8_t>& data) {
    static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (std::size_t i = 0; i < data.size(); i += 3) {
      const std::uint32_t b = std::uint32_t(data[i]) << 16 |
                              (i + 1 < data.size() ? std::uint32_t(data[i + 1]) << 8 : 0) |
                              (i + 2 < data.size() ? std::uint32_t(data[i + 2]) : 0);
      out.push_back(table[(b >> 18) & 63]);
      out.push_back(table[(b >> 12) & 63]);
      out.push_back(i + 1 < data.size() ? table[(b >> 6) & 63] : '=');
      out.push_back(i + 2 < data.size() ? table[b & 63] : '=');
    }
    return out;
  }
};

// A UV sphere (outward normals, uvs from longitude and latitude).
inline GltfPrimitive uvSphere(glm::vec3 centre, float radius, int slices = 32, int stacks = 16,
                              bool withNormals = true) {
  GltfPrimitive p;
  for (int j = 0; j <= stacks; ++j) {
    const float theta = glm::pi<float>() * float(j) / float(stacks);
    for (int i = 0; i <= slices; ++i) {
      const float phi = glm::two_pi<float>() * float(i) / float(slices);
      const glm::vec3 n(std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi));
      p.positions.push_back(centre + radius * n);
      if (withNormals) p.normals.push_back(n);
      p.uvs.push_back(glm::vec2(float(i) / float(slices), float(j) / float(stacks)));
    }
  }
  const int row = slices + 1;
  for (int j = 0; j < stacks; ++j) {
    for (int i = 0; i < slices; ++i) {
      const std::uint32_t a = std::uint32_t(j * row + i), b = a + 1, c = a + std::uint32_t(row), d = c + 1;
      p.indices.insert(p.indices.end(), {a, c, b, b, c, d});
    }
  }
  return p;
}

// An axis-aligned box [lo, hi] without normals (the loader gives it face normals).
inline GltfPrimitive flatBox(glm::vec3 lo, glm::vec3 hi) {
  GltfPrimitive p;
  for (int i = 0; i < 8; ++i)
    p.positions.push_back(glm::vec3(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z));
  p.indices = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4,
               2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
  return p;
}

}  // namespace vvrt::test
