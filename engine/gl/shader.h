// A GL program built from a vertex and a fragment stage, each given as a version line plus a
// list of source strings (no #include: the caller concatenates, e.g. raycast_prelude.glsl and
// raycast_core.glsl). A build that fails keeps the previous program running (sokol's FAILED
// state: the app goes on drawing the last good shader while the user fixes the source) and logs
// the stage, the program's name and the driver's info log. Uniforms are set by name with
// cached locations. Needs a current context; destroy it before its context.
#pragma once

#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include <glm/glm.hpp>

#include "vvrt/engine/gl/gl_handle.h"

namespace vvrt::gl {

struct ShaderStageSource {
  std::string version;             // "#version 450 core" (a newline is added)
  std::vector<std::string> parts;  // concatenated in order; part k reports as source string k+1
};

enum class ProgramState {
  Empty,               // never built
  Ready,               // the last build linked; it is in use
  Failed,              // the last build failed and there is no earlier program
  FailedKeptPrevious,  // the last build failed; the previous program is still in use
};
std::string_view toString(ProgramState state);

class ShaderProgram {
 public:
  explicit ShaderProgram(std::string name);

  // Compiles and links; true when the new program replaced the old one. On failure the state
  // becomes Failed or FailedKeptPrevious and lastError() holds the logged message.
  bool build(const ShaderStageSource& vertex, const ShaderStageSource& fragment);
  // Whole sources (each with its own #version line).
  bool build(std::string_view vertexSource, std::string_view fragmentSource);

  // Binds the program in use; false (and binds 0) when there is none.
  bool use() const;

  ProgramState state() const { return state_; }
  bool usable() const { return bool(program_); }
  unsigned int id() const { return program_.get(); }
  const std::string& name() const { return name_; }
  const std::string& lastError() const { return lastError_; }

  // -1 when the program has no such active uniform (warned once per name and program).
  int uniformLocation(std::string_view uniform);
  // Setters do nothing when there is no program or no such uniform; they do not need use().
  void setUniform(std::string_view uniform, float value);
  void setUniform(std::string_view uniform, int value);
  void setUniform(std::string_view uniform, const glm::vec2& value);
  void setUniform(std::string_view uniform, const glm::vec3& value);
  void setUniform(std::string_view uniform, const glm::vec4& value);
  void setUniform(std::string_view uniform, const glm::ivec2& value);
  void setUniform(std::string_view uniform, const glm::ivec3& value);
  void setUniform(std::string_view uniform, const glm::ivec4& value);
  void setUniform(std::string_view uniform, const glm::mat3& value);
  void setUniform(std::string_view uniform, const glm::mat4& value);

 private:
  struct StringHash {
    using is_transparent = void;
    std::size_t operator()(std::string_view s) const { return std::hash<std::string_view>{}(s); }
  };
  // Runs `set(location)` with the program bound (glProgramUniform needs 4.1; 3.3 binds).
  template <typename SetFn>
  void withLocation(std::string_view uniform, SetFn set);

  std::string name_;
  ProgramHandle program_;
  ProgramState state_ = ProgramState::Empty;
  std::string lastError_;
  std::string source_;  // the current program's stages, to tell a typo from a compiled-out uniform
  std::unordered_map<std::string, int, StringHash, std::equal_to<>> locations_;
};

}  // namespace vvrt::gl
