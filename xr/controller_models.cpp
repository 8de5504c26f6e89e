// Controller and headset geometry (controller_models.h).
#include "vvrt/xr/controller_models.h"

#include <glm/gtc/matrix_transform.hpp>

namespace vvrt::xr {

void appendControllers(const Controllers& hands, const Interaction& interaction, const RoomMeshes& meshes,
                       std::vector<engine::PropInstance>& bodies, engine::GeometryList& out,
                       const ControllerLook& look) {
  for (int h = 0; h < 2; ++h) {
    const ControllerState& s = hands[std::size_t(h)];
    if (!s.tracked) continue;
    // 1. The body: the model at the aim pose (its ring around the ray's start, its grip below),
    //    one colour while it grabs.
    const bool grabbing = interaction.grabbed(h) != Grabbed::Nothing;
    if (meshes.controller >= 0)
      bodies.push_back(
          {meshes.controller, s.aim.matrix(), grabbing ? std::optional<glm::vec4>(look.grabbingColour) : std::nullopt});
    // 2. The aim ray and a dot where it ends.
    const glm::vec3 end = s.aim.position + s.aim.forward() * interaction.pointerLength(h);
    const glm::vec4 ray = s.select ? look.selectingColour : look.rayColour;
    out.cylinders.push_back({s.aim.position, look.rayRadius, end, look.rayMinPixels, ray});
    out.spheres.push_back({end, look.dotRadius, ray});
  }
}

void appendHeadset(const std::array<engine::View, 2>& eyes, engine::GeometryList& out, float frustumLength,
                   glm::vec4 colour) {
  // 1. The body: a box at the eyes' midpoint, oriented as the left eye.
  const glm::mat4 worldFromEye = glm::inverse(eyes[0].view);
  glm::mat4 body = worldFromEye;
  body[3] = glm::vec4(0.5f * (eyes[0].eyePosition() + eyes[1].eyePosition()), 1.0f);
  out.boxes.push_back(
      {glm::scale(body, glm::vec3(0.09f, 0.05f, 0.05f)) * glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 0.0f, 1.0f)),
       colour});
  // 2. Each eye's frustum: the cube's edges under the inverse view-projection of a projection
  //    cut at frustumLength (the near plane kept), so it reads as the eye's field of view.
  for (const engine::View& eye : eyes) {
    glm::mat4 p = eye.projection;
    // glm::frustum's depth terms for (near, far): p[2][2] = −(f+n)/(f−n), p[3][2] = −2fn/(f−n).
    const float n = p[3][2] / (p[2][2] - 1.0f), f = frustumLength;
    p[2][2] = -(f + n) / (f - n);
    p[3][2] = -2.0f * f * n / (f - n);
    out.boxEdges.push_back({glm::inverse(p * eye.view), colour});
  }
}

}  // namespace vvrt::xr
