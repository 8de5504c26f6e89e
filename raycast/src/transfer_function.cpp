// Transfer-function points, their table (RENDERING.md §5) and their JSON form.
#include "vvrt/raycast/transfer_function.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <nlohmann/json.hpp>

#include "json_input.h"
#include "vvrt/raycast/error.h"

namespace vvrt {

namespace {
bool unitRange(float v) { return std::isfinite(v) && v >= 0.0f && v <= 1.0f; }
}  // namespace

TransferFunction::TransferFunction(std::vector<ControlPoint> points) : points_(std::move(points)) {
  if (points_.empty()) throw SceneError("transfer function: needs at least one control point");
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const auto& p = points_[i];
    bool ok = unitRange(p.density);
    for (int c = 0; c < 4; ++c) ok = ok && unitRange(p.rgba[c]);
    if (!ok) {
      throw SceneError("transfer function: point " + std::to_string(i) +
                       " has a value outside [0,1] (density, r, g, b and a must each be in [0,1])");
    }
  }
  // Stable: points with equal density keep their order, which decides the step (§5).
  std::stable_sort(points_.begin(), points_.end(),
                   [](const ControlPoint& a, const ControlPoint& b) { return a.density < b.density; });
}

glm::vec4 TransferFunction::evaluate(float d) const {
  if (points_.empty()) return glm::vec4(0.0f);
  if (d < points_.front().density) return points_.front().rgba;
  if (d >= points_.back().density) return points_.back().rgba;
  // The last point with density ≤ d: at a step the later point holds (right-continuous).
  std::size_t i = 0;
  while (i + 1 < points_.size() && points_[i + 1].density <= d) ++i;
  const ControlPoint& a = points_[i];
  const ControlPoint& b = points_[i + 1];  // exists: d < back().density
  const float w = (d - a.density) / (b.density - a.density);
  return glm::mix(a.rgba, b.rgba, w);
}

TransferFunction::Table TransferFunction::table() const {
  Table t;
  for (int j = 0; j < kTableSize; ++j) t[std::size_t(j)] = evaluate(float(j) / float(kTableSize - 1));
  return t;
}

TransferFunction TransferFunction::fromJson(const std::string& jsonText, const std::string& where) {
  const nlohmann::json j = json_input::parse(jsonText, where);
  if (!j.is_object()) throw SceneError(where + ": expected an object {\"points\": [[d, r, g, b, a], ...]}");
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it.key() != "points") throw SceneError(where + ": unknown field '" + it.key() + "' (expected 'points')");
  }
  if (!j.contains("points")) throw SceneError(where + ": missing field 'points'");
  const auto& pts = j.at("points");
  if (!pts.is_array()) throw SceneError(where + ": field 'points' must be an array of [d, r, g, b, a]");
  std::vector<ControlPoint> points;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto& p = pts[i];
    const std::string field = "points[" + std::to_string(i) + "]";
    if (!p.is_array() || p.size() != 5) throw SceneError(where + ": field '" + field + "' must be [d, r, g, b, a]");
    ControlPoint cp;
    float v[5];
    for (std::size_t c = 0; c < 5; ++c) {
      if (!p[c].is_number()) throw SceneError(where + ": field '" + field + "' must hold 5 numbers");
      v[c] = p[c].get<float>();
      if (!unitRange(v[c])) {
        throw SceneError(where + ": field '" + field + "' has a value outside [0,1]");
      }
    }
    cp.density = v[0];
    cp.rgba = glm::vec4(v[1], v[2], v[3], v[4]);
    points.push_back(cp);
  }
  if (points.empty()) throw SceneError(where + ": field 'points' is empty");
  return TransferFunction(std::move(points));
}

TransferFunction TransferFunction::fromFile(const std::string& path) {
  return fromJson(json_input::readFile(path, "transfer-function file"), path);
}

std::string TransferFunction::toJson() const {
  nlohmann::json pts = nlohmann::json::array();
  for (const auto& p : points_) pts.push_back({p.density, p.rgba.x, p.rgba.y, p.rgba.z, p.rgba.w});
  return nlohmann::json{{"points", pts}}.dump();
}

namespace {
using P = ControlPoint;
const std::map<std::string, std::vector<ControlPoint>>& presets() {
  static const std::map<std::string, std::vector<ControlPoint>> table = {
      // The original VVRT's presets (../shared/VVRT.md).
      {"bucky",
       {P{0.2f, {0, 0, 0, 0}}, P{0.4f, {0, 0, 0, 0.3f}}, P{0.7f, {0.5f, 0.5f, 0.5f, 0.3f}}, P{0.9f, {1, 1, 1, 0.3f}},
        P{1.0f, {1, 1, 1, 0.3f}}}},
      {"engine", {P{0.0f, {0, 0, 0, 0}}, P{0.2f, {0, 0, 0, 0}}, P{0.556f, {1, 0, 0, 0.3f}}, P{1.0f, {0, 0, 1, 0.7f}}}},
      {"hazelnut",
       {P{0.06f, {0, 0, 0, 0}}, P{0.07f, {0, 1, 0, 0.3f}}, P{0.32f, {0, 1, 0, 0.3f}}, P{0.33f, {0, 0, 1, 0.3f}},
        P{0.42f, {1, 0.55f, 0, 0.3f}}}},
      {"grey", {P{0.0f, {0, 0, 0, 0}}, P{1.0f, {1, 1, 1, 1}}}},
      // MNI T1: skin faint, grey/white matter warm.
      {"mri",
       {P{0.0f, {0, 0, 0, 0}}, P{0.15f, {0, 0, 0, 0}}, P{0.3f, {0.9f, 0.6f, 0.45f, 0.02f}},
        P{0.5f, {1.0f, 0.85f, 0.7f, 0.08f}}, P{0.8f, {1, 1, 0.95f, 0.3f}}, P{1.0f, {1, 1, 1, 0.5f}}}},
      {"ml",
       {P{0.0f, {0, 0, 0, 0}}, P{0.45f, {0.1f, 0.2f, 0.9f, 0.0f}}, P{0.6f, {0.2f, 0.7f, 1.0f, 0.15f}},
        P{0.8f, {1.0f, 0.9f, 0.3f, 0.4f}}, P{1.0f, {1, 0.3f, 0.1f, 0.6f}}}},
      {"phantom",
       {P{0.0f, {0, 0, 0, 0}}, P{0.05f, {0, 0, 0, 0}}, P{0.15f, {0.3f, 0.5f, 0.9f, 0.01f}},
        P{0.3f, {0.9f, 0.8f, 0.6f, 0.05f}}, P{1.0f, {1, 1, 1, 0.6f}}}},
      {"sphere", {P{0.0f, {0, 0, 0, 0}}, P{0.5f, {1.0f, 0.6f, 0.2f, 0.3f}}, P{1.0f, {1.0f, 0.9f, 0.6f, 0.5f}}}},
  };
  return table;
}
}  // namespace

TransferFunction TransferFunction::preset(const std::string& name) {
  const auto& table = presets();
  auto it = table.find(name);
  if (it == table.end()) {
    std::string known;
    for (const auto& kv : table) known += (known.empty() ? "" : ", ") + kv.first;
    throw SceneError("unknown transfer-function preset '" + name + "' (known: " + known + ")");
  }
  return TransferFunction(it->second);
}

std::vector<std::string> TransferFunction::presetNames() {
  std::vector<std::string> names;
  for (const auto& kv : presets()) names.push_back(kv.first);
  return names;
}

}  // namespace vvrt
