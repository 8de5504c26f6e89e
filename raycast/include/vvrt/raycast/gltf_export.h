// Writing a scene of plain shapes as a glTF 2.0 binary (.glb) through tinygltf's writer, so a
// student can open the teaching scene in any glTF viewer or web page (issue 14 item 6). Owns the
// file's layout: one buffer, a material per colour, unit shapes (sphere, cylinder) placed by
// EXT_mesh_gpu_instancing or baked into plain triangles, line lists, triangle meshes with their
// textures, and the root node that turns the scene's up into glTF's +Y. Knows nothing of the
// teaching scene (engine/scene/scene_export.h turns one into calls here). No GL.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "vvrt/raycast/mesh_asset.h"

namespace vvrt {

// The unit shapes a family of instances is made of (the writer's own tessellation):
//   Sphere    radius 1 around the origin;
//   Cylinder  radius 1 around +Z from z = 0 to z = 1, open ends.
enum class GltfShape { Sphere, Cylinder };

// One instance: world = T · R · S · unit shape (EXT_mesh_gpu_instancing holds exactly these).
struct GltfTrs {
  glm::vec3 translation{0.0f};
  glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
  glm::vec3 scale{1.0f};
};

struct GltfExportOptions {
  // On: a family of instances with more than one member is one node with EXT_mesh_gpu_instancing
  // (listed as required, so a viewer without it says so instead of drawing one instance). Off:
  // every instance is baked into plain triangles, which every viewer draws, at many times the size.
  bool instancing = true;
  // The baked or written buffer may not grow past this (a dense screen's samples baked without
  // instancing); past it the export is refused with a message that says so.
  std::size_t maxBufferBytes = std::size_t(1) << 30;
  // The scene's up: the root node rotates it onto glTF's +Y.
  glm::vec3 up{0.0f, 1.0f, 0.0f};
};

// What was written, for messages and tests.
struct GltfExportCounts {
  std::size_t nodes = 0, meshes = 0, materials = 0, cameras = 0;
  std::size_t instances = 0;       // unit shapes placed, instanced or baked
  std::size_t instancedNodes = 0;  // nodes with EXT_mesh_gpu_instancing
  std::size_t triangles = 0;       // written triangles (a unit shape's once when instanced)
  std::size_t lineSegments = 0;
  std::size_t bufferBytes = 0;
};

// Colours are given as our renderer draws them (display values, RENDERING.md: no sRGB framebuffer)
// and stored linear, as glTF wants, so a viewer's output encoding gives the same values back.
// Unlit parts use KHR_materials_unlit (a viewer without it lights them, which is its fallback).
class GltfExport {
 public:
  explicit GltfExport(GltfExportOptions options = {});
  ~GltfExport();
  GltfExport(const GltfExport&) = delete;
  GltfExport& operator=(const GltfExport&) = delete;
  GltfExport(GltfExport&&) noexcept;
  GltfExport& operator=(GltfExport&&) noexcept;

  // A family of unit shapes of one colour (rgb, opacity: below 1 is alpha-blended).
  void addInstances(const std::string& name, GltfShape shape, const std::vector<GltfTrs>& instances, glm::vec4 colour,
                    bool lit);
  // Triangles already in world space, of one colour; normals empty: face normals are computed.
  void addTriangles(const std::string& name, const std::vector<glm::vec3>& positions,
                    const std::vector<glm::vec3>& normals, const std::vector<std::uint32_t>& indices, glm::vec4 colour,
                    bool lit);
  // Line segments (pairs of points) of one colour, unlit.
  void addLines(const std::string& name, const std::vector<glm::vec3>& segmentEnds, glm::vec4 colour);
  // A perspective camera at `eye` looking at `target` (a viewer lists it to look through).
  void addCamera(const std::string& name, glm::vec3 eye, glm::vec3 target, glm::vec3 up, float fovYDegrees,
                 float aspect);
  // A loaded mesh (world space, its parts' colours and textures as loaded or overridden).
  void addMesh(const MeshAsset& mesh, const std::string& name);

  GltfExportCounts counts() const;
  // The .glb bytes.
  std::string glb() const;
  // Writes glb() to `path` through a temporary file renamed over it (output_file.h); throws
  // InputError naming the path.
  void write(const std::string& path) const;

  // The display value `c` (0..1) as glTF's linear value (the sRGB transfer function inverted).
  static float linearFromDisplay(float c);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  GltfExportCounts counts_;
};

}  // namespace vvrt
