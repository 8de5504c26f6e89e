// What the tutorial's step checks (tutorial_levels.cpp) and the scenarios' checks
// (scenarios.cpp) share: numbers as their messages print them, and when two volume sources name
// the same volume.
#pragma once

#include <cstdio>
#include <string>

#include "vvrt/raycast/scene.h"

namespace vvrt::ui {

inline std::string formatNumber(double v, int decimals = 2) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

inline bool sameVolume(const VolumeSource& a, const VolumeSource& b) {
  return a.source == b.source && a.builtinDims == b.builtinDims;
}

}  // namespace vvrt::ui
