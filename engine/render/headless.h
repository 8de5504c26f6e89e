// Headless GL renders (OSMesa): the volume seen from a scene's camera, as the live raycaster
// draws it. What `vvrt render --backend gl` and the GL-vs-CPU golden tests use.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "vvrt/raycast/scene.h"
#include "vvrt/raycast/volume.h"

namespace vvrt::engine {

struct GlImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // row 0 at the top
  double frameMs = 0;             // the draw, glFinish included (median of `frames` when > 1)
  std::string glInfo;             // version | renderer
};

// Renders scene.camera's view of `volume` with the GLSL raycaster. Optional per-pixel geometry
// (colour RGB8 and depth in [0,1], row 0 at the top, image size) stands behind the volume.
// Throws InputError when no GL context can be made or the shader does not build.
struct HeadlessGeometry {
  const std::vector<std::uint8_t>* colorRgb8 = nullptr;
  const std::vector<float>* depth = nullptr;
};
GlImage renderVolumeHeadless(const Scene& scene, const Volume& volume, const HeadlessGeometry& geometry = {},
                             int frames = 1, bool hardwareFilter = false);

}  // namespace vvrt::engine
