// glTF 2.0 through tinygltf (Debian's libtinygltf, which also parses the JSON and the GLB
// container): this file adds what a hostile file needs on top (every index, accessor and buffer
// range checked before it is read, size limits, external files read only within the limit,
// images decoded by our own stb call so their size is checked before they are), and turns the
// node graph into world-space triangles.
#include "vvrt/raycast/mesh_asset.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <stb_image.h>
#include <tiny_gltf.h>

#include "jpeg_image.h"

namespace vvrt {

namespace {

// State the tinygltf callbacks share: the limits and what has been spent of them.
struct LoadContext {
  const MeshLimits* limits;
  std::string where;
  std::size_t textureBytes = 0;
};

bool fileExists(const std::string& path, void*) { return std::filesystem::is_regular_file(path); }
// tinygltf's default expands `~` and variables through wordexp; a path in a file is a path.
std::string expandPath(const std::string& path, void*) { return path; }
bool writeNothing(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err = "writing is not supported";
  return false;
}
bool readExternal(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
  const auto& ctx = *static_cast<LoadContext*>(user);
  if (!ctx.limits->externalFiles) {
    *err = "refers to an external file '" + path + "', which this load does not allow";
    return false;
  }
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) {
    *err = "cannot read the external file '" + path + "': " + ec.message();
    return false;
  }
  if (size > ctx.limits->fileBytes) {
    *err = "the external file '" + path + "' has " + std::to_string(size) + " bytes, more than the limit of " +
           std::to_string(ctx.limits->fileBytes);
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  out->resize(std::size_t(size));
  if (size > 0 && !in.read(reinterpret_cast<char*>(out->data()), std::streamsize(size))) {
    *err = "cannot read the external file '" + path + "'";
    return false;
  }
  return true;
}

// Decodes an image as RGBA8 after checking its size from the header: PNG through stb_image, JPEG
// through libjpeg-turbo (jpeg_image.h), glTF's two image formats.
bool decodeImage(tinygltf::Image* image, int index, std::string* err, const unsigned char* bytes, std::size_t size,
                 LoadContext& ctx) {
  if (!bytes || size == 0) {
    *err = "image " + std::to_string(index) + " is empty";  // (stb_image would memcpy from null)
    return false;
  }
  if (size > std::size_t(std::numeric_limits<int>::max())) {
    *err = "image " + std::to_string(index) + " is too large";
    return false;
  }
  const int side = ctx.limits->textureSide;
  const std::size_t bytesLeft = ctx.limits->textureBytes - std::min(ctx.textureBytes, ctx.limits->textureBytes);
  int w = 0, h = 0, comp = 0;
  std::vector<std::uint8_t> rgba;
  if (looksLikeJpeg(bytes, size)) {
    std::string why;
    if (!decodeJpeg(bytes, size, side, bytesLeft, w, h, rgba, &why)) {
      *err = "image " + std::to_string(index) + ": " + why;
      return false;
    }
  } else {
    if (!stbi_info_from_memory(bytes, int(size), &w, &h, &comp)) {
      *err = "image " + std::to_string(index) + " is neither PNG nor JPEG (the image formats glTF allows)";
      return false;
    }
    if (w < 1 || h < 1 || w > side || h > side) {
      *err = "image " + std::to_string(index) + " is " + std::to_string(w) + "x" + std::to_string(h) +
             ", outside the limit of 1.." + std::to_string(side) + " a side";
      return false;
    }
    if (std::size_t(w) * std::size_t(h) * 4 > bytesLeft) {
      *err = "the images need more than the limit of " + std::to_string(ctx.limits->textureBytes) + " bytes decoded";
      return false;
    }
    stbi_uc* pixels = stbi_load_from_memory(bytes, int(size), &w, &h, &comp, 4);
    if (!pixels) {
      *err = "image " + std::to_string(index) + " cannot be decoded: " + stbi_failure_reason();
      return false;
    }
    rgba.assign(pixels, pixels + std::size_t(w) * std::size_t(h) * 4);
    stbi_image_free(pixels);
  }
  const std::size_t bytesNeeded = rgba.size();
  ctx.textureBytes += bytesNeeded;
  image->width = w;
  image->height = h;
  image->component = 4;
  image->bits = 8;
  image->pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  image->image = std::move(rgba);
  return true;
}

// tinygltf's image callback. An image in a buffer view is left for decodeBufferViewImages: tinygltf
// 2.7 hands over the view's bytes without checking that the view lies inside its buffer (the fuzzer
// found stb_image reading past the end), so those are decoded after the load, range-checked.
bool loadImage(tinygltf::Image* image, const int index, std::string* err, std::string*, int, int,
               const unsigned char* bytes, int size, void* user) {
  if (image->bufferView >= 0) return true;
  if (size < 0) {
    *err = "image " + std::to_string(index) + " has a negative size";
    return false;
  }
  return decodeImage(image, index, err, bytes, std::size_t(size), *static_cast<LoadContext*>(user));
}

// The images in buffer views, each view checked against its buffer before a byte is read.
void decodeBufferViewImages(tinygltf::Model& model, LoadContext& ctx) {
  for (std::size_t i = 0; i < model.images.size(); ++i) {
    tinygltf::Image& im = model.images[i];
    if (im.bufferView < 0 || !im.image.empty()) continue;
    const std::string name = "image " + std::to_string(i);
    if (std::size_t(im.bufferView) >= model.bufferViews.size())
      throw MeshError(ctx.where + ": " + name + " names a missing buffer view");
    const auto& v = model.bufferViews[std::size_t(im.bufferView)];
    if (v.buffer < 0 || std::size_t(v.buffer) >= model.buffers.size())
      throw MeshError(ctx.where + ": " + name + ": its buffer view names no buffer");
    const auto& b = model.buffers[std::size_t(v.buffer)].data;
    if (v.byteOffset > b.size() || v.byteLength > b.size() - v.byteOffset)
      throw MeshError(ctx.where + ": " + name + ": its buffer view runs past the end of its buffer");
    std::string err;
    if (!decodeImage(&im, int(i), &err, b.data() + v.byteOffset, v.byteLength, ctx))
      throw MeshError(ctx.where + ": " + err);
  }
}

// Reads accessors and walks nodes, failing with the file's name and the glTF object at fault.
class Flattener {
 public:
  Flattener(const tinygltf::Model& model, const std::string& where, const MeshLimits& limits)
      : m_(model), where_(where), limits_(limits) {}

