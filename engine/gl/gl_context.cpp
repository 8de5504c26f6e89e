// GL loading shared by every context: glad's entry points are process globals, so they are
// reloaded whenever a different context becomes current (OSMesa's and GLX's function pointers
// are not interchangeable). Also the debug-output hook and the factory.
#include "vvrt/engine/gl/gl_context.h"

#include <glad/gl.h>

#include <atomic>
#include <sstream>

#include "vvrt/engine/gl/gl_log.h"
#include "vvrt/engine/gl/glfw_context.h"
#include "vvrt/engine/gl/osmesa_context.h"

namespace vvrt::gl {
namespace {

std::atomic<std::uint64_t> g_nextContextId{1};
// The context glad was last loaded for (0: none). GL is used from one thread.
std::uint64_t g_loadedContextId = 0;

std::string_view debugSourceName(GLenum source) {
  switch (source) {
    case GL_DEBUG_SOURCE_API: return "api";
    case GL_DEBUG_SOURCE_WINDOW_SYSTEM: return "window system";
    case GL_DEBUG_SOURCE_SHADER_COMPILER: return "shader compiler";
    case GL_DEBUG_SOURCE_THIRD_PARTY: return "third party";
    case GL_DEBUG_SOURCE_APPLICATION: return "application";
    default: return "other";
  }
}

std::string_view debugTypeName(GLenum type) {
  switch (type) {
    case GL_DEBUG_TYPE_ERROR: return "error";
    case GL_DEBUG_TYPE_DEPRECATED_BEHAVIOR: return "deprecated";
    case GL_DEBUG_TYPE_UNDEFINED_BEHAVIOR: return "undefined behaviour";
    case GL_DEBUG_TYPE_PORTABILITY: return "portability";
    case GL_DEBUG_TYPE_PERFORMANCE: return "performance";
    case GL_DEBUG_TYPE_MARKER: return "marker";
    default: return "other";
  }
}

LogLevel debugSeverityLevel(GLenum severity) {
  switch (severity) {
    case GL_DEBUG_SEVERITY_HIGH: return LogLevel::Error;
    case GL_DEBUG_SEVERITY_MEDIUM: return LogLevel::Warning;
    case GL_DEBUG_SEVERITY_LOW: return LogLevel::Info;
    default: return LogLevel::Debug;  // GL_DEBUG_SEVERITY_NOTIFICATION
  }
}

void GLAD_API_PTR onDebugMessage(GLenum source, GLenum type, GLuint id, GLenum severity, GLsizei length,
                                 const GLchar* message, const void* /*user*/) {
  const std::string_view text =
      length >= 0 ? std::string_view(message, std::size_t(length)) : std::string_view(message);
  // Compiler messages repeat the info log that ShaderProgram reports with the program's name.
  const LogLevel level = source == GL_DEBUG_SOURCE_SHADER_COMPILER ? LogLevel::Debug : debugSeverityLevel(severity);
  VVRT_LOG(level,
           "GL debug (" << debugSourceName(source) << ", " << debugTypeName(type) << ", id " << id << "): " << text);
}

std::string glString(GLenum name) {
  const GLubyte* s = glGetString(name);
  return s ? std::string(reinterpret_cast<const char*>(s)) : std::string();
}

// KHR_debug is core in 4.3; on a 3.3 context it may come as KHR_debug or ARB_debug_output.
bool enableDebugOutput() {
  if (GLAD_GL_VERSION_4_3 || GLAD_GL_KHR_debug) {
    glEnable(GL_DEBUG_OUTPUT);
    // Synchronous: the message arrives inside the offending call, on this thread.
    glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
    glDebugMessageCallback(onDebugMessage, nullptr);
    glDebugMessageControl(GL_DONT_CARE, GL_DONT_CARE, GL_DONT_CARE, 0, nullptr, GL_TRUE);
    return true;
  }
  if (GLAD_GL_ARB_debug_output) {
    glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS_ARB);
    glDebugMessageCallbackARB(onDebugMessage, nullptr);
    return true;
  }
  return false;
}

}  // namespace

std::string_view toString(ContextKind kind) {
  switch (kind) {
    case ContextKind::OSMesa: return "osmesa";
    case ContextKind::Glfw: return "glfw";
  }
  return "?";
}

std::string GlInfo::toString() const {
  std::ostringstream os;
  os << major << '.' << minor << (coreProfile ? " core" : " compatibility") << ": " << version << " | " << renderer
     << " | " << vendor << " | GLSL " << glslVersion << (debugOutput ? " | debug output on" : " | no debug output");
  return os.str();
}

GlContext::GlContext() : id_(g_nextContextId.fetch_add(1)) {}

GlContext::~GlContext() { forgetGl(); }

void GlContext::forgetGl() {
  if (g_loadedContextId == id_) g_loadedContextId = 0;
}

bool GlContext::activateGl(GlProcLoader load, std::string& error) {
  if (g_loadedContextId != id_) {
    // glad also reads the context's version, so the GLAD_GL_VERSION_* flags follow the context.
    if (gladLoadGL(load) == 0) {
      g_loadedContextId = 0;
      error = "could not load GL entry points (gladLoadGL failed)";
      return false;
    }
    g_loadedContextId = id_;
  }
  if (!initialised_) {
    initialised_ = true;
    glGetIntegerv(GL_MAJOR_VERSION, &info_.major);
    glGetIntegerv(GL_MINOR_VERSION, &info_.minor);
    GLint profileMask = 0;
    glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profileMask);
    info_.coreProfile = (profileMask & GL_CONTEXT_CORE_PROFILE_BIT) != 0;
    info_.version = glString(GL_VERSION);
    info_.renderer = glString(GL_RENDERER);
    info_.vendor = glString(GL_VENDOR);
    info_.glslVersion = glString(GL_SHADING_LANGUAGE_VERSION);
    info_.debugOutput = enableDebugOutput();
    VVRT_LOG(LogLevel::Info, kindName() << " context: " << info_.toString());
  }
  return true;
}

std::unique_ptr<GlContext> createContext(const ContextOptions& options, std::string& error) {
  error.clear();
  if (options.size.x <= 0 || options.size.y <= 0) {
    std::ostringstream os;
    os << "context size must be positive, got " << options.size.x << " x " << options.size.y;
    error = os.str();
    return nullptr;
  }
  switch (options.kind) {
    case ContextKind::OSMesa: return OsMesaContext::create(options, error);
    case ContextKind::Glfw: return GlfwContext::create(options, error);
  }
  error = "unknown context kind";
  return nullptr;
}

std::unique_ptr<GlContext> createContext(ContextKind kind, glm::ivec2 size, std::string_view title,
                                         std::string& error) {
  ContextOptions options;
  options.kind = kind;
  options.size = size;
  options.title = std::string(title);
  return createContext(options, error);
}

}  // namespace vvrt::gl
