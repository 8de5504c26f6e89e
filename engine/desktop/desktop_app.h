// The desktop app: a GLFW window showing the teaching scene (virtual camera, screen, rays,
// samples) with the live raycast, driven by mouse and keys as in the original VVRT
// (desktop_input.h, desktop_keys.h). Its headless twin, which draws the same frame offscreen,
// is renderSceneView (scene_view.h).
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vvrt/engine/desktop/desktop_extension.h"
#include "vvrt/engine/desktop/scene_view.h"
#include "vvrt/engine/render/frame_renderer.h"
#include "vvrt/engine/session/quality_controller.h"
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
  // The frame budget (engine/session/quality_controller.h): adaptive quality while moving,
  // full quality when still. No budget given: 33 ms, or the headset's display period.
  bool adaptiveQuality = true;
  std::optional<double> frameBudgetMs;
  int qualityStartLevel = 0;          // QualityOptions::startLevel: where the first motion starts
  float orbitDegreesPerFrame = 0.0f;  // the observer (and the headset's world) turns each frame
  bool recordFrames = false;          // fill DesktopResult::frames
};

// One frame as it was made, for `--stats` (the GPU times arrive frames later; -1 when none
// came: no timer queries, or the frame's results were not ready when the run ended).
struct FrameRecord {
  int frame = 0;
  double wallMs = 0;  // start of this frame to the start of the next (what the user waits)
  double workMs = 0;  // after the headset's wait for its frame, to after the swap
  // The process's CPU time (user + system, every thread: llvmpipe's too) over the same span as
  // wallMs: on a shared machine it says what the frame costs where the wall time says how long
  // it waited for a core. -1 where getrusage failed.
  double cpuMs = -1;
  std::array<double, int(FramePass::Count)> gpuMs{};
  double gpuTotalMs = -1;
  QualityLevel level;
  double budgetMs = 0;   // the target this frame (--frame-budget, the display period, or 33)
  float stepVoxels = 0;  // the step drawn with (the settings' step times the level's factor)
  bool moved = false;
  std::string phase;                  // "full", "moving", "settling"
  std::optional<QualityError> error;  // measured on this frame (the first full one after motion)
};

struct DesktopResult {
  bool opened = false;  // false: no display (message in error), nothing ran
  std::string error;    // also set when the window could not be made again after a context reset
  int framesRendered = 0;
  double medianFrameMs = 0;
  int contextResets = 0;  // GL context resets the loop recovered from (a new window each)
  // What the window said while it ran (each also logged once): the live view turned off (and
  // why), a lost GL context.
  std::vector<std::string> messages;
  bool gpuTimerAvailable = false;
  std::vector<FrameRecord> frames;  // with options.recordFrames
};

// Runs the window until closed or options.frames. The observer starts at scene.camera.
// Extensions (the UI's panels, the headset) join the frame loop as desktop_extension.h says.
//
// Faults leave the window running with a message: when the live raycast cannot be drawn (a
// shader that does not build, a volume beyond GL_MAX_3D_TEXTURE_SIZE or GPU memory) the scene
// is drawn without it and the title and the log say why; after a GL context reset the window,
// its context, the renderer and the extensions are made again (the scene, settings and camera
// are kept), up to kMaxContextResets times.
constexpr int kMaxContextResets = 3;
DesktopResult runDesktop(const Scene& scene, std::shared_ptr<const Volume> volume, const DesktopOptions& options,
                         const std::vector<DesktopExtension*>& extensions = {});

}  // namespace vvrt::engine