  [[noreturn]] void fail(const std::string& what) const { throw MeshError(where_ + ": " + what); }

  MeshAsset run() {
    MeshAsset asset;
    asset.name = where_;
    readTextures(asset);
    std::vector<int> roots;
    if (!m_.scenes.empty()) {
      const int s = m_.defaultScene >= 0 && std::size_t(m_.defaultScene) < m_.scenes.size() ? m_.defaultScene : 0;
      roots = m_.scenes[std::size_t(s)].nodes;
    } else {
      // No scene: every node no other node names as a child.
      std::vector<bool> child(m_.nodes.size(), false);
      for (const auto& n : m_.nodes)
        for (int c : n.children)
          if (c >= 0 && std::size_t(c) < child.size()) child[std::size_t(c)] = true;
      for (std::size_t i = 0; i < m_.nodes.size(); ++i)
        if (!child[i]) roots.push_back(int(i));
    }
    for (int r : roots) visit(r, glm::dmat4(1.0), 0, asset);
    if (asset.parts.empty()) fail("holds no triangles (no node of its scene places a mesh with triangles)");
    return asset;
  }

 private:
  void readTextures(MeshAsset& asset) {
    for (std::size_t i = 0; i < m_.textures.size(); ++i) {
      const auto& t = m_.textures[i];
      MeshTexture out;
      if (t.source >= 0 && std::size_t(t.source) < m_.images.size()) {
        const auto& im = m_.images[std::size_t(t.source)];
        if (im.width > 0 && im.height > 0 && im.component == 4 && im.bits == 8 &&
            im.image.size() == std::size_t(im.width) * std::size_t(im.height) * 4) {
          out.width = im.width;
          out.height = im.height;
          out.rgba = im.image;
        }
      }
      if (t.sampler >= 0 && std::size_t(t.sampler) < m_.samplers.size()) {
        const auto& s = m_.samplers[std::size_t(t.sampler)];
        out.wrapS = wrapOf(s.wrapS);
        out.wrapT = wrapOf(s.wrapT);
      }
      asset.textures.push_back(std::move(out));
    }
  }
  static TextureWrap wrapOf(int mode) {
    if (mode == TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE) return TextureWrap::ClampToEdge;
    if (mode == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT) return TextureWrap::MirroredRepeat;
    return TextureWrap::Repeat;
  }

