// The test runtime's script: what the simulated headset does (README.md, "Script format").
// Parsed once per xrCreateInstance from $VVRT_XR_SCRIPT; sampled by frame index. No OpenXR
// handles or GL here, only data and the interpolation rules.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "vvrt/tests/xr_runtime/xr_math.h"

namespace vvrt::xrrt {

// Field of view of one eye, in radians (OpenXR's XrFovf: left and down are negative).
struct Fov {
  double left = 0, right = 0, up = 0, down = 0;
};

// One controller at one keyframe, every field resolved (carried forward from the previous
// keyframe when the script leaves it out).
struct HandState {
  bool present = true;
  Pose grip;
  Pose aim;
  bool select = false;
  double trigger = 0;
  double squeeze = 0;
  std::array<double, 2> thumbstick{0, 0};
  bool thumbstickClick = false;
  bool thumbstickTouch = false;
  std::array<double, 2> trackpad{0, 0};
  bool trackpadClick = false;
  bool trackpadTouch = false;
  bool menu = false;
  bool system = false;
  bool a = false, b = false, x = false, y = false;
  bool thumbrest = false;
};

struct Keyframe {
  double frame = 0;
  Pose head;
  HandState hands[2];  // 0 left, 1 right
};

enum class ScriptEventKind { Visible, Focused, Stopping, LossPending, RequestExit, InstanceLoss, RuntimeFailure };

struct ScriptEvent {
  uint64_t frame = 0;
  ScriptEventKind kind = ScriptEventKind::RequestExit;
  uint64_t lostAfterFrames = 1;  // loss_pending: xrWaitFrame calls until XR_ERROR_SESSION_LOST
  bool headsetLost = false;      // loss_pending: the system is gone afterwards
  // stopping (the headset taken off): after xrEndSession the session is IDLE for this many
  // xrPollEvent calls, then READY (put on again); -1: it stays IDLE.
  int64_t readyAfterPolls = -1;
};

struct Script {
  std::string path;  // empty: the built-in default
  // xrGetSystem fails with XR_ERROR_FORM_FACTOR_UNAVAILABLE for this many attempts.
  uint64_t unavailableAttempts = 0;
  bool depthLayerExtension = true;
  uint32_t viewWidth = 256, viewHeight = 256;
  uint32_t maxViewWidth = 2048, maxViewHeight = 2048;
  Fov fov[2];
  double ipd = 0.064;
  bool stage = true;
  double stageWidth = 2.0, stageDepth = 2.0;
  Pose localInStage;
  std::string interactionProfile = "/interaction_profiles/khr/simple_controller";
  double framePeriodMs = 11.111;
  bool throttle = false;
  std::vector<Keyframe> keyframes;  // sorted by frame, at least one
  std::vector<ScriptEvent> events;  // in script order

  // Samples at a fractional frame index: poses interpolated between the keyframes around it,
  // buttons and analog values held from the last keyframe at or before it.
  Pose headAt(double frame) const;
  HandState handAt(int hand, double frame) const;
};

// The default script (no $VVRT_XR_SCRIPT): a standing head at (0, 1.6, 0) looking down -Z.
Script defaultScript();

// Reads and checks a script file. False with `error` naming the file and the field.
bool loadScript(const std::string& path, Script& script, std::string& error);

// $VVRT_XR_SCRIPT, or the default. False (and `error`) when the named file is bad.
bool loadScriptFromEnvironment(Script& script, std::string& error);

// Profile paths this runtime knows as a device ("/interaction_profiles/...").
bool isKnownInteractionProfile(const std::string& path);

}  // namespace vvrt::xrrt
