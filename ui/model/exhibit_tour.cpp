// The attract mode's tour (exhibit_tour.h).
#include "vvrt/ui/model/exhibit_tour.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/gtc/matrix_transform.hpp>

namespace vvrt::ui {

ExhibitTour::ExhibitTour(std::vector<const ExhibitDataset*> datasets) : datasets_(std::move(datasets)) {
  for (const ExhibitDataset* d : datasets_)
    for (const TourStep& s : d->tour) loop_ += s.seconds;
}

TourPosition ExhibitTour::at(double seconds) const {
  TourPosition p;
  if (datasets_.empty() || !(loop_ > 0)) return p;
  double t = std::fmod(std::max(0.0, seconds), loop_);
  for (std::size_t d = 0; d < datasets_.size(); ++d) {
    double turn = 0, rise = 0;
    const std::vector<TourStep>& tour = datasets_[d]->tour;
    for (std::size_t s = 0; s < tour.size(); ++s) {
      if (t < tour[s].seconds || (d + 1 == datasets_.size() && s + 1 == tour.size())) {
        p.dataset = d;
        p.step = s;
        p.stepSeconds = std::min(t, tour[s].seconds);
        p.progress = std::clamp(p.stepSeconds / tour[s].seconds, 0.0, 1.0);
        // Eased, so the camera starts and ends each shot at rest.
        const double eased = 0.5 - 0.5 * std::cos(p.progress * 3.14159265358979323846);
        p.turnDegrees = turn + eased * double(tour[s].orbitDegrees);
        p.riseDegrees = rise + eased * double(tour[s].elevationDegrees);
        return p;
      }
      t -= tour[s].seconds;
      turn += double(tour[s].orbitDegrees);
      rise += double(tour[s].elevationDegrees);
    }
  }
  return p;
}

Camera touredCamera(const Camera& start, double turnDegrees, double riseDegrees) {
  Camera c = start;
  const glm::vec3 up = glm::length(start.up) > 0 ? glm::normalize(start.up) : glm::vec3(0, 1, 0);
  glm::vec3 offset = start.eye - start.target;
  // The rise first (about the horizontal axis across the view), held within 80° of the up axis.
  const float distance = glm::length(offset);
  if (distance <= 0) return c;
  const float elevation = std::asin(std::clamp(glm::dot(offset / distance, up), -1.0f, 1.0f));
  const float limit = glm::radians(80.0f);
  const float target = std::clamp(elevation + glm::radians(float(riseDegrees)), -limit, limit);
  const glm::vec3 across = glm::cross(up, offset);
  if (glm::length(across) > 1e-6f) {
    const glm::mat4 r = glm::rotate(glm::mat4(1.0f), -(target - elevation), glm::normalize(across));
    offset = glm::vec3(r * glm::vec4(offset, 0.0f));
  }
  const glm::mat4 turn = glm::rotate(glm::mat4(1.0f), glm::radians(float(turnDegrees)), up);
  c.eye = start.target + glm::vec3(turn * glm::vec4(offset, 0.0f));
  return c;
}

Camera limitVisitorCamera(const Camera& c, const Camera& start, const VisitorOrbitLimits& limits) {
  const float startDistance = glm::length(start.eye - start.target);
  if (!(startDistance > 0)) return c;
  Camera out = c;
  bool changed = false;
  const glm::vec3 up = glm::length(start.up) > 0 ? glm::normalize(start.up) : glm::vec3(0, 1, 0);
  // The target: within panRadius of the start's.
  const glm::vec3 moved = c.target - start.target;
  const float pan = glm::length(moved), maxPan = limits.panRadius * startDistance;
  if (pan > maxPan) {
    out.target = start.target + moved * (maxPan / pan);
    changed = true;
  }
  // The eye: the same direction from the (limited) target, at an allowed distance and elevation.
  glm::vec3 offset = c.eye - c.target;
  float distance = glm::length(offset);
  if (!(distance > 0)) {
    offset = start.eye - start.target;
    distance = startDistance;
    changed = true;
  }
  glm::vec3 dir = offset / distance;
  const float maxElevation = glm::radians(limits.maxElevationDegrees);
  const float elevation = std::asin(std::clamp(glm::dot(dir, up), -1.0f, 1.0f));
  if (std::fabs(elevation) > maxElevation) {
    glm::vec3 flat = dir - glm::dot(dir, up) * up;
    if (glm::length(flat) < 1e-6f) flat = start.eye - start.target - glm::dot(start.eye - start.target, up) * up;
    flat = glm::length(flat) > 1e-6f ? glm::normalize(flat) : glm::vec3(0, 0, 1);
    const float e = std::copysign(maxElevation, elevation);
    dir = std::cos(e) * flat + std::sin(e) * up;
    changed = true;
  }
  const float held = std::clamp(distance, limits.nearest * startDistance, limits.farthest * startDistance);
  changed = changed || held != distance;
  if (changed) out.eye = out.target + dir * held;
  return out;
}

float pointOfInterestCloseness(const glm::vec3& target, const std::vector<PointOfInterest>& points,
                               std::size_t* which) {
  float best = 0.0f;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const float r = std::max(1e-6f, points[i].radius);
    // 1 within half the radius, 0 at the radius and beyond, smooth between.
    const float x = std::clamp((r - glm::length(target - points[i].at)) / (0.5f * r), 0.0f, 1.0f);
    const float w = x * x * (3.0f - 2.0f * x);
    if (w > best) {
      best = w;
      if (which) *which = i;
    }
  }
  return best;
}

