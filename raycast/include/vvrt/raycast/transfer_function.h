// The transfer function (RENDERING.md §5): control points (d, r, g, b, a), piecewise linear,
// steps where points share a density (right-continuous), clamped outside; evaluated by both
// paths only through the 1024-entry table built here.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace vvrt {

struct ControlPoint {
  float density = 0.0f;
  glm::vec4 rgba{0.0f};  // display values; a is the opacity of a one-voxel slab
};

class TransferFunction {
 public:
  static constexpr int kTableSize = 1024;
  using Table = std::array<glm::vec4, kTableSize>;

  TransferFunction() = default;
  // Throws SceneError when points is empty or a value is outside [0,1] or not finite.
  explicit TransferFunction(std::vector<ControlPoint> points);

  const std::vector<ControlPoint>& points() const { return points_; }  // sorted by density
  // The exact piecewise-linear function (used to build the table, and by tests).
  glm::vec4 evaluate(float d) const;
  // Entry j holds evaluate(j/1023).
  Table table() const;

  // JSON: {"points": [[d, r, g, b, a], ...]}. `where` names the source in error messages.
  static TransferFunction fromJson(const std::string& jsonText, const std::string& where);
  static TransferFunction fromFile(const std::string& path);
  std::string toJson() const;

  // Named presets: "bucky", "engine", "hazelnut" (the original VVRT's), "grey" (a linear ramp),
  // "mri", "ml" (Marschner–Lobb), "phantom", "sphere".
  static TransferFunction preset(const std::string& name);
  static std::vector<std::string> presetNames();

 private:
  std::vector<ControlPoint> points_;
};

}  // namespace vvrt