  static glm::dmat4 localMatrix(const tinygltf::Node& n) {
    if (n.matrix.size() == 16) return glm::make_mat4(n.matrix.data());  // column-major, as glm
    glm::dmat4 T(1.0), R(1.0), S(1.0);
    if (n.translation.size() == 3) T = glm::translate(glm::dmat4(1.0), glm::make_vec3(n.translation.data()));
    if (n.rotation.size() == 4) {
      const glm::dquat q(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);  // glTF: x, y, z, w
      if (glm::length(q) > 0.0) R = glm::mat4_cast(glm::normalize(q));
    }
    if (n.scale.size() == 3) S = glm::scale(glm::dmat4(1.0), glm::make_vec3(n.scale.data()));
    return T * R * S;
  }

  void visit(int index, const glm::dmat4& parent, int depth, MeshAsset& asset) {
    if (index < 0 || std::size_t(index) >= m_.nodes.size()) fail("node " + std::to_string(index) + " does not exist");
    if (depth >= limits_.nodeDepth) {
      fail("its node hierarchy is deeper than the limit of " + std::to_string(limits_.nodeDepth) +
           " (or a node is its own ancestor)");
    }
    const tinygltf::Node& n = m_.nodes[std::size_t(index)];
    const glm::dmat4 world = parent * localMatrix(n);
    for (int i = 0; i < 16; ++i) {
      if (!std::isfinite(glm::value_ptr(world)[i]))
        fail("node " + std::to_string(index) + " has a non-finite transform");
    }
    if (n.mesh >= 0) {
      if (std::size_t(n.mesh) >= m_.meshes.size()) fail("node " + std::to_string(index) + " names a missing mesh");
      for (const glm::dmat4& instance : instanceMatrices(n, index)) {
        if (++instances_ > limits_.nodeInstances) {
          fail("its nodes place more than the limit of " + std::to_string(limits_.nodeInstances) + " meshes");
        }
        const glm::dmat4 placed = world * instance;
        const double det = glm::determinant(glm::dmat3(placed));
        if (!(std::fabs(det) > 1e-30) || !std::isfinite(det))
          fail("node " + std::to_string(index) + " has a singular transform (a zero scale)");
        const auto& mesh = m_.meshes[std::size_t(n.mesh)];
        for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
          addPrimitive(mesh.primitives[p], "mesh " + std::to_string(n.mesh) + " primitive " + std::to_string(p), placed,
                       asset);
        }
      }
    }
    for (int c : n.children) visit(c, world, depth + 1, asset);
  }

