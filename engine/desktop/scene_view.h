// The observer's views of the teaching scene as the desktop window frames them (one view, or two
// for stereo), and the window's headless twin: the same frame drawn offscreen, for `vvrt render
// --view scene` (or a stereo render) and for a machine with no display.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "vvrt/engine/render/headless.h"
#include "vvrt/engine/render/view.h"
#include "vvrt/raycast/scene.h"
#include "vvrt/raycast/volume.h"

namespace vvrt::engine {

enum class StereoMode { Off, SideBySide, Anaglyph };
bool parseStereoMode(const std::string& text, StereoMode& out);

// The observer views of one window frame for a framebuffer of `size`: one, two side by side, or
// two full-size for anaglyph (LiveScene::draw masks the colour channels per eye).
std::vector<View> desktopViews(const Camera& camera, glm::ivec2 size, StereoMode stereo, float separation);

// The observer's view of the whole teaching scene (what the window shows on its first frame
// with the animation finished), rendered offscreen (HeadlessTarget) into an RGB8 image.
// teachingGeometry false: the volume alone (for stereo renders of `--view volume`). selectedPixel:
// only that pixel's rays, as when it is picked in the window (its samples, the skipped empty
// space).
using SceneViewImage = GlImage;
SceneViewImage renderSceneView(const Scene& scene, std::shared_ptr<const Volume> volume, StereoMode stereo,
                               float eyeSeparation = 0.064f, int frames = 1, bool teachingGeometry = true,
                               std::optional<glm::ivec2> selectedPixel = std::nullopt);

}  // namespace vvrt::engine
