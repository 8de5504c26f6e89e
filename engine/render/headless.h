// Headless GL renders (OSMesa): the one offscreen path every image without a window takes
// (HeadlessTarget: the context, the target, the timed frames, the read-back), and on it the
// volume seen from a scene's camera as the live raycaster draws it, for `vvrt render --backend
// gl` and the GL-vs-CPU golden tests. The teaching scene's view (renderSceneView,
// engine/desktop/scene_view.h) draws through HeadlessTarget too.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "vvrt/engine/gl/framebuffer.h"
#include "vvrt/engine/gl/gl_context.h"
#include "vvrt/engine/render/view.h"
#include "vvrt/raycast/mesh_asset.h"
#include "vvrt/raycast/scene.h"
#include "vvrt/raycast/volume.h"

namespace vvrt::engine {

struct GlImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // row 0 at the top
  double frameMs = 0;             // the draw, glFinish included (median of `frames` when > 1)
  // The process's CPU time over the same frames (all threads: llvmpipe's rasteriser threads run
  // in this process), median like frameMs. On a shared machine it moves less with the load than
  // wall time does, so A/B comparisons of the live raycaster can use it.
  double frameCpuMs = 0;
  double frameMinMs = 0;  // the fastest of the timed frames
  std::string glInfo;     // version | renderer
};

// What a failed set-up says, before the GL's reason: "<noContext> (<why>)", "<noTarget>: <why>".
struct HeadlessFailureText {
  std::string noContext;
  std::string noTarget;
};

// An OSMesa context and one offscreen target of `size` (RGB8 colour, `depth`), current while it
// lives: GL objects made meanwhile belong to it and must go before it does.
class HeadlessTarget {
 public:
  // Throws InputError (the text's message) when there is no context or the target is incomplete.
  HeadlessTarget(glm::ivec2 size, gl::DepthFormat depth, const HeadlessFailureText& text);

  RenderTarget target() const { return {target_.id(), target_.size()}; }
  // Binds the target and runs `draw` max(1, frames) times, each timed to glFinish; returns the
  // image with the median time and the context's version | renderer.
  // `warmup` untimed frames first (llvmpipe compiles a shader variant at its first draw).
  GlImage render(int frames, const std::function<void()>& draw, int warmup = 0);

 private:
  std::unique_ptr<gl::GlContext> context_;
  gl::Framebuffer target_;
};

// Renders scene.camera's view of `volume` with the GLSL raycaster. Optional per-pixel geometry
// (colour RGB8 and depth in [0,1], row 0 at the top, image size) stands behind the volume.
// Throws InputError when no GL context can be made or the shader does not build.
// Or meshes (world space, RENDERING.md §10), drawn by the mesh pass into a colour + depth target
// that stands behind the volume the same way.
struct HeadlessGeometry {
  const std::vector<std::uint8_t>* colorRgb8 = nullptr;
  const std::vector<float>* depth = nullptr;
  const std::vector<MeshAsset>* meshes = nullptr;
};
GlImage renderVolumeHeadless(const Scene& scene, const Volume& volume, const HeadlessGeometry& geometry = {},
                             int frames = 1, bool hardwareFilter = false, int warmup = 0);

}  // namespace vvrt::engine