  // The node's mesh placements within the node: one identity, or with EXT_mesh_gpu_instancing
  // (vvrt export writes it) one T·R·S per instance from its accessors, each counted against the
  // instance limit before the list is built.
  std::vector<glm::dmat4> instanceMatrices(const tinygltf::Node& n, int index) const {
    const auto ext = n.extensions.find("EXT_mesh_gpu_instancing");
    if (ext == n.extensions.end()) return {glm::dmat4(1.0)};
    const std::string what = "node " + std::to_string(index) + " EXT_mesh_gpu_instancing";
    if (!ext->second.IsObject() || !ext->second.Has("attributes") || !ext->second.Get("attributes").IsObject())
      fail(what + " has no attributes object");
    const tinygltf::Value& attrs = ext->second.Get("attributes");
    std::size_t count = 0;
    bool any = false;
    auto attribute = [&](const char* name, int type, int components, bool allowInts) {
      if (!attrs.Has(name)) return std::vector<double>();
      const tinygltf::Value& v = attrs.Get(name);
      if (!v.IsNumber()) fail(what + " " + name + " is not an accessor index");
      std::vector<double> values = read(v.GetNumberAsInt(), type, what + " " + name, allowInts);
      const std::size_t c = values.size() / std::size_t(components);
      if (any && c != count)
        fail(what + " " + name + " has " + std::to_string(c) + " instances, another attribute " +
             std::to_string(count));
      if (c > limits_.nodeInstances) {
        fail(what + " places " + std::to_string(c) + " instances, more than the limit of " +
             std::to_string(limits_.nodeInstances) + " meshes");
      }
      count = c;
      any = true;
      return values;
    };
    const std::vector<double> T = attribute("TRANSLATION", TINYGLTF_TYPE_VEC3, 3, false);
    const std::vector<double> R = attribute("ROTATION", TINYGLTF_TYPE_VEC4, 4, true);  // may be normalised ints
    const std::vector<double> S = attribute("SCALE", TINYGLTF_TYPE_VEC3, 3, false);
    if (!any) fail(what + " names none of TRANSLATION, ROTATION and SCALE");
    std::vector<glm::dmat4> out(count, glm::dmat4(1.0));
    for (std::size_t i = 0; i < count; ++i) {
      glm::dmat4 t(1.0), r(1.0), sc(1.0);
      if (!T.empty()) t = glm::translate(glm::dmat4(1.0), glm::dvec3(T[3 * i], T[3 * i + 1], T[3 * i + 2]));
      if (!R.empty()) {
        const glm::dquat q(R[4 * i + 3], R[4 * i], R[4 * i + 1], R[4 * i + 2]);  // x, y, z, w
        if (glm::length(q) > 0.0) r = glm::mat4_cast(glm::normalize(q));
      }
      if (!S.empty()) sc = glm::scale(glm::dmat4(1.0), glm::dvec3(S[3 * i], S[3 * i + 1], S[3 * i + 2]));
      out[i] = t * r * sc;
    }
    return out;
  }

