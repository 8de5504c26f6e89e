#include "vvrt/engine/render/frame_renderer.h"

#include <glad/gl.h>

#include <algorithm>
#include <chrono>
#include <optional>

namespace vvrt::embedded {
extern const std::string_view fullscreenVertex;
}

namespace vvrt::engine {

namespace {
// Copies the geometry target's colour and depth into the bound framebuffer (preview off).
constexpr const char* kCopyFragment = R"glsl(#version 450 core
uniform sampler2D colorTexture;
uniform sampler2D depthTexture;
uniform ivec2 viewportOrigin;
out vec4 fragColor;
void main() {
  ivec2 p = ivec2(gl_FragCoord.xy) - viewportOrigin;
  fragColor = vec4(texelFetch(colorTexture, p, 0).xyz, 1.0f);
  gl_FragDepth = texelFetch(depthTexture, p, 0).x;
}
)glsl";

double msSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}
}  // namespace

const char* toString(FramePass pass) {
  switch (pass) {
    case FramePass::Geometry: return "geometry";
    case FramePass::Volume: return "volume";
    case FramePass::Upscale: return "upscale";
    case FramePass::WorldTextures: return "world_textures";
    case FramePass::Mirror: return "mirror";
    case FramePass::Overlay: return "overlay";
    case FramePass::Count: break;
  }
  return "?";
}

FrameRenderer::FrameRenderer()
    : volume_(std::make_unique<VolumePass>()), geometry_(std::make_unique<GeometryPass>()),
      meshes_(std::make_unique<MeshPass>()), copy_(std::make_unique<gl::ShaderProgram>("geometry copy")),
      gpuTimer_(std::make_unique<gl::GpuTimer>()) {
  copy_->build("#version 450 core\n" + std::string(embedded::fullscreenVertex), kCopyFragment);
  glGenVertexArrays(1, &emptyVertexArray_);
}

FrameRenderer::~FrameRenderer() {
  if (emptyVertexArray_) glDeleteVertexArrays(1, &emptyVertexArray_);
}

void FrameRenderer::render(const std::vector<View>& views, const RenderTarget& target, const FrameInput& input,
                           bool timed) {
  const auto frameStart = std::chrono::steady_clock::now();
  stats_ = {};
  if (input.geometry) geometry_->upload(*input.geometry);
  volume_->setStepFactor(input.stepFactor);
  const float scale = std::clamp(input.renderScale, 0.125f, 1.0f);
  for (const View& view : views) {
    if (scale >= 1.0f) {
      renderView(view, target.framebuffer, input, timed);
      continue;
    }
    // Draw the view small, then stretch it over the view's viewport in the target.
    const glm::ivec2 small(std::max(1, int(float(view.viewport.z) * scale + 0.5f)),
                           std::max(1, int(float(view.viewport.w) * scale + 0.5f)));
    if (scaledTarget_.size() != small || !scaledTarget_.ready()) scaledTarget_.resize(small);
    View scaled = view;
    scaled.viewport = glm::ivec4(0, 0, small.x, small.y);
    scaledTarget_.bind();
    glClearColor(input.background.x, input.background.y, input.background.z, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    renderView(scaled, scaledTarget_.id(), input, timed);
    gl::GpuPassScope gpu(gpuTimer_.get(), int(FramePass::Upscale));
    glBindFramebuffer(GL_READ_FRAMEBUFFER, scaledTarget_.id());
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, target.framebuffer);
    glBlitFramebuffer(0, 0, small.x, small.y, view.viewport.x, view.viewport.y, view.viewport.x + view.viewport.z,
                      view.viewport.y + view.viewport.w, GL_COLOR_BUFFER_BIT, GL_LINEAR);
    glBindFramebuffer(GL_FRAMEBUFFER, target.framebuffer);
  }
  if (timed) glFinish();
  stats_.totalMs = msSince(frameStart);
}

void FrameRenderer::renderView(const View& view, std::uint32_t framebuffer, const FrameInput& input, bool timed) {
  // 1. Geometry (the teaching scene's opaque part, the meshes) for this view, offscreen at the view's size (origin 0).
  const glm::ivec2 size(view.viewport.z, view.viewport.w);
  if (geometryTarget_.size() != size || !geometryTarget_.ready()) geometryTarget_.resize(size);
  View local = view;
  local.viewport = glm::ivec4(0, 0, size.x, size.y);
  auto t = std::chrono::steady_clock::now();
  {
    gl::GpuPassScope gpu(gpuTimer_.get(), int(FramePass::Geometry));
    geometryTarget_.bind();
    glClearColor(input.background.x, input.background.y, input.background.z, 1.0f);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    if (input.geometry) geometry_->drawOpaque(local);
    meshes_->draw(local);
  }
  if (timed) glFinish();
  stats_.geometryMs += msSince(t);

  // 2. Into the target: the volume over the geometry (it writes the geometry's depth on), or
  //    the geometry alone.
  t = std::chrono::steady_clock::now();
  std::optional<gl::GpuPassScope> volumeGpu(std::in_place, gpuTimer_.get(), int(FramePass::Volume));
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
  glViewport(view.viewport.x, view.viewport.y, view.viewport.z, view.viewport.w);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_ALWAYS);
  glDepthMask(GL_TRUE);
  bool drawn = false;
  if (input.showPreview) {
    GeometryInput g;
    g.colorTexture = geometryTarget_.colourTexture();
    g.depthTexture = geometryTarget_.depthTexture();
    g.useDepth = (input.geometry != nullptr || !meshes_->empty()) && input.depthCompositing;
    g.colourWithoutDepth = input.geometry != nullptr && geometry_->hasHaze();
    drawn = volume_->draw(view, g);
  }
  if (!drawn && copy_->use()) {
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, geometryTarget_.colourTexture());
    glActiveTexture(GL_TEXTURE1);
    glBindTexture(GL_TEXTURE_2D, geometryTarget_.depthTexture());
    glActiveTexture(GL_TEXTURE0);
    copy_->setUniform("colorTexture", 0);
    copy_->setUniform("depthTexture", 1);
    copy_->setUniform("viewportOrigin", glm::ivec2(view.viewport.x, view.viewport.y));
    glBindVertexArray(emptyVertexArray_);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glBindVertexArray(0);
  }
  glDepthFunc(GL_LESS);
  glDisable(GL_DEPTH_TEST);
  volumeGpu.reset();
  if (timed) glFinish();
  stats_.volumeMs += msSince(t);

  // 3. Transparent geometry (the virtual screen, the grey box) over everything.
  if (input.geometry) {
    gl::GpuPassScope gpu(gpuTimer_.get(), int(FramePass::Geometry));
    geometry_->drawTransparent(view);
  }
}

}  // namespace vvrt::engine
