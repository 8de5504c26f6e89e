// The controllers through OpenXR actions (spec §11): one action set "vvrt" with, per hand
// (subaction paths /user/hand/left and /user/hand/right), the grip and aim poses, select
// (boolean), squeeze (float), thumbstick (vector2), menu, recentre and tool (boolean) and a
// haptic output; suggested bindings for
// khr/simple_controller, oculus/touch_controller, valve/index_controller and htc/vive_controller
// (bindingTable() lists them); each frame it syncs the actions and reads each hand into a
// ControllerState in the scene's world (interaction.h). Owns the action set and the action
// spaces; the instance and the session are the caller's (headset.h).
#pragma once

#include <array>
#include <string>
#include <vector>

#include <openxr/openxr.h>

#include "vvrt/xr/interaction.h"

namespace vvrt::xr {

enum class ActionId { GripPose, AimPose, Select, Squeeze, Thumbstick, Menu, Recentre, Tool, Haptic };

struct SuggestedBinding {
  ActionId action;
  const char* path;  // "/user/hand/left/input/select/click"
};
struct ProfileBindings {
  const char* profile;  // "/interaction_profiles/khr/simple_controller"
  std::vector<SuggestedBinding> bindings;
};
// The suggested bindings of the four profiles (valid paths per the spec's §6.4 profile lists).
const std::vector<ProfileBindings>& bindingTable();

class ControllerInput {
 public:
  // Creates the action set and actions and suggests every profile's bindings. A profile the
  // runtime refuses (XR_ERROR_PATH_UNSUPPORTED) is logged and skipped; other failures throw.
  explicit ControllerInput(XrInstance instance);
  ~ControllerInput();
  ControllerInput(const ControllerInput&) = delete;
  ControllerInput& operator=(const ControllerInput&) = delete;

  // Once per session: the action spaces and xrAttachSessionActionSets.
  void attach(XrSession session);
  // Before the session is destroyed: the action spaces.
  void detach();

  // xrSyncActions, then each hand's buttons and its poses located in `space` at `time`, brought
  // into the world by worldFromSpace. Not focused (another app has the input): nothing tracked.
  Controllers read(XrSpace space, XrTime time, const glm::mat4& worldFromSpace, bool focused);

  // A vibration on one hand (xrApplyHapticFeedback on the haptic action): `amplitude` 0..1 for
  // `seconds`, at the runtime's frequency. Nothing without a session.
  void vibrate(int hand, float amplitude, double seconds);

  // "left: /interaction_profiles/oculus/touch_controller, right: none" (logged on change).
  std::string currentProfiles() const;

 private:
  XrInstance instance_ = XR_NULL_HANDLE;
  XrSession session_ = XR_NULL_HANDLE;
  XrActionSet set_ = XR_NULL_HANDLE;
  std::array<XrAction, 9> actions_{};
  std::array<XrPath, 2> hands_{};
  std::array<XrSpace, 2> gripSpaces_{}, aimSpaces_{};
};

}  // namespace vvrt::xr
