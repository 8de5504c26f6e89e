// Copies between framebuffers for mirrors and picture-in-picture: a rectangle of one
// framebuffer into a rectangle of another (glBlitFramebuffer: the bytes as they are, no sRGB
// conversion since GL_FRAMEBUFFER_SRGB stays off), a rectangle cleared to a colour, and the
// letterbox fit that keeps an image's aspect in a window. GL 3.3 calls only.
#pragma once

#include <glm/glm.hpp>

namespace vvrt::gl {

// x, y (bottom-left), width, height.
using PixelRect = glm::ivec4;

// The largest rectangle of `imageSize`'s aspect centred in `area` (letterbox / pillarbox).
PixelRect fitRect(glm::ivec2 imageSize, PixelRect area);

// Colour from framebuffer `from` (rectangle `source`) into `to` (rectangle `destination`),
// linear filtering when the sizes differ. Restores the draw and read bindings it found.
void blitColour(unsigned int from, PixelRect source, unsigned int to, PixelRect destination);

// Clears `rect` of framebuffer `target` to `colour` (scissored), restoring the scissor state.
void clearRect(unsigned int target, PixelRect rect, glm::vec4 colour);

}  // namespace vvrt::gl