  // The elements of an accessor as doubles, `components` per element, range-checked.
  std::vector<double> read(int accessorIndex, int wantType, const std::string& what, bool allowInts) const {
    if (accessorIndex < 0 || std::size_t(accessorIndex) >= m_.accessors.size())
      fail(what + " names accessor " + std::to_string(accessorIndex) + ", which does not exist");
    const auto& a = m_.accessors[std::size_t(accessorIndex)];
    const std::string name = what + " (accessor " + std::to_string(accessorIndex) + ")";
    if (a.type != wantType) fail(name + " has the wrong type for its use");
    if (a.sparse.isSparse) fail(name + " is sparse, which is not supported");
    const int components = tinygltf::GetNumComponentsInType(std::uint32_t(a.type));
    const int size = tinygltf::GetComponentSizeInBytes(std::uint32_t(a.componentType));
    if (components < 1 || size < 1) fail(name + " has an unknown component type");
    if (a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT && !allowInts) fail(name + " must hold floats");
    if (a.componentType == TINYGLTF_COMPONENT_TYPE_DOUBLE) fail(name + " holds doubles, which glTF does not allow");
    if (a.bufferView < 0 || std::size_t(a.bufferView) >= m_.bufferViews.size())
      fail(name + " has no buffer view (accessors without data are not supported)");
    const auto& v = m_.bufferViews[std::size_t(a.bufferView)];
    if (v.buffer < 0 || std::size_t(v.buffer) >= m_.buffers.size()) fail(name + ": its buffer view names no buffer");
    const auto& b = m_.buffers[std::size_t(v.buffer)].data;
    if (v.byteOffset > b.size() || v.byteLength > b.size() - v.byteOffset)
      fail(name + ": its buffer view runs past the end of its buffer");
    const std::size_t element = std::size_t(components) * std::size_t(size);
    const std::size_t stride = v.byteStride ? v.byteStride : element;
    if (stride < element) fail(name + ": the buffer view's stride is shorter than an element");
    if (a.count == 0) return {};
    if (a.count > (std::numeric_limits<std::size_t>::max() - element) / stride || a.byteOffset > v.byteLength ||
        (a.count - 1) * stride + element > v.byteLength - a.byteOffset)
      fail(name + " runs past the end of its buffer view");
    if (a.count * std::size_t(components) > limits_.triangles * 9)
      fail(name + " has more elements than the triangle limit allows");
    std::vector<double> out(a.count * std::size_t(components));
    const std::uint8_t* base = b.data() + v.byteOffset + a.byteOffset;
    for (std::size_t i = 0; i < a.count; ++i) {
      const std::uint8_t* e = base + i * stride;
      for (int c = 0; c < components; ++c)
        out[i * std::size_t(components) + std::size_t(c)] =
            component(e + std::size_t(c) * std::size_t(size), a.componentType, a.normalized);
    }
    return out;
  }
  static double component(const std::uint8_t* p, int type, bool normalized) {
    auto get = [p](auto v) {
      std::memcpy(&v, p, sizeof v);
      return v;
    };
    switch (type) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT: return double(get(float{}));
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? get(std::uint8_t{}) / 255.0 : get(std::uint8_t{});
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
        return normalized ? get(std::uint16_t{}) / 65535.0 : get(std::uint16_t{});
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return double(get(std::uint32_t{}));
      case TINYGLTF_COMPONENT_TYPE_BYTE:
        return normalized ? std::max(get(std::int8_t{}) / 127.0, -1.0) : get(std::int8_t{});
      case TINYGLTF_COMPONENT_TYPE_SHORT:
        return normalized ? std::max(get(std::int16_t{}) / 32767.0, -1.0) : get(std::int16_t{});
      default: return 0.0;
    }
  }

  void addPrimitive(const tinygltf::Primitive& prim, const std::string& what, const glm::dmat4& world,
                    MeshAsset& asset) {
    const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
    // Points and lines are not surfaces: nothing for §10 to hit.
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN)
      return;
    const auto pos = prim.attributes.find("POSITION");
    if (pos == prim.attributes.end()) fail(what + " has no POSITION attribute");
    const std::vector<double> P = read(pos->second, TINYGLTF_TYPE_VEC3, what + " POSITION", false);
    const std::size_t vertices = P.size() / 3;
    for (double x : P)
      if (!std::isfinite(x)) fail(what + " has a non-finite vertex position");

