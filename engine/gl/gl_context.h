// The seam between the engine and whatever gives it a GL context (hello_xr's IPlatformPlugin):
// a GLFW window on the desktop, an OSMesa client buffer in tests and headless renders. The
// renderer never sees which one it has. This header owns the interface, the context options
// and the factory; it does not include GL (osmesa_context.cpp must include Mesa's gl.h, which
// cannot share a translation unit with glad's).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include <glm/glm.hpp>

namespace vvrt::gl {

enum class ContextKind { OSMesa, Glfw };
std::string_view toString(ContextKind kind);  // "osmesa", "glfw"

struct ContextOptions {
  ContextKind kind = ContextKind::OSMesa;
  glm::ivec2 size{640, 480};   // window or client-buffer size, in pixels
  std::string title = "VVRT";  // GLFW window title
  bool vsync = false;          // GLFW: swap interval 1 instead of 0
  bool visible = true;         // GLFW: show the window
  bool debugContext = true;    // ask for a debug context (KHR_debug output is enabled either way)
};

// What the driver gave us, read once when GL is first loaded for a context.
struct GlInfo {
  int major = 0;
  int minor = 0;
  bool coreProfile = false;
  bool debugOutput = false;  // KHR_debug / ARB_debug_output messages reach the logger
  std::string version;       // GL_VERSION
  std::string renderer;      // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  std::string vendor;        // GL_VENDOR
  std::string glslVersion;   // GL_SHADING_LANGUAGE_VERSION
  // "4.5 core: 4.5 (Core Profile) Mesa 22.3.6 | llvmpipe (...) | GLSL 4.50"
  std::string toString() const;
};

// A GL context and its default framebuffer. One thread; make it current before any GL call.
class GlContext {
 public:
  using GlProc = void (*)();
  using GlProcLoader = GlProc (*)(const char* name);

  GlContext();
  virtual ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  // Makes the context current on this thread and (re)loads the GL entry points for it.
  virtual bool makeCurrent() = 0;
  virtual glm::ivec2 framebufferSize() const = 0;
  virtual void swapBuffers() = 0;
  virtual bool shouldClose() const = 0;
  virtual void pollEvents() = 0;
  virtual std::string_view kindName() const = 0;

  // Valid after the first successful makeCurrent (creation makes the context current).
  const GlInfo& info() const { return info_; }

 protected:
  // Called by makeCurrent once the native context is current: loads glad through `load` when
  // another context (or none) was loaded last, and on the first call reads GlInfo and enables
  // debug output. False, with `error` set, when GL cannot be loaded.
  bool activateGl(GlProcLoader load, std::string& error);
  // Called by destructors before the native context goes away.
  void forgetGl();

 private:
  std::uint64_t id_;
  bool initialised_ = false;
  GlInfo info_;
};

// Creates a context and makes it current; null with a message in `error` when it cannot (e.g.
// GLFW with no display: "no display: ..."). Never throws and never exits.
std::unique_ptr<GlContext> createContext(const ContextOptions& options, std::string& error);
std::unique_ptr<GlContext> createContext(ContextKind kind, glm::ivec2 size, std::string_view title, std::string& error);

}  // namespace vvrt::gl
