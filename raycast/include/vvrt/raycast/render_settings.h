// The settings model shared by the CPU tracer and (later) the GLSL raycaster: one struct, so a
// change reaches both paths the same way. Plain values; validation in validate().
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace vvrt {

enum class Compositing { Accumulate = 0, Average = 1, Maximum = 2, First = 3 };  // = VVRT_* in the core
const char* toString(Compositing c);
bool parseCompositing(const std::string& text, Compositing& out);

// Clipping (RENDERING.md §9), in world space. At most kMaxClipPlanes planes (as VTK); the core's
// VVRT_MAX_CLIP_PLANES is the same number.
constexpr int kMaxClipPlanes = 6;

// Keeps the half-space normal·x ≤ offset. Any non-zero normal: the half-space does not depend on
// its length (the march uses normal/|normal| and offset/|normal|).
struct ClipPlane {
  glm::vec3 normal{0.0f, 0.0f, 1.0f};
  float offset = 0.0f;
  bool operator==(const ClipPlane&) const = default;
};

// Keeps the box [min, max] (world, axis aligned), turned about its centre by rotationDegrees
// (X, then Y, then Z, as the model transform).
struct ClipBox {
  glm::vec3 min{-0.5f};
  glm::vec3 max{0.5f};
  glm::vec3 rotationDegrees{0.0f};
  glm::mat3 rotation() const;
  bool operator==(const ClipBox&) const = default;
};

struct RenderSettings {
  Compositing compositing = Compositing::Accumulate;
  float stepVoxels = 1.0f;  // Δ/δ
  bool earlyTermination = false;
  float opacityCutoff = 0.99f;  // Accumulate: stop after the first sample with A ≥ cutoff
  float isoValue = 0.5f;        // First: density matching value
  bool lighting = false;
  bool opacityCorrection = true;  // off = the "per sample" teaching mode (α = a)
  glm::vec3 background{0.68f, 0.68f, 0.68f};
  // Blinn–Phong (RENDERING.md §7).
  float ambient = 0.25f, diffuse = 0.75f, specular = 0.25f, shininess = 32.0f;
  std::optional<glm::vec3> pointLight;  // world position; none = headlight
  // Per-ray cap on the number of segments (RENDERING.md §4). A ray that would need more covers
  // its chord with this many (a wider step) and is counted as capped.
  int maxSegments = 1 << 16;
  // Skip macro cells the TF leaves invisible (Accumulate image renders). Exact: only samples
  // whose alpha is provably 0 are skipped. Off for measuring what it saves.
  bool skipEmptySpace = true;
  // Offset each ray's sample grid by a fraction of the step that depends on the voxel it enters
  // the volume through (the same in both eyes and on both paths; RENDERING.md §4). Breaks the
  // wood-grain rings of fixed-step sampling into noise.
  bool jitter = false;
  // Clipping (§9): the marched interval of every ray is cut to the kept region. Geometry is not
  // clipped.
  std::vector<ClipPlane> clipPlanes;
  std::optional<ClipBox> clipBox;

  // Throws SceneError naming the first bad field.
  void validate() const;
};

// Pinhole camera (RENDERING.md §3).
struct Camera {
  glm::vec3 eye{1.6f, 1.1f, 1.9f};
  glm::vec3 target{0.0f};
  glm::vec3 up{0.0f, 1.0f, 0.0f};
  float fovDegrees = 30.0f;
  // The near cut n of RENDERING.md §3: rays start no nearer than n along the view axis. 0: none
  // (rays start at the eye, also inside the volume).
  float nearCut = 0.0f;
  void validate() const;  // throws SceneError (eye == target, up parallel to the view, fov range)
};

// Model transform of the volume: world = T · R · S · box (uniform scale).
struct ModelTransform {
  glm::vec3 translation{0.0f};
  glm::vec3 rotationDegrees{0.0f};  // applied X, then Y, then Z
  float scale = 1.0f;
  glm::mat4 matrix() const;
  void validate() const;
};

}  // namespace vvrt
