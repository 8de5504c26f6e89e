// One frame of the teaching scene for a list of views: per view, the geometry pass into an
// offscreen colour+depth target, then the live volume raycast composited over it (depth carried
// into the output so transparent geometry is depth-tested against the opaque geometry), then the
// transparent geometry. The same call serves a desktop window, stereo, XR swapchain images and
// test FBOs (the caller passes views and a target; the renderer knows no device).
#pragma once

#include <memory>
#include <vector>

#include "vvrt/engine/gl/framebuffer.h"
#include "vvrt/engine/gl/gpu_timer.h"
#include "vvrt/engine/gl/shader.h"
#include "vvrt/engine/render/geometry_pass.h"
#include "vvrt/engine/render/mesh_pass.h"
#include "vvrt/engine/render/view.h"
#include "vvrt/engine/render/volume_pass.h"

namespace vvrt::engine {

struct FrameInput {
  const GeometryList* geometry = nullptr;  // null: the volume alone
  bool showPreview = true;                 // the live raycast (off: the geometry alone)
  bool depthCompositing = true;            // off: the volume ignores the geometry's depth (Fig. 12)
  glm::vec3 background{0.68f};
  // Fraction of the view's resolution the frame is drawn at (0.125–1), then scaled up with
  // linear filtering: the speed-for-sharpness knob of the live view (the user's, 0.25–1, times
  // the frame budget's). 1 draws straight into the target.
  float renderScale = 1.0f;
  // The settings' step is multiplied by this in the live raycast (the frame budget's longer
  // step while moving; 1 is the settings' own step).
  float stepFactor = 1.0f;
};

// The passes the GPU timer reports (FrameRenderer::gpuTimer()), per frame.
// Upscale: a reduced frame stretched over its view; Mirror: the headset's eyes into the window.
enum class FramePass { Geometry, Volume, Upscale, WorldTextures, Mirror, Overlay, Count };
const char* toString(FramePass pass);  // "geometry", "volume", "upscale", "world_textures", "mirror", "overlay"

struct FrameStats {
  double geometryMs = 0, volumeMs = 0, totalMs = 0;  // CPU-side submission + glFinish when timed
};

class FrameRenderer {
 public:
  FrameRenderer();  // needs a current context
  ~FrameRenderer();
  FrameRenderer(const FrameRenderer&) = delete;
  FrameRenderer& operator=(const FrameRenderer&) = delete;

  VolumePass& volume() { return *volume_; }
  GeometryPass& geometry() { return *geometry_; }
  // The scene's glTF meshes (RENDERING.md §10): drawn opaque into the geometry target of every
  // view, so the volume stops at them; upload when they change.
  MeshPass& meshes() { return *meshes_; }

  // Draws every view into `target` (bound here; each view's viewport). The target needs a depth
  // buffer for transparent geometry to be depth-tested. timed: glFinish between passes.
  void render(const std::vector<View>& views, const RenderTarget& target, const FrameInput& input, bool timed = false);
  const FrameStats& stats() const { return stats_; }

  // GPU time per pass (FramePass), for whoever runs frames (beginFrame / endFrame there); the
  // renderer times its geometry and volume passes inside a begun frame.
  gl::GpuTimer& gpuTimer() { return *gpuTimer_; }

 private:
  std::unique_ptr<VolumePass> volume_;
  std::unique_ptr<GeometryPass> geometry_;
  std::unique_ptr<MeshPass> meshes_;
  std::unique_ptr<gl::ShaderProgram> copy_;
  std::unique_ptr<gl::GpuTimer> gpuTimer_;  // geometry colour + depth into the target (preview off)
  // Draws one view into `framebuffer` with its viewport (the body of render()).
  void renderView(const View& view, std::uint32_t framebuffer, const FrameInput& input, bool timed);

  gl::Framebuffer geometryTarget_;
  gl::Framebuffer scaledTarget_;  // the frame at renderScale, before it is scaled up
  unsigned int emptyVertexArray_ = 0;
  FrameStats stats_;
};

}  // namespace vvrt::engine
