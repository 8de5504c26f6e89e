// The GL side of RENDERING.md §10: a scene's glTF meshes (mesh_asset.h, already in world space)
// as vertex arrays and textures, drawn opaque with depth written, lit like the volume
// (surface_shading.glsl). The frame renderer draws them into its geometry target before the
// volume pass, which then stops each ray at their depth, in every view and both eyes. Binding
// and clearing the target is the caller's.
//
// Props are meshes that move: uploaded once each (addProp, in their file's space) and placed by
// a model matrix per frame (setInstances: the headset's controllers, plinth and floor), drawn by
// the same program into the same target as the scene's meshes, so the volume stops at them too.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vvrt/engine/gl/gl_handle.h"
#include "vvrt/engine/gl/shader.h"
#include "vvrt/engine/render/view.h"
#include "vvrt/raycast/mesh_asset.h"
#include "vvrt/raycast/render_settings.h"

namespace vvrt::engine {

// One placement of a prop for one frame.
struct PropInstance {
  int prop = -1;                    // MeshPass::addProp's (LiveScene::addPropMesh's) number
  glm::mat4 model{1.0f};            // world from the file's space (any affine: normals by its inverse transpose)
  std::optional<glm::vec4> colour;  // replaces every part's base colour and texture (a grabbing hand)
};

class MeshPass {
 public:
  MeshPass();  // builds the program; needs a current context
  ~MeshPass();
  MeshPass(const MeshPass&) = delete;
  MeshPass& operator=(const MeshPass&) = delete;

  // Replaces what is drawn (an empty list: nothing). Call when the meshes change, not per frame.
  void upload(const std::vector<MeshAsset>& meshes);
  // The light and its coefficients (RENDERING.md §7): the volume's settings.
  void setLighting(const RenderSettings& settings);
  // Uploads a prop (its vertices as the file has them) and returns its number, 0, 1, … in order.
  int addProp(const MeshAsset& asset);
  int propCount() const { return int(props_.size()); }
  void clearProps();
  // This frame's placements of the props (an instance naming no uploaded prop is skipped);
  // kept until the next call.
  void setInstances(std::vector<PropInstance> instances) { instances_ = std::move(instances); }
  // Draws into the bound framebuffer with view.viewport: depth test and writes on (GL's defaults
  // restored after). Nothing when there are no meshes or the program did not build.
  void draw(const View& view);

  bool empty() const { return scene_.parts.empty() && instances_.empty(); }
  std::size_t triangleCount() const { return triangles_; }
  const gl::ShaderProgram& program() const { return program_; }

 private:
  struct Part {
    gl::BufferHandle vertices, indices;
    gl::VertexArrayHandle vertexArray;
    int indexCount = 0;
    glm::vec4 baseColour{1.0f};
    int texture = -1;  // into textures_
  };
  // The parts of one asset and the textures they index.
  struct Set {
    std::vector<Part> parts;
    std::vector<gl::TextureHandle> textures;
  };
  static void uploadInto(const MeshAsset& mesh, Set& set);
  void drawSet(const Set& set, const glm::mat4& model, const std::optional<glm::vec4>& colour);
  gl::ShaderProgram program_{"mesh surface"};
  Set scene_;               // the scene's meshes, in world space
  std::vector<Set> props_;  // by prop number
  std::vector<PropInstance> instances_;
  RenderSettings lighting_;
  std::size_t triangles_ = 0;
};

}  // namespace vvrt::engine
