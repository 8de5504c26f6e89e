// An offscreen render target: an RGBA8 colour texture and a depth texture (24-bit or 32-bit
// float) on one framebuffer object. What the renderer draws into when it is not drawing to a
// window (tests, headless renders, later the XR swapchain copies). A target that cannot be made
// complete goes into the Failed state with a message, and binding it is then a no-op.
// GL 3.3 calls only, so it works on the fallback context. Destroy it before its context.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "vvrt/engine/gl/gl_handle.h"

namespace vvrt::gl {

enum class DepthFormat { Depth24, Depth32F };

enum class TargetState { Empty, Ready, Failed };

class Framebuffer {
 public:
  Framebuffer() = default;
  explicit Framebuffer(glm::ivec2 size, DepthFormat depth = DepthFormat::Depth24);

  // (Re)creates the attachments at `size` (contents undefined); true when complete.
  bool resize(glm::ivec2 size);

  // Binds for drawing and reading and sets the viewport to the whole target.
  bool bind() const;
  // Binds the default framebuffer (the window's, or OSMesa's buffer).
  static void bindDefault();

  // The colour attachment as RGB8, tightly packed, row 0 at the top (as raycast's Image and
  // PNG files). Leaves the read framebuffer binding as it found it. Empty when not Ready.
  std::vector<std::uint8_t> readPixelsRgb8() const;

  TargetState state() const { return state_; }
  bool ready() const { return state_ == TargetState::Ready; }
  const std::string& error() const { return error_; }
  glm::ivec2 size() const { return size_; }
  unsigned int id() const { return objects_.framebuffer.get(); }
  unsigned int colourTexture() const { return objects_.colour.get(); }
  unsigned int depthTexture() const { return objects_.depth.get(); }

 private:
  // The GL objects, dropped together (resize, failure); the framebuffer is declared last so it
  // goes first.
  struct Objects {
    TextureHandle colour, depth;
    FramebufferHandle framebuffer;
  };

  glm::ivec2 size_{0, 0};
  DepthFormat depthFormat_ = DepthFormat::Depth24;
  TargetState state_ = TargetState::Empty;
  std::string error_;
  Objects objects_;
};

}  // namespace vvrt::gl
