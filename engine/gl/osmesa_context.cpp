// OSMesa context creation (4.5 core, else 3.3 core) and its client buffer. This file includes
// Mesa's GL/osmesa.h (and so GL/gl.h) and therefore not glad; the one GL call it makes,
// glFinish, goes through OSMesaGetProcAddress.
#include "vvrt/engine/gl/osmesa_context.h"

#include <cstring>
#include <sstream>

#include <GL/osmesa.h>

#include "vvrt/engine/gl/gl_log.h"

namespace vvrt::gl {
namespace {

GlContext::GlProc osmesaProc(const char* name) {
  return reinterpret_cast<GlContext::GlProc>(OSMesaGetProcAddress(name));
}

OSMesaContext createCore(int major, int minor) {
  const int attributes[] = {
      OSMESA_FORMAT,
      OSMESA_RGBA,
      OSMESA_DEPTH_BITS,
      24,
      OSMESA_STENCIL_BITS,
      8,
      OSMESA_PROFILE,
      OSMESA_CORE_PROFILE,
      OSMESA_CONTEXT_MAJOR_VERSION,
      major,
      OSMESA_CONTEXT_MINOR_VERSION,
      minor,
      0,
  };
  return OSMesaCreateContextAttribs(attributes, nullptr);
}

void finish() {
  using FinishFn = void (*)();
  static const auto glFinishFn = reinterpret_cast<FinishFn>(OSMesaGetProcAddress("glFinish"));
  if (glFinishFn) glFinishFn();
}

}  // namespace

std::unique_ptr<OsMesaContext> OsMesaContext::create(const ContextOptions& options, std::string& error) {
  std::unique_ptr<OsMesaContext> self(new OsMesaContext());
  self->context_ = createCore(4, 5);
  if (self->context_ == nullptr) {
    VVRT_LOG(LogLevel::Warning, "OSMesa refused a 4.5 core context; trying 3.3 core");
    self->context_ = createCore(3, 3);
    if (self->context_ == nullptr) {
      error = "OSMesa could not create a 4.5 or a 3.3 core-profile context";
      return nullptr;
    }
    VVRT_LOG(LogLevel::Info, "OSMesa: using a 3.3 core context (4.5 was refused)");
  } else {
    VVRT_LOG(LogLevel::Debug, "OSMesa: 4.5 core context");
  }
  int maxSize[2] = {0, 0};
  OSMesaGetIntegerv(OSMESA_MAX_WIDTH, &maxSize[0]);
  OSMesaGetIntegerv(OSMESA_MAX_HEIGHT, &maxSize[1]);
  if ((maxSize[0] > 0 && options.size.x > maxSize[0]) || (maxSize[1] > 0 && options.size.y > maxSize[1])) {
    std::ostringstream os;
    os << "OSMesa buffer " << options.size.x << " x " << options.size.y << " exceeds the maximum " << maxSize[0]
       << " x " << maxSize[1];
    error = os.str();
    return nullptr;
  }
  self->size_ = options.size;
  self->buffer_.assign(std::size_t(options.size.x) * std::size_t(options.size.y) * 4u, 0);
  if (!self->bindBuffer(error)) return nullptr;
  return self;
}

OsMesaContext::~OsMesaContext() {
  forgetGl();
  if (context_ != nullptr) {
    if (OSMesaGetCurrentContext() == context_) OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
    OSMesaDestroyContext(context_);
  }
}

bool OsMesaContext::bindBuffer(std::string& error) {
  if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, size_.x, size_.y)) {
    error = "OSMesaMakeCurrent failed";
    return false;
  }
  return activateGl(osmesaProc, error);
}

bool OsMesaContext::makeCurrent() {
  std::string error;
  if (!bindBuffer(error)) {
    VVRT_LOG(LogLevel::Error, "osmesa: " << error);
    return false;
  }
  return true;
}

void OsMesaContext::swapBuffers() { finish(); }

bool OsMesaContext::resize(glm::ivec2 size) {
  if (size.x <= 0 || size.y <= 0) {
    VVRT_LOG(LogLevel::Error, "osmesa: resize to " << size.x << " x " << size.y << " ignored");
    return false;
  }
  size_ = size;
  buffer_.assign(std::size_t(size.x) * std::size_t(size.y) * 4u, 0);
  return makeCurrent();
}

std::vector<std::uint8_t> OsMesaContext::readPixels() {
  if (OSMesaGetCurrentContext() != context_) makeCurrent();
  finish();
  // OSMesa keeps row 0 at the bottom (OSMESA_Y_UP defaults to true); flip to top-first.
  const std::size_t rowBytes = std::size_t(size_.x) * 4u;
  std::vector<std::uint8_t> out(buffer_.size());
  for (int y = 0; y < size_.y; ++y) {
    std::memcpy(out.data() + std::size_t(y) * rowBytes, buffer_.data() + std::size_t(size_.y - 1 - y) * rowBytes,
                rowBytes);
  }
  return out;
}

}  // namespace vvrt::gl