VisitorOrbitLimits limitsNear(const glm::vec3& target, const std::vector<PointOfInterest>& points,
                              const VisitorOrbitLimits& base) {
  std::size_t i = 0;
  const float w = pointOfInterestCloseness(target, points, &i);
  if (w <= 0.0f) return base;
  VisitorOrbitLimits l = base;
  const PointOfInterest& p = points[i];
  // Only ever looser: a point cannot make the view stricter than the base.
  l.nearest = base.nearest + w * (std::min(p.nearest, base.nearest) - base.nearest);
  l.maxElevationDegrees = base.maxElevationDegrees +
                          w * (std::max(p.maxElevationDegrees, base.maxElevationDegrees) - base.maxElevationDegrees);
  return l;
}

Camera limitVisitorCamera(const Camera& c, const Camera& start, const std::vector<PointOfInterest>& points,
                          const VisitorOrbitLimits& base) {
  if (points.empty()) return limitVisitorCamera(c, start, base);
  const float startDistance = glm::length(start.eye - start.target);
  if (!(startDistance > 0)) return c;
  // The target: where it is when that is within the pan radius or a point's radius, else the
  // nearest place that is.
  Camera moved = c;
  const glm::vec3 fromStart = c.target - start.target;
  const float maxPan = base.panRadius * startDistance;
  bool inside = glm::length(fromStart) <= maxPan;
  for (const PointOfInterest& p : points) inside = inside || glm::length(c.target - p.at) <= p.radius;
  if (!inside) {
    glm::vec3 best = start.target + fromStart * (maxPan / glm::length(fromStart));
    for (const PointOfInterest& p : points) {
      const glm::vec3 d = c.target - p.at;
      const glm::vec3 onBall = p.at + d * (p.radius / glm::length(d));
      if (glm::length(onBall - c.target) < glm::length(best - c.target)) best = onBall;
    }
    moved.eye += best - c.target;  // the whole view moves: the eye keeps its offset
    moved.target = best;
  }
  // The distance and the angle: the limits at that target, the pan already settled.
  VisitorOrbitLimits limits = limitsNear(moved.target, points, base);
  limits.panRadius = std::numeric_limits<float>::max();
  return limitVisitorCamera(moved, start, limits);
}

}  // namespace vvrt::ui
