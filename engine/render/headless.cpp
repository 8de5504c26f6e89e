#include "vvrt/engine/render/headless.h"

#include <glad/gl.h>

#include <algorithm>
#include <chrono>

#include <time.h>

#include "vvrt/engine/render/mesh_pass.h"
#include "vvrt/engine/render/view.h"
#include "vvrt/engine/render/volume_pass.h"
#include "vvrt/raycast/error.h"

namespace vvrt::engine {

namespace {
// A 2D texture from top-row-first data (GL's row 0 is the bottom).
unsigned int uploadFlipped(const void* data, int w, int h, GLenum internal, GLenum format, GLenum type,
                           std::size_t pixelBytes) {
  std::vector<std::uint8_t> flipped(std::size_t(w) * std::size_t(h) * pixelBytes);
  const auto* src = static_cast<const std::uint8_t*>(data);
  const std::size_t row = std::size_t(w) * pixelBytes;
  for (int y = 0; y < h; ++y)
    std::copy_n(src + std::size_t(h - 1 - y) * row, row, flipped.data() + std::size_t(y) * row);
  unsigned int tex = 0;
  glGenTextures(1, &tex);
  glBindTexture(GL_TEXTURE_2D, tex);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GLint(internal), w, h, 0, format, type, flipped.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glBindTexture(GL_TEXTURE_2D, 0);
  return tex;
}
}  // namespace

namespace {
// CPU time of every thread of this process so far, ms.
double processCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

std::unique_ptr<gl::GlContext> createOffscreenContext(glm::ivec2 size, const HeadlessFailureText& text) {
  std::string error;
  auto context = gl::createContext(gl::ContextKind::OSMesa, size, "vvrt", error);
  if (!context) throw InputError(text.noContext + " (" + error + ")");
  return context;
}
}  // namespace

// The context comes first in the member list: the target's GL objects are made in it.
HeadlessTarget::HeadlessTarget(glm::ivec2 size, gl::DepthFormat depth, const HeadlessFailureText& text)
    : context_(createOffscreenContext(size, text)), target_(size, depth) {
  if (!target_.ready()) throw InputError(text.noTarget + ": " + target_.error());
}

GlImage HeadlessTarget::render(int frames, const std::function<void()>& draw, int warmup) {
  for (int i = 0; i < warmup; ++i) {
    target_.bind();
    draw();
    glFinish();
  }
  std::vector<double> times, cpuTimes;
  for (int i = 0; i < std::max(1, frames); ++i) {
    target_.bind();
    const double cpuStart = processCpuMs();
    const auto start = std::chrono::steady_clock::now();
    draw();
    glFinish();
    times.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    cpuTimes.push_back(processCpuMs() - cpuStart);
  }
  std::sort(times.begin(), times.end());
  std::sort(cpuTimes.begin(), cpuTimes.end());
  GlImage out;
  out.frameMs = times[times.size() / 2];
  out.frameCpuMs = cpuTimes[cpuTimes.size() / 2];
  out.frameMinMs = times.front();
  out.width = target_.size().x;
  out.height = target_.size().y;
  out.rgb = target_.readPixelsRgb8();
  const auto info = context_->info();
  out.glInfo = info.version + " | " + info.renderer;
  return out;
}

GlImage renderVolumeHeadless(const Scene& scene, const Volume& volume, const HeadlessGeometry& geometry, int frames,
                             bool hardwareFilter, int warmup) {
  const glm::ivec2 size = scene.imageSize;
  HeadlessTarget target(
      size, gl::DepthFormat::Depth32F,
      {"--backend gl: cannot create an OpenGL context", "--backend gl: cannot create the render target"});
  VolumePass pass;
  pass.setFilter(hardwareFilter ? VolumeFilter::Hardware : VolumeFilter::Exact);
  pass.setVolume(volume);
  pass.setTransferFunction(scene.transferFunction);
  pass.setSettings(scene.render, scene.model);
  // Rays start at the eye, cut only by the camera's near cut (RENDERING.md §3), as on the CPU.
  pass.setNearCut(scene.camera.nearCut);
  // A volume the GPU cannot hold, or a shader that did not build, is an error here, not a blank
  // image with exit 0 (the CPU backend renders any volume that loads).
  if (const std::string problem = pass.problem(); !problem.empty())
    throw InputError("--backend gl: " + problem + " (--backend cpu renders it)");
  GeometryInput input;
  if (geometry.colorRgb8 && geometry.depth) {
    input.colorTexture =
        uploadFlipped(geometry.colorRgb8->data(), size.x, size.y, GL_RGB8, GL_RGB, GL_UNSIGNED_BYTE, 3);
    input.depthTexture = uploadFlipped(geometry.depth->data(), size.x, size.y, GL_R32F, GL_RED, GL_FLOAT, 4);
  }
  const Camera& c = scene.camera;
  const View view = pinholeView(c.eye, c.target, c.up, c.fovDegrees, size);
  // Meshes: drawn once into their own colour + depth target, which then stands behind the volume.
  std::unique_ptr<MeshPass> meshPass;
  std::unique_ptr<gl::Framebuffer> meshTarget;
  // (Per-pixel geometry, when given too, is what stands behind; the two are not merged.)
  if (geometry.meshes && !geometry.meshes->empty() && !input.colorTexture) {
    meshPass = std::make_unique<MeshPass>();
    if (!meshPass->program().usable())
      throw InputError("--backend gl: the mesh shader did not build: " + meshPass->program().lastError());
    meshPass->upload(*geometry.meshes);
    meshPass->setLighting(scene.render);
    meshTarget = std::make_unique<gl::Framebuffer>(size, gl::DepthFormat::Depth32F);
    if (!meshTarget->ready()) throw InputError("--backend gl: cannot create the mesh target: " + meshTarget->error());
    meshTarget->bind();
    const glm::vec3 b = scene.render.background;
    glClearColor(b.x, b.y, b.z, 1.0f);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    meshPass->draw(view);
  }
  GeometryInput drawInput = input;
  if (meshTarget) {
    drawInput.colorTexture = meshTarget->colourTexture();
    drawInput.depthTexture = meshTarget->depthTexture();
  }
  GlImage out = target.render(
      frames, [&] { pass.draw(view, drawInput); }, warmup);
  if (input.colorTexture) glDeleteTextures(1, &input.colorTexture);
  if (input.depthTexture) glDeleteTextures(1, &input.depthTexture);
  return out;
}

}  // namespace vvrt::engine
