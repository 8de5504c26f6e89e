// glGetError names and the checked-call report (gl_check.h).
#include "vvrt/engine/gl/gl_check.h"

#include <glad/gl.h>

#include <cstdio>
#include <string>

#include "vvrt/engine/gl/gl_log.h"

namespace vvrt::gl {

std::string_view glErrorName(unsigned int error) {
  switch (error) {
    case GL_NO_ERROR: return "GL_NO_ERROR";
    case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
    case GL_STACK_UNDERFLOW: return "GL_STACK_UNDERFLOW";
    case GL_STACK_OVERFLOW: return "GL_STACK_OVERFLOW";
    default: break;
  }
  static thread_local char buffer[32];
  std::snprintf(buffer, sizeof buffer, "GL error 0x%04X", error);
  return buffer;
}

bool checkGlErrors(const char* call, const char* file, int line) {
  if (glad_glGetError == nullptr) {
    VVRT_LOG(LogLevel::Error, call << " at " << file << ':' << line << ": GL is not loaded");
    return false;
  }
  // glGetError returns one flag per call; a lost context can report GL_CONTEXT_LOST forever,
  // so the loop is bounded.
  bool clean = true;
  for (int i = 0; i < 16; ++i) {
    const GLenum error = glGetError();
    if (error == GL_NO_ERROR) break;
    clean = false;
    VVRT_LOG(LogLevel::Error, glErrorName(error) << " after " << call << " at " << file << ':' << line);
  }
  return clean;
}

}  // namespace vvrt::gl
