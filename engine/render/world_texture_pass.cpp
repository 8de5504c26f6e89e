#include "vvrt/engine/render/world_texture_pass.h"

#include <glad/gl.h>

namespace vvrt::engine {

namespace {
constexpr const char* kVertex = R"glsl(#version 450 core
uniform mat4 clipFromQuad;
out vec2 uv;
void main() {
  // A triangle strip over [−1,1]²: (−1,−1), (1,−1), (−1,1), (1,1).
  vec2 corner = vec2(float(gl_VertexID & 1), float(gl_VertexID >> 1)) * 2.0 - 1.0;
  uv = corner * 0.5 + 0.5;
  gl_Position = clipFromQuad * vec4(corner, 0.0, 1.0);
}
)glsl";
constexpr const char* kFragment = R"glsl(#version 450 core
uniform sampler2D panel;
in vec2 uv;
out vec4 fragColor;
void main() {
  vec4 c = texture(panel, uv);
  if (c.a < 0.02) discard;  // no depth for what is not there
  fragColor = c;
}
)glsl";
}  // namespace

WorldTexturePass::WorldTexturePass() : program_("world texture") {
  program_.build(kVertex, kFragment);
  glGenVertexArrays(1, &vertexArray_);
}

WorldTexturePass::~WorldTexturePass() {
  if (vertexArray_) glDeleteVertexArrays(1, &vertexArray_);
}

void WorldTexturePass::draw(const std::vector<WorldTexture>& quads, const View& view) {
  if (quads.empty() || !program_.use()) return;
  glViewport(view.viewport.x, view.viewport.y, view.viewport.z, view.viewport.w);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  glBindVertexArray(vertexArray_);
  glActiveTexture(GL_TEXTURE0);
  program_.setUniform("panel", 0);
  for (const WorldTexture& q : quads) {
    if (q.texture == 0) continue;
    glBindTexture(GL_TEXTURE_2D, q.texture);
    program_.setUniform("clipFromQuad", view.projection * view.view * q.transform);
    glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
  }
  glBindTexture(GL_TEXTURE_2D, 0);
  glBindVertexArray(0);
  glDisable(GL_BLEND);
  glDisable(GL_DEPTH_TEST);
  glUseProgram(0);
}

}  // namespace vvrt::engine
