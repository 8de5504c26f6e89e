// The ray animation of the teaching scene (VVRT.md "Animate rays"): each ray grows from the
// virtual camera at `speed` world units per second and its samples appear as the front passes
// them; all rays together, or one pixel after another. Time comes from the caller (advance(dt)),
// so the state is a pure function of the lengths, the settings and the summed dt: tests and
// recorded sessions replay exactly. No GL, no clock.
#pragma once

#include <cstddef>
#include <vector>

namespace vvrt::engine {

enum class RayAnimationMode {
  AllAtOnce,   // every ray starts at t = 0
  Sequential,  // ray k starts when ray k − 1 has reached its end (rows top to bottom)
};

struct RayAnimationSettings {
  bool enabled = true;  // off: every ray is drawn whole
  RayAnimationMode mode = RayAnimationMode::AllAtOnce;
  bool loop = false;          // start over after `loopPause` seconds of the whole picture
  float speed = 2.0f / 3.0f;  // world units per second (VVRT's 2 for its 3-unit box)
  float loopPause = 1.0f;     // seconds the finished picture stays before a loop restarts
};

class RayAnimation {
 public:
  explicit RayAnimation(RayAnimationSettings settings = {}) : settings_(settings) {}

  // The drawn length of each ray from its origin (0: the ray is not drawn, and in Sequential mode
  // takes no time). Keeps the clock: call reset() to start over.
  void setRayLengths(std::vector<float> lengths);
  void setSettings(const RayAnimationSettings& settings) { settings_ = settings; }
  const RayAnimationSettings& settings() const { return settings_; }

  void advance(double dt);  // dt ≥ 0 seconds (negative is ignored)
  void reset() { time_ = 0.0; }
  double time() const { return time_; }

  // Seconds until every ray is whole (0 without rays; +inf when speed ≤ 0 and there is length).
  double duration() const;
  // True when every ray is whole and no loop will restart it (disabled counts as finished).
  bool finished() const;

  // How far ray `ray` has grown from its origin, in world units: in [0, its length], or +inf
  // when the animation is off or finished (so callers need no special case for "all of it").
  float grownLength(std::size_t ray) const;
  // Sequential mode: the ray now growing, −1 when none (not started, finished, or AllAtOnce).
  int growingRay() const;

 private:
  // Time within the current loop.
  double localTime() const;
  double startOf(std::size_t ray) const { return ray < starts_.size() ? starts_[ray] : 0.0; }

  RayAnimationSettings settings_;
  std::vector<float> lengths_;
  std::vector<double> starts_;  // Sequential: where the front is when each ray starts (length units)
  double totalLength_ = 0.0;    // the sum of the lengths (Sequential's run)
  double maxLength_ = 0.0;      // the longest (AllAtOnce's run)
  double time_ = 0.0;
};

}  // namespace vvrt::engine
