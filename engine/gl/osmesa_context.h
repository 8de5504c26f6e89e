// A headless GL context: Mesa's OSMesa renders the default framebuffer into a client buffer in
// our memory (llvmpipe on the CPU), so tests and headless renders need no display and no GPU.
// It owns the OSMesa context and the buffer; it does not own any GL object made in it.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "vvrt/engine/gl/gl_context.h"

struct osmesa_context;  // OSMesaContext, from GL/osmesa.h

namespace vvrt::gl {

class OsMesaContext final : public GlContext {
 public:
  // Asks for 4.5 core and falls back to 3.3 core (logged); null with `error` when both fail.
  static std::unique_ptr<OsMesaContext> create(const ContextOptions& options, std::string& error);
  ~OsMesaContext() override;

  bool makeCurrent() override;
  glm::ivec2 framebufferSize() const override { return size_; }
  // glFinish: there is nothing to present, but the buffer is complete after it.
  void swapBuffers() override;
  bool shouldClose() const override { return false; }
  void pollEvents() override {}
  std::string_view kindName() const override { return "osmesa"; }

  // Reallocates the client buffer (contents undefined) and makes the context current on it.
  bool resize(glm::ivec2 size);
  // The default framebuffer after glFinish: RGBA8, tightly packed, row 0 at the top.
  std::vector<std::uint8_t> readPixels();

 private:
  OsMesaContext() = default;
  bool bindBuffer(std::string& error);

  osmesa_context* context_ = nullptr;
  glm::ivec2 size_{0, 0};
  std::vector<std::uint8_t> buffer_;  // RGBA8, OSMesa's order: row 0 at the bottom
};

}  // namespace vvrt::gl
