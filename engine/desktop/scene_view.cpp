#include "vvrt/engine/desktop/scene_view.h"

#include <algorithm>

#include "vvrt/engine/render/frame_renderer.h"
#include "vvrt/engine/session/live_scene.h"

namespace vvrt::engine {

bool parseStereoMode(const std::string& text, StereoMode& out) {
  if (text == "off" || text.empty()) out = StereoMode::Off;
  else if (text == "sbs") out = StereoMode::SideBySide;
  else if (text == "anaglyph") out = StereoMode::Anaglyph;
  else return false;
  return true;
}

std::vector<View> desktopViews(const Camera& c, glm::ivec2 size, StereoMode stereo, float separation) {
  if (stereo == StereoMode::Off) return {pinholeView(c.eye, c.target, c.up, c.fovDegrees, size)};
  const float convergence = std::max(0.1f, glm::length(c.target - c.eye));
  if (stereo == StereoMode::SideBySide) {
    const glm::ivec2 half(std::max(1, size.x / 2), size.y);
    std::vector<View> v = stereoViews(c.eye, c.target, c.up, c.fovDegrees, half, separation, convergence);
    v[1].viewport.x = half.x;
    return v;
  }
  return stereoViews(c.eye, c.target, c.up, c.fovDegrees, size, separation, convergence);
}

SceneViewImage renderSceneView(const Scene& scene, std::shared_ptr<const Volume> volume, StereoMode stereo,
                               float eyeSeparation, int frames, bool teachingGeometry,
                               std::optional<glm::ivec2> selectedPixel) {
  const glm::ivec2 size = scene.imageSize;
  HeadlessTarget target(
      size, gl::DepthFormat::Depth24,
      {"cannot create an OpenGL context for the scene view", "cannot create the scene view's render target"});
  FrameRenderer renderer;
  // A headless image: the camera's near cut (RENDERING.md §3), not the views' near plane.
  renderer.volume().setNearCut(scene.camera.nearCut);
  LiveScene live(scene, std::move(volume));
  live.animation.setSettings({false});  // the whole picture
  live.sceneOptions.selectedPixel = selectedPixel;
  const std::vector<View> views = desktopViews(scene.camera, size, stereo, eyeSeparation);
  return target.render(frames, [&] {
    live.prepare(renderer);
    live.draw(renderer, views, target.target(), live.frameInput(teachingGeometry), stereo == StereoMode::Anaglyph);
  });
}

}  // namespace vvrt::engine
