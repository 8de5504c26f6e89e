// Framebuffer-to-framebuffer copies and the letterbox fit (blit.h).
#include "vvrt/engine/gl/blit.h"

#include <glad/gl.h>

#include <algorithm>

#include "vvrt/engine/gl/gl_check.h"

namespace vvrt::gl {

PixelRect fitRect(glm::ivec2 imageSize, PixelRect area) {
  if (imageSize.x <= 0 || imageSize.y <= 0 || area.z <= 0 || area.w <= 0) return {area.x, area.y, 0, 0};
  // Scale by the tighter of the two axes, then centre.
  const double scale = std::min(double(area.z) / imageSize.x, double(area.w) / imageSize.y);
  const int w = std::max(1, int(imageSize.x * scale + 0.5)), h = std::max(1, int(imageSize.y * scale + 0.5));
  return {area.x + (area.z - w) / 2, area.y + (area.w - h) / 2, std::min(w, area.z), std::min(h, area.w)};
}

void blitColour(unsigned int from, PixelRect source, unsigned int to, PixelRect destination) {
  GLint previousRead = 0, previousDraw = 0;
  glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &previousRead);
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &previousDraw);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, from);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, to);
  const bool sameSize = source.z == destination.z && source.w == destination.w;
  VVRT_GL_CHECK(glBlitFramebuffer(source.x, source.y, source.x + source.z, source.y + source.w, destination.x,
                                  destination.y, destination.x + destination.z, destination.y + destination.w,
                                  GL_COLOR_BUFFER_BIT, sameSize ? GL_NEAREST : GL_LINEAR));
  glBindFramebuffer(GL_READ_FRAMEBUFFER, GLuint(previousRead));
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, GLuint(previousDraw));
}

void clearRect(unsigned int target, PixelRect rect, glm::vec4 colour) {
  GLint previousDraw = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &previousDraw);
  const GLboolean scissor = glIsEnabled(GL_SCISSOR_TEST);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, target);
  glEnable(GL_SCISSOR_TEST);
  glScissor(rect.x, rect.y, rect.z, rect.w);
  glClearColor(colour.x, colour.y, colour.z, colour.w);
  glClear(GL_COLOR_BUFFER_BIT);
  if (!scissor) glDisable(GL_SCISSOR_TEST);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, GLuint(previousDraw));
}

}  // namespace vvrt::gl
