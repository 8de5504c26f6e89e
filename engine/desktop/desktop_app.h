// The desktop app: a GLFW window showing the teaching scene (virtual camera, screen, rays,
// samples) with the live raycast, driven by mouse and keys as in the original VVRT
// (desktop_input.h, desktop_keys.h). Its headless twin, which draws the same frame offscreen,
// is renderSceneView (scene_view.h).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "vvrt/engine/desktop/desktop_extension.h"
#include "vvrt/engine/desktop/scene_view.h"
#include "vvrt/raycast/scene.h"
#include "vvrt/raycast/volume.h"

namespace vvrt::engine {

struct DesktopOptions {
  int frames = 0;          // 0: until the window closes; N: render N frames and exit
  std::string screenshot;  // save the last frame as PNG
  glm::ivec2 windowSize{1280, 800};
  StereoMode stereo = StereoMode::Off;
  float eyeSeparation = 0.064f;  // world units (the volume's box is 1 across)
  bool animate = true;
  float renderScale = 1.0f;  // the live view's resolution scale (0.25–1); keys 9 / 0
  bool visible = true;
};

struct DesktopResult {
  bool opened = false;  // false: no display (message in error), nothing ran
  std::string error;
  int framesRendered = 0;
  double medianFrameMs = 0;
};

// Runs the window until closed or options.frames. The observer starts at scene.camera.
// Extensions (the UI's panels, the headset) join the frame loop as desktop_extension.h says.
DesktopResult runDesktop(const Scene& scene, std::shared_ptr<const Volume> volume, const DesktopOptions& options,
                         const std::vector<DesktopExtension*>& extensions = {});

}  // namespace vvrt::engine
