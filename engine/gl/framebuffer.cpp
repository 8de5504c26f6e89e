// Framebuffer object creation, completeness reporting, and the top-row-first readback.
#include "vvrt/engine/gl/framebuffer.h"

#include <glad/gl.h>

#include <cstring>
#include <sstream>

#include "vvrt/engine/gl/gl_check.h"
#include "vvrt/engine/gl/gl_log.h"

namespace vvrt::gl {
namespace {

std::string_view framebufferStatusName(GLenum status) {
  switch (status) {
    case GL_FRAMEBUFFER_COMPLETE: return "GL_FRAMEBUFFER_COMPLETE";
    case GL_FRAMEBUFFER_UNDEFINED: return "GL_FRAMEBUFFER_UNDEFINED";
    case GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT: return "GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT";
    case GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT: return "GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT";
    case GL_FRAMEBUFFER_UNSUPPORTED: return "GL_FRAMEBUFFER_UNSUPPORTED";
    case GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE: return "GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE";
    default: return "unknown framebuffer status";
  }
}

// Nearest filtering and clamping: the target is read texel for texel, never filtered.
void setTextureSampling() {
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

}  // namespace

Framebuffer::Framebuffer(glm::ivec2 size, DepthFormat depth) : depthFormat_(depth) { resize(size); }

bool Framebuffer::resize(glm::ivec2 size) {
  objects_ = {};
  size_ = size;
  error_.clear();
  GLint maxSize = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &maxSize);
  if (size.x <= 0 || size.y <= 0 || size.x > maxSize || size.y > maxSize) {
    std::ostringstream os;
    os << "framebuffer size " << size.x << " x " << size.y << " is outside 1 .. " << maxSize;
    error_ = os.str();
    state_ = TargetState::Failed;
    VVRT_LOG(LogLevel::Error, error_);
    return false;
  }

  GLint previousTexture = 0, previousFramebuffer = 0;
  glGetIntegerv(GL_TEXTURE_BINDING_2D, &previousTexture);
  glGetIntegerv(GL_FRAMEBUFFER_BINDING, &previousFramebuffer);

  // 1. Colour: RGBA8, the format the readback and PNG files use.
  objects_.colour = makeTexture();
  glBindTexture(GL_TEXTURE_2D, objects_.colour.get());
  setTextureSampling();
  VVRT_GL_CHECK(glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, size.x, size.y, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr));
  // 2. Depth as a texture, so that the raycaster can read it (RENDERING.md §4, hybrid scenes).
  objects_.depth = makeTexture();
  glBindTexture(GL_TEXTURE_2D, objects_.depth.get());
  setTextureSampling();
  if (depthFormat_ == DepthFormat::Depth32F) {
    VVRT_GL_CHECK(glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT32F, size.x, size.y, 0, GL_DEPTH_COMPONENT, GL_FLOAT,
                               nullptr));
  } else {
    VVRT_GL_CHECK(glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, size.x, size.y, 0, GL_DEPTH_COMPONENT,
                               GL_UNSIGNED_INT, nullptr));
  }
  // 3. Attach and check completeness.
  objects_.framebuffer = makeFramebuffer();
  glBindFramebuffer(GL_FRAMEBUFFER, objects_.framebuffer.get());
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, objects_.colour.get(), 0);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, objects_.depth.get(), 0);
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);

  glBindTexture(GL_TEXTURE_2D, GLuint(previousTexture));
  glBindFramebuffer(GL_FRAMEBUFFER, GLuint(previousFramebuffer));

  if (status != GL_FRAMEBUFFER_COMPLETE) {
    std::ostringstream os;
    os << "framebuffer " << size.x << " x " << size.y << " ("
       << (depthFormat_ == DepthFormat::Depth32F ? "depth32F" : "depth24")
       << ") is incomplete: " << framebufferStatusName(status);
    error_ = os.str();
    state_ = TargetState::Failed;
    VVRT_LOG(LogLevel::Error, error_);
    objects_ = {};
    return false;
  }
  state_ = TargetState::Ready;
  return true;
}

bool Framebuffer::bind() const {
  if (state_ != TargetState::Ready) return false;
  glBindFramebuffer(GL_FRAMEBUFFER, objects_.framebuffer.get());
  glViewport(0, 0, size_.x, size_.y);
  return true;
}

void Framebuffer::bindDefault() { glBindFramebuffer(GL_FRAMEBUFFER, 0); }

std::vector<std::uint8_t> Framebuffer::readPixelsRgb8() const {
  if (state_ != TargetState::Ready) return {};
  GLint previousRead = 0, previousAlignment = 4, previousPackBuffer = 0;
  glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &previousRead);
  glGetIntegerv(GL_PACK_ALIGNMENT, &previousAlignment);
  glGetIntegerv(GL_PIXEL_PACK_BUFFER_BINDING, &previousPackBuffer);
  glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);  // read into client memory, not a bound buffer

  const std::size_t rowBytes = std::size_t(size_.x) * 3u;
  std::vector<std::uint8_t> bottomUp(rowBytes * std::size_t(size_.y));
  glBindFramebuffer(GL_READ_FRAMEBUFFER, objects_.framebuffer.get());
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);  // RGB rows are not 4-byte multiples in general
  VVRT_GL_CHECK(glReadPixels(0, 0, size_.x, size_.y, GL_RGB, GL_UNSIGNED_BYTE, bottomUp.data()));
  glPixelStorei(GL_PACK_ALIGNMENT, previousAlignment);
  glBindBuffer(GL_PIXEL_PACK_BUFFER, GLuint(previousPackBuffer));
  glBindFramebuffer(GL_READ_FRAMEBUFFER, GLuint(previousRead));

  // GL's row 0 is the bottom one; images keep row 0 at the top.
  std::vector<std::uint8_t> topDown(bottomUp.size());
  for (int y = 0; y < size_.y; ++y) {
    std::memcpy(topDown.data() + std::size_t(y) * rowBytes, bottomUp.data() + std::size_t(size_.y - 1 - y) * rowBytes,
                rowBytes);
  }
  return topDown;
}

}  // namespace vvrt::gl
