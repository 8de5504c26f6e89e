// Parsing and sampling of the runtime's script (README.md, "Script format"). Every field is
// checked by name: unknown fields are errors (a typo must not silently become a default).
#include "vvrt/tests/xr_runtime/script.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace vvrt::xrrt {
namespace {

using nlohmann::json;

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

// A script error: the message names the field ("keyframes[2].head.position").
struct ScriptError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

[[noreturn]] void fail(const std::string& field, const std::string& what) { throw ScriptError(field + ": " + what); }

void checkKeys(const json& object, const std::string& field, std::initializer_list<const char*> allowed) {
  if (!object.is_object()) fail(field, "expected an object");
  for (const auto& item : object.items()) {
    if (std::find_if(allowed.begin(), allowed.end(), [&](const char* k) { return item.key() == k; }) == allowed.end()) {
      fail(field.empty() ? item.key() : field + "." + item.key(), "unknown field");
    }
  }
}

std::string sub(const std::string& field, const char* key) { return field.empty() ? key : field + "." + key; }

bool getBool(const json& v, const std::string& field) {
  if (!v.is_boolean()) fail(field, "expected true or false");
  return v.get<bool>();
}
double getNumber(const json& v, const std::string& field) {
  if (!v.is_number()) fail(field, "expected a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) fail(field, "expected a finite number");
  return d;
}
std::vector<double> getNumbers(const json& v, const std::string& field, size_t count) {
  if (!v.is_array() || v.size() != count) fail(field, "expected an array of " + std::to_string(count) + " numbers");
  std::vector<double> out;
  for (size_t i = 0; i < count; ++i) out.push_back(getNumber(v[i], field + "[" + std::to_string(i) + "]"));
  return out;
}
uint64_t getCount(const json& v, const std::string& field) {
  const double d = getNumber(v, field);
  if (d < 0 || d != std::floor(d) || d > 1e15) fail(field, "expected a whole number >= 0");
  return uint64_t(d);
}

Pose getPose(const json& v, const std::string& field, const Pose& previous) {
  checkKeys(v, field, {"position", "orientation"});
  Pose p = previous;
  if (v.contains("position")) {
    const auto n = getNumbers(v["position"], sub(field, "position"), 3);
    p.position = {n[0], n[1], n[2]};
  }
  if (v.contains("orientation")) {
    const auto n = getNumbers(v["orientation"], sub(field, "orientation"), 4);
    const Quat q{n[0], n[1], n[2], n[3]};
    if (norm(q) < 1e-6) fail(sub(field, "orientation"), "quaternion (x y z w) has zero length");
    p.orientation = normalized(q);
  }
  return p;
}

Fov getFov(const json& v, const std::string& field) {
  checkKeys(v, field, {"left", "right", "up", "down"});
  for (const char* k : {"left", "right", "up", "down"}) {
    if (!v.contains(k)) fail(sub(field, k), "missing");
  }
  Fov f{getNumber(v["left"], sub(field, "left")) * kDegToRad, getNumber(v["right"], sub(field, "right")) * kDegToRad,
        getNumber(v["up"], sub(field, "up")) * kDegToRad, getNumber(v["down"], sub(field, "down")) * kDegToRad};
  if (!(f.left < f.right) || !(f.down < f.up)) fail(field, "needs left < right and down < up");
  if (f.left <= -90 * kDegToRad || f.right >= 90 * kDegToRad || f.down <= -90 * kDegToRad || f.up >= 90 * kDegToRad) {
    fail(field, "angles must lie strictly between -90 and 90 degrees");
  }
  return f;
}

// The right eye mirrors the left one when the script gives a single fov.
Fov mirrored(const Fov& f) { return {-f.right, -f.left, f.up, f.down}; }

void parseHand(const json& v, const std::string& field, HandState& hand) {
  checkKeys(
      v, field,
      {"present", "grip", "aim", "select", "trigger", "squeeze", "thumbstick", "thumbstick_click", "thumbstick_touch",
       "trackpad", "trackpad_click", "trackpad_touch", "menu", "system", "a", "b", "x", "y", "thumbrest"});
  if (v.contains("present")) hand.present = getBool(v["present"], sub(field, "present"));
  if (v.contains("grip")) {
    hand.grip = getPose(v["grip"], sub(field, "grip"), hand.grip);
    if (!v.contains("aim")) hand.aim = hand.grip;
  }
  if (v.contains("aim")) hand.aim = getPose(v["aim"], sub(field, "aim"), hand.aim);
  // select and trigger stand for each other when only one is given (README: profiles).
  if (v.contains("select")) hand.select = getBool(v["select"], sub(field, "select"));
  if (v.contains("trigger")) {
    hand.trigger = getNumber(v["trigger"], sub(field, "trigger"));
    if (hand.trigger < 0 || hand.trigger > 1) fail(sub(field, "trigger"), "expected a value in [0, 1]");
    if (!v.contains("select")) hand.select = hand.trigger >= 0.5;
  } else if (v.contains("select")) {
    hand.trigger = hand.select ? 1.0 : 0.0;
  }
  if (v.contains("squeeze")) {
    hand.squeeze = getNumber(v["squeeze"], sub(field, "squeeze"));
    if (hand.squeeze < 0 || hand.squeeze > 1) fail(sub(field, "squeeze"), "expected a value in [0, 1]");
  }
  auto stick = [&](const char* key, std::array<double, 2>& out) {
    const auto n = getNumbers(v[key], sub(field, key), 2);
    for (int i = 0; i < 2; ++i) {
      if (n[size_t(i)] < -1 || n[size_t(i)] > 1) fail(sub(field, key), "components must lie in [-1, 1]");
      out[size_t(i)] = n[size_t(i)];
    }
  };
  // thumbstick and trackpad likewise (a Vive has a trackpad where a Touch has a stick).
  if (v.contains("thumbstick")) {
    stick("thumbstick", hand.thumbstick);
    if (!v.contains("trackpad")) hand.trackpad = hand.thumbstick;
  }
  if (v.contains("trackpad")) {
    stick("trackpad", hand.trackpad);
    if (!v.contains("thumbstick")) hand.thumbstick = hand.trackpad;
  }
  if (v.contains("thumbstick_click")) {
    hand.thumbstickClick = getBool(v["thumbstick_click"], sub(field, "thumbstick_click"));
    if (!v.contains("trackpad_click")) hand.trackpadClick = hand.thumbstickClick;
  }
  if (v.contains("trackpad_click")) {
    hand.trackpadClick = getBool(v["trackpad_click"], sub(field, "trackpad_click"));
    if (!v.contains("thumbstick_click")) hand.thumbstickClick = hand.trackpadClick;
  }
  if (v.contains("thumbstick_touch"))
    hand.thumbstickTouch = getBool(v["thumbstick_touch"], sub(field, "thumbstick_touch"));
  if (v.contains("trackpad_touch")) hand.trackpadTouch = getBool(v["trackpad_touch"], sub(field, "trackpad_touch"));
  if (v.contains("menu")) hand.menu = getBool(v["menu"], sub(field, "menu"));
  if (v.contains("system")) hand.system = getBool(v["system"], sub(field, "system"));
  if (v.contains("a")) hand.a = getBool(v["a"], sub(field, "a"));
  if (v.contains("b")) hand.b = getBool(v["b"], sub(field, "b"));
  if (v.contains("x")) hand.x = getBool(v["x"], sub(field, "x"));
  if (v.contains("y")) hand.y = getBool(v["y"], sub(field, "y"));
  if (v.contains("thumbrest")) hand.thumbrest = getBool(v["thumbrest"], sub(field, "thumbrest"));
}

void parseScript(const json& root, Script& s) {
  checkKeys(root, "",
            {"headset", "headset_available_after_attempts", "depth_layer_extension", "view", "stage", "stage_bounds",
             "local_in_stage", "interaction_profile", "frame_period_ms", "throttle", "keyframes", "events"});
  bool headset = true;
  if (root.contains("headset")) headset = getBool(root["headset"], "headset");
  if (root.contains("headset_available_after_attempts")) {
    s.unavailableAttempts = getCount(root["headset_available_after_attempts"], "headset_available_after_attempts");
  } else if (!headset) {
    s.unavailableAttempts = std::numeric_limits<uint64_t>::max();
  }
  if (root.contains("depth_layer_extension"))
    s.depthLayerExtension = getBool(root["depth_layer_extension"], "depth_layer_extension");
  if (root.contains("view")) {
    const json& v = root["view"];
    checkKeys(v, "view", {"size", "max_size", "fov_deg", "ipd"});
    auto size = [&](const char* key, uint32_t& w, uint32_t& h) {
      const auto n = getNumbers(v[key], sub("view", key), 2);
      for (double d : n) {
        if (d < 1 || d > 16384 || d != std::floor(d))
          fail(sub("view", key), "expected two whole numbers in [1, 16384]");
      }
      w = uint32_t(n[0]);
      h = uint32_t(n[1]);
    };
    if (v.contains("size")) size("size", s.viewWidth, s.viewHeight);
    s.maxViewWidth = std::max(s.maxViewWidth, s.viewWidth);
    s.maxViewHeight = std::max(s.maxViewHeight, s.viewHeight);
    if (v.contains("max_size")) {
      size("max_size", s.maxViewWidth, s.maxViewHeight);
      if (s.maxViewWidth < s.viewWidth || s.maxViewHeight < s.viewHeight)
        fail("view.max_size", "smaller than view.size");
    }
    if (v.contains("fov_deg")) {
      const json& f = v["fov_deg"];
      if (f.is_array()) {
        if (f.size() != 2) fail("view.fov_deg", "expected one fov object or an array of two (left eye, right eye)");
        s.fov[0] = getFov(f[0], "view.fov_deg[0]");
        s.fov[1] = getFov(f[1], "view.fov_deg[1]");
      } else {
        s.fov[0] = getFov(f, "view.fov_deg");
        s.fov[1] = mirrored(s.fov[0]);
      }
    }
    if (v.contains("ipd")) {
      s.ipd = getNumber(v["ipd"], "view.ipd");
      if (s.ipd < 0 || s.ipd > 1) fail("view.ipd", "expected metres in [0, 1]");
    }
  }
  if (root.contains("stage")) s.stage = getBool(root["stage"], "stage");
  if (root.contains("stage_bounds")) {
    const auto n = getNumbers(root["stage_bounds"], "stage_bounds", 2);
    if (n[0] <= 0 || n[1] <= 0) fail("stage_bounds", "expected a positive width and depth in metres");
    s.stageWidth = n[0];
    s.stageDepth = n[1];
  }
  if (root.contains("local_in_stage")) s.localInStage = getPose(root["local_in_stage"], "local_in_stage", Pose{});
  if (root.contains("interaction_profile")) {
    const json& p = root["interaction_profile"];
    if (p.is_null()) {
      s.interactionProfile.clear();
    } else {
      if (!p.is_string()) fail("interaction_profile", "expected a string or null");
      s.interactionProfile = p.get<std::string>();
      if (!isKnownInteractionProfile(s.interactionProfile)) {
        fail("interaction_profile", "'" + s.interactionProfile + "' is not an OpenXR 1.0 interaction profile");
      }
    }
  }
  if (root.contains("frame_period_ms")) {
    s.framePeriodMs = getNumber(root["frame_period_ms"], "frame_period_ms");
    if (s.framePeriodMs <= 0 || s.framePeriodMs > 10000) fail("frame_period_ms", "expected milliseconds in (0, 10000]");
  }
  if (root.contains("throttle")) s.throttle = getBool(root["throttle"], "throttle");

  // Keyframes: each resolved fully by carrying the previous one forward.
  Keyframe current = s.keyframes.front();
  if (root.contains("keyframes")) {
    const json& list = root["keyframes"];
    if (!list.is_array()) fail("keyframes", "expected an array");
    if (!list.empty()) s.keyframes.clear();
    double lastFrame = -1;
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string field = "keyframes[" + std::to_string(i) + "]";
      const json& k = list[i];
      checkKeys(k, field, {"frame", "head", "left", "right"});
      if (!k.contains("frame")) fail(sub(field, "frame"), "missing");
      current.frame = double(getCount(k["frame"], sub(field, "frame")));
      if (current.frame <= lastFrame) fail(sub(field, "frame"), "keyframes must be in increasing frame order");
      lastFrame = current.frame;
      if (k.contains("head")) current.head = getPose(k["head"], sub(field, "head"), current.head);
      if (k.contains("left")) parseHand(k["left"], sub(field, "left"), current.hands[0]);
      if (k.contains("right")) parseHand(k["right"], sub(field, "right"), current.hands[1]);
      s.keyframes.push_back(current);
    }
  }
  if (root.contains("events")) {
    const json& list = root["events"];
    if (!list.is_array()) fail("events", "expected an array");
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string field = "events[" + std::to_string(i) + "]";
      const json& e = list[i];
      checkKeys(e, field,
                {"frame", "state", "request_exit", "instance_loss", "runtime_failure", "lost_after_frames",
                 "headset_lost", "ready_after_polls"});
      if (!e.contains("frame")) fail(sub(field, "frame"), "missing");
      ScriptEvent event;
      event.frame = getCount(e["frame"], sub(field, "frame"));
      int kinds = 0;
      if (e.contains("state")) {
        ++kinds;
        if (!e["state"].is_string())
          fail(sub(field, "state"), "expected \"visible\", \"focused\", \"stopping\" or \"loss_pending\"");
        const std::string state = e["state"].get<std::string>();
        if (state == "visible") {
          event.kind = ScriptEventKind::Visible;
        } else if (state == "focused") {
          event.kind = ScriptEventKind::Focused;
        } else if (state == "stopping") {
          event.kind = ScriptEventKind::Stopping;
        } else if (state == "loss_pending") {
          event.kind = ScriptEventKind::LossPending;
        } else {
          fail(sub(field, "state"),
               "'" + state + "' is not one of \"visible\", \"focused\", \"stopping\", \"loss_pending\"");
        }
      }
      if (e.contains("request_exit")) {
        ++kinds;
        if (!getBool(e["request_exit"], sub(field, "request_exit")))
          fail(sub(field, "request_exit"), "only true is meaningful");
        event.kind = ScriptEventKind::RequestExit;
      }
      if (e.contains("instance_loss")) {
        ++kinds;
        if (!getBool(e["instance_loss"], sub(field, "instance_loss")))
          fail(sub(field, "instance_loss"), "only true is meaningful");
        event.kind = ScriptEventKind::InstanceLoss;
      }
      if (e.contains("runtime_failure")) {
        ++kinds;
        if (!getBool(e["runtime_failure"], sub(field, "runtime_failure")))
          fail(sub(field, "runtime_failure"), "only true is meaningful");
        event.kind = ScriptEventKind::RuntimeFailure;
      }
      if (kinds != 1)
        fail(field, "needs exactly one of \"state\", \"request_exit\", \"instance_loss\", \"runtime_failure\"");
      if (e.contains("lost_after_frames") || e.contains("headset_lost")) {
        if (event.kind != ScriptEventKind::LossPending)
          fail(field, "lost_after_frames and headset_lost go with \"state\": \"loss_pending\"");
        if (e.contains("lost_after_frames")) {
          event.lostAfterFrames = getCount(e["lost_after_frames"], sub(field, "lost_after_frames"));
          if (event.lostAfterFrames < 1) fail(sub(field, "lost_after_frames"), "expected 1 or more");
        }
        if (e.contains("headset_lost")) event.headsetLost = getBool(e["headset_lost"], sub(field, "headset_lost"));
      }
      if (e.contains("ready_after_polls")) {
        if (event.kind != ScriptEventKind::Stopping) fail(field, "ready_after_polls goes with \"state\": \"stopping\"");
        event.readyAfterPolls = int64_t(getCount(e["ready_after_polls"], sub(field, "ready_after_polls")));
      }
      s.events.push_back(event);
    }
  }
}

