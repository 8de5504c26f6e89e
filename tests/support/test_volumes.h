// Shared helpers for the tracer tests: small volumes built in the test (no files, no builtins),
// transfer functions with known values, the world geometry of RENDERING.md §1 recomputed in
// double, and a scratch folder per test. Header-only; owns no test.
#pragma once

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>

#include <glm/glm.hpp>

#include "vvrt/raycast/render_settings.h"
#include "vvrt/raycast/transfer_function.h"
#include "vvrt/raycast/volume.h"

namespace vvrt::test {

// A float32 volume whose density is field(x, y, z) at each voxel (indices), value range [0,1].
template <class Field>
Volume fieldVolume(glm::ivec3 dims, Field field, glm::vec3 spacing = glm::vec3(1.0f)) {
  Volume v(dims, DType::Float32, spacing);
  v.setValueRange(0.0f, 1.0f);
  float* data = v.as<float>();
  for (int z = 0; z < dims.z; ++z)
    for (int y = 0; y < dims.y; ++y)
      for (int x = 0; x < dims.x; ++x) data[v.index(x, y, z)] = float(std::clamp(double(field(x, y, z)), 0.0, 1.0));
  return v;
}

inline Volume constantVolume(glm::ivec3 dims, float density, glm::vec3 spacing = glm::vec3(1.0f)) {
  return fieldVolume(
      dims, [density](int, int, int) { return density; }, spacing);
}

// Deterministic uint8 noise (a 32-bit LCG), full 0..255 range.
inline Volume noiseVolume(glm::ivec3 dims, std::uint32_t seed = 12345u, glm::vec3 spacing = glm::vec3(1.0f)) {
  Volume v(dims, DType::UInt8, spacing);
  std::uint8_t* data = v.as<std::uint8_t>();
  std::uint32_t state = seed;
  for (std::size_t i = 0; i < v.voxelCount(); ++i) {
    state = state * 1664525u + 1013904223u;
    data[i] = static_cast<std::uint8_t>(state >> 24);
  }
  return v;
}

// One control point: the same (rgb, a) at every density.
inline TransferFunction constantTF(glm::vec3 rgb, float a) {
  return TransferFunction({ControlPoint{0.5f, glm::vec4(rgb, a)}});
}

// Two points at densities 0 and 1: linear in between.
inline TransferFunction rampTF(glm::vec4 at0, glm::vec4 at1) {
  return TransferFunction({ControlPoint{0.0f, at0}, ControlPoint{1.0f, at1}});
}

// rgb = d, a = 1: the composited colour of Average/Maximum reads the chosen density back.
inline TransferFunction densityReadoutTF() { return rampTF(glm::vec4(0, 0, 0, 1), glm::vec4(1, 1, 1, 1)); }

inline RenderSettings settingsFor(Compositing c, float stepVoxels) {
  RenderSettings s;
  s.compositing = c;
  s.stepVoxels = stepVoxels;
  return s;
}

// RENDERING.md §1 in double: world extent e (largest side 1) and voxel size δ.
inline glm::dvec3 worldExtent(glm::ivec3 dims, glm::dvec3 spacing = glm::dvec3(1.0)) {
  const glm::dvec3 E = glm::dvec3(dims) * spacing;
  return E / std::max(E.x, std::max(E.y, E.z));
}
inline double voxelSize(glm::ivec3 dims, glm::dvec3 spacing = glm::dvec3(1.0)) {
  const glm::dvec3 e = worldExtent(dims, spacing);
  return std::min(e.x / dims.x, std::min(e.y / dims.y, e.z / dims.z));
}
// World position of continuous voxel coordinate g (cell-centred, §2), no model transform.
inline glm::dvec3 worldOfVoxel(glm::dvec3 g, glm::ivec3 dims, glm::dvec3 spacing = glm::dvec3(1.0)) {
  const glm::dvec3 e = worldExtent(dims, spacing);
  return (g + 0.5) / glm::dvec3(dims) * e - e * 0.5;
}

// Independent slab test in double (§3): the chord [t0, t1] of a ray through [lo, hi];
// returns false for a miss. Zero direction components: inside the slab (planes included) or miss.
inline bool chord(glm::dvec3 origin, glm::dvec3 dir, glm::dvec3 lo, glm::dvec3 hi, double& t0, double& t1) {
  double tn = -std::numeric_limits<double>::infinity(), tf = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    if (dir[i] == 0.0) {
      if (origin[i] < lo[i] || origin[i] > hi[i]) return false;
      continue;
    }
    const double a = (lo[i] - origin[i]) / dir[i], b = (hi[i] - origin[i]) / dir[i];
    tn = std::max(tn, std::min(a, b));
    tf = std::min(tf, std::max(a, b));
  }
  t0 = std::max(tn, 0.0);
  t1 = tf;
  return t1 > t0;
}

inline bool finite(glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
inline bool finite(glm::dvec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
inline bool finite(glm::vec4 v) { return finite(glm::vec3(v)) && std::isfinite(v.w); }
inline double maxAbs(glm::dvec3 a, glm::dvec3 b) {
  const glm::dvec3 d = glm::abs(a - b);
  return std::max(d.x, std::max(d.y, d.z));
}

// A fresh, empty scratch folder named after the running test (removed by ScratchDir's destructor).
class ScratchDir {
 public:
  ScratchDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = "vvrt-test-" + std::to_string(::getpid());
    if (info) name += std::string("-") + info->test_suite_name() + "-" + info->name();
    path_ = std::filesystem::temp_directory_path() / name;
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace vvrt::test
