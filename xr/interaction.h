// What the controllers do to the teaching scene, as plain logic: per frame it takes each hand's
// state (poses in the scene's world, buttons, axes) and edits the one LiveScene — the volume's
// model transform, the virtual camera, the render settings, the selected pixel — so it is tested
// without a runtime, a headset or GL. xr_input.h turns OpenXR actions into ControllerStates;
// nothing here calls OpenXR.
//
//   squeeze (one hand)      grab: the volume (or the virtual camera, when the hand is at its body)
//                           follows the hand rigidly from where it was grabbed
//   squeeze (both hands)    the volume: scaled by the change of the hands' distance, turned with
//                           the line between them, carried by their midpoint
//   select (aim ray)        pick the virtual-screen pixel (or a sample's sphere) the ray hits
//                           first: its ray is selected (the UI opens its calculation); the
//                           selected pixel again: deselect
//   thumbstick up / down    step size ×1.25 / ÷1.25 (the desktop's = and − keys), repeating
//                           every repeatSeconds while held
//   menu                    show / hide the UI panel (panelVisible(), read by ui/)
//   recentre                recentreRequested(): the owner brings the volume in front of the head
//   tool                    that hand's tool: grab → clip plane → clip box → grab (clip_tools.h)
//   squeeze, plane tool     the scissors: the first clip plane is the blade at the hand while held
//   squeeze, box tool       at a corner of the clip box: drags it; elsewhere: carries the box
//                           (the first grab makes one on the volume's box)
//   select, plane/box tool  removes the clip plane / the clip box
//
// A grab that starts, a select that picks something and a tool change ask for a haptic pulse on
// that hand (pulses(), sent by the owner through xrApplyHapticFeedback), so a hand feels what it
// did.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "vvrt/engine/session/live_scene.h"
#include "vvrt/xr/clip_tools.h"
#include "vvrt/xr/xr_math.h"

namespace vvrt::xr {

enum Hand : int { kLeftHand = 0, kRightHand = 1 };

// One controller this frame, in the scene's world.
struct ControllerState {
  bool tracked = false;  // grip and aim poses valid this frame
  Pose grip;             // where the hand holds it (models, grabbing)
  Pose aim;              // the pointing ray: origin, −Z forward (picking)
  bool select = false;
  float squeeze = 0.0f;  // 0..1 (a click reads as 0 or 1)
  glm::vec2 thumbstick{0.0f};
  bool menu = false;
  bool recentre = false;
  bool tool = false;  // the tool button (Touch, Index: the thumbstick's click)
};
using Controllers = std::array<ControllerState, 2>;

// A hand's aim ray and buttons for the UI's world-space panel (ui/ reads them through
// XrExtension::pointers()).
struct XrPointer {
  bool active = false;  // tracked this frame
  glm::vec3 origin{0.0f};
  glm::vec3 direction{0.0f, 0.0f, -1.0f};  // unit
  bool select = false;
  bool squeeze = false;
};

enum class Grabbed { Nothing, Volume, VirtualCamera, ClipPlane, ClipBox, ClipBoxCorner };

// A haptic pulse a hand should feel this frame.
struct HapticPulse {
  int hand = 0;
  float amplitude = 0.5f;  // 0..1
  double seconds = 0.03;
};

struct InteractionSettings {
  float squeezeOn = 0.6f, squeezeOff = 0.4f;  // hysteresis, so a trembling finger does not drop it
  float cameraGrabRadius = 0.1f;              // grip within this of the virtual camera's body
  float thumbstickThreshold = 0.7f;
  double repeatSeconds = 0.25;
  float stepFactor = 1.25f;
  float minStepVoxels = 0.0625f, maxStepVoxels = 64.0f;  // as the desktop keys
  float minScale = 0.05f, maxScale = 20.0f;
  float pointerLength = 2.0f;               // drawn aim ray when it hits nothing
  HapticPulse selectPulse{0, 0.35f, 0.02};  // short and light: a click
  HapticPulse grabPulse{0, 0.6f, 0.05};     // firmer: it is in the hand
  HapticPulse toolPulse{0, 0.2f, 0.015};    // faint: the hand changed tools
  float clipCornerRadius = 0.06f;           // grip within this of a clip box corner drags it
  float minClipBoxSide = 0.01f;             // a dragged clip box stays at least 1 cm thick
};

// ModelTransform's rotation (degrees, X then Y then Z: R = Rz·Ry·Rx) as a quaternion, and back.
glm::quat modelRotation(const ModelTransform& model);
glm::vec3 rotationDegreesOf(const glm::quat& rotation);

class Interaction {
 public:
  explicit Interaction(InteractionSettings settings = {}) : settings_(settings) {}