// Index of the last keyframe at or before `frame` (0 when before the first).
size_t keyframeAtOrBefore(const std::vector<Keyframe>& keys, double frame) {
  size_t i = 0;
  while (i + 1 < keys.size() && keys[i + 1].frame <= frame) ++i;
  return i;
}

// Interpolation weight between keyframe i and i + 1 (0 at or past the ends).
double weight(const std::vector<Keyframe>& keys, size_t i, double frame) {
  if (i + 1 >= keys.size() || frame <= keys[i].frame) return 0;
  return std::clamp((frame - keys[i].frame) / (keys[i + 1].frame - keys[i].frame), 0.0, 1.0);
}

}  // namespace

Script defaultScript() {
  Script s;
  s.fov[0] = {-45 * kDegToRad, 40 * kDegToRad, 42 * kDegToRad, -44 * kDegToRad};
  s.fov[1] = mirrored(s.fov[0]);
  Keyframe k;
  k.head.position = {0, 1.6, 0};
  k.hands[0].grip.position = {-0.2, 1.3, -0.3};
  k.hands[0].aim = k.hands[0].grip;
  k.hands[1].grip.position = {0.2, 1.3, -0.3};
  k.hands[1].aim = k.hands[1].grip;
  s.keyframes.push_back(k);
  return s;
}

