// The GL-vs-CPU golden harness shared by the golden tests (RENDERING.md §8): one OSMesa
// context and one VolumePass per test program, the 8-bit agreement rule with knife-edge
// exemption (a pixel whose CPU value moves by more than 1/255 when an input moves by 1e-5), and
// GL | CPU | diff PNGs for failing cases. Header-only; include it in one test file per program.
#pragma once

#include <glad/gl.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "vvrt/engine/gl/framebuffer.h"
#include "vvrt/engine/gl/gl_context.h"
#include "vvrt/engine/render/view.h"
#include "vvrt/engine/render/volume_pass.h"
#include "vvrt/raycast/image.h"
#include "vvrt/raycast/procedural.h"
#include "vvrt/raycast/tracer.h"
#include "vvrt/raycast/transfer_function.h"
#include "vvrt/raycast/volume_io.h"
#include "vvrt/tests/support/lsan_mesa.h"
#include "vvrt/tests/support/test_output.h"

namespace vvrt::engine::golden {
namespace {  // one test program includes this once

constexpr int kSize = 96;               // W = H: small enough for llvmpipe on 2 cores
constexpr float kPerturbation = 1e-5f;  // RENDERING.md §8's knife-edge test

// ---- comparison -------------------------------------------------------------------------------

struct Agreement {
  int maxDelta = 0;           // over all pixels and channels, 8-bit steps
  int maxDeltaNotExempt = 0;  // the same outside knife-edge pixels
  std::size_t within1 = 0;    // pixels whose every channel is within 1/255
  std::size_t over2 = 0;      // pixels with some channel off by more than 2/255
  std::size_t exempt = 0;     // of those, knife-edge pixels
  std::size_t pixels = 0;
  double fractionWithin1() const { return pixels ? double(within1) / double(pixels) : 0.0; }
  bool passes() const { return maxDeltaNotExempt <= 2 && fractionWithin1() >= 0.999; }
  std::string toString() const {
    std::ostringstream s;
    s << "max |Δ| " << maxDelta << "/255 (" << maxDeltaNotExempt << "/255 outside " << exempt << " knife-edge px), "
      << std::fixed << std::setprecision(3) << 100.0 * fractionWithin1() << " % within 1/255, " << over2
      << " px over 2/255";
    return s.str();
  }
};

int channelDelta(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b, std::size_t pixel) {
  int d = 0;
  for (std::size_t c = 0; c < 3; ++c) d = std::max(d, std::abs(int(a[3 * pixel + c]) - int(b[3 * pixel + c])));
  return d;
}

// `exempt` (may be empty): per pixel, true where the model itself jumps.
Agreement compare(const std::vector<std::uint8_t>& gl, const std::vector<std::uint8_t>& cpu,
                  const std::vector<bool>& exempt = {}) {
  Agreement a;
  a.pixels = cpu.size() / 3;
  for (std::size_t i = 0; i < a.pixels; ++i) {
    const int d = channelDelta(gl, cpu, i);
    a.maxDelta = std::max(a.maxDelta, d);
    if (d <= 1) ++a.within1;
    if (d > 2) {
      ++a.over2;
      if (!exempt.empty() && exempt[i]) {
        ++a.exempt;
        continue;
      }
    }
    a.maxDeltaNotExempt = std::max(a.maxDeltaNotExempt, d);
  }
  return a;
}

// OSPRay style: GL | CPU | |Δ|·32 side by side, so a failing case can be looked at
// (test_golden_jitter.cpp writes none: unused there).
[[maybe_unused]] std::string writeDiffImage(const std::string& name, const std::vector<std::uint8_t>& gl,
                                            const std::vector<std::uint8_t>& cpu, int w, int h) {
  const std::filesystem::path dir = vvrt::test::outputDir("engine");
  std::vector<std::uint8_t> out(std::size_t(3 * w) * std::size_t(h) * 3);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t src = (std::size_t(y) * std::size_t(w) + std::size_t(x)) * 3;
      for (int c = 0; c < 3; ++c) {
        const std::size_t row = std::size_t(y) * std::size_t(3 * w);
        out[(row + std::size_t(x)) * 3 + std::size_t(c)] = gl[src + std::size_t(c)];
        out[(row + std::size_t(w + x)) * 3 + std::size_t(c)] = cpu[src + std::size_t(c)];
        const int d = std::abs(int(gl[src + std::size_t(c)]) - int(cpu[src + std::size_t(c)]));
        out[(row + std::size_t(2 * w + x)) * 3 + std::size_t(c)] = std::uint8_t(std::min(255, d * 32));
      }
    }
  }
  const std::string path = (dir / ("golden_diff_" + name + ".png")).string();
  writePngRgb8(path, 3 * w, h, out);
  return path;
}

