// The controllers and the headset as simple geometry for the teaching scene's GeometryList
// (render/geometry_pass.h): a controller is a small box at its grip with its aim ray (a thin
// cylinder to what it points at, a dot there); the headset, seen by the desktop's spectator
// view, is a box at the head and each eye's frustum. Plain CPU structs: no GL, no OpenXR.
#pragma once

#include <array>

#include "vvrt/engine/render/geometry_pass.h"
#include "vvrt/engine/render/view.h"
#include "vvrt/xr/interaction.h"

namespace vvrt::xr {

struct ControllerLook {
  glm::vec3 halfSize{0.025f, 0.02f, 0.06f};  // the body, along the grip's x, y, z
  glm::vec4 colour{0.25f, 0.27f, 0.32f, 1.0f};
  glm::vec4 grabbingColour{0.95f, 0.75f, 0.3f, 1.0f};
  glm::vec4 rayColour{0.4f, 0.85f, 1.0f, 1.0f};
  glm::vec4 selectingColour{1.0f, 1.0f, 1.0f, 1.0f};
  float rayRadius = 0.0025f;
  float rayMinPixels = 0.75f;
  float dotRadius = 0.008f;
};

// Appends each tracked hand's body and aim ray (its length: interaction.pointerLength(hand)).
void appendControllers(const Controllers& hands, const Interaction& interaction, engine::GeometryList& out,
                       const ControllerLook& look = {});

// Appends the headset: a box at the eyes' midpoint and each eye's frustum to `frustumLength`.
void appendHeadset(const std::array<engine::View, 2>& eyes, engine::GeometryList& out, float frustumLength = 0.25f,
                   glm::vec4 colour = {0.9f, 0.35f, 0.3f, 1.0f});

}  // namespace vvrt::xr