    // Indices (or 0, 1, 2, ...), then the mode's triangles.
    std::vector<std::uint32_t> list;
    if (prim.indices >= 0) {
      if (std::size_t(prim.indices) >= m_.accessors.size())
        fail(what + " indices name accessor " + std::to_string(prim.indices) + ", which does not exist");
      const int type = m_.accessors[std::size_t(prim.indices)].componentType;
      if (type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
          type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
        fail(what + " indices must be unsigned integers");
      const std::vector<double> I = read(prim.indices, TINYGLTF_TYPE_SCALAR, what + " indices", true);
      list.reserve(I.size());
      for (double i : I) {
        if (!(i >= 0.0 && i < double(vertices)))
          fail(what + " has index " + std::to_string(std::uint64_t(i)) + ", past its " + std::to_string(vertices) +
               " vertices");
        list.push_back(std::uint32_t(i));
      }
    } else {
      if (vertices > std::numeric_limits<std::uint32_t>::max()) fail(what + " has too many vertices");
      list.resize(vertices);
      for (std::size_t i = 0; i < vertices; ++i) list[i] = std::uint32_t(i);
    }
    std::vector<std::uint32_t> tris;
    if (mode == TINYGLTF_MODE_TRIANGLES) {
      tris.assign(list.begin(), list.begin() + std::ptrdiff_t(list.size() / 3 * 3));
    } else {
      for (std::size_t i = 2; i < list.size(); ++i) {
        if (mode == TINYGLTF_MODE_TRIANGLE_FAN) tris.insert(tris.end(), {list[0], list[i - 1], list[i]});
        else if (i % 2 == 0) tris.insert(tris.end(), {list[i - 2], list[i - 1], list[i]});
        else tris.insert(tris.end(), {list[i - 1], list[i - 2], list[i]});  // keep the winding
      }
    }
    if (tris.empty()) return;
    triangles_ += tris.size() / 3;
    if (triangles_ > limits_.triangles)
      fail("has more than the limit of " + std::to_string(limits_.triangles) + " triangles");

    // Material: base colour factor and texture.
    MeshPart part;
    int texCoord = 0;
    if (prim.material >= 0) {
      if (std::size_t(prim.material) >= m_.materials.size()) fail(what + " names a missing material");
      const auto& pbr = m_.materials[std::size_t(prim.material)].pbrMetallicRoughness;
      if (pbr.baseColorFactor.size() == 4) {
        for (int c = 0; c < 4; ++c) {
          const double f = pbr.baseColorFactor[std::size_t(c)];
          if (!std::isfinite(f)) fail(what + ": its material's baseColorFactor is not finite");
          part.baseColour[c] = float(std::clamp(f, 0.0, 1.0));
        }
      }
      const int t = pbr.baseColorTexture.index;
      if (t >= 0) {
        if (std::size_t(t) >= asset.textures.size()) fail(what + ": its material names a missing texture");
        if (!asset.textures[std::size_t(t)].rgba.empty()) part.texture = t;
        texCoord = pbr.baseColorTexture.texCoord;
      }
    }
    std::vector<double> UV;
    if (part.texture >= 0) {
      const auto uv = prim.attributes.find("TEXCOORD_" + std::to_string(texCoord));
      if (uv == prim.attributes.end()) {
        part.texture = -1;  // a texture without coordinates to read it at: the factor alone
      } else {
        UV = read(uv->second, TINYGLTF_TYPE_VEC2, what + " TEXCOORD_" + std::to_string(texCoord), true);
        if (UV.size() / 2 != vertices) fail(what + ": TEXCOORD has another count than POSITION");
        for (double x : UV)
          if (!std::isfinite(x)) fail(what + " has a non-finite texture coordinate");
      }
    }
    std::vector<double> N;
    if (const auto nrm = prim.attributes.find("NORMAL"); nrm != prim.attributes.end()) {
      N = read(nrm->second, TINYGLTF_TYPE_VEC3, what + " NORMAL", false);
      if (N.size() != P.size()) fail(what + ": NORMAL has another count than POSITION");
      // A normal that cannot be normalised would shade as NaN: the primitive takes face normals.
      for (std::size_t i = 0; i < vertices && !N.empty(); ++i) {
        const glm::dvec3 n(N[3 * i], N[3 * i + 1], N[3 * i + 2]);
        if (!std::isfinite(n.x + n.y + n.z) || !(glm::length(n) > 1e-12)) N.clear();
      }
    }

    // Into world space (normals by the inverse transpose).
    const glm::dmat3 normalMatrix = glm::transpose(glm::inverse(glm::dmat3(world)));
    auto position = [&](std::size_t i) {
      return glm::vec3(world * glm::dvec4(P[3 * i], P[3 * i + 1], P[3 * i + 2], 1.0));
    };
    auto uvAt = [&](std::size_t i) {
      return UV.empty() ? glm::vec2(0.0f) : glm::vec2(float(UV[2 * i]), float(UV[2 * i + 1]));
    };
    if (!N.empty()) {
      part.positions.resize(vertices);
      part.normals.resize(vertices);
      for (std::size_t i = 0; i < vertices; ++i) {
        part.positions[i] = position(i);
        part.normals[i] = glm::vec3(glm::normalize(normalMatrix * glm::dvec3(N[3 * i], N[3 * i + 1], N[3 * i + 2])));
      }
      if (!UV.empty()) {
        part.uvs.resize(vertices);
        for (std::size_t i = 0; i < vertices; ++i) part.uvs[i] = uvAt(i);
      }
      part.indices = std::move(tris);
    } else {
      // Face normals (§10): each triangle gets its own three vertices.
      const std::size_t n = tris.size();
      part.positions.resize(n);
      part.normals.resize(n);
      if (!UV.empty()) part.uvs.resize(n);
      part.indices.resize(n);
      for (std::size_t t = 0; t < n; t += 3) {
        const glm::vec3 a = position(tris[t]), b = position(tris[t + 1]), c = position(tris[t + 2]);
        const glm::vec3 cr = glm::cross(b - a, c - a);
        const float len = glm::length(cr);
        const glm::vec3 face = len > 0.0f && std::isfinite(len) ? cr / len : glm::vec3(0.0f, 0.0f, 1.0f);
        for (std::size_t k = 0; k < 3; ++k) {
          part.positions[t + k] = k == 0 ? a : (k == 1 ? b : c);
          part.normals[t + k] = face;
          if (!UV.empty()) part.uvs[t + k] = uvAt(tris[t + k]);
          part.indices[t + k] = std::uint32_t(t + k);
        }
      }
    }
    for (const glm::vec3& p : part.positions)
      if (!std::isfinite(p.x + p.y + p.z)) fail(what + " is placed outside float range by its node transforms");
    asset.parts.push_back(std::move(part));
  }

