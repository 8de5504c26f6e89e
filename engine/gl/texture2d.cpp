#include "vvrt/engine/gl/texture2d.h"

#include <utility>

#include <glad/gl.h>

#include "vvrt/engine/gl/gl_check.h"

namespace vvrt::gl {

Texture2D::~Texture2D() { release(); }

Texture2D::Texture2D(Texture2D&& other) noexcept
    : texture_(std::exchange(other.texture_, 0u)), size_(std::exchange(other.size_, glm::ivec2(0))) {}

Texture2D& Texture2D::operator=(Texture2D&& other) noexcept {
  if (this != &other) {
    release();
    texture_ = std::exchange(other.texture_, 0u);
    size_ = std::exchange(other.size_, glm::ivec2(0));
  }
  return *this;
}

void Texture2D::release() {
  if (texture_ != 0) glDeleteTextures(1, &texture_);
  texture_ = 0;
  size_ = glm::ivec2(0);
}

bool Texture2D::uploadRgb8(glm::ivec2 size, const std::vector<std::uint8_t>& rgb, TextureFilter filter) {
  if (size.x < 1 || size.y < 1 || rgb.size() != std::size_t(size.x) * std::size_t(size.y) * 3) return false;
  return upload(size, rgb.data(), false, filter);
}

bool Texture2D::uploadRgba8(glm::ivec2 size, const std::vector<std::uint8_t>& rgba, TextureFilter filter) {
  if (size.x < 1 || size.y < 1 || rgba.size() != std::size_t(size.x) * std::size_t(size.y) * 4) return false;
  return upload(size, rgba.data(), true, filter);
}

bool Texture2D::upload(glm::ivec2 size, const std::uint8_t* data, bool alpha, TextureFilter filter) {
  GLint previous = 0;
  glGetIntegerv(GL_TEXTURE_BINDING_2D, &previous);
  if (texture_ == 0) glGenTextures(1, &texture_);
  glBindTexture(GL_TEXTURE_2D, texture_);
  const GLint f = filter == TextureFilter::Nearest ? GL_NEAREST : GL_LINEAR;
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, f);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, f);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  // Row 0 of the bytes goes to t = 0: ImGui's Image() maps uv (0,0) to the top-left corner.
  const GLenum format = alpha ? GL_RGBA : GL_RGB;
  if (size != size_) {
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, size.x, size.y, 0, format, GL_UNSIGNED_BYTE, data);
    size_ = size;
  } else {
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, size.x, size.y, format, GL_UNSIGNED_BYTE, data);
  }
  const bool ok = checkGlErrors("Texture2D::upload", __FILE__, __LINE__);
  glBindTexture(GL_TEXTURE_2D, GLuint(previous));
  return ok;
}

}  // namespace vvrt::gl
