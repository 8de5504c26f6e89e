// The live GLSL raycaster: the volume as a 3D texture in its stored type, the TF table and the
// empty-cell flags as textures, and a full-screen pass per view that runs raycast_core.glsl and
// composites over the geometry pass's colour and depth (RENDERING.md §4, §7). The same settings
// model as the CPU tracer (RenderSettings, ModelTransform) drives it.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include <glm/glm.hpp>

#include "gl/shader.h"
#include "render/view.h"
#include "vvrt/raycast/macro_cells.h"
#include "vvrt/raycast/render_settings.h"
#include "vvrt/raycast/transfer_function.h"
#include "vvrt/raycast/volume.h"

namespace vvrt::engine {

// The geometry behind the volume for one view: colour and depth textures of the viewport's size
// (0 = none: the background stands behind).
struct GeometryInput {
  unsigned int colorTexture = 0;
  unsigned int depthTexture = 0;
  // Cut rays at the geometry's depth (RENDERING.md §4). Off shows what the original's broken
  // compositing looked like: the volume drawn over geometry that sits inside it.
  bool useDepth = true;
};

// How the live raycaster reconstructs the volume (RENDERING.md §8): Exact = 8 texelFetch and
// float weights, the path the CPU agreement rule applies to; Hardware = one GL_LINEAR read per
// sample (much faster on llvmpipe and GPUs), whose deviation the golden tests measure and report.
// int16 volumes (integer textures cannot be filtered) always take the exact path.
enum class VolumeFilter { Exact, Hardware };

class VolumePass {
 public:
  VolumePass();
  ~VolumePass();
  VolumePass(const VolumePass&) = delete;
  VolumePass& operator=(const VolumePass&) = delete;

  // Uploads the voxels in their stored type (R8, R16, R16I, R32F) and rebuilds the program for
  // that type when it changed. Call when the volume changes, not per frame.
  void setVolume(const Volume& volume);
  // Uploads the 1024-entry table and the empty-cell flags for it. Call when the TF changes.
  void setTransferFunction(const TransferFunction& tf);
  void setSettings(const RenderSettings& settings, const ModelTransform& model);
  void setFilter(VolumeFilter filter);
  VolumeFilter filter() const;  // the one in effect (Exact for int16)

  // Draws the volume for `view` into the bound framebuffer (the view's viewport), over
  // `geometry`. Returns false (and draws nothing) when there is no usable program or volume.
  bool draw(const View& view, const GeometryInput& geometry);

  // Rebuilds the program from its sources (VVRT_SHADER_DIR, else the embedded copies); a build
  // that fails keeps the previous program.
  void reloadShaders();

  const gl::ShaderProgram& program() const { return *program_; }
  std::size_t textureBytes() const { return textureBytes_; }

 private:
  void buildProgram();
  void uploadTable(const TransferFunction::Table& table);

  std::unique_ptr<gl::ShaderProgram> program_;
  std::string volumeDefine_;
  VolumeFilter filter_ = VolumeFilter::Exact;
  bool filterable_ = true;
  unsigned int volumeTexture_ = 0, tfTexture_ = 0, emptyCellTexture_ = 0, vertexArray_ = 0;
  glm::ivec3 dims_{0};
  glm::vec3 extent_{1.0f};
  float voxelSize_ = 1.0f;
  float densityScale_ = 1.0f, densityOffset_ = 0.0f;
  std::shared_ptr<const MacroCellGrid> cells_;
  TransferFunction::Table table_{};
  bool hasTable_ = false;
  RenderSettings settings_;
  ModelTransform model_;
  std::size_t textureBytes_ = 0;
};

}  // namespace vvrt::engine
