// GLFW window creation with a clear "no display" answer, the 4.5 -> 3.3 core fallback, and the
// reference count that pairs glfwInit with glfwTerminate.
#define GLFW_INCLUDE_NONE
#include "gl/glfw_context.h"

#include <GLFW/glfw3.h>

#include <cstdlib>
#include <sstream>

#include "gl/gl_log.h"

namespace vvrt::gl {
namespace {

// GLFW reports errors through one process-wide callback; keep the last for our messages.
std::string g_lastGlfwError;
int g_glfwUsers = 0;

void onGlfwError(int code, const char* description) {
  g_lastGlfwError = description ? description : "unknown GLFW error";
  // Expected during the version fallback, so only Debug; callers report what matters.
  VVRT_LOG(LogLevel::Debug, "GLFW error 0x" << std::hex << code << ": " << g_lastGlfwError);
}

GlContext::GlProc glfwProc(const char* name) { return glfwGetProcAddress(name); }

bool acquireGlfw(std::string& error) {
  if (g_glfwUsers > 0) {
    ++g_glfwUsers;
    return true;
  }
  glfwSetErrorCallback(onGlfwError);
  // GLFW on Debian is built for X11 only; without DISPLAY glfwInit fails anyway, but this
  // message says what to do.
  const char* display = std::getenv("DISPLAY");
  if (display == nullptr || *display == '\0') {
    error = "no display: DISPLAY is not set (run under Xvfb, or use the OSMesa context)";
    return false;
  }
  g_lastGlfwError.clear();
  if (glfwInit() != GLFW_TRUE) {
    error = "no display: glfwInit failed for DISPLAY=" + std::string(display) +
            (g_lastGlfwError.empty() ? std::string() : " (" + g_lastGlfwError + ")");
    return false;
  }
  g_glfwUsers = 1;
  return true;
}

void releaseGlfw() {
  if (g_glfwUsers > 0 && --g_glfwUsers == 0) glfwTerminate();
}

GLFWwindow* createWindow(const ContextOptions& options, int major, int minor) {
  glfwDefaultWindowHints();
  glfwWindowHint(GLFW_CLIENT_API, GLFW_OPENGL_API);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, major);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, minor);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_OPENGL_DEBUG_CONTEXT, options.debugContext ? GLFW_TRUE : GLFW_FALSE);
  glfwWindowHint(GLFW_VISIBLE, options.visible ? GLFW_TRUE : GLFW_FALSE);
  glfwWindowHint(GLFW_DEPTH_BITS, 24);
  glfwWindowHint(GLFW_STENCIL_BITS, 8);
  return glfwCreateWindow(options.size.x, options.size.y, options.title.c_str(), nullptr, nullptr);
}

}  // namespace

std::unique_ptr<GlfwContext> GlfwContext::create(const ContextOptions& options,
                                                 std::string& error) {
  std::unique_ptr<GlfwContext> self(new GlfwContext());
  if (!acquireGlfw(error)) return nullptr;
  self->ownsGlfw_ = true;

  g_lastGlfwError.clear();
  self->window_ = createWindow(options, 4, 5);
  if (self->window_ == nullptr) {
    VVRT_LOG(LogLevel::Warning, "GLFW: no 4.5 core context (" << g_lastGlfwError
                                                             << "); trying 3.3 core");
    g_lastGlfwError.clear();
    self->window_ = createWindow(options, 3, 3);
    if (self->window_ == nullptr) {
      error = "GLFW could not create a window with a 4.5 or 3.3 core context: " + g_lastGlfwError;
      return nullptr;  // the destructor releases GLFW
    }
    VVRT_LOG(LogLevel::Info, "GLFW: using a 3.3 core context (4.5 was refused)");
  }
  glfwMakeContextCurrent(self->window_);
  if (!self->activateGl(glfwProc, error)) return nullptr;
  glfwSwapInterval(options.vsync ? 1 : 0);
  return self;
}

GlfwContext::~GlfwContext() {
  forgetGl();
  if (window_ != nullptr) {
    if (glfwGetCurrentContext() == window_) glfwMakeContextCurrent(nullptr);
    glfwDestroyWindow(window_);
  }
  if (ownsGlfw_) releaseGlfw();
}

bool GlfwContext::makeCurrent() {
  glfwMakeContextCurrent(window_);
  std::string error;
  if (!activateGl(glfwProc, error)) {
    VVRT_LOG(LogLevel::Error, "glfw: " << error);
    return false;
  }
  return true;
}

glm::ivec2 GlfwContext::framebufferSize() const {
  glm::ivec2 size{0, 0};
  glfwGetFramebufferSize(window_, &size.x, &size.y);
  return size;
}

void GlfwContext::swapBuffers() { glfwSwapBuffers(window_); }
bool GlfwContext::shouldClose() const { return glfwWindowShouldClose(window_) == GLFW_TRUE; }
void GlfwContext::pollEvents() { glfwPollEvents(); }

}  // namespace vvrt::gl
