// Actions, suggested bindings and the per-frame read of both controllers (xr_input.h).
#include "vvrt/xr/xr_input.h"

#include <cstring>
#include <iostream>

#include "vvrt/xr/xr_check.h"

namespace vvrt::xr {

namespace {
constexpr std::array<const char*, 2> kHandPaths{"/user/hand/left", "/user/hand/right"};

XrPath toPath(XrInstance instance, const char* text) {
  XrPath path = XR_NULL_PATH;
  VVRT_XR(xrStringToPath(instance, text, &path));
  return path;
}

std::string pathText(XrInstance instance, XrPath path) {
  if (path == XR_NULL_PATH) return "none";
  char buffer[XR_MAX_PATH_LENGTH];
  std::uint32_t length = 0;
  if (XR_FAILED(xrPathToString(instance, path, sizeof buffer, &length, buffer))) return "?";
  return buffer;
}

// Both hands' bindings of one component: {"/user/hand/left" + suffix, "/user/hand/right" + suffix}.
void both(std::vector<SuggestedBinding>& out, ActionId action, const char* leftPath, const char* rightPath) {
  out.push_back({action, leftPath});
  out.push_back({action, rightPath});
}
}  // namespace

const std::vector<ProfileBindings>& bindingTable() {
  // Spec §6.4: the components each profile has. Where a profile lacks one (simple has no squeeze
  // or thumbstick, Index no menu button) the closest it has stands in, or nothing does.
  static const std::vector<ProfileBindings> table = [] {
    std::vector<ProfileBindings> t;
    auto haptics = [](std::vector<SuggestedBinding>& b) {
      both(b, ActionId::Haptic, "/user/hand/left/output/haptic", "/user/hand/right/output/haptic");
    };
    auto poses = [](std::vector<SuggestedBinding>& b) {
      both(b, ActionId::GripPose, "/user/hand/left/input/grip/pose", "/user/hand/right/input/grip/pose");
      both(b, ActionId::AimPose, "/user/hand/left/input/aim/pose", "/user/hand/right/input/aim/pose");
    };
    {  // select/click, menu/click, the poses: no squeeze, no thumbstick (no grabbing)
      ProfileBindings p{"/interaction_profiles/khr/simple_controller", {}};
      poses(p.bindings);
      both(p.bindings, ActionId::Select, "/user/hand/left/input/select/click", "/user/hand/right/input/select/click");
      both(p.bindings, ActionId::Menu, "/user/hand/left/input/menu/click", "/user/hand/right/input/menu/click");
      haptics(p.bindings);
      t.push_back(std::move(p));
    }
    {  // trigger/value (read as a boolean), squeeze/value, thumbstick; menu/click on the left
       // only, b/click stands in on the right (system/click is the runtime's)
      ProfileBindings p{"/interaction_profiles/oculus/touch_controller", {}};
      poses(p.bindings);
      both(p.bindings, ActionId::Select, "/user/hand/left/input/trigger/value", "/user/hand/right/input/trigger/value");
      both(p.bindings, ActionId::Squeeze, "/user/hand/left/input/squeeze/value",
           "/user/hand/right/input/squeeze/value");
      both(p.bindings, ActionId::Thumbstick, "/user/hand/left/input/thumbstick", "/user/hand/right/input/thumbstick");
      p.bindings.push_back({ActionId::Menu, "/user/hand/left/input/menu/click"});
      p.bindings.push_back({ActionId::Menu, "/user/hand/right/input/b/click"});
      // Recentre on the lower face button of each hand: X on the left, A on the right.
      p.bindings.push_back({ActionId::Recentre, "/user/hand/left/input/x/click"});
      p.bindings.push_back({ActionId::Recentre, "/user/hand/right/input/a/click"});
      // The cutting tools (clip_tools.h) on the thumbstick's click, which the step leaves free.
      both(p.bindings, ActionId::Tool, "/user/hand/left/input/thumbstick/click",
           "/user/hand/right/input/thumbstick/click");
      haptics(p.bindings);
      t.push_back(std::move(p));
    }
    {  // trigger/click, squeeze/value, thumbstick; no menu button: b/click (system is SteamVR's)
      ProfileBindings p{"/interaction_profiles/valve/index_controller", {}};
      poses(p.bindings);
      both(p.bindings, ActionId::Select, "/user/hand/left/input/trigger/click", "/user/hand/right/input/trigger/click");
      both(p.bindings, ActionId::Squeeze, "/user/hand/left/input/squeeze/value",
           "/user/hand/right/input/squeeze/value");
      both(p.bindings, ActionId::Thumbstick, "/user/hand/left/input/thumbstick", "/user/hand/right/input/thumbstick");
      both(p.bindings, ActionId::Menu, "/user/hand/left/input/b/click", "/user/hand/right/input/b/click");
      both(p.bindings, ActionId::Recentre, "/user/hand/left/input/a/click", "/user/hand/right/input/a/click");
      both(p.bindings, ActionId::Tool, "/user/hand/left/input/thumbstick/click",
           "/user/hand/right/input/thumbstick/click");
      haptics(p.bindings);
      t.push_back(std::move(p));
    }
    {  // trigger/click, squeeze/click (read as 0 or 1), the trackpad as the thumbstick, menu/click
      ProfileBindings p{"/interaction_profiles/htc/vive_controller", {}};
      poses(p.bindings);
      both(p.bindings, ActionId::Select, "/user/hand/left/input/trigger/click", "/user/hand/right/input/trigger/click");
      both(p.bindings, ActionId::Squeeze, "/user/hand/left/input/squeeze/click",
           "/user/hand/right/input/squeeze/click");
      both(p.bindings, ActionId::Thumbstick, "/user/hand/left/input/trackpad", "/user/hand/right/input/trackpad");
      both(p.bindings, ActionId::Menu, "/user/hand/left/input/menu/click", "/user/hand/right/input/menu/click");
      // The trackpad pressed (the step reads its touch position, so a press in its middle).
      both(p.bindings, ActionId::Recentre, "/user/hand/left/input/trackpad/click",
           "/user/hand/right/input/trackpad/click");
      // No button is left for the cutting tools (its trackpad's click recentres, its menu
      // shows the panel): a Vive hand keeps the grab tool.
      haptics(p.bindings);
      t.push_back(std::move(p));
    }
    return t;
  }();
  return table;
}

ControllerInput::ControllerInput(XrInstance instance) : instance_(instance) {
  // 1. The action set and its actions, each for both hands.
  XrActionSetCreateInfo setInfo{XR_TYPE_ACTION_SET_CREATE_INFO};
  std::strcpy(setInfo.actionSetName, "vvrt");
  std::strcpy(setInfo.localizedActionSetName, "VVRT");
  VVRT_XR(xrCreateActionSet(instance_, &setInfo, &set_));
  for (std::size_t h = 0; h < 2; ++h) hands_[h] = toPath(instance_, kHandPaths[h]);
  struct Spec {
    ActionId id;
    const char* name;
    const char* localized;
    XrActionType type;
  };
  const Spec specs[] = {
      {ActionId::GripPose, "grip_pose", "Hold pose", XR_ACTION_TYPE_POSE_INPUT},
      {ActionId::AimPose, "aim_pose", "Pointer pose", XR_ACTION_TYPE_POSE_INPUT},
      {ActionId::Select, "select", "Select a pixel or sample", XR_ACTION_TYPE_BOOLEAN_INPUT},
      {ActionId::Squeeze, "squeeze", "Grab", XR_ACTION_TYPE_FLOAT_INPUT},
      {ActionId::Thumbstick, "thumbstick", "Step size", XR_ACTION_TYPE_VECTOR2F_INPUT},
      {ActionId::Menu, "menu", "Show or hide the panel", XR_ACTION_TYPE_BOOLEAN_INPUT},
      {ActionId::Recentre, "recentre", "Bring the volume in front of you", XR_ACTION_TYPE_BOOLEAN_INPUT},
      {ActionId::Tool, "tool", "Grab, clip plane or clip box", XR_ACTION_TYPE_BOOLEAN_INPUT},
      {ActionId::Haptic, "haptic", "Pulse on select and grab", XR_ACTION_TYPE_VIBRATION_OUTPUT},
  };
  for (const Spec& s : specs) {
    XrActionCreateInfo info{XR_TYPE_ACTION_CREATE_INFO};
    std::strcpy(info.actionName, s.name);
    std::strcpy(info.localizedActionName, s.localized);
    info.actionType = s.type;
    info.countSubactionPaths = 2;
    info.subactionPaths = hands_.data();
    VVRT_XR(xrCreateAction(set_, &info, &actions_[std::size_t(s.id)]));
  }
  // 2. Suggested bindings, one call per profile; the runtime picks what fits the devices.
  for (const ProfileBindings& profile : bindingTable()) {
    std::vector<XrActionSuggestedBinding> bindings;
    for (const SuggestedBinding& b : profile.bindings) {
      bindings.push_back({actions_[std::size_t(b.action)], toPath(instance_, b.path)});
    }
    XrInteractionProfileSuggestedBinding suggested{XR_TYPE_INTERACTION_PROFILE_SUGGESTED_BINDING};
    suggested.interactionProfile = toPath(instance_, profile.profile);
    suggested.countSuggestedBindings = std::uint32_t(bindings.size());
    suggested.suggestedBindings = bindings.data();
    const XrResult r = xrSuggestInteractionProfileBindings(instance_, &suggested);
    if (r == XR_ERROR_PATH_UNSUPPORTED || r == XR_ERROR_PATH_INVALID) {
      // A runtime that does not know a profile (or one of its paths) refuses it; the rest work.
      std::cerr << "vvrt: OpenXR: the runtime refused the bindings for " << profile.profile << " (" << resultName(r)
                << ")\n";
      continue;
    }
    VVRT_XR(r);
  }
}

ControllerInput::~ControllerInput() {
  detach();
  // Destroying the set destroys its actions (spec §11.3). No throw from a destructor: a failure
  // here only leaks what the instance's destruction frees anyway.
  if (set_ != XR_NULL_HANDLE) xrDestroyActionSet(set_);
}

void ControllerInput::attach(XrSession session) {
  session_ = session;
  for (std::size_t h = 0; h < 2; ++h) {
    XrActionSpaceCreateInfo info{XR_TYPE_ACTION_SPACE_CREATE_INFO};
    info.subactionPath = hands_[h];
    info.poseInActionSpace.orientation.w = 1.0f;
    info.action = actions_[std::size_t(ActionId::GripPose)];
    VVRT_XR(xrCreateActionSpace(session_, &info, &gripSpaces_[h]));
    info.action = actions_[std::size_t(ActionId::AimPose)];
    VVRT_XR(xrCreateActionSpace(session_, &info, &aimSpaces_[h]));
  }
  XrSessionActionSetsAttachInfo attachInfo{XR_TYPE_SESSION_ACTION_SETS_ATTACH_INFO};
  attachInfo.countActionSets = 1;
  attachInfo.actionSets = &set_;
  VVRT_XR(xrAttachSessionActionSets(session_, &attachInfo));
}

void ControllerInput::detach() {
  for (std::size_t h = 0; h < 2; ++h) {
    if (gripSpaces_[h] != XR_NULL_HANDLE) xrDestroySpace(gripSpaces_[h]);
    if (aimSpaces_[h] != XR_NULL_HANDLE) xrDestroySpace(aimSpaces_[h]);
    gripSpaces_[h] = aimSpaces_[h] = XR_NULL_HANDLE;
  }
  session_ = XR_NULL_HANDLE;
}

Controllers ControllerInput::read(XrSpace space, XrTime time, const glm::mat4& worldFromSpace, bool focused) {
  Controllers out{};
  if (session_ == XR_NULL_HANDLE || !focused) return out;  // only a focused session gets input (§9.3)
  // 1. Sync the set (XR_SESSION_NOT_FOCUSED is a success code: every action then reads inactive).
  XrActiveActionSet active{set_, XR_NULL_PATH};
  XrActionsSyncInfo sync{XR_TYPE_ACTIONS_SYNC_INFO};
  sync.countActiveActionSets = 1;
  sync.activeActionSets = &active;
  if (VVRT_XR(xrSyncActions(session_, &sync)) == XR_SESSION_NOT_FOCUSED) return out;
  for (std::size_t h = 0; h < 2; ++h) {
    ControllerState& s = out[h];
    XrActionStateGetInfo get{XR_TYPE_ACTION_STATE_GET_INFO};
    get.subactionPath = hands_[h];
    // 2. Buttons and axes (an inactive action reads as released / zero).
    get.action = actions_[std::size_t(ActionId::Select)];
    XrActionStateBoolean select{XR_TYPE_ACTION_STATE_BOOLEAN};
    VVRT_XR(xrGetActionStateBoolean(session_, &get, &select));
    s.select = select.isActive && select.currentState;
    get.action = actions_[std::size_t(ActionId::Menu)];
    XrActionStateBoolean menu{XR_TYPE_ACTION_STATE_BOOLEAN};
    VVRT_XR(xrGetActionStateBoolean(session_, &get, &menu));
    s.menu = menu.isActive && menu.currentState;
    get.action = actions_[std::size_t(ActionId::Recentre)];
    XrActionStateBoolean recentre{XR_TYPE_ACTION_STATE_BOOLEAN};
    VVRT_XR(xrGetActionStateBoolean(session_, &get, &recentre));
    s.recentre = recentre.isActive && recentre.currentState;
    get.action = actions_[std::size_t(ActionId::Tool)];
    XrActionStateBoolean tool{XR_TYPE_ACTION_STATE_BOOLEAN};
    VVRT_XR(xrGetActionStateBoolean(session_, &get, &tool));
    s.tool = tool.isActive && tool.currentState;
    get.action = actions_[std::size_t(ActionId::Squeeze)];
    XrActionStateFloat squeeze{XR_TYPE_ACTION_STATE_FLOAT};
    VVRT_XR(xrGetActionStateFloat(session_, &get, &squeeze));
    s.squeeze = squeeze.isActive ? squeeze.currentState : 0.0f;
    get.action = actions_[std::size_t(ActionId::Thumbstick)];
    XrActionStateVector2f stick{XR_TYPE_ACTION_STATE_VECTOR2F};
    VVRT_XR(xrGetActionStateVector2f(session_, &get, &stick));
    s.thumbstick = stick.isActive ? glm::vec2(stick.currentState.x, stick.currentState.y) : glm::vec2(0.0f);
    // 3. Poses: tracked when both spaces locate with valid position and orientation.
    get.action = actions_[std::size_t(ActionId::GripPose)];
    XrActionStatePose pose{XR_TYPE_ACTION_STATE_POSE};
    VVRT_XR(xrGetActionStatePose(session_, &get, &pose));
    if (!pose.isActive) continue;
    constexpr XrSpaceLocationFlags kValid =
        XR_SPACE_LOCATION_POSITION_VALID_BIT | XR_SPACE_LOCATION_ORIENTATION_VALID_BIT;
    XrSpaceLocation grip{XR_TYPE_SPACE_LOCATION}, aim{XR_TYPE_SPACE_LOCATION};
    VVRT_XR(xrLocateSpace(gripSpaces_[h], space, time, &grip));
    VVRT_XR(xrLocateSpace(aimSpaces_[h], space, time, &aim));
    if ((grip.locationFlags & kValid) != kValid || (aim.locationFlags & kValid) != kValid) continue;
    s.tracked = true;
    s.grip = transformPose(worldFromSpace, toPose(grip.pose));
    s.aim = transformPose(worldFromSpace, toPose(aim.pose));
  }
  return out;
}

void ControllerInput::vibrate(int hand, float amplitude, double seconds) {
  if (session_ == XR_NULL_HANDLE || hand < 0 || hand > 1) return;
  XrHapticActionInfo info{XR_TYPE_HAPTIC_ACTION_INFO};
  info.action = actions_[std::size_t(ActionId::Haptic)];
  info.subactionPath = hands_[std::size_t(hand)];
  XrHapticVibration vibration{XR_TYPE_HAPTIC_VIBRATION};
  vibration.amplitude = amplitude;
  vibration.duration = XrDuration(seconds * 1e9);
  vibration.frequency = XR_FREQUENCY_UNSPECIFIED;
  // XR_SESSION_NOT_FOCUSED is a success code: the pulse is dropped, as the spec allows.
  VVRT_XR(xrApplyHapticFeedback(session_, &info, reinterpret_cast<const XrHapticBaseHeader*>(&vibration)));
}

std::string ControllerInput::currentProfiles() const {
  if (session_ == XR_NULL_HANDLE) return "no session";
  std::string text;
  for (std::size_t h = 0; h < 2; ++h) {
    XrInteractionProfileState state{XR_TYPE_INTERACTION_PROFILE_STATE};
    const XrResult r = xrGetCurrentInteractionProfile(session_, hands_[h], &state);
    text += std::string(h == 0 ? "left: " : ", right: ") +
            (XR_FAILED(r) ? resultName(r) : pathText(instance_, state.interactionProfile));
  }
  return text;
}

}  // namespace vvrt::xr
