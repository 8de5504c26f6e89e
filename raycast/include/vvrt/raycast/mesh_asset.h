// Triangle meshes from glTF 2.0 files (.gltf with its buffers, .glb), placed in world space
// (RENDERING.md §10): what both paths draw, the GL mesh pass and the CPU tracer's Embree scene.
// Owns reading (through tinygltf), the checks a hostile file meets (size limits, indices and
// accessors in range, a message naming the file and the problem), flattening the node hierarchy
// into world-space triangles, and the scene's per-mesh transform and colour override. Does not
// own drawing or intersecting them. No GL.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "vvrt/raycast/error.h"
#include "vvrt/raycast/render_settings.h"

namespace vvrt {

// A glTF file that cannot be read or is out of bounds.
class MeshError : public InputError {
 public:
  using InputError::InputError;
};

// The bounds every mesh file is held to (docs/limits.md). A file over one is refused with a
// message naming the limit, before its memory is allocated where the size is known up front.
struct MeshLimits {
  std::size_t fileBytes = std::size_t(512) << 20;    // the .gltf/.glb and each external buffer or image
  std::size_t triangles = std::size_t(1) << 24;      // all primitives of all nodes, instances counted
  int textureSide = 8192;                            // each side of each image
  std::size_t textureBytes = std::size_t(1) << 30;   // all decoded images together (RGBA8)
  int nodeDepth = 64;                                // nesting of the node hierarchy
  std::size_t nodeInstances = std::size_t(1) << 16;  // meshes placed by nodes (a node graph can repeat one)
  bool externalFiles = true;                         // buffers and images in other files (fuzzing: off)
};

// An RGBA8 image with glTF's sampler wrap modes (filtering is always bilinear on level 0, §10).
enum class TextureWrap { Repeat, ClampToEdge, MirroredRepeat };
struct MeshTexture {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  // row 0 first, as glTF's uv (0,0) is the first texel
  TextureWrap wrapS = TextureWrap::Repeat, wrapT = TextureWrap::Repeat;
  // The texel at (u, v) bilinearly filtered as GL_LINEAR on level 0 with these wrap modes, in
  // [0,1] (values as stored).
  glm::vec4 sample(glm::vec2 uv) const;
};

// One glTF primitive placed by one node: triangles in world space (or the file's space before
// placeMesh), with a normal and a uv per vertex. A primitive without normals is given its face
// normals (its triangles then have vertices of their own).
struct MeshPart {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;
  std::vector<glm::vec2> uvs;  // empty: no texture coordinates (texture unused)
  std::vector<std::uint32_t> indices;
  glm::vec4 baseColour{1.0f};  // baseColorFactor
  int texture = -1;            // into MeshAsset::textures, or −1
  std::size_t triangleCount() const { return indices.size() / 3; }
};

struct MeshAsset {
  std::string name;  // the file, for messages
  std::vector<MeshPart> parts;
  std::vector<MeshTexture> textures;
  std::size_t triangleCount() const;
  // World-space bounds of every vertex (min > max when empty).
  glm::vec3 boundsMin() const;
  glm::vec3 boundsMax() const;
};

// The file (.gltf or .glb, by its content), its default scene (or its first, or every root node
// when it has none) flattened: every node's mesh with the product of the node transforms, once
// per instance where the node has EXT_mesh_gpu_instancing.
// Throws MeshError naming the file and the problem.
MeshAsset loadMeshAsset(const std::string& path, const MeshLimits& limits = {});
// The same from bytes in memory; `where` names them in messages, `baseDir` resolves external files.
MeshAsset meshAssetFromMemory(const std::uint8_t* data, std::size_t size, const std::string& where,
                              const std::string& baseDir, const MeshLimits& limits = {});

// A mesh of a scene: the file, where it stands (world = T·R·S·file), and an optional colour that
// replaces every material's base colour factor and texture.
struct MeshPlacement {
  std::string file;
  ModelTransform transform;
  std::optional<glm::vec3> colour;
  bool operator==(const MeshPlacement& o) const {
    return file == o.file && colour == o.colour && transform.translation == o.transform.translation &&
           transform.rotationDegrees == o.transform.rotationDegrees && transform.scale == o.transform.scale;
  }
};

// The asset moved into world space by the placement (normals by the inverse transpose).
MeshAsset placeMesh(MeshAsset asset, const ModelTransform& transform, const std::optional<glm::vec3>& colour);
// Loads and places every mesh of a scene (relative paths were resolved by the scene loader).
std::vector<MeshAsset> loadSceneMeshes(const std::vector<MeshPlacement>& meshes, const MeshLimits& limits = {});

}  // namespace vvrt