bool loadScript(const std::string& path, Script& script, std::string& error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = "VVRT test runtime: cannot read the script " + path + " (VVRT_XR_SCRIPT)";
    return false;
  }
  std::stringstream text;
  text << in.rdbuf();
  const std::string source = text.str();
  json root;
  try {
    root = json::parse(source, nullptr, true, /*ignore_comments=*/true);
  } catch (const json::parse_error& e) {
    // Turn the byte offset into a line and column for the message.
    size_t line = 1, column = 1;
    for (size_t i = 0; i + 1 < e.byte && i < source.size(); ++i) {
      if (source[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    error = "VVRT test runtime: script " + path + ": line " + std::to_string(line) + ", column " +
            std::to_string(column) + ": not valid JSON (" + e.what() + ")";
    return false;
  }
  Script s = defaultScript();
  s.path = path;
  try {
    parseScript(root, s);
  } catch (const ScriptError& e) {
    error = "VVRT test runtime: script " + path + ": " + e.what();
    return false;
  } catch (const json::exception& e) {
    error = "VVRT test runtime: script " + path + ": " + e.what();
    return false;
  }
  script = std::move(s);
  return true;
}

bool loadScriptFromEnvironment(Script& script, std::string& error) {
  const char* path = std::getenv("VVRT_XR_SCRIPT");
  if (!path || !*path) {
    script = defaultScript();
    return true;
  }
  return loadScript(path, script, error);
}

Pose Script::headAt(double frame) const {
  const size_t i = keyframeAtOrBefore(keyframes, frame);
  const double t = weight(keyframes, i, frame);
  if (t <= 0) return keyframes[i].head;
  return interpolate(keyframes[i].head, keyframes[i + 1].head, t);
}

HandState Script::handAt(int hand, double frame) const {
  const size_t i = keyframeAtOrBefore(keyframes, frame);
  const double t = weight(keyframes, i, frame);
  HandState h = keyframes[i].hands[hand];
  if (t > 0) {
    const HandState& next = keyframes[i + 1].hands[hand];
    h.grip = interpolate(h.grip, next.grip, t);
    h.aim = interpolate(h.aim, next.aim, t);
  }
  return h;
}

}  // namespace vvrt::xrrt
