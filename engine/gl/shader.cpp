// Shader compilation and linking with keep-the-last-good-program semantics, and uniform
// setters with a per-program location cache.
#include "vvrt/engine/gl/shader.h"

#include <glad/gl.h>

#include <type_traits>
#include <utility>

#include <glm/gtc/type_ptr.hpp>

#include "vvrt/engine/gl/gl_check.h"
#include "vvrt/engine/gl/gl_log.h"

namespace vvrt::gl {
namespace {

static_assert(std::is_same_v<GLuint, unsigned int> && std::is_same_v<GLint, int>);

std::string_view stageName(GLenum stage) {
  return stage == GL_VERTEX_SHADER ? "vertex" : stage == GL_FRAGMENT_SHADER ? "fragment" : "shader";
}

std::string shaderInfoLog(GLuint shader) {
  GLint length = 0;
  glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
  std::string log(std::size_t(length > 0 ? length : 0), '\0');
  if (length > 0) glGetShaderInfoLog(shader, length, nullptr, log.data());
  while (!log.empty() && (log.back() == '\0' || log.back() == '\n')) log.pop_back();
  return log;
}

std::string programInfoLog(GLuint program) {
  GLint length = 0;
  glGetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
  std::string log(std::size_t(length > 0 ? length : 0), '\0');
  if (length > 0) glGetProgramInfoLog(program, length, nullptr, log.data());
  while (!log.empty() && (log.back() == '\0' || log.back() == '\n')) log.pop_back();
  return log;
}

// The version line, then each part after `#line 1 k` so that the driver's "k:line" in an info
// log points into part k (1-based); the version line is source string 0.
std::string assemble(const ShaderStageSource& source) {
  std::string text = source.version;
  if (text.empty() || text.back() != '\n') text += '\n';
  for (std::size_t k = 0; k < source.parts.size(); ++k) {
    text += "#line 1 " + std::to_string(k + 1) + "\n";
    text += source.parts[k];
    if (text.back() != '\n') text += '\n';
  }
  return text;
}

// Compiles one stage; 0 with `error` set on failure.
GLuint compile(GLenum stage, const std::string& text, const std::string& programName, std::string& error) {
  const GLuint shader = glCreateShader(stage);
  if (shader == 0) {
    error = "shader '" + programName + "' (" + std::string(stageName(stage)) + "): glCreateShader failed";
    return 0;
  }
  const char* data = text.c_str();
  const auto length = static_cast<GLint>(text.size());
  glShaderSource(shader, 1, &data, &length);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    error = "shader '" + programName + "' (" + std::string(stageName(stage)) + "): compile failed:\n" +
            shaderInfoLog(shader);
    glDeleteShader(shader);
    return 0;
  }
  return shader;
}

}  // namespace

std::string_view toString(ProgramState state) {
  switch (state) {
    case ProgramState::Empty: return "empty";
    case ProgramState::Ready: return "ready";
    case ProgramState::Failed: return "failed";
    case ProgramState::FailedKeptPrevious: return "failed (previous program kept)";
  }
  return "?";
}

ShaderProgram::ShaderProgram(std::string name) : name_(std::move(name)) {}

bool ShaderProgram::build(const ShaderStageSource& vertex, const ShaderStageSource& fragment) {
  return build(assemble(vertex), assemble(fragment));
}

bool ShaderProgram::build(std::string_view vertexSource, std::string_view fragmentSource) {
  std::string error;
  GLuint program = 0;
  // 1. Compile both stages (the fragment stage too when the vertex one fails: one edit, all
  //    errors).
  const GLuint vs = compile(GL_VERTEX_SHADER, std::string(vertexSource), name_, error);
  std::string fragmentError;
  const GLuint fs = compile(GL_FRAGMENT_SHADER, std::string(fragmentSource), name_, fragmentError);
  if (!fragmentError.empty()) error += (error.empty() ? "" : "\n") + fragmentError;
  // 2. Link.
  if (vs != 0 && fs != 0) {
    program = glCreateProgram();
    glAttachShader(program, vs);
    glAttachShader(program, fs);
    glLinkProgram(program);
    GLint linked = GL_FALSE;
    glGetProgramiv(program, GL_LINK_STATUS, &linked);
    if (linked != GL_TRUE) {
      error = "program '" + name_ + "': link failed:\n" + programInfoLog(program);
      glDeleteProgram(program);
      program = 0;
    } else {
      glDetachShader(program, vs);
      glDetachShader(program, fs);
    }
  }
  if (vs != 0) glDeleteShader(vs);
  if (fs != 0) glDeleteShader(fs);

  // 3. Swap in the new program, or keep the previous one.
  if (program == 0) {
    state_ = program_ ? ProgramState::FailedKeptPrevious : ProgramState::Failed;
    lastError_ = error;
    VVRT_LOG(LogLevel::Error, error << (program_ ? "\n(keeping the previous program)" : ""));
    return false;
  }
  program_.reset(program);
  locations_.clear();  // the new program's uniforms may lie elsewhere
  source_ = std::string(vertexSource) + "\n" + std::string(fragmentSource);
  state_ = ProgramState::Ready;
  lastError_.clear();
  return true;
}

