// The controllers and the headset for the teaching scene: a controller is the project's glTF
// model (controller.glb, room_meshes.h) placed at its aim pose each frame, a mesh-pass instance,
// with its aim ray as geometry (render/geometry_pass.h: a thin cylinder to what it points at, a
// dot there); the headset, seen by the desktop's spectator view, is a box at the head and each
// eye's frustum. Plain CPU structs: no GL, no OpenXR.
#pragma once

#include <array>

#include "vvrt/engine/render/geometry_pass.h"
#include "vvrt/engine/render/mesh_pass.h"
#include "vvrt/engine/render/view.h"
#include "vvrt/xr/interaction.h"
#include "vvrt/xr/room_placement.h"

namespace vvrt::xr {

struct ControllerLook {
  // The model's own colours, all of them replaced by this while the hand grabs.
  glm::vec4 grabbingColour{0.95f, 0.75f, 0.3f, 1.0f};
  glm::vec4 rayColour{0.4f, 0.85f, 1.0f, 1.0f};
  glm::vec4 selectingColour{1.0f, 1.0f, 1.0f, 1.0f};
  float rayRadius = 0.0025f;
  float rayMinPixels = 0.75f;
  float dotRadius = 0.008f;
};

// Appends each tracked hand's model at its aim pose (the file's origin and −Z on the aim ray, as
// scripts/make_mesh_assets.py makes it; none when meshes.controller < 0) to `bodies`, and its aim
// ray (its length: interaction.pointerLength(hand)) to `out`.
void appendControllers(const Controllers& hands, const Interaction& interaction, const RoomMeshes& meshes,
                       std::vector<engine::PropInstance>& bodies, engine::GeometryList& out,
                       const ControllerLook& look = {});

// Appends the headset: a box at the eyes' midpoint and each eye's frustum to `frustumLength`.
void appendHeadset(const std::array<engine::View, 2>& eyes, engine::GeometryList& out, float frustumLength = 0.25f,
                   glm::vec4 colour = {0.9f, 0.35f, 0.3f, 1.0f});

}  // namespace vvrt::xr
