// The desktop app: a GLFW window showing the teaching scene (virtual camera, screen, rays,
// samples) with the live raycast, driven by mouse and keys as in the original VVRT. Also the
// headless twin (renderSceneView) that draws the same frame offscreen, for `vvrt render --view
// scene` and for a machine with no display.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "vvrt/engine/desktop/desktop_extension.h"
#include "vvrt/engine/render/view.h"

#include "vvrt/raycast/scene.h"
#include "vvrt/raycast/volume.h"

namespace vvrt::engine {

enum class StereoMode { Off, SideBySide, Anaglyph };
bool parseStereoMode(const std::string& text, StereoMode& out);

struct DesktopOptions {
  int frames = 0;            // 0: until the window closes; N: render N frames and exit
  std::string screenshot;    // save the last frame as PNG
  glm::ivec2 windowSize{1280, 800};
  StereoMode stereo = StereoMode::Off;
  float eyeSeparation = 0.064f;  // world units (the volume's box is 1 across)
  bool animate = true;
  float renderScale = 1.0f;      // the live view's resolution scale (0.25–1); keys 9 / 0
  bool visible = true;
};

struct DesktopResult {
  bool opened = false;       // false: no display (message in error), nothing ran
  std::string error;
  int framesRendered = 0;
  double medianFrameMs = 0;
};

// Runs the window until closed or options.frames. The observer starts at scene.camera.
// Extensions (the UI's panels, the headset) join the frame loop as desktop_extension.h says.
DesktopResult runDesktop(const Scene& scene, std::shared_ptr<const Volume> volume, const DesktopOptions& options,
                         const std::vector<DesktopExtension*>& extensions = {});

// The observer views of one window frame for a framebuffer of `size`: one, two side by side, or
// two full-size for anaglyph (LiveScene::draw masks the colour channels per eye).
std::vector<View> desktopViews(const Camera& camera, glm::ivec2 size, StereoMode stereo, float separation);

// The observer's view of the whole teaching scene (what the window shows on its first frame
// with the animation finished), rendered offscreen with OSMesa into an RGB8 image.
struct SceneViewImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
  double frameMs = 0;
};
// teachingGeometry false: the volume alone (for stereo renders of `--view volume`).
SceneViewImage renderSceneView(const Scene& scene, std::shared_ptr<const Volume> volume, StereoMode stereo,
                               float eyeSeparation = 0.064f, int frames = 1, bool teachingGeometry = true);

}  // namespace vvrt::engine