  const tinygltf::Model& m_;
  std::string where_;
  const MeshLimits& limits_;
  std::size_t triangles_ = 0, instances_ = 0;
};

}  // namespace

glm::vec4 MeshTexture::sample(glm::vec2 uv) const {
  if (rgba.empty() || width < 1 || height < 1) return glm::vec4(1.0f);
  // GL_LINEAR on level 0 (OpenGL 4.6 §8.14.2): i0 = wrap(⌊u·w − ½⌋), i1 = wrap(i0 + 1), α = frac.
  auto wrap = [](long i, int size, TextureWrap mode) -> int {
    const long n = size;
    switch (mode) {
      case TextureWrap::ClampToEdge: return int(std::clamp(i, 0L, n - 1));
      case TextureWrap::MirroredRepeat: {
        long m = ((i % (2 * n)) + 2 * n) % (2 * n) - n;  // in [−n, n)
        m = m >= 0 ? m : -(1 + m);
        return int(n - 1 - m);
      }
      case TextureWrap::Repeat: break;
    }
    return int(((i % n) + n) % n);
  };
  auto axis = [&](float s, int size, TextureWrap mode, int& i0, int& i1, float& a) {
    // Very large coordinates lose their fraction in float either way; keep the index in range.
    const double x = std::clamp(double(s) * double(size) - 0.5, -1e15, 1e15);
    const double f = std::floor(x);
    a = float(x - f);
    i0 = wrap(long(f), size, mode);
    i1 = wrap(long(f) + 1, size, mode);
  };
  int x0, x1, y0, y1;
  float ax, ay;
  axis(uv.x, width, wrapS, x0, x1, ax);
  axis(uv.y, height, wrapT, y0, y1, ay);
  auto texel = [&](int x, int y) {
    const std::size_t i = (std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4;
    return glm::vec4(rgba[i], rgba[i + 1], rgba[i + 2], rgba[i + 3]) / 255.0f;
  };
  return glm::mix(glm::mix(texel(x0, y0), texel(x1, y0), ax), glm::mix(texel(x0, y1), texel(x1, y1), ax), ay);
}

std::size_t MeshAsset::triangleCount() const {
  std::size_t n = 0;
  for (const auto& p : parts) n += p.triangleCount();
  return n;
}

glm::vec3 MeshAsset::boundsMin() const {
  glm::vec3 lo(std::numeric_limits<float>::max());
  for (const auto& p : parts)
    for (const auto& v : p.positions) lo = glm::min(lo, v);
  return lo;
}

glm::vec3 MeshAsset::boundsMax() const {
  glm::vec3 hi(std::numeric_limits<float>::lowest());
  for (const auto& p : parts)
    for (const auto& v : p.positions) hi = glm::max(hi, v);
  return hi;
}

MeshAsset meshAssetFromMemory(const std::uint8_t* data, std::size_t size, const std::string& where,
                              const std::string& baseDir, const MeshLimits& limits) {
  if (size > limits.fileBytes) {
    throw MeshError(where + ": has " + std::to_string(size) + " bytes, more than the limit of " +
                    std::to_string(limits.fileBytes));
  }
  if (size > std::size_t(std::numeric_limits<unsigned int>::max())) throw MeshError(where + ": too large");
  LoadContext ctx{&limits, where};
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(loadImage, &ctx);
  loader.SetFsCallbacks(tinygltf::FsCallbacks{fileExists, expandPath, readExternal, writeNothing, &ctx});
  tinygltf::Model model;
  std::string err, warn;
  const bool binary = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
  bool ok = false;
  if (binary) {
    ok = loader.LoadBinaryFromMemory(&model, &err, &warn, data, static_cast<unsigned int>(size), baseDir);
  } else {
    ok = loader.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(data),
                                    static_cast<unsigned int>(size), baseDir);
  }
  if (!ok) {
    // tinygltf's messages end in newlines and may hold several lines; one line here.
    std::string why = err.empty() ? "not a glTF 2.0 file" : err;
    std::replace(why.begin(), why.end(), '\n', ' ');
    while (!why.empty() && why.back() == ' ') why.pop_back();
    throw MeshError(where + ": cannot read it as glTF 2.0 (" + std::string(binary ? ".glb" : ".gltf") + "): " + why);
  }
  decodeBufferViewImages(model, ctx);
  return Flattener(model, where, limits).run();
}

