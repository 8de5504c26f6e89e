// The teaching scene as geometry (VVRT.md "What a user sees"): the virtual camera (a small body
// and its frustum), the virtual screen (one quad per pixel in the pixel's final colour), every
// ray as three cylinders (before, inside, after the volume), every sample as a sphere in its
// transfer-function colour, the volume's box and a floor grid. It turns a Scene and the tracer's
// RayRecords into a GeometryList of plain structs; it draws nothing and calls no GL (the
// geometry pass does), so it is tested on the CPU alone.
//
// Sizes are VVRT's divided by 3 (its box is 3 units, ours 1: RENDERING.md §1). The ray and sample
// sizes also follow the model's scale, as the sample spacing does.
#pragma once

#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "vvrt/engine/render/geometry_pass.h"
#include "vvrt/engine/scene/ray_animation.h"
#include "vvrt/raycast/scene.h"
#include "vvrt/raycast/tracer.h"

namespace vvrt::engine {

struct TeachingSceneOptions {
  bool showPreview = true;                  // the live raycast shows the volume: no grey box
  bool hideMissedRays = false;              // rays that miss the box are not drawn
  std::optional<glm::ivec2> selectedPixel;  // only this pixel's rays (x right, y down from the top)
  // Super-sampled (k > 1): the selected pixel's sub-ray the ray table shows (0..k²−1); the
  // pixel's other k² − 1 rays are drawn without their samples. −1: all with samples.
  int selectedSubRay = -1;
  // > 0: the selected pixel's samples at this world radius instead of sampleRadius, and its rays
  // no thicker than a quarter of it (the voxel grid along the ray needs both smaller than a voxel
  // to show where the samples fall).
  float selectedSampleRadius = 0.0f;
  bool showSamples = true;
  bool showScreen = true;
  bool showVirtualCamera = true;  // body and frustum lines
  bool showBoxEdges = true;       // the volume box's 12 edges, preview or not
  bool showGrid = true;
  // With early ray termination the records stop at the terminating sample; the ray's inside
  // section then ends with that sample's segment and there is no after section, so the
  // termination is seen. Off: the ray runs on through the box as in VVRT.
  bool cutRayAtTermination = true;
  // Empty-space skipping along the selected pixel's ray(s) (RayRecord::skipped): each interval an
  // image render jumps over as dashes along the ray (skipColour, thicker than the ray; its
  // skipped samples are then not drawn: the render never computes them),
  // and the macro cells it jumps through as one faint line box per jump (skipCellColour: dim but
  // opaque, as the voxel grid's cells: a translucent line is the background layer, which the
  // volume pass paints over inside the box's outline). Needs TeachingSceneInput::volumeDims.
  bool showSkipped = true;
  glm::vec4 skipColour{0.3f, 0.95f, 0.55f, 1.0f};
  glm::vec4 skipCellColour{0.2f, 0.5f, 0.34f, 1.0f};
  int maxSkipDashes = 48;  // per interval: dashes of at least a voxel, at most this many

  float screenOpacity = 0.8f;
  float pixelGap = 0.06f;  // fraction of a pixel left between screen quads

  float insideRadius = 0.01f / 3.0f;    // ray inside the volume
  float outsideRadius = 0.004f / 3.0f;  // ray before and after the volume
  float sampleRadius = 0.05f / 3.0f;    // VVRT's spheres are 0.1 across
  // Samples the TF makes fully transparent: drawn as translucent ghosts, a little smaller — up
  // to maxGhostRays rays; beyond that (a dense screen) thousands of ghosts would only hide the
  // volume behind a grey wall, so they are left out (0: never draw them).
  glm::vec4 emptySampleColour{0.8f, 0.82f, 0.88f, 0.3f};
  float emptySampleScale = 0.7f;
  int maxGhostRays = 256;
  // Dense screens: beyond denseRays drawn rays, with f = √(denseRays / rays) (not below
  // minDenseFade), each ray's opacity is √f inside the volume and half that outside it, drawn as
  // haze under the volume (GeometryList::hazeCylinders: one draw, near first, mostly one layer a
  // pixel); its samples shrink by max(f, minDenseSampleScale). So 64×64 = 4096 rays (f = 0.25,
  // opacity 0.5) are a veil the volume shows through. A selected pixel's rays are drawn in full.
  int denseRays = 256;
  float minDenseFade = 0.1f;
  float minDenseSampleScale = 0.5f;

