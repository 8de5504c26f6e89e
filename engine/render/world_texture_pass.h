// Textured quads placed in the world: the UI's panel in the headset (an offscreen ImGui frame),
// drawn after the scene in each view, depth-tested against it and blended over it (the panel's
// translucent window background lets the scene show through a little).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <glm/glm.hpp>

#include "vvrt/engine/gl/shader.h"
#include "vvrt/engine/render/view.h"

namespace vvrt::engine {

struct WorldTexture {
  std::uint32_t texture = 0;  // a GL 2-D texture, RGBA; its bottom row at the quad's bottom edge
  glm::mat4 transform{1.0f};  // [−1,1]² in the XY plane → the world (the geometry pass's quad)
};

class WorldTexturePass {
 public:
  WorldTexturePass();  // needs a current context
  ~WorldTexturePass();
  WorldTexturePass(const WorldTexturePass&) = delete;
  WorldTexturePass& operator=(const WorldTexturePass&) = delete;

  // Into the bound framebuffer, in view.viewport; leaves depth test and blending off.
  void draw(const std::vector<WorldTexture>& quads, const View& view);
  bool ready() const { return program_.usable(); }

 private:
  gl::ShaderProgram program_;
  unsigned int vertexArray_ = 0;
};

}  // namespace vvrt::engine