bool ShaderProgram::use() const {
  glUseProgram(program_.get());
  return bool(program_);
}

int ShaderProgram::uniformLocation(std::string_view uniform) {
  if (!program_) return -1;
  if (auto it = locations_.find(uniform); it != locations_.end()) return it->second;
  const std::string key(uniform);
  const GLint location = glGetUniformLocation(program_.get(), key.c_str());
  if (location < 0) {
    // A name the sources never mention is a mistake worth a warning; one they declare but this
    // variant compiled out (the raycaster's programs per method and lighting share one uniform
    // list) is normal, worth a debug line only.
    const bool declared = source_.find(key) != std::string::npos;
    VVRT_LOG(declared ? LogLevel::Debug : LogLevel::Warning,
             "program '" << name_ << "' has no active uniform '" << key << "'" << (declared ? " (compiled out)" : ""));
  }
  locations_.emplace(key, location);
  return location;
}

template <typename SetFn>
void ShaderProgram::withLocation(std::string_view uniform, SetFn set) {
  const GLint location = uniformLocation(uniform);
  if (location < 0) return;
  if (GLAD_GL_VERSION_4_1) {
    set(location);
    return;
  }
  GLint current = 0;
  glGetIntegerv(GL_CURRENT_PROGRAM, &current);
  if (GLuint(current) != program_.get()) glUseProgram(program_.get());
  set(location);
  if (GLuint(current) != program_.get()) glUseProgram(GLuint(current));
}

// With 4.1 the lambdas use glProgramUniform*, otherwise glUniform* on the bound program.
#define VVRT_SET_UNIFORM(Type, programCall, bareCall)                    \
  void ShaderProgram::setUniform(std::string_view uniform, Type value) { \
    withLocation(uniform, [&](GLint location) {                          \
      if (GLAD_GL_VERSION_4_1) {                                         \
        programCall;                                                     \
      } else {                                                           \
        bareCall;                                                        \
      }                                                                  \
    });                                                                  \
  }

VVRT_SET_UNIFORM(float, glProgramUniform1f(program_.get(), location, value), glUniform1f(location, value))
VVRT_SET_UNIFORM(int, glProgramUniform1i(program_.get(), location, value), glUniform1i(location, value))
VVRT_SET_UNIFORM(const glm::vec2&, glProgramUniform2fv(program_.get(), location, 1, glm::value_ptr(value)),
                 glUniform2fv(location, 1, glm::value_ptr(value)))
VVRT_SET_UNIFORM(const glm::vec3&, glProgramUniform3fv(program_.get(), location, 1, glm::value_ptr(value)),
                 glUniform3fv(location, 1, glm::value_ptr(value)))
VVRT_SET_UNIFORM(const glm::vec4&, glProgramUniform4fv(program_.get(), location, 1, glm::value_ptr(value)),
                 glUniform4fv(location, 1, glm::value_ptr(value)))
VVRT_SET_UNIFORM(const glm::ivec2&, glProgramUniform2iv(program_.get(), location, 1, glm::value_ptr(value)),
                 glUniform2iv(location, 1, glm::value_ptr(value)))
VVRT_SET_UNIFORM(const glm::ivec3&, glProgramUniform3iv(program_.get(), location, 1, glm::value_ptr(value)),
                 glUniform3iv(location, 1, glm::value_ptr(value)))
VVRT_SET_UNIFORM(const glm::ivec4&, glProgramUniform4iv(program_.get(), location, 1, glm::value_ptr(value)),
                 glUniform4iv(location, 1, glm::value_ptr(value)))
VVRT_SET_UNIFORM(const glm::mat3&,
                 glProgramUniformMatrix3fv(program_.get(), location, 1, GL_FALSE, glm::value_ptr(value)),
                 glUniformMatrix3fv(location, 1, GL_FALSE, glm::value_ptr(value)))
VVRT_SET_UNIFORM(const glm::mat4&,
                 glProgramUniformMatrix4fv(program_.get(), location, 1, GL_FALSE, glm::value_ptr(value)),
                 glUniformMatrix4fv(location, 1, GL_FALSE, glm::value_ptr(value)))

#undef VVRT_SET_UNIFORM

}  // namespace vvrt::gl