  // One frame: `dt` seconds since the last (for the thumbstick's repeat).
  void update(const Controllers& hands, double dt, engine::LiveScene& scene);
  // Drops every grab (the session stopped: the hands are gone).
  void release();

  bool panelVisible() const { return panelVisible_; }
  void setPanelVisible(bool visible) { panelVisible_ = visible; }
  // The UI's panel takes this hand's select (its pointer is over the panel): no picking.
  void setPointerBlocked(int hand, bool blocked) { blocked_[std::size_t(hand)] = blocked; }

  const std::array<XrPointer, 2>& pointers() const { return pointers_; }
  Grabbed grabbed(int hand) const { return grabs_[std::size_t(hand)].what; }
  // What squeeze does with each hand (its tool button cycles it).
  HandTool tool(int hand) const { return tools_[std::size_t(hand)]; }
  const std::array<HandTool, 2>& tools() const { return tools_; }
  void setTool(int hand, HandTool tool) { tools_[std::size_t(hand)] = tool; }
  // What this frame's update asks for: pulses (a grab started, a select picked something) and a
  // recentre (the button went down on either hand).
  const std::vector<HapticPulse>& pulses() const { return pulses_; }
  bool recentreRequested() const { return recentre_; }
  // The sample picked on the selected pixel's ray, if the last pick hit a sample.
  std::optional<int> selectedSample() const { return selectedSample_; }
  // How far each hand's aim ray reaches this frame (to what it points at, or pointerLength).
  float pointerLength(int hand) const { return pointerLengths_[std::size_t(hand)]; }
  const InteractionSettings& settings() const { return settings_; }

 private:
  struct Grab {
    Grabbed what = Grabbed::Nothing;
    Pose handStart;
    ModelTransform modelStart;
    VirtualScreen screenStart;
    ClipBox boxStart;  // the clip box as grabbed, and the corner dragged (ClipBoxCorner)
    int corner = 0;
  };
  struct TwoHandGrab {
    bool active = false;
    glm::vec3 leftStart{0.0f}, rightStart{0.0f};
    ModelTransform modelStart;
  };
  void updateGrabs(const Controllers& hands, engine::LiveScene& scene);
  void updatePick(int hand, const ControllerState& state, engine::LiveScene& scene);
  void updateThumbstick(const Controllers& hands, double dt, engine::LiveScene& scene);
  void anchor(int hand, const ControllerState& state, Grabbed what, const engine::LiveScene& scene);
  void startClipGrab(int hand, const ControllerState& state, engine::LiveScene& scene);
  void applyClipGrab(int hand, const ControllerState& state, engine::LiveScene& scene);
  bool removeCut(int hand, engine::LiveScene& scene);

  InteractionSettings settings_;
  std::array<Grab, 2> grabs_{};
  TwoHandGrab twoHand_;
  std::array<bool, 2> squeezing_{false, false};
  std::array<bool, 2> previousSelect_{false, false}, previousMenu_{false, false}, previousRecentre_{false, false},
      previousTool_{false, false};
  std::array<HandTool, 2> tools_{HandTool::Grab, HandTool::Grab};
  std::vector<HapticPulse> pulses_;
  bool recentre_ = false;
  std::array<bool, 2> blocked_{false, false};
  std::array<XrPointer, 2> pointers_{};
  std::array<float, 2> pointerLengths_{2.0f, 2.0f};
  int thumbstickDirection_ = 0;  // −1, 0, +1: held down, centred, held up
  double thumbstickRepeat_ = 0.0;
  bool panelVisible_ = false;
  std::optional<int> selectedSample_;
};

}  // namespace vvrt::xr
