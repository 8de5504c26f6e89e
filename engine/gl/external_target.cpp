// Framebuffer objects around textures owned elsewhere (OpenXR swapchain images).
#include "vvrt/engine/gl/external_target.h"

#include <glad/gl.h>

#include <sstream>

#include "vvrt/engine/gl/gl_check.h"
#include "vvrt/engine/gl/gl_log.h"

namespace vvrt::gl {

ExternalTarget::ExternalTarget(unsigned int colourTexture, unsigned int depthTexture, glm::ivec2 size)
    : depth_(depthTexture) {
  GLint previousTexture = 0, previousFramebuffer = 0;
  glGetIntegerv(GL_TEXTURE_BINDING_2D, &previousTexture);
  glGetIntegerv(GL_FRAMEBUFFER_BINDING, &previousFramebuffer);
  // 1. Our own depth when the owner gives none: the renderer depth-tests its passes.
  if (depth_ == 0) {
    ownDepth_ = makeTexture();
    depth_ = ownDepth_.get();
    glBindTexture(GL_TEXTURE_2D, depth_);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    VVRT_GL_CHECK(glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, size.x, size.y, 0, GL_DEPTH_COMPONENT,
                               GL_UNSIGNED_INT, nullptr));
  }
  // 2. Attach and check completeness.
  framebuffer_ = makeFramebuffer();
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_.get());
  VVRT_GL_CHECK(glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, colourTexture, 0));
  VVRT_GL_CHECK(glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, depth_, 0));
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  glBindTexture(GL_TEXTURE_2D, GLuint(previousTexture));
  glBindFramebuffer(GL_FRAMEBUFFER, GLuint(previousFramebuffer));
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    std::ostringstream os;
    os << "external render target (colour texture " << colourTexture << ", depth texture " << depthTexture << ", "
       << size.x << " x " << size.y << ") is incomplete: status 0x" << std::hex << status;
    error_ = os.str();
    state_ = TargetState::Failed;
    VVRT_LOG(LogLevel::Error, error_);
    return;
  }
  state_ = TargetState::Ready;
}

}  // namespace vvrt::gl
