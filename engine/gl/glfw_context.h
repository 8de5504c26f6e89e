// A desktop GL context: a GLFW window (X11 on Debian, so Xvfb works too). It owns the window
// and GLFW's initialisation (shared by all windows, terminated with the last one). It does not
// own input handling beyond what shouldClose needs; the UI reads the window through window().
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "vvrt/engine/gl/gl_context.h"

struct GLFWwindow;

namespace vvrt::gl {

// The window's native X11/GLX handles, as opaque pointers so that this header pulls in neither
// Xlib nor GLX (an OpenXR GL session on Linux names them: XrGraphicsBindingOpenGLXlibKHR).
struct GlxHandles {
  void* display = nullptr;     // Display*
  void* context = nullptr;     // GLXContext
  unsigned long drawable = 0;  // GLXDrawable (the window's GLXWindow)
  void* fbConfig = nullptr;    // GLXFBConfig the context was made with
  std::uint32_t visualId = 0;  // that config's X visual id
};

class GlfwContext final : public GlContext {
 public:
  // Asks for 4.5 core, falls back to 3.3 core. Null with `error` when there is no display
  // ("no display: DISPLAY is not set", "no display: X11: Failed to open display :99") or no
  // context; never crashes.
  static std::unique_ptr<GlfwContext> create(const ContextOptions& options, std::string& error);
  ~GlfwContext() override;

  bool makeCurrent() override;
  glm::ivec2 framebufferSize() const override;
  void swapBuffers() override;
  bool shouldClose() const override;
  void pollEvents() override;
  std::string_view kindName() const override { return "glfw"; }

  GLFWwindow* window() const { return window_; }

  // The native handles of this window's GLX context (for an OpenXR session that shares it).
  // False with `error` when GLFW does not run on GLX or a GLX query fails.
  bool glxHandles(GlxHandles& out, std::string& error) const;

 private:
  GlfwContext() = default;

  GLFWwindow* window_ = nullptr;
  bool ownsGlfw_ = false;  // this object holds one reference to glfwInit
};

}  // namespace vvrt::gl