// ---- the two paths ----------------------------------------------------------------------------

[[maybe_unused]] Camera goldenCamera() {
  Camera c;
  c.eye = glm::vec3(1.6f, 1.1f, 1.9f);
  c.target = glm::vec3(0.0f);
  c.fovDegrees = 32.0f;
  return c;
}

// The camera's image on the CPU (with its near cut).
Image renderCpu(const Volume& volume, const TransferFunction& tf, const RenderSettings& settings, const Camera& camera,
                const ModelTransform& model = {}) {
  const Tracer tracer(volume, tf, settings, model);
  return tracer.render(camera, kSize, kSize);
}

// A view's image (kSize², top row first) on the CPU, ray by ray: each pixel's direction as the
// live raycaster forms it from the view (volume_pass.frag: the camera basis and the projection's
// tangents, so asymmetric stereo frusta too), the near cut `nearCut` along the view axis.
[[maybe_unused]] Image renderCpuView(const Volume& volume, const TransferFunction& tf, const RenderSettings& settings,
                                     const View& view, float nearCut, const ModelTransform& model = {}) {
  const Tracer tracer(volume, tf, settings, model);
  const glm::dmat4 inverseView = glm::inverse(glm::dmat4(view.view));
  const glm::dmat4 P(view.projection);
  const glm::vec3 R(glm::normalize(glm::dvec3(inverseView[0]))), U(glm::normalize(glm::dvec3(inverseView[1])));
  const glm::vec3 F(-glm::normalize(glm::dvec3(inverseView[2])));
  const glm::vec2 tanScale(float(1.0 / P[0][0]), float(1.0 / P[1][1]));
  const glm::vec2 tanOffset(float(P[2][0] / P[0][0]), float(P[2][1] / P[1][1]));
  const glm::vec3 eye = view.eyePosition();
  const int w = view.viewport.z, h = view.viewport.w;
  Image image(w, h);
  for (int py = 0; py < h; ++py) {
    for (int px = 0; px < w; ++px) {
      const int gy = h - 1 - py;  // GL's rows count from the bottom
      const glm::vec2 ndc =
          (glm::vec2(float(px), float(gy)) + glm::vec2(0.5f)) / glm::vec2(float(w), float(h)) * 2.0f - glm::vec2(1.0f);
      const glm::vec3 D =
          glm::normalize(R * (ndc.x * tanScale.x + tanOffset.x) + U * (ndc.y * tanScale.y + tanOffset.y) + F);
      const RayValue<float> v = tracer.cast(eye, D, std::numeric_limits<float>::infinity(), NearCut{nearCut, F});
      image.pixels[std::size_t(py) * std::size_t(w) + std::size_t(px)] = v.pixel;
    }
  }
  return image;
}

// Pixels whose CPU value moves by more than 1/255 (any channel, clamped display values) when an
// input moves by 1e-5, each up and down: the camera translated along x, y and z (every ray moves
// sideways), the target alone moved along x, y and z (every ray turns by a few 1e-6 rad: the size
// of the GL path's own ray error), the iso value (First) and the cutoff (early termination).
// Moving the eye alone would not do: the camera pivots about the target, so the rays near the
// middle of the image hardly move.
// `render` draws the CPU image of a (moved) camera with (moved) settings; knifeEdgePixels below
// is this with the camera's own image.
using CpuRender = std::function<Image(const Camera&, const RenderSettings&)>;
std::vector<bool> knifeEdgePixelsOf(const CpuRender& renderCpuImage, const RenderSettings& settings,
                                    const Camera& camera, const Image& reference) {
  std::vector<bool> exempt(reference.pixels.size(), false);
  auto mark = [&](const Image& moved) {
    for (std::size_t i = 0; i < exempt.size(); ++i) {
      const glm::vec3 a = glm::clamp(moved.pixels[i], 0.0f, 1.0f), b = glm::clamp(reference.pixels[i], 0.0f, 1.0f);
      const glm::vec3 d = glm::abs(a - b);
      if (std::max({d.x, d.y, d.z}) > 1.0f / 255.0f) exempt[i] = true;
    }
  };
  for (const glm::vec3 axis : {glm::vec3(1, 0, 0), glm::vec3(0, 1, 0), glm::vec3(0, 0, 1)}) {
    for (const float sign : {1.0f, -1.0f}) {
      const glm::vec3 offset = axis * (sign * kPerturbation);
      Camera translated = camera;
      translated.eye += offset;
      translated.target += offset;
      mark(renderCpuImage(translated, settings));
      Camera turned = camera;
      turned.target += offset;
      mark(renderCpuImage(turned, settings));
    }
  }
  for (const float sign : {1.0f, -1.0f}) {
    if (settings.compositing == Compositing::First) {
      RenderSettings s = settings;
      s.isoValue += sign * kPerturbation;
      mark(renderCpuImage(camera, s));
    }
    if (settings.compositing == Compositing::Accumulate && settings.earlyTermination) {
      RenderSettings s = settings;
      s.opacityCutoff += sign * kPerturbation;
      mark(renderCpuImage(camera, s));
    }
  }
  return exempt;
}

