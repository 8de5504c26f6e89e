// A render target around colour (and depth) textures that someone else owns: an OpenXR
// swapchain image, whose GL texture the runtime created in our context. It owns only the
// framebuffer object (and, when no depth texture is given, a depth texture of its own, so the
// renderer's depth-tested passes work); the textures stay the owner's. A target that cannot be
// made complete goes into the Failed state with a message (framebuffer.h's convention).
// GL 3.3 calls only. Destroy it before its context, and before the textures' owner frees them.
#pragma once

#include <string>

#include <glm/glm.hpp>

#include "vvrt/engine/gl/framebuffer.h"
#include "vvrt/engine/gl/gl_handle.h"

namespace vvrt::gl {

class ExternalTarget {
 public:
  ExternalTarget() = default;
  // colourTexture: a GL_TEXTURE_2D of `size`; depthTexture: a depth GL_TEXTURE_2D of the same
  // size, or 0 for a DEPTH_COMPONENT24 texture owned by this target.
  ExternalTarget(unsigned int colourTexture, unsigned int depthTexture, glm::ivec2 size);

  TargetState state() const { return state_; }
  bool ready() const { return state_ == TargetState::Ready; }
  const std::string& error() const { return error_; }
  unsigned int id() const { return framebuffer_.get(); }
  unsigned int depthTexture() const { return depth_; }

 private:
  TargetState state_ = TargetState::Empty;
  std::string error_;
  unsigned int depth_ = 0;  // the owner's, or ownDepth_'s
  TextureHandle ownDepth_;
  FramebufferHandle framebuffer_;  // last, so it goes before the depth texture it holds
};

}  // namespace vvrt::gl