MeshAsset loadMeshAsset(const std::string& path, const MeshLimits& limits) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw MeshError(path + ": no such mesh file");
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw MeshError(path + ": cannot read it: " + ec.message());
  if (size > limits.fileBytes) {
    throw MeshError(path + ": has " + std::to_string(size) + " bytes, more than the limit of " +
                    std::to_string(limits.fileBytes));
  }
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  std::ifstream in(path, std::ios::binary);
  if (size > 0 && !in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(size)))
    throw MeshError(path + ": cannot read it");
  const std::string base = std::filesystem::path(path).parent_path().string();
  return meshAssetFromMemory(bytes.data(), bytes.size(), path, base.empty() ? "." : base, limits);
}

MeshAsset placeMesh(MeshAsset asset, const ModelTransform& transform, const std::optional<glm::vec3>& colour) {
  const glm::mat4 M = transform.matrix();
  const glm::mat3 normalMatrix = glm::transpose(glm::inverse(glm::mat3(M)));
  for (MeshPart& p : asset.parts) {
    for (glm::vec3& v : p.positions) v = glm::vec3(M * glm::vec4(v, 1.0f));
    for (glm::vec3& n : p.normals) n = glm::normalize(normalMatrix * n);
    if (colour) {
      p.baseColour = glm::vec4(*colour, 1.0f);
      p.texture = -1;
    }
  }
  return asset;
}

std::vector<MeshAsset> loadSceneMeshes(const std::vector<MeshPlacement>& meshes, const MeshLimits& limits) {
  std::vector<MeshAsset> out;
  std::size_t triangles = 0;
  for (const MeshPlacement& m : meshes) {
    out.push_back(placeMesh(loadMeshAsset(m.file, limits), m.transform, m.colour));
    triangles += out.back().triangleCount();
    if (triangles > limits.triangles) {
      throw MeshError(m.file + ": the scene's meshes hold more than the limit of " + std::to_string(limits.triangles) +
                      " triangles together");
    }
  }
  return out;
}

}  // namespace vvrt
