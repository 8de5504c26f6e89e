// What the renderer draws for: a list of views into a render target. One desktop view, two
// stereo views, two OpenXR swapchain images and a test FBO all arrive the same way, so the
// renderer never knows which device it serves (STYLE.md: "the renderer sees views, not devices").
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace vvrt::engine {

struct View {
  glm::mat4 view{1.0f};        // world → eye
  glm::mat4 projection{1.0f};  // eye → clip (OpenGL clip space, z in [−1, 1])
  glm::ivec4 viewport{0};      // x, y (bottom-left, GL convention), width, height in the target
  // The eye's world position (inverse(view) applied to the origin); rays start here.
  glm::vec3 eyePosition() const { return glm::vec3(glm::inverse(view)[3]); }
};

// A framebuffer and its size: a window's default framebuffer (0), an FBO, or an XR swapchain
// image attached to an FBO by the caller.
struct RenderTarget {
  std::uint32_t framebuffer = 0;
  glm::ivec2 size{0};
};

// A pinhole camera (RENDERING.md §3) as a view: the projection the CPU tracer's rays imply, so
// the live raycaster and the tracer cast the same ray through each pixel centre.
View pinholeView(glm::vec3 eye, glm::vec3 target, glm::vec3 up, float fovDegrees, glm::ivec2 size, float zNear = 0.01f,
                 float zFar = 100.0f);

// Two eyes for desktop stereo: the camera moved ±separation/2 along its right vector, parallel
// axes with asymmetric frusta converging at `convergence` (the same form OpenXR's per-eye
// asymmetric fields of view take). Left eye first.
std::vector<View> stereoViews(glm::vec3 eye, glm::vec3 target, glm::vec3 up, float fovDegrees, glm::ivec2 eyeSize,
                              float separation, float convergence, float zNear = 0.01f, float zFar = 100.0f);

// A projection from the four half-angle tangents of an asymmetric field of view (OpenXR's
// XrFovf, angles in radians: left and down negative).
glm::mat4 asymmetricProjection(float angleLeft, float angleRight, float angleUp, float angleDown, float zNear,
                               float zFar);

}  // namespace vvrt::engine
