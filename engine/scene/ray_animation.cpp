// Ray growth as a function of time: lengths are prefix-summed once, so grownLength is O(1).
#include "vvrt/engine/scene/ray_animation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace vvrt::engine {

void RayAnimation::setRayLengths(std::vector<float> lengths) {
  lengths_ = std::move(lengths);
  starts_.assign(lengths_.size(), 0.0);
  double sum = 0.0, longest = 0.0;
  for (std::size_t i = 0; i < lengths_.size(); ++i) {
    lengths_[i] = std::isfinite(lengths_[i]) ? std::max(lengths_[i], 0.0f) : 0.0f;
    starts_[i] = sum;  // in length units; divided by the speed when read
    sum += double(lengths_[i]);
    longest = std::max(longest, double(lengths_[i]));
  }
  totalLength_ = sum;
  maxLength_ = longest;
}

void RayAnimation::advance(double dt) {
  if (dt > 0.0 && std::isfinite(dt)) time_ += dt;
}

double RayAnimation::duration() const {
  const double length = settings_.mode == RayAnimationMode::Sequential ? totalLength_ : maxLength_;
  if (length <= 0.0) return 0.0;
  if (settings_.speed <= 0.0f) return std::numeric_limits<double>::infinity();
  return length / double(settings_.speed);
}

double RayAnimation::localTime() const {
  const double d = duration();
  if (!settings_.loop || !std::isfinite(d)) return time_;
  const double period = d + std::max(0.0, double(settings_.loopPause));
  if (period <= 0.0) return time_;
  return std::fmod(time_, period);
}

bool RayAnimation::finished() const {
  if (!settings_.enabled) return true;
  if (settings_.loop) return false;
  return time_ >= duration();
}

float RayAnimation::grownLength(std::size_t ray) const {
  constexpr float kWhole = std::numeric_limits<float>::infinity();
  if (!settings_.enabled || finished() || ray >= lengths_.size()) return kWhole;
  const double t = localTime();
  if (t >= duration()) return kWhole;  // the loop's pause: the whole picture
  const double front = t * double(std::max(settings_.speed, 0.0f));
  const double start = settings_.mode == RayAnimationMode::Sequential ? startOf(ray) : 0.0;
  return float(std::clamp(front - start, 0.0, double(lengths_[ray])));
}

int RayAnimation::growingRay() const {
  if (!settings_.enabled || settings_.mode != RayAnimationMode::Sequential || finished()) return -1;
  const double front = localTime() * double(std::max(settings_.speed, 0.0f));
  for (std::size_t i = 0; i < lengths_.size(); ++i) {
    if (lengths_[i] > 0.0f && front >= startOf(i) && front < startOf(i) + double(lengths_[i])) return int(i);
  }
  return -1;
}

}  // namespace vvrt::engine
