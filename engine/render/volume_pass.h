// The live GLSL raycaster: the volume as a 3D texture in its stored type, the TF table and the
// empty-cell flags as textures, and a full-screen pass per view that runs raycast_core.glsl and
// composites over the geometry pass's colour and depth (RENDERING.md §4, §7). The same settings
// model as the CPU tracer (RenderSettings, ModelTransform) drives it.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "vvrt/engine/gl/shader.h"
#include "vvrt/engine/render/view.h"
#include "vvrt/raycast/macro_cells.h"
#include "vvrt/raycast/march_params.h"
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
  // Take the geometry's colour also where it wrote no depth: translucent layers blended into it
  // without depth (a dense screen's haze of rays, GeometryList::hazeCylinders) show behind the
  // volume. Off (no such layer): the background there, exactly as before.
  bool colourWithoutDepth = false;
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

  // Uploads the voxels in their stored type (R8, R16, R16I, R32F) and selects (building it the
  // first time) the program for that type. Call when the volume changes, not per frame.
  //
  // Programs: one per volume type, filter, compositing method and lighting, built when first
  // needed and kept. The method and lighting are compile-time constants of the shader, because
  // llvmpipe executes both sides of every branch: a run-time switch would make every sample pay
  // for all four methods and for shading (volume_pass.frag).
  void setVolume(const Volume& volume);
  // Uploads the 1024-entry table and the empty-cell radii for it. Call when the TF changes.
  void setTransferFunction(const TransferFunction& tf);
  // Switching the method or lighting selects another program (a compile the first time).
  void setSettings(const RenderSettings& settings, const ModelTransform& model);
  void setFilter(VolumeFilter filter);
  // Multiplies the settings' step (the frame budget's coarser step while moving; 1: as set).
  void setStepFactor(float factor);
  VolumeFilter filter() const;  // the one in effect (Exact for int16)
  // The near cut of RENDERING.md §3 (rays start at the eye and are cut at n along the view axis):
  // a distance n ≥ 0, as the CPU tracer's Camera::nearCut (headless renders: the camera's, 0
  // unless given), or none (the default, for live views) to cut at each view's near plane.
  void setNearCut(std::optional<float> distance);

  // Draws the volume for `view` into the bound framebuffer (the view's viewport), over
  // `geometry`. Returns false (and draws nothing) when there is no usable program or volume:
  // problem() then says why.
  bool draw(const View& view, const GeometryInput& geometry);

  // Why draw() cannot show the volume, in a user's words; empty while it can. A volume larger
  // than GL_MAX_3D_TEXTURE_SIZE along an axis, one the GPU has no memory for (GL_OUT_OF_MEMORY
  // after the upload), or a raycasting shader that did not build (for a program that failed and
  // had no earlier one). The texture of a volume that could not be uploaded is deleted rather
  // than drawn blank.
  std::string problem() const;

  // The program for the current volume type, filter, method and lighting.
  const gl::ShaderProgram& program() const { return *program_; }

  // The lit hardware path's gradient texture (uint8 volumes, 8 bytes a voxel): built by the
  // first draw() that reads it (lighting on, hardware filter) and deleted by the first draw()
  // that does not, so an unlit or exact session never builds it. In use: built, and the current
  // program reads it.
  bool gradientTextureBuilt() const { return gradientTexture_ != 0; }
  bool gradientTextureInUse() const;
  bool lineTextureBuilt() const { return lineTexture_ != 0; }

 private:
  // The defines that pick the program variant for the current state.
  std::string programDefines() const;
  // Points program_ at the variant for the current state, building it when it is new (or, with
  // retryFailed, when its last build failed). Does nothing before a volume is set.
  void selectProgram(bool retryFailed);
  void buildProgram(gl::ShaderProgram& program, const std::string& defines);
  void uploadTable(const TransferFunction::Table& table);
  // The corner texture (2×2 voxels per texel, volume_pass.cpp's cornerQuads) in the volume's type.
  void uploadCorners(const Volume& volume, unsigned int internal, unsigned int format, unsigned int type);
  // The lit hardware path's texture of central differences and densities (uint8 volumes,
  // volume_pass.cpp's gradientTexels): one filtered read per lit sample instead of six exact ones.
  // Built from the volume texture's voxels; gradientTexture_ stays 0 where the GPU refused it.
  void uploadGradients();
  bool gradientTextureFits(const Volume& volume) const;
  // Does the current state read the gradient texture (lighting on, hardware filter)?
  bool gradientsWanted() const;
  // Builds or frees the gradient texture for the current state, reselecting the program.
  void syncGradients();
  // Every segment the march's loop takes is one Δ0 long (the VVRT_UNIT_SEGMENTS program).
  bool unitSegments() const;
  // The lit exact path's x-lines (uint8 volumes, volume_pass.cpp's voxelLines): a sample's density
  // and §7's gradient in 12 RGBA8 fetches instead of 14 with their selects.
  // Built in draw() on the first lit exact Accumulate frame (syncLines), from the volume texture.
  void uploadLines();
  bool lineBufferFits(const Volume& volume) const;
  bool linesWanted() const;
  void syncLines();
  void dropLines();
  // The R8 volume texture's bytes, read back (the derived textures are built from them).
  std::vector<std::uint8_t> storedVoxelsU8() const;
  // The hardware path's filtered texture for uint8 volumes (volume_pass.cpp's sliceSlabs): slabs of
  // 3 slices and the next in a 2D RGBA8 array, read with one bilinear fetch, not a trilinear one.
  void uploadSliceSlabs(const Volume& volume);
  // Records why the volume could not be uploaded and drops its texture.
  void rejectVolume(std::string why);

  std::map<std::string, std::unique_ptr<gl::ShaderProgram>> programs_;  // by programDefines()
  gl::ShaderProgram* program_ = nullptr;  // the one in use; a placeholder before the first volume
  std::string volumeDefine_;
  VolumeFilter filter_ = VolumeFilter::Exact;
  bool filterable_ = true;
  unsigned int volumeTexture_ = 0, tfTexture_ = 0, emptyCellTexture_ = 0, vertexArray_ = 0;
  unsigned int cornerTexture_ = 0;
  bool hasCorners_ = false;  // the corner texture is uploaded (the exact reads take 2 fetches, not 8)
  unsigned int gradientTexture_ = 0;
  bool gradientsPossible_ = false;  // the volume can have one (uint8, fits), and no upload failed
  unsigned int lineTexture_ = 0, lineBuffer_ = 0;
  bool linesPossible_ = false;  // the volume can have x-lines (uint8, fits), and no upload failed
  unsigned int slabTexture_ = 0;
  bool hasSlabs_ = false;  // the slab texture is uploaded (the filtered read takes 4 texels, not 8)
  VolumeShape shape_;
  float densityScale_ = 1.0f, densityOffset_ = 0.0f;
  std::shared_ptr<const MacroCellGrid> cells_;
  TransferFunction::Table table_{};
  bool hasTable_ = false;
  std::string uploadProblem_;  // the last volume or table upload's failure, empty when it went well
  RenderSettings settings_;
  ModelTransform model_;
  std::optional<float> nearCut_;
  float stepFactor_ = 1.0f;
};

}  // namespace vvrt::engine
