// Scene + ray records → GeometryList. Each part of the picture is one function below.
#include "vvrt/engine/scene/teaching_scene.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/gtc/matrix_transform.hpp>

#include "vvrt/raycast/camera_frame.h"
#include "vvrt/raycast/up_axis.h"

namespace vvrt::engine {
namespace {

// Placements take (R, U, −F) of the camera's frame (RENDERING.md §3) as their axes: it is
// right-handed (R × U = −F), so the unit meshes keep their counter-clockwise outside under culling.

glm::mat4 columns(glm::vec3 x, glm::vec3 y, glm::vec3 z, glm::vec3 origin) {
  return glm::mat4(glm::vec4(x, 0.0f), glm::vec4(y, 0.0f), glm::vec4(z, 0.0f), glm::vec4(origin, 1.0f));
}

glm::vec3 displayColour(glm::vec3 c) {
  // NaN-safe clamp: a bad pixel shows black rather than poisoning the instance.
  const auto channel = [](float v) { return std::isfinite(v) ? std::clamp(v, 0.0f, 1.0f) : 0.0f; };
  return {channel(c.x), channel(c.y), channel(c.z)};
}

// The volume box: model · scale(e/2) takes [−1,1]³ onto [−e/2, e/2] placed by the model.
glm::mat4 boxTransform(const TeachingSceneInput& input) {
  return input.scene.model.matrix() * glm::scale(glm::mat4(1.0f), 0.5f * input.volumeExtent);
}

// Where the ray's drawn parts end (distances along the ray from its origin).
struct RaySpans {
  bool hit = false;
  float entry = 0, exit = 0;  // the inside section (hit only)
  float end = 0;              // the far end of the whole drawn ray
};

RaySpans spansOf(const RayRecord& ray, const TeachingSceneOptions& options) {
  RaySpans s;
  s.hit = ray.hitBox && ray.t1 > ray.t0;
  if (!s.hit) {
    s.end = options.missLength;
    return s;
  }
  s.entry = ray.t0;
  s.exit = ray.t1;
  const bool terminated = ray.terminatedAt >= 0 && std::size_t(ray.terminatedAt) < ray.samples.size();
  if (options.cutRayAtTermination && terminated) {
    const SampleRecord& last = ray.samples[std::size_t(ray.terminatedAt)];
    s.exit = std::min(ray.t1, last.t + 0.5f * last.segmentLength);
    s.end = s.exit;
  } else {
    // Past the box the ray runs on a little beyond VVRT's miss length (never shorter than it).
    s.end = std::max(options.missLength, s.exit + 0.1f * options.missLength);
  }
  return s;
}

void addCylinder(std::vector<CylinderInstance>& out, std::vector<InstanceTag>& tags, InstanceTag tag,
                 const RayRecord& ray, float from, float to, float grown, float radius, float minPixels,
                 glm::vec4 colour) {
  to = std::min(to, grown);
  if (!(to > from)) return;
  // Tags run alongside the instances (the teaching scene's come first in each family).
  tags.resize(out.size());
  out.push_back({ray.origin + from * ray.direction, radius, ray.origin + to * ray.direction, minPixels, colour});
  tags.push_back(tag);
}

// fade < 1: a dense screen's ray, as haze (TeachingSceneOptions::denseRays).
void addRay(GeometryList& out, const RayRecord& ray, InstanceTag tag, const TeachingSceneOptions& options,
            float sizeScale, float grown, bool ghosts, bool samples, float fade) {
  const RaySpans s = spansOf(ray, options);
  const bool haze = fade < 1.0f;
  std::vector<CylinderInstance>& to = haze ? out.hazeCylinders : out.cylinders;
  std::vector<InstanceTag>& tags = haze ? out.hazeTags : out.cylinderTags;
  // The haze is drawn one layer per pixel (GeometryPass: the nearest haze ray only, not the ~13
  // a 64×64 bundle stacks), so its opacity is √f, which meets 1 at denseRays as f does. Outside
  // the volume a faded ray is lighter still: the part that samples nothing.
  const float hazeOpacity = std::sqrt(fade);
  const glm::vec4 inside(displayColour(ray.pixel), haze ? hazeOpacity : 1.0f);
  const glm::vec4 outside(glm::vec3(inside), haze ? 0.5f * hazeOpacity : 1.0f);
  float thin = options.outsideRadius * sizeScale, thick = options.insideRadius * sizeScale;
  if (options.selectedPixel && options.selectedSampleRadius > 0.0f) {
    // The voxel grid is shown around this ray: a line through the cells (its pixel floor keeps
    // it in sight), so it hides neither them nor its small samples.
    thick = std::min(thick, 0.25f * options.selectedSampleRadius);
    thin = std::min(thin, thick);
  }
  if (!s.hit) {
    addCylinder(to, tags, tag, ray, 0.0f, s.end, grown, thin, options.outsideMinPixels, outside);
    return;
  }
  addCylinder(to, tags, tag, ray, 0.0f, s.entry, grown, thin, options.outsideMinPixels, outside);
  addCylinder(to, tags, tag, ray, s.entry, s.exit, grown, thick, options.insideMinPixels, inside);
  if (grown > s.exit) addCylinder(to, tags, tag, ray, s.exit, s.end, grown, thin, options.outsideMinPixels, outside);

  if (!options.showSamples || !samples) return;
  const float radius =
      options.selectedPixel && options.selectedSampleRadius > 0.0f
          ? options.selectedSampleRadius
          : options.sampleRadius * sizeScale * (haze ? std::max(fade, options.minDenseSampleScale) : 1.0f);
  out.sphereTags.resize(out.spheres.size());
  // A selected ray's skipped samples are not drawn: the image render never computes them, and
  // the skip's dashes stand where they would be (addSkips).
  const bool showSkips = options.showSkipped && options.selectedPixel && !ray.skipped.empty();
  std::size_t nextSkip = 0;
  for (std::size_t k = 0; k < ray.samples.size(); ++k) {
    const SampleRecord& sample = ray.samples[k];
    if (sample.t > grown) break;
    if (showSkips) {
      while (nextSkip < ray.skipped.size() && std::size_t(ray.skipped[nextSkip].to) <= k) ++nextSkip;
      if (nextSkip < ray.skipped.size() && std::size_t(ray.skipped[nextSkip].from) <= k) continue;
    }
    const InstanceTag sampleTag{tag.pixel, tag.ray,
                                std::int32_t(k)};  // samples are in ray order; the front has not reached the rest
    // A sample whose TF opacity is 0 adds nothing to the pixel: a faint ghost, not a black ball
    // (a TF's colour there is usually black, which reads as "dark matter" on a dark background).
    if (sample.tfColor.w <= 0.0f) {
      if (ghosts) {
        out.spheres.push_back({sample.position, radius * options.emptySampleScale, options.emptySampleColour});
        out.sphereTags.push_back(sampleTag);
      }
    } else {
      out.spheres.push_back({sample.position, radius, glm::vec4(displayColour(glm::vec3(sample.tfColor)), 1.0f)});
      out.sphereTags.push_back(sampleTag);
    }
  }
}

// The jumps of empty-space skipping along a selected ray: dashes over each skipped stretch, a
// faint line box around the macro cells it crossed (cells of kCellSize voxels: cell c covers the
// voxel coordinates g + ½ ∈ [c·B, (c+1)·B), cut to the box where the grid overhangs it).
void addSkips(GeometryList& out, const RayRecord& ray, InstanceTag tag, const TeachingSceneInput& input,
              const TeachingSceneOptions& options, float sizeScale, float grown) {
  if (ray.skipped.empty()) return;
  const glm::vec3 extent = input.volumeExtent;
  const glm::vec3 dims = glm::vec3(glm::max(input.volumeDims, glm::ivec3(1)));
  const glm::vec3 voxel = extent / dims * sizeScale;
  const float dash = std::min({voxel.x, voxel.y, voxel.z});
  float thick = options.insideRadius * sizeScale;
  if (options.selectedPixel && options.selectedSampleRadius > 0.0f)
    thick = std::min(thick, 0.25f * options.selectedSampleRadius);
  const float radius = 2.5f * thick;
  const glm::mat4 box = boxTransform(input);  // [−1,1]³ onto the placed box
  const float B = float(MacroCellGrid::kCellSize);
  for (const SkippedInterval& s : ray.skipped) {
    const float length = s.t1 - s.t0;
    if (!(length > 0.0f)) continue;
    // Dash and gap of equal length: n dashes of length/(2n − 1), each at least a voxel long.
    const int n =
        std::clamp(int((length / std::max(dash, 1e-6f) + 1.0f) / 2.0f), 1, std::max(1, options.maxSkipDashes));
    const float piece = length / float(2 * n - 1);
    for (int i = 0; i < n; ++i) {
      const float from = s.t0 + float(2 * i) * piece;
      addCylinder(out.cylinders, out.cylinderTags, tag, ray, from, from + piece, grown, radius,
                  options.insideMinPixels + 0.5f, options.skipColour);
    }
    if (input.volumeDims.x <= 0 || !(grown > s.t0)) continue;
    // The cells' box in [−1,1]³ of the volume box: g + ½ = c·B ↦ 2(c·B/n) − 1.
    const glm::vec3 lo = glm::max(2.0f * glm::vec3(s.cellLow) * B / dims - 1.0f, glm::vec3(-1.0f));
    const glm::vec3 hi = glm::min(2.0f * glm::vec3(s.cellHigh + 1) * B / dims - 1.0f, glm::vec3(1.0f));
    const glm::mat4 cells =
        box * glm::translate(glm::mat4(1.0f), 0.5f * (lo + hi)) * glm::scale(glm::mat4(1.0f), 0.5f * (hi - lo));
    out.boxEdges.push_back({cells, options.skipCellColour});
  }
}

void addScreen(GeometryList& out, const TeachingSceneInput& input, const TeachingSceneOptions& options) {
  const VirtualScreen& screen = input.scene.virtualScreen;
  const int k = screen.supersample;
  const bool complete = raysComplete(input);
  for (int py = 0; py < screen.height; ++py) {
    for (int px = 0; px < screen.width; ++px) {
      // A pixel without a record (rays not traced yet) shows as a dark quad; a super-sampled
      // one the mean of its k² rays (§3).
      const glm::vec3 c =
          complete ? displayColour(superSampledPixel(input.rays, superSampleIndex(screen.width, px, py, k, 0), k))
                   : glm::vec3(0.1f);
      out.quadTags.resize(out.quads.size());
      out.quads.push_back(
          {screenPixelTransform(screen, px, py, options.pixelGap), glm::vec4(c, options.screenOpacity)});
      out.quadTags.push_back({std::int32_t(py * screen.width + px), -1, -1});
    }
  }
  if (options.selectedPixel) {
    const glm::ivec2 p = *options.selectedPixel;
    if (p.x >= 0 && p.y >= 0 && p.x < screen.width && p.y < screen.height) {
      // The box edges flattened onto the quad's plane: its outline.
      glm::mat4 outline = screenPixelTransform(screen, p.x, p.y, 0.0f);
      outline[2] = glm::vec4(0.0f);
      out.boxEdges.push_back({outline, options.selectionColour});
      // Super-sampled: its k×k sub-pixels, each crossed by one of the pixel's rays at its centre.
      if (k > 1) {
        const glm::vec4 dim(glm::vec3(options.selectionColour) * 0.7f, 0.8f);
        for (int j = 0; j < k; ++j) {
          for (int i = 0; i < k; ++i) {
            glm::mat4 cell = outline;
            cell[0] /= float(k);
            cell[1] /= float(k);
            // The quad spans [−1,1]: sub-pixel (i, j)'s centre sits at −1 + 2(i + 0.5)/k along R
            // and 1 − 2(j + 0.5)/k along U (rows go down).
            cell[3] = outline[3] + outline[0] * (2.0f * subPixelOffset(k, i) - 1.0f) -
                      outline[1] * (2.0f * subPixelOffset(k, j) - 1.0f);
            out.boxEdges.push_back({cell, dim});
          }
        }
      }
    }
  }
}

void addVirtualCamera(GeometryList& out, const TeachingSceneInput& input, const TeachingSceneOptions& options) {
  const VirtualScreen& screen = input.scene.virtualScreen;
  const CameraFrame f(screen.camera);
  // Body: a small box behind the eye, the eye at its front face; a lens in front of it.
  const float w = 0.035f, h = 0.028f, depth = 0.045f;
  out.boxes.push_back({columns(f.R * w, f.U * h, -f.F * depth, f.eye - f.F * depth), options.cameraColour});
  const glm::vec4 lens(glm::vec3(options.cameraColour) * 0.55f, 1.0f);
  out.cylinders.push_back({f.eye - f.F * 0.004f, 0.018f, f.eye + f.F * 0.016f, 0.0f, lens});
  // Frustum from (almost) the eye to the screen plane: the cube's edges under the inverse of
  // this camera's view-projection, its far face the screen's outline.
  const float aspect = float(screen.width) / float(screen.height);
  const float d = screen.screenDistance;
  const glm::mat4 projection = glm::perspective(glm::radians(screen.camera.fovDegrees), aspect, 1e-3f * d, d);
  const glm::mat4 view = glm::lookAt(screen.camera.eye, screen.camera.target, screen.camera.up);
  out.boxEdges.push_back({glm::inverse(projection * view), options.frustumColour});
}

void addGrid(GeometryList& out, const TeachingSceneInput& input, const TeachingSceneOptions& options) {
  // Across the scene's up, just below the lowest corner of the (placed) box, centred under it.
  const glm::mat3 frame = upFrame(input.up);
  const glm::vec3 a = frame[0], up = frame[1], b = frame[2];
  const glm::mat4 box = boxTransform(input);
  float lowest = std::numeric_limits<float>::infinity();
  for (int i = 0; i < 8; ++i) {
    const glm::vec4 corner = box * glm::vec4(i & 1 ? 1.0f : -1.0f, i & 2 ? 1.0f : -1.0f, i & 4 ? 1.0f : -1.0f, 1.0f);
    lowest = std::min(lowest, glm::dot(glm::vec3(corner), up));
  }
  const glm::vec3 centre(box[3]);
  // Half-size 2 gives cells of 0.1 (kGridCells = 40); doubled until the virtual camera stands on it.
  const glm::vec3 toEye = input.scene.virtualScreen.camera.eye - centre;
  const glm::vec2 toCamera(glm::dot(toEye, a), glm::dot(toEye, b));
  float half = 2.0f;
  while (half < 64.0f && std::max(std::abs(toCamera.x), std::abs(toCamera.y)) + 0.25f > half) half *= 2.0f;
  const glm::vec3 origin = centre + (lowest - 0.02f - glm::dot(centre, up)) * up;
  out.grids.push_back({columns(a * half, up, b * half, origin), options.gridColour});
}

}  // namespace

glm::mat4 screenPixelTransform(const VirtualScreen& screen, int px, int py, float gap) {
  const CameraFrame f(screen.camera);
  const float W = float(screen.width), H = float(screen.height), d = screen.screenDistance;
  // The pixel centre's ray direction before normalising (§3), scaled to the screen plane.
  const float x = (2.0f * (float(px) + 0.5f) / W - 1.0f) * f.tanHalfFov * W / H;
  const float y = (1.0f - 2.0f * (float(py) + 0.5f) / H) * f.tanHalfFov;
  const glm::vec3 centre = f.eye + d * (f.F + x * f.R + y * f.U);
  const float half = d * f.tanHalfFov / H * (1.0f - std::clamp(gap, 0.0f, 0.9f));  // pixels are square
  return columns(f.R * half, f.U * half, -f.F, centre);
}

std::size_t pixelOfRay(const TeachingSceneInput& input, std::size_t index) {
  return index / std::size_t(superSampleCount(input.scene.virtualScreen.supersample));
}

bool raysComplete(const TeachingSceneInput& input) {
  const VirtualScreen& screen = input.scene.virtualScreen;
  return input.rays.size() ==
         std::size_t(screen.width) * std::size_t(screen.height) * std::size_t(superSampleCount(screen.supersample));
}

bool rayVisible(const TeachingSceneInput& input, const TeachingSceneOptions& options, std::size_t index) {
  if (index >= input.rays.size()) return false;
  if (options.selectedPixel) {
    const glm::ivec2 p = *options.selectedPixel;
    const int W = input.scene.virtualScreen.width;
    if (p.x < 0 || p.y < 0 || p.x >= W) return false;
    if (pixelOfRay(input, index) != std::size_t(p.y) * std::size_t(W) + std::size_t(p.x)) return false;
  }
  return !(options.hideMissedRays && !input.rays[index].hitBox);
}

float denseRayFade(const TeachingSceneOptions& options, std::size_t visibleRays) {
  if (options.denseRays <= 0 || visibleRays <= std::size_t(options.denseRays)) return 1.0f;
  return std::max(options.minDenseFade, std::sqrt(float(options.denseRays) / float(visibleRays)));
}

std::vector<float> teachingRayLengths(const TeachingSceneInput& input, const TeachingSceneOptions& options) {
  std::vector<float> lengths(input.rays.size(), 0.0f);
  for (std::size_t i = 0; i < input.rays.size(); ++i) {
    if (rayVisible(input, options, i)) lengths[i] = spansOf(input.rays[i], options).end;
  }
  return lengths;
}

void buildTeachingScene(const TeachingSceneInput& input, const TeachingSceneOptions& options,
                        const RayAnimation* animation, GeometryList& out) {
  out.clear();
  const float sizeScale = input.scene.model.scale;
  const glm::mat4 box = boxTransform(input);

  // Rays and samples first: they are most of the instances (one pass, capacity reserved).
  std::size_t samples = 0;
  for (const RayRecord& ray : input.rays) samples += ray.samples.size();
  if (options.showSamples) {
    out.spheres.reserve(samples);
    out.sphereTags.reserve(samples);
  }
  out.cylinders.reserve(3 * input.rays.size() + 1);
  out.cylinderTags.reserve(3 * input.rays.size());
  std::size_t visibleRays = 0;
  for (std::size_t i = 0; i < input.rays.size(); ++i) visibleRays += rayVisible(input, options, i) ? 1 : 0;
  const bool ghosts = visibleRays <= std::size_t(std::max(0, options.maxGhostRays));
  const float fade = options.selectedPixel ? 1.0f : denseRayFade(options, visibleRays);
  if (fade < 1.0f) {
    out.hazeCylinders.reserve(3 * visibleRays);
    out.hazeTags.reserve(3 * visibleRays);
  }
  for (std::size_t i = 0; i < input.rays.size(); ++i) {
    if (!rayVisible(input, options, i)) continue;
    const float grown = animation ? animation->grownLength(i) : std::numeric_limits<float>::infinity();
    // A selected super-sampled pixel: the sub-ray in the ray table with its samples, the others
    // of its group as bare rays.
    const bool samplesHere =
        !options.selectedPixel || options.selectedSubRay < 0 ||
        i % std::size_t(superSampleCount(input.scene.virtualScreen.supersample)) == std::size_t(options.selectedSubRay);
    const InstanceTag tag{std::int32_t(pixelOfRay(input, i)), std::int32_t(i), -1};
    if (grown > 0.0f) addRay(out, input.rays[i], tag, options, sizeScale, grown, ghosts, samplesHere, fade);
    if (grown > 0.0f && options.showSkipped && options.selectedPixel && samplesHere)
      addSkips(out, input.rays[i], tag, input, options, sizeScale, grown);
  }

  if (options.showVirtualCamera) addVirtualCamera(out, input, options);
  if (options.showScreen) addScreen(out, input, options);
  if (options.showBoxEdges) out.boxEdges.push_back({box, options.boxEdgeColour});
  if (!options.showPreview) out.boxes.push_back({box, options.boxColour});
  if (options.showGrid) addGrid(out, input, options);
}

GeometryList buildTeachingScene(const TeachingSceneInput& input, const TeachingSceneOptions& options,
                                const RayAnimation* animation) {
  GeometryList out;
  buildTeachingScene(input, options, animation, out);
  return out;
}

Camera observerCameraFor(const Scene& scene, const Volume& volume) {
  const Camera& vc = scene.virtualScreen.camera;
  const glm::vec3 centre = glm::vec3(scene.model.matrix() * glm::vec4(0, 0, 0, 1));
  const glm::vec3 target = 0.5f * (centre + vc.eye);
  const glm::vec3 axis = vc.eye - centre;
  const glm::vec3 up = resolveUpAxis(scene, volume).up;
  // Look across the virtual camera's axis: a side direction, raised 25 degrees.
  glm::vec3 side = glm::cross(up, axis);
  if (glm::length(side) < 1e-6f) side = glm::cross(glm::vec3(1, 0, 0), axis);
  side = glm::normalize(side);
  const glm::vec3 dir = glm::normalize(side * 0.9f + up * 0.42f + glm::normalize(axis) * 0.25f);
  const float radius = 0.5f * glm::length(axis) + 0.5f * glm::length(volume.worldExtent()) * scene.model.scale;
  Camera c;
  c.fovDegrees = 40.0f;
  c.target = target;
  c.up = up;
  c.eye = target + dir * (radius / std::tan(glm::radians(c.fovDegrees) * 0.5f) * 0.85f);
  return c;
}

}  // namespace vvrt::engine
