// glGetError names and the checked-call report (gl_check.h).
#include "vvrt/engine/gl/gl_check.h"

#include <glad/gl.h>

#include <atomic>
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

namespace {
// Process-wide, as GL errors are per context and tests inject from the thread that draws.
std::atomic<unsigned int> g_injectedError{GL_NO_ERROR};
std::atomic<int> g_simulatedReset{int(ContextReset::None)};

unsigned int takeInjected() { return g_injectedError.exchange(GL_NO_ERROR); }
}  // namespace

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

unsigned int takeGlError() {
  unsigned int first = takeInjected();
  if (glad_glGetError == nullptr) return first;
  for (int i = 0; i < 16; ++i) {
    const GLenum error = glGetError();
    if (error == GL_NO_ERROR) break;
    if (first == GL_NO_ERROR) first = error;
  }
  return first;
}

void discardPendingGlErrors(const char* before) {
  if (glad_glGetError == nullptr) return;
  for (int i = 0; i < 16; ++i) {
    const GLenum error = glGetError();
    if (error == GL_NO_ERROR) break;
    VVRT_LOG(LogLevel::Warning, glErrorName(error) << " pending before " << before << " (left by an earlier call)");
  }
}

void injectGlErrorForTesting(unsigned int error) { g_injectedError = error; }

std::string_view toString(ContextReset reset) {
  switch (reset) {
    case ContextReset::None: return "no reset";
    case ContextReset::Guilty: return "GL_GUILTY_CONTEXT_RESET (this context caused it)";
    case ContextReset::Innocent: return "GL_INNOCENT_CONTEXT_RESET (another context caused it)";
    case ContextReset::Unknown: return "GL_UNKNOWN_CONTEXT_RESET";
  }
  return "unknown reset";
}

ContextReset contextResetStatus() {
  const auto simulated = ContextReset(g_simulatedReset.exchange(int(ContextReset::None)));
  if (simulated != ContextReset::None) return simulated;
  if (!GLAD_GL_VERSION_4_5 || glad_glGetGraphicsResetStatus == nullptr) return ContextReset::None;
  switch (glGetGraphicsResetStatus()) {
    case GL_GUILTY_CONTEXT_RESET: return ContextReset::Guilty;
    case GL_INNOCENT_CONTEXT_RESET: return ContextReset::Innocent;
    case GL_UNKNOWN_CONTEXT_RESET: return ContextReset::Unknown;
    default: return ContextReset::None;
  }
}

void simulateContextResetForTesting(ContextReset reset) { g_simulatedReset = int(reset); }

}  // namespace vvrt::gl
