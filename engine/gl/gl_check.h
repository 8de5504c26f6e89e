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

// Drains glGetError (bounded) without logging and returns the first error, GL_NO_ERROR (0) when
// there was none. For calls whose failure is an expected state to report in the caller's words
// (a texture the GPU cannot hold: GL_OUT_OF_MEMORY after glTexImage3D).
unsigned int takeGlError();

// Before a call whose errors the caller reports itself: drains what earlier calls left, logging
// each as theirs (not the coming call's). Does not consume an injected error.
void discardPendingGlErrors(const char* before);

// A fault a test cannot provoke on llvmpipe on demand: the next takeGlError (only: the checked
// calls of VVRT_GL_CHECK are not affected) reports `error` as if glGetError had returned it, e.g.
// GL_OUT_OF_MEMORY after the volume's glTexImage3D.
void injectGlErrorForTesting(unsigned int error);

// A GPU reset that took the context with it (GL_KHR_robustness, core in GL 4.5). After a reset
// every GL object of the context is gone and GL calls do nothing: the owner must make a new
// context and everything in it.
enum class ContextReset { None, Guilty, Innocent, Unknown };
// "GL_GUILTY_CONTEXT_RESET (this context caused it)", ...
std::string_view toString(ContextReset reset);
// glGetGraphicsResetStatus of the current context: None without GL 4.5 (a 3.3 context cannot
// tell) or when the context was made without reset notification. llvmpipe never resets, so
// tests simulate one: simulateContextResetForTesting makes the next call report `reset`.
ContextReset contextResetStatus();
void simulateContextResetForTesting(ContextReset reset);

}  // namespace vvrt::gl

#define VVRT_GL_CHECK(call) (static_cast<void>(call), ::vvrt::gl::checkGlErrors(#call, __FILE__, __LINE__))

#define VVRT_GL_CHECK_VALUE(call)                         \
  ([&]() {                                                \
    auto vvrt_gl_value_ = (call);                         \
    ::vvrt::gl::checkGlErrors(#call, __FILE__, __LINE__); \
    return vvrt_gl_value_;                                \
  }())
