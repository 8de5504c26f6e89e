#include "vvrt/engine/gl/texture2d.h"

#include <glad/gl.h>

#include "vvrt/engine/gl/gl_check.h"

namespace vvrt::gl {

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
  if (!texture_) texture_ = makeTexture();
  glBindTexture(GL_TEXTURE_2D, texture_.get());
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
