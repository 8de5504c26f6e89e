// A 2D RGB8/RGBA8 texture for images the UI shows (the Render Image result, panel frames for
// the headset's quad): upload from CPU bytes, point or linear filtering, clamp to edge. Owns one
// GL texture name; destroy it before its context. GL 3.3 calls only.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "vvrt/engine/gl/gl_handle.h"

namespace vvrt::gl {

enum class TextureFilter { Nearest, Linear };

class Texture2D {
 public:
  // Uploads tightly packed RGB8 (3 bytes a pixel) or RGBA8 (4) with row 0 at the top of the
  // image (stored so that texture coordinate v = 0 is the top row, as ImGui draws images).
  // (Re)allocates when the size changes. False when the byte count does not match the size.
  bool uploadRgb8(glm::ivec2 size, const std::vector<std::uint8_t>& rgb, TextureFilter filter = TextureFilter::Nearest);
  bool uploadRgba8(glm::ivec2 size, const std::vector<std::uint8_t>& rgba,
                   TextureFilter filter = TextureFilter::Nearest);

  unsigned int id() const { return texture_.get(); }
  glm::ivec2 size() const { return size_; }
  bool empty() const { return !texture_; }

 private:
  bool upload(glm::ivec2 size, const std::uint8_t* data, bool alpha, TextureFilter filter);
  TextureHandle texture_;
  glm::ivec2 size_{0};
};

}  // namespace vvrt::gl
