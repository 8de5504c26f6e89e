// GLFW window creation with a clear "no display" answer, the 4.5 -> 3.3 core fallback, and the
// reference count that pairs glfwInit with glfwTerminate.
#define GLFW_INCLUDE_NONE
#include "vvrt/engine/gl/glfw_context.h"

#include <dlfcn.h>

#include <GL/glx.h>
#include <GLFW/glfw3.h>

// GLFW's native accessors (glfw3native.h), declared here: that header's X11 part includes
// Xrandr's headers, which are not installed (and not needed for these three).
extern "C" {
Display* glfwGetX11Display(void);
GLXContext glfwGetGLXContext(GLFWwindow* window);
GLXWindow glfwGetGLXWindow(GLFWwindow* window);
}

#include <cstdlib>
#include <sstream>

#include "vvrt/engine/gl/gl_log.h"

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
  // Reset notification (GLX_ARB_create_context_robustness, ignored by GLFW where the driver
  // lacks it): after a GPU reset glGetGraphicsResetStatus says so, and the desktop loop makes a
  // new context instead of drawing into a dead one (gl_check.h, contextResetStatus).
  glfwWindowHint(GLFW_CONTEXT_ROBUSTNESS, GLFW_LOSE_CONTEXT_ON_RESET);
  glfwWindowHint(GLFW_VISIBLE, options.visible ? GLFW_TRUE : GLFW_FALSE);
  glfwWindowHint(GLFW_DEPTH_BITS, 24);
  glfwWindowHint(GLFW_STENCIL_BITS, 8);
  return glfwCreateWindow(options.size.x, options.size.y, options.title.c_str(), nullptr, nullptr);
}

}  // namespace

std::unique_ptr<GlfwContext> GlfwContext::create(const ContextOptions& options, std::string& error) {
  std::unique_ptr<GlfwContext> self(new GlfwContext());
  if (!acquireGlfw(error)) return nullptr;
  self->ownsGlfw_ = true;

  g_lastGlfwError.clear();
  self->window_ = createWindow(options, 4, 5);
  if (self->window_ == nullptr) {
    VVRT_LOG(LogLevel::Warning, "GLFW: no 4.5 core context (" << g_lastGlfwError << "); trying 3.3 core");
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

namespace {
// GLFW loads libGL at run time, so GLX's own functions are looked up in the library it loaded
// (RTLD_NOLOAD: never a second copy) rather than linked: the engine stays free of a GLX link.
template <class F>
F glxFunction(const char* name) {
  for (const char* lib : {"libGLX.so.0", "libGL.so.1", "libGL.so"}) {
    if (void* handle = dlopen(lib, RTLD_LAZY | RTLD_NOLOAD)) {
      void* f = dlsym(handle, name);
      dlclose(handle);  // drops our reference only; GLFW still holds the library
      if (f) return reinterpret_cast<F>(f);
    }
  }
  return reinterpret_cast<F>(glfwGetProcAddress(name));
}
}  // namespace

bool GlfwContext::glxHandles(GlxHandles& out, std::string& error) const {
  out = {};
  if (window_ == nullptr) {
    error = "no window";
    return false;
  }
  Display* display = glfwGetX11Display();
  GLXContext context = glfwGetGLXContext(window_);
  GLXWindow drawable = glfwGetGLXWindow(window_);
  if (display == nullptr || context == nullptr || drawable == 0) {
    error = "the GLFW window has no X11 display / GLX context / GLX window (" + g_lastGlfwError + ")";
    return false;
  }
  using QueryContext = int (*)(Display*, GLXContext, int, int*);
  using ChooseFBConfig = GLXFBConfig* (*)(Display*, int, const int*, int*);
  using GetFBConfigAttrib = int (*)(Display*, GLXFBConfig, int, int*);
  using XFreeFn = int (*)(void*);
  const auto queryContext = glxFunction<QueryContext>("glXQueryContext");
  const auto chooseFBConfig = glxFunction<ChooseFBConfig>("glXChooseFBConfig");
  const auto getFBConfigAttrib = glxFunction<GetFBConfigAttrib>("glXGetFBConfigAttrib");
  if (!queryContext || !chooseFBConfig || !getFBConfigAttrib) {
    error = "GLX 1.3 functions (glXQueryContext, glXChooseFBConfig, glXGetFBConfigAttrib) not found";
    return false;
  }
  // 1. The config the context was created with: its id, then the config of that id.
  int configId = 0, screen = 0;
  if (queryContext(display, context, GLX_FBCONFIG_ID, &configId) != Success) {
    error = "glXQueryContext(GLX_FBCONFIG_ID) failed";
    return false;
  }
  queryContext(display, context, GLX_SCREEN, &screen);
  const int attributes[] = {GLX_FBCONFIG_ID, configId, None};
  int count = 0;
  GLXFBConfig* configs = chooseFBConfig(display, screen, attributes, &count);
  if (configs == nullptr || count < 1) {
    error = "glXChooseFBConfig found no config with id " + std::to_string(configId);
    return false;
  }
  GLXFBConfig config = configs[0];
  // The array is Xlib's (XFree); the config it points to lives as long as the display.
  void* x11 = dlopen("libX11.so.6", RTLD_LAZY | RTLD_NOLOAD);
  if (auto xFree = x11 ? reinterpret_cast<XFreeFn>(dlsym(x11, "XFree")) : nullptr) xFree(configs);
  if (x11) dlclose(x11);
  // 2. Its visual.
  int visualId = 0;
  getFBConfigAttrib(display, config, GLX_VISUAL_ID, &visualId);
  out.display = display;
  out.context = context;
  out.drawable = static_cast<unsigned long>(drawable);
  out.fbConfig = config;
  out.visualId = static_cast<std::uint32_t>(visualId);
  return true;
}

}  // namespace vvrt::gl
