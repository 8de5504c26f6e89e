// The GL calls behind GlHandle (gl_handle.h): one name generated or deleted at a time.
#include "vvrt/engine/gl/gl_handle.h"

#include <glad/gl.h>

namespace vvrt::gl {

void deleteBuffer(unsigned int name) { glDeleteBuffers(1, &name); }
void deleteTexture(unsigned int name) { glDeleteTextures(1, &name); }
void deleteFramebuffer(unsigned int name) { glDeleteFramebuffers(1, &name); }
void deleteVertexArray(unsigned int name) { glDeleteVertexArrays(1, &name); }
void deleteProgram(unsigned int name) { glDeleteProgram(name); }

BufferHandle makeBuffer() {
  GLuint name = 0;
  glGenBuffers(1, &name);
  return BufferHandle(name);
}

TextureHandle makeTexture() {
  GLuint name = 0;
  glGenTextures(1, &name);
  return TextureHandle(name);
}

FramebufferHandle makeFramebuffer() {
  GLuint name = 0;
  glGenFramebuffers(1, &name);
  return FramebufferHandle(name);
}

VertexArrayHandle makeVertexArray() {
  GLuint name = 0;
  glGenVertexArrays(1, &name);
  return VertexArrayHandle(name);
}

}  // namespace vvrt::gl
