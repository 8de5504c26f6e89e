// OpenXR's poses and fields of view as the engine's matrices and views, and where the tracked
// space sits in the teaching scene's world. Pure functions of plain values (OpenXR structs are
// plain C data), so tests check them without a runtime.
//
// Conventions: OpenXR spaces are right-handed, +Y up, −Z forward (spec §2.16), like GL's eye
// space; a pose is the space-from-local rigid transform. The scene's world is the one the desktop
// observer sees (the volume's 1-unit box at the origin); one world unit is one metre.
#pragma once

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>
#include <openxr/openxr.h>

#include "vvrt/engine/render/view.h"
#include "vvrt/raycast/render_settings.h"

namespace vvrt::xr {

// A rigid pose in the scene's world (or any space): position and orientation.
struct Pose {
  glm::vec3 position{0.0f};
  glm::quat orientation{1.0f, 0.0f, 0.0f, 0.0f};  // glm: w, x, y, z
  glm::mat4 matrix() const;                       // space-from-local
  glm::vec3 forward() const { return orientation * glm::vec3(0, 0, -1); }
};

Pose toPose(const XrPosef& pose);
glm::mat4 toMatrix(const XrPosef& pose);
// The pose under a rigid transform (worldFromSpace · pose).
Pose transformPose(const glm::mat4& worldFromSpace, const Pose& pose);

// The near and far planes of the eyes, also submitted with the depth layer (nearZ, farZ).
inline constexpr float kEyeNear = 0.01f;
inline constexpr float kEyeFar = 100.0f;

// One eye as a View: view = inverse(worldFromSpace · pose), the projection from the four
// half-angles (render/view.h asymmetricProjection: the desktop's stereo path), the viewport the
// whole image of `size`.
engine::View eyeView(const XrPosef& pose, const XrFovf& fov, glm::ivec2 size, const glm::mat4& worldFromSpace,
                     float zNear = kEyeNear, float zFar = kEyeFar);

// Where the tracked space lies in the world: room_placement.h.

}  // namespace vvrt::xr
