// Pose arithmetic for the test runtime: rigid transforms as (orientation quaternion, position),
// composed the OpenXR way (a pose of A in B maps A's coordinates into B's). Plain structs of
// float so that they convert to and from XrPosef without glm; no GL, no OpenXR calls.
#pragma once

#include <cmath>

#include <openxr/openxr.h>

namespace vvrt::xrrt {

struct Vec3 {
  double x = 0, y = 0, z = 0;
};
struct Quat {
  double x = 0, y = 0, z = 0, w = 1;
};
struct Pose {
  Quat orientation;
  Vec3 position;
};

inline Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3 operator*(Vec3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
inline double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 cross(Vec3 a, Vec3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }

inline Quat operator*(Quat a, Quat b) {
  return {a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y, a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
          a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w, a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z};
}
inline Quat conjugate(Quat q) { return {-q.x, -q.y, -q.z, q.w}; }
inline double norm(Quat q) { return std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w); }
inline Quat normalized(Quat q) {
  const double n = norm(q);
  return {q.x / n, q.y / n, q.z / n, q.w / n};
}
// v' = q v q*, expanded (t = 2 q.xyz x v; v' = v + w t + q.xyz x t).
inline Vec3 rotate(Quat q, Vec3 v) {
  const Vec3 u{q.x, q.y, q.z};
  const Vec3 t = cross(u, v) * 2.0;
  return v + t * q.w + cross(u, t);
}

// a * b: first b, then a (b expressed in a's frame).
inline Pose compose(const Pose& a, const Pose& b) {
  return {normalized(a.orientation * b.orientation), a.position + rotate(a.orientation, b.position)};
}
inline Pose inverse(const Pose& p) {
  const Quat qi = conjugate(p.orientation);
  return {qi, rotate(qi, p.position) * -1.0};
}

inline Vec3 lerp(Vec3 a, Vec3 b, double t) { return a + (b - a) * t; }
// Shortest-arc slerp; falls back to normalized lerp for nearly equal rotations.
inline Quat slerp(Quat a, Quat b, double t) {
  double d = a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w;
  if (d < 0) {
    b = {-b.x, -b.y, -b.z, -b.w};
    d = -d;
  }
  if (d > 0.9995) {
    return normalized({a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t, a.z + (b.z - a.z) * t, a.w + (b.w - a.w) * t});
  }
  const double theta = std::acos(d);
  const double s = std::sin(theta);
  const double wa = std::sin((1 - t) * theta) / s;
  const double wb = std::sin(t * theta) / s;
  return {a.x * wa + b.x * wb, a.y * wa + b.y * wb, a.z * wa + b.z * wb, a.w * wa + b.w * wb};
}
inline Pose interpolate(const Pose& a, const Pose& b, double t) {
  return {slerp(a.orientation, b.orientation, t), lerp(a.position, b.position, t)};
}

// Angular velocity (rad/s, in the base frame) that turns a into b within dt seconds.
inline Vec3 angularVelocity(Quat a, Quat b, double dt) {
  Quat d = b * conjugate(a);
  if (d.w < 0) d = {-d.x, -d.y, -d.z, -d.w};
  const double s = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
  if (s < 1e-12) return {};
  const double angle = 2.0 * std::atan2(s, d.w);
  return Vec3{d.x / s, d.y / s, d.z / s} * (angle / dt);
}

inline XrPosef toXr(const Pose& p) {
  XrPosef r{};
  r.orientation = {float(p.orientation.x), float(p.orientation.y), float(p.orientation.z), float(p.orientation.w)};
  r.position = {float(p.position.x), float(p.position.y), float(p.position.z)};
  return r;
}
inline Pose fromXr(const XrPosef& p) {
  return {{p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w},
          {p.position.x, p.position.y, p.position.z}};
}
inline XrVector3f toXr(Vec3 v) { return {float(v.x), float(v.y), float(v.z)}; }

}  // namespace vvrt::xrrt
