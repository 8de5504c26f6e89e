// The observer's view of the teaching scene on the CPU (`vvrt render --view scene --backend
// cpu`, issue 14 item 4): the scene's rays traced by the session, its geometry built as the GL
// scene view builds it (buildTeachingScene), put into one Embree scene (scene_shapes.h) and seen
// through each pixel of the observer camera in the geometry pass's layers — background lines,
// the nearest opaque thing, the haze — the volume traced over them by the CPU tracer (§4: the
// geometry's distance cuts each ray, its colour stands behind), and the translucent things (the
// virtual screen) blended on top. Shading: docs/geometry-shading.md. No GL.
#pragma once

#include <memory>

#include "vvrt/engine/scene/teaching_scene.h"
#include "vvrt/raycast/image.h"
#include "vvrt/raycast/scene.h"
#include "vvrt/raycast/volume.h"

namespace vvrt::engine {

struct CpuSceneViewOptions {
  int threads = 0;             // 0: all cores
  TeachingSceneOptions scene;  // what the scene shows (LiveScene's defaults)
  // Find the silhouette pixels (CpuSceneView::silhouette): a pixel whose ray meets other thin
  // things (lines, rays under 2 pixels wide: GL rasterises them as bands, with its own coverage
  // rule) within thinOffset pixels sideways, or other solid things within solidOffset pixels.
  // Half a pixel: GL's band and line coverage differ from a ribbon's or a round tube's by up to
  // that (a pixel is drawn when its centre is inside the band; 0.4 leaves a floor line's
  // neighbour 16/255 off in the golden test, docs/geometry-shading.md).
  bool silhouettes = false;
  float thinOffset = 0.5f;
  float solidOffset = 1.0f / 16.0f;
};

struct CpuSceneView {
  Image image;
  double totalMs = 0;  // all of it: trace, geometry, BVH, pixels
  double bvhMs = 0;    // SceneShapes::build
  std::size_t shapes = 0;
  std::size_t geometryPixels = 0;  // pixels whose ray meets any geometry
  std::vector<bool> silhouette;    // per pixel, when asked for (CpuSceneViewOptions::silhouettes)
  std::size_t silhouettePixels = 0;
};

// scene.camera is the observer; scene.imageSize the image. threads 0: all cores.
CpuSceneView renderSceneViewCpu(const Scene& scene, std::shared_ptr<const Volume> volume,
                                const CpuSceneViewOptions& options = {});

}  // namespace vvrt::engine
