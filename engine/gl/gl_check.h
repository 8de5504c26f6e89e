// Checked GL calls (STYLE.md, errors at the boundaries): an unexpected GL error is logged with
// the call's text, the error's name and file:line, and the program keeps running. Expected
// failures (a shader that does not compile) are states, not GL errors: see shader.h.
//
//   VVRT_GL_CHECK(glBindTexture(GL_TEXTURE_2D, id));          // a statement; yields true if clean
//   GLuint shader = VVRT_GL_CHECK_VALUE(glCreateShader(type)); // keeps the call's value
#pragma once

#include <string_view>

namespace vvrt::gl {

// "GL_INVALID_ENUM", ..., or "GL error 0x1234" for an unknown code.
std::string_view glErrorName(unsigned int error);

// Drains glGetError (bounded), logging each error as
//   "GL_INVALID_ENUM after glEnable(0xDEAD) at engine/gl/foo.cpp:12".
// True when there was none. Needs a current context with GL loaded.
bool checkGlErrors(const char* call, const char* file, int line);

}  // namespace vvrt::gl

#define VVRT_GL_CHECK(call) (static_cast<void>(call), ::vvrt::gl::checkGlErrors(#call, __FILE__, __LINE__))

#define VVRT_GL_CHECK_VALUE(call)                         \
  ([&]() {                                                \
    auto vvrt_gl_value_ = (call);                         \
    ::vvrt::gl::checkGlErrors(#call, __FILE__, __LINE__); \
    return vvrt_gl_value_;                                \
  }())