[[maybe_unused]] std::vector<bool> knifeEdgePixels(const Volume& volume, const TransferFunction& tf,
                                                   const RenderSettings& settings, const Camera& camera,
                                                   const Image& reference, const ModelTransform& model = {}) {
  return knifeEdgePixelsOf([&](const Camera& c, const RenderSettings& s) { return renderCpu(volume, tf, s, c, model); },
                           settings, camera, reference);
}

// One context, one target and one VolumePass for the whole program.
class GlHarness {
 public:
  static GlHarness& get() {
    static GlHarness harness;
    return harness;
  }
  bool ready() const { return ready_; }
  const std::string& error() const { return error_; }
  std::string info() const { return context_ ? context_->info().toString() : ""; }

  // The camera's image, with its near cut (as renderVolumeHeadless draws it).
  std::vector<std::uint8_t> render(const Volume& volume, const TransferFunction& tf, const RenderSettings& settings,
                                   const Camera& camera, VolumeFilter filter, const ModelTransform& model = {}) {
    const View view = pinholeView(camera.eye, camera.target, camera.up, camera.fovDegrees, glm::ivec2(kSize));
    return renderView(volume, tf, settings, view, filter, camera.nearCut, model);
  }
  // Any view of kSize² (a stereo eye: an asymmetric frustum) with the near cut `nearCut`, or with
  // none to cut at the view's near plane (what live views do).
  std::vector<std::uint8_t> renderView(const Volume& volume, const TransferFunction& tf, const RenderSettings& settings,
                                       const View& view, VolumeFilter filter, std::optional<float> nearCut,
                                       const ModelTransform& model = {}) {
    context_->makeCurrent();
    pass_->setFilter(filter);
    if (uploaded_ != &volume) {
      pass_->setVolume(volume);
      uploaded_ = &volume;
    }
    pass_->setTransferFunction(tf);
    pass_->setSettings(settings, model);
    pass_->setNearCut(nearCut);
    if (!pass_->program().usable()) {
      ADD_FAILURE() << "the raycasting program did not build: " << pass_->program().lastError();
      return {};
    }
    target_->bind();
    EXPECT_TRUE(pass_->draw(view, GeometryInput{}));
    glFinish();
    return target_->readPixelsRgb8();
  }
  // Volumes are kept by address: a test that frees its volume says so.
  void forget(const Volume& volume) {
    if (uploaded_ == &volume) uploaded_ = nullptr;
  }

 private:
  GlHarness() {
    context_ = gl::createContext(gl::ContextKind::OSMesa, glm::ivec2(kSize), "golden", error_);
    if (!context_) return;
    pass_ = std::make_unique<VolumePass>();
    target_ = std::make_unique<gl::Framebuffer>(glm::ivec2(kSize), gl::DepthFormat::Depth32F);
    ready_ = target_->ready();
    if (!ready_) error_ = target_->error();
  }
  // Static: lives until exit; GL objects go before the context.
  ~GlHarness() {
    if (context_) context_->makeCurrent();
    target_.reset();
    pass_.reset();
    context_.reset();
  }

  std::unique_ptr<gl::GlContext> context_;
  std::unique_ptr<VolumePass> pass_;
  std::unique_ptr<gl::Framebuffer> target_;
  const Volume* uploaded_ = nullptr;
  bool ready_ = false;
  std::string error_;
};

}  // namespace
}  // namespace vvrt::engine::golden