  float missLength = 10.0f / 3.0f;  // a ray that hits nothing; the far end of the others
  float insideMinPixels = 1.0f;     // radius floors in pixels, so rays stay visible
  float outsideMinPixels = 0.5f;

  glm::vec4 boxColour{0.55f, 0.56f, 0.6f, 0.22f};  // the grey box (preview off)
  glm::vec4 boxEdgeColour{0.78f, 0.8f, 0.85f, 1.0f};
  glm::vec4 gridColour{0.62f, 0.64f, 0.7f, 0.22f};  // translucent: a background layer
  glm::vec4 cameraColour{0.5f, 0.52f, 0.58f, 1.0f};
  glm::vec4 frustumColour{0.95f, 0.8f, 0.4f, 1.0f};   // not white: rays are often light grey
  glm::vec4 selectionColour{1.0f, 1.0f, 1.0f, 1.0f};  // outline of the selected pixel
};

// Pixel (px, py)'s rays are rays[(py·W + px)·k² + sub] (Tracer::traceScreen's order, k the
// screen's supersample; k = 1: rays[py·W + px]). Holds references: the scene and the rays must
// outlive it.
struct TeachingSceneInput {
  const Scene& scene;
  glm::vec3 volumeExtent;  // Volume::worldExtent()
  const std::vector<RayRecord>& rays;
  glm::vec3 up{0.0f, 1.0f, 0.0f};  // the world's up (TeachingSession::up()): the grid lies across it
  glm::ivec3 volumeDims{0};        // Volume::dims(), for the skipped macro cells (0: not drawn)
};

// The pixel (py·W + px) ray `index` belongs to, and whether the rays are a whole screen's.
std::size_t pixelOfRay(const TeachingSceneInput& input, std::size_t index);
bool raysComplete(const TeachingSceneInput& input);

// Whether ray `index` is drawn under the options (selection, hidden misses).
bool rayVisible(const TeachingSceneInput& input, const TeachingSceneOptions& options, std::size_t index);

// The fade of a screen's rays when `visibleRays` are drawn (1: opaque; TeachingSceneOptions::denseRays).
float denseRayFade(const TeachingSceneOptions& options, std::size_t visibleRays);

// The drawn length of each ray from its origin (0 for rays not drawn): what RayAnimation needs.
// Call again (and hand the result to setRayLengths) when the rays or these options change.
std::vector<float> teachingRayLengths(const TeachingSceneInput& input, const TeachingSceneOptions& options);

// Fills `out` (cleared first, its capacity reused). With an animation, each ray is cut at the
// animation's grown length and only the samples the front has passed are shown.
void buildTeachingScene(const TeachingSceneInput& input, const TeachingSceneOptions& options,
                        const RayAnimation* animation, GeometryList& out);
GeometryList buildTeachingScene(const TeachingSceneInput& input, const TeachingSceneOptions& options,
                                const RayAnimation* animation = nullptr);

// The world transform of pixel (px, py)'s quad on the virtual screen ([−1,1]² → the pixel, gap
// included, facing the virtual camera): its centre lies on the pixel's ray at `screenDistance`
// along the view direction.
// An observer pose that frames the whole teaching scene: the volume, the virtual camera and its
// rays, seen from the side and a little above, upright under the scene's up (up_axis.h).
Camera observerCameraFor(const Scene& scene, const Volume& volume);

glm::mat4 screenPixelTransform(const VirtualScreen& screen, int px, int py, float gap = 0.0f);

}  // namespace vvrt::engine
