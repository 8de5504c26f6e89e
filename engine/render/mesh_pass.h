// The GL side of RENDERING.md §10: a scene's glTF meshes (mesh_asset.h, already in world space)
// as vertex arrays and textures, drawn opaque with depth written, lit like the volume
// (surface_shading.glsl). The frame renderer draws them into its geometry target before the
// volume pass, which then stops each ray at their depth, in every view and both eyes. Binding
// and clearing the target is the caller's.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "vvrt/engine/gl/gl_handle.h"
#include "vvrt/engine/gl/shader.h"
#include "vvrt/engine/render/view.h"
#include "vvrt/raycast/mesh_asset.h"
#include "vvrt/raycast/render_settings.h"

namespace vvrt::engine {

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
  // Draws into the bound framebuffer with view.viewport: depth test and writes on (GL's defaults
  // restored after). Nothing when there are no meshes or the program did not build.
  void draw(const View& view);

  bool empty() const { return parts_.empty(); }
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
  gl::ShaderProgram program_{"mesh surface"};
  std::vector<Part> parts_;
  std::vector<gl::TextureHandle> textures_;
  RenderSettings lighting_;
  std::size_t triangles_ = 0;
};

}  // namespace vvrt::engine
