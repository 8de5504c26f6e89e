// The controllers' effect on the teaching scene (interaction.h).
#include "vvrt/xr/interaction.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>
#define GLM_ENABLE_EXPERIMENTAL
#include <glm/gtx/euler_angles.hpp>
#include <glm/gtx/quaternion.hpp>

#include "vvrt/raycast/camera_frame.h"

namespace vvrt::xr {

glm::quat modelRotation(const ModelTransform& model) {
  const glm::vec3 r = glm::radians(model.rotationDegrees);
  return glm::normalize(glm::quat_cast(glm::eulerAngleZYX(r.z, r.y, r.x)));
}

glm::vec3 rotationDegreesOf(const glm::quat& rotation) {
  float z = 0, y = 0, x = 0;
  glm::extractEulerAngleZYX(glm::mat4_cast(glm::normalize(rotation)), z, y, x);
  return glm::degrees(glm::vec3(x, y, z));
}

namespace {
// The rigid motion that takes `from` to `to`, applied to a point.
glm::vec3 carry(const Pose& from, const Pose& to, glm::vec3 point) {
  return to.position + (to.orientation * glm::inverse(from.orientation)) * (point - from.position);
}
glm::vec3 carryDirection(const Pose& from, const Pose& to, glm::vec3 direction) {
  return (to.orientation * glm::inverse(from.orientation)) * direction;
}
}  // namespace

void Interaction::anchor(int hand, const ControllerState& state, Grabbed what, const engine::LiveScene& scene) {
  Grab& g = grabs_[std::size_t(hand)];
  g.what = what;
  g.handStart = state.grip;
  g.modelStart = scene.session.scene().model;
  g.screenStart = scene.session.scene().virtualScreen;
}

void Interaction::release() {
  for (Grab& g : grabs_) g.what = Grabbed::Nothing;
  twoHand_.active = false;
  squeezing_ = {false, false};
  thumbstickDirection_ = 0;
  for (XrPointer& p : pointers_) p.active = false;
}

void Interaction::update(const Controllers& hands, double dt, engine::LiveScene& scene) {
  pulses_.clear();
  recentre_ = false;
  // 0. The tool button: on the press, the hand's next tool (a squeeze in this frame uses it).
  for (int h = 0; h < 2; ++h) {
    const std::size_t i = std::size_t(h);
    const bool pressed = hands[i].tracked && hands[i].tool;
    if (pressed && !previousTool_[i]) {
      tools_[i] = nextTool(tools_[i]);
      HapticPulse pulse = settings_.toolPulse;
      pulse.hand = h;
      pulses_.push_back(pulse);
    }
    previousTool_[i] = pressed;
  }
  updateGrabs(hands, scene);
  for (int h = 0; h < 2; ++h) {
    const ControllerState& s = hands[std::size_t(h)];
    XrPointer& p = pointers_[std::size_t(h)];
    p.active = s.tracked;
    p.origin = s.aim.position;
    p.direction = s.aim.forward();
    p.select = s.select;
    p.squeeze = squeezing_[std::size_t(h)];
    updatePick(h, s, scene);
    // 3. Menu: a press toggles the panel.
    if (s.menu && !previousMenu_[std::size_t(h)]) panelVisible_ = !panelVisible_;
    previousMenu_[std::size_t(h)] = s.menu;
    // 4. Recentre: on the press.
    const bool recentre = s.tracked && s.recentre;
    if (recentre && !previousRecentre_[std::size_t(h)]) recentre_ = true;
    previousRecentre_[std::size_t(h)] = recentre;
  }
  updateThumbstick(hands, dt, scene);
}

void Interaction::updateGrabs(const Controllers& hands, engine::LiveScene& scene) {
  // 1. Squeeze edges with hysteresis; an untracked hand lets go.
  std::array<bool, 2> started{false, false}, ended{false, false};
  for (std::size_t h = 0; h < 2; ++h) {
    const bool was = squeezing_[h];
    const bool now =
        hands[h].tracked && (was ? hands[h].squeeze > settings_.squeezeOff : hands[h].squeeze >= settings_.squeezeOn);
    started[h] = now && !was;
    ended[h] = was && !now;
    squeezing_[h] = now;
  }
  const Camera& vc = scene.session.scene().virtualScreen.camera;
  const glm::vec3 body = vc.eye - glm::normalize(vc.target - vc.eye) * 0.0225f;  // the body's centre
  for (int h = 0; h < 2; ++h) {
    if (ended[std::size_t(h)]) grabs_[std::size_t(h)].what = Grabbed::Nothing;
    if (started[std::size_t(h)]) {
      const ControllerState& s = hands[std::size_t(h)];
      HapticPulse pulse = settings_.grabPulse;
      pulse.hand = h;
      if (tools_[std::size_t(h)] != HandTool::Grab) {
        startClipGrab(h, s, scene);
        pulses_.push_back(pulse);
        continue;
      }
      const bool atCamera = std::min(glm::distance(s.grip.position, vc.eye), glm::distance(s.grip.position, body)) <
                            settings_.cameraGrabRadius;
      anchor(h, s, atCamera ? Grabbed::VirtualCamera : Grabbed::Volume, scene);
      pulses_.push_back(pulse);
    }
  }
  // 2. Both hands on the volume: scale, turn and carry about the hands' midpoint.
  const bool both = grabs_[0].what == Grabbed::Volume && grabs_[1].what == Grabbed::Volume;
  if (both && (!twoHand_.active || started[0] || started[1])) {
    twoHand_ = {true, hands[0].grip.position, hands[1].grip.position, scene.session.scene().model};
  }
  if (!both && twoHand_.active) {
    // One hand let go: the other carries on from here, not from where it first grabbed.
    twoHand_.active = false;
    for (int h = 0; h < 2; ++h) {
      if (grabs_[std::size_t(h)].what == Grabbed::Volume) anchor(h, hands[std::size_t(h)], Grabbed::Volume, scene);
    }
  }
  if (twoHand_.active) {
    const glm::vec3 before = twoHand_.rightStart - twoHand_.leftStart;
    const glm::vec3 after = hands[1].grip.position - hands[0].grip.position;
    if (glm::length(before) > 1e-4f && glm::length(after) > 1e-4f) {
      const ModelTransform& m0 = twoHand_.modelStart;
      const float ratio =
          std::clamp(m0.scale * glm::length(after) / glm::length(before), settings_.minScale, settings_.maxScale) /
          m0.scale;
      const glm::quat turn = glm::rotation(glm::normalize(before), glm::normalize(after));
      const glm::vec3 midBefore = 0.5f * (twoHand_.leftStart + twoHand_.rightStart);
      const glm::vec3 midAfter = 0.5f * (hands[0].grip.position + hands[1].grip.position);
      ModelTransform m = m0;
      m.scale = m0.scale * ratio;
      m.translation = midAfter + ratio * (turn * (m0.translation - midBefore));
      m.rotationDegrees = rotationDegreesOf(turn * modelRotation(m0));
      scene.session.setModel(m);
    }
    return;
  }
  // 3. One hand: what it holds follows it rigidly from where it was grabbed.
  for (int h = 0; h < 2; ++h) {
    const Grab& g = grabs_[std::size_t(h)];
    const ControllerState& s = hands[std::size_t(h)];
    if (g.what == Grabbed::Volume) {
      ModelTransform m = g.modelStart;
      m.translation = carry(g.handStart, s.grip, g.modelStart.translation);
      m.rotationDegrees =
          rotationDegreesOf(s.grip.orientation * glm::inverse(g.handStart.orientation) * modelRotation(g.modelStart));
      scene.session.setModel(m);
    } else if (g.what == Grabbed::VirtualCamera) {
      VirtualScreen screen = g.screenStart;
      screen.camera.eye = carry(g.handStart, s.grip, g.screenStart.camera.eye);
      screen.camera.target = carry(g.handStart, s.grip, g.screenStart.camera.target);
      screen.camera.up = carryDirection(g.handStart, s.grip, g.screenStart.camera.up);
      scene.session.setVirtualScreen(screen);
    } else if (g.what != Grabbed::Nothing) {
      applyClipGrab(h, s, scene);
    }
  }
}

void Interaction::startClipGrab(int hand, const ControllerState& s, engine::LiveScene& scene) {
  Grab& g = grabs_[std::size_t(hand)];
  g.handStart = s.grip;
  if (tools_[std::size_t(hand)] == HandTool::Plane) {
    g.what = Grabbed::ClipPlane;
    return;
  }
  // The box tool: a box to hold first (on the volume's box: nothing cut yet), then a corner
  // under the hand is dragged, or else the whole box is carried.
  RenderSettings r = scene.session.scene().render;
  if (!r.clipBox) {
    r.clipBox = boxOnVolume(scene.session.scene().model, scene.session.volume().worldExtent());
    scene.session.setRenderSettings(r);
  }
  g.boxStart = *r.clipBox;
  const std::optional<int> corner = cornerNear(g.boxStart, s.grip.position, settings_.clipCornerRadius);
  g.what = corner ? Grabbed::ClipBoxCorner : Grabbed::ClipBox;
  g.corner = corner.value_or(0);
}

void Interaction::applyClipGrab(int hand, const ControllerState& s, engine::LiveScene& scene) {
  const Grab& g = grabs_[std::size_t(hand)];
  RenderSettings r = scene.session.scene().render;
  if (g.what == Grabbed::ClipPlane) {
    // The blade is the hand: the first plane (the one the desktop's controls edit) follows it.
    const ClipPlane blade = planeAtHand(s.aim);
    if (r.clipPlanes.empty()) r.clipPlanes.push_back(blade);
    else r.clipPlanes.front() = blade;
  } else if (g.what == Grabbed::ClipBox) {
    r.clipBox = carryBox(g.boxStart, g.handStart, s.grip);
  } else if (g.what == Grabbed::ClipBoxCorner) {
    r.clipBox = dragCorner(g.boxStart, g.corner, s.grip.position - g.handStart.position, settings_.minClipBoxSide);
  } else {
    return;
  }
  scene.session.setRenderSettings(r);
}

bool Interaction::removeCut(int hand, engine::LiveScene& scene) {
  RenderSettings r = scene.session.scene().render;
  const HandTool tool = tools_[std::size_t(hand)];
  if (tool == HandTool::Plane && !r.clipPlanes.empty()) r.clipPlanes.erase(r.clipPlanes.begin());
  else if (tool == HandTool::Box && r.clipBox) r.clipBox.reset();
  else return false;
  scene.session.setRenderSettings(r);
  return true;
}

void Interaction::updatePick(int hand, const ControllerState& s, engine::LiveScene& scene) {
  const std::size_t h = std::size_t(hand);
  const bool pressed = s.tracked && s.select && !previousSelect_[h];
  previousSelect_[h] = s.tracked && s.select;
  pointerLengths_[h] = settings_.pointerLength;
  if (!s.tracked) return;
  // What the ray points at, every frame (the drawn ray stops there); picked on a press. One query
  // of the teaching geometry's Embree scene (LiveScene::pick): samples, rays, screen pixels,
  // meshes and the UI's panel, the nearest first.
  const glm::vec3 origin = s.aim.position, direction = s.aim.forward();
  const engine::ScenePick pick = scene.pick(origin, direction);
  const bool selects = (pick.kind == engine::PickKind::Sample || pick.kind == engine::PickKind::Ray ||
                        pick.kind == engine::PickKind::ScreenPixel) &&
                       pick.pixel.x >= 0;
  const bool onPanel = pick.kind == engine::PickKind::Panel;
  if (pick.kind != engine::PickKind::Nothing) pointerLengths_[h] = pick.distance;
  if (!pressed) return;
  if (tools_[h] != HandTool::Grab && !blocked_[h]) {
    // A cutting tool's select removes its cut (felt when there was one).
    if (removeCut(hand, scene)) {
      HapticPulse pulse = settings_.selectPulse;
      pulse.hand = hand;
      pulses_.push_back(pulse);
    }
    return;
  }
  // A press that lands on something (a pixel, a sample, a ray, or the UI's panel, which then
  // takes the select) is felt.
  if (selects || onPanel || blocked_[h]) {
    HapticPulse pulse = settings_.selectPulse;
    pulse.hand = hand;
    pulses_.push_back(pulse);
  }
  if (blocked_[h] || onPanel || !selects) return;
  if (pick.kind == engine::PickKind::Sample) {
    scene.sceneOptions.selectedPixel = pick.pixel;
    selectedSample_ = pick.tag.sample;
  } else {
    // The selected pixel again: back to every ray.
    if (scene.sceneOptions.selectedPixel == pick.pixel && !selectedSample_) scene.sceneOptions.selectedPixel.reset();
    else scene.sceneOptions.selectedPixel = pick.pixel;
    selectedSample_.reset();
  }
}

void Interaction::updateThumbstick(const Controllers& hands, double dt, engine::LiveScene& scene) {
  // Either hand; the one pushed further wins.
  float y = 0.0f;
  for (const ControllerState& s : hands) {
    if (s.tracked && std::abs(s.thumbstick.y) > std::abs(y)) y = s.thumbstick.y;
  }
  const int direction = y >= settings_.thumbstickThreshold ? 1 : (y <= -settings_.thumbstickThreshold ? -1 : 0);
  bool step = false;
  if (direction != thumbstickDirection_) {
    step = direction != 0;  // pushed: one step now
    thumbstickRepeat_ = settings_.repeatSeconds;
  } else if (direction != 0) {
    thumbstickRepeat_ -= std::max(0.0, dt);
    if (thumbstickRepeat_ <= 0.0) {  // held: one more step per repeat period
      step = true;
      thumbstickRepeat_ += settings_.repeatSeconds;
    }
  }
  thumbstickDirection_ = direction;
  if (!step) return;
  RenderSettings r = scene.session.scene().render;
  const float next = direction > 0 ? r.stepVoxels * settings_.stepFactor : r.stepVoxels / settings_.stepFactor;
  r.stepVoxels = std::clamp(next, settings_.minStepVoxels, settings_.maxStepVoxels);
  scene.session.setRenderSettings(r);
}

}  // namespace vvrt::xr
