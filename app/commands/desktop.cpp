// `vvrt` with no subcommand: the desktop window. Without a display it says so once and renders
// the same scene offscreen to a PNG instead (the observer's view of the whole teaching scene).
#include <algorithm>
#include <cmath>
#include <iostream>
#include <optional>

#include <nlohmann/json.hpp>

#include "vvrt/app/commands/commands.h"
#include "vvrt/app/commands/desktop_plugins.h"
#include "vvrt/app/commands/scene_flags.h"
#include "vvrt/engine/desktop/desktop_app.h"
#include "vvrt/engine/scene/teaching_scene.h"
#include "vvrt/raycast/error.h"
#include "vvrt/raycast/image.h"
#include "vvrt/raycast/output_file.h"

namespace vvrt::cli {

namespace {
struct DesktopFlags {
  SceneFlags scene;
  int frames = 0;
  std::string screenshot;
  std::string stereo = "off";
  std::string window = "1280x800";
  float renderScale = 1.0f;
  std::optional<double> frameBudget;
  float orbit = 0.0f;
  std::string stats;
  std::string fallbackOut = "vvrt-scene.png";
};

// --stats: one object per frame (docs/cli.md), written through the careful output-file path.
void writeFrameStats(const std::string& path, const engine::DesktopResult& r, const engine::DesktopOptions& o,
                     bool xr) {
  nlohmann::json frames = nlohmann::json::array();
  for (const engine::FrameRecord& f : r.frames) {
    nlohmann::json gpu = nlohmann::json::object();
    if (f.gpuTotalMs >= 0) {
      for (int p = 0; p < int(engine::FramePass::Count); ++p)
        gpu[engine::toString(engine::FramePass(p))] = f.gpuMs[std::size_t(p)];
      gpu["total"] = f.gpuTotalMs;
    }
    nlohmann::json j{
        {"frame", f.frame},
        {"wall_ms", f.wallMs},
        {"work_ms", f.workMs},
        {"cpu_ms", f.cpuMs >= 0 ? nlohmann::json(f.cpuMs) : nlohmann::json(nullptr)},
        {"gpu_ms", f.gpuTotalMs >= 0 ? gpu : nlohmann::json(nullptr)},
        {"budget_ms", f.budgetMs},
        {"render_scale", std::max(0.125f, f.level.renderScale * o.renderScale)},  // as FrameRenderer clamps
        {"step_factor", f.level.stepFactor},
        {"step_voxels", f.stepVoxels},
        {"moved", f.moved},
        {"quality", f.phase}};
    if (f.error) {
      j["error"] = {{"render_scale", f.error->level.renderScale},
                    {"step_factor", f.error->level.stepFactor},
                    {"max_delta", f.error->maxDelta},
                    {"fraction_over_1", f.error->fractionOver1},
                    {"rmse", f.error->rmse}};
    }
    frames.push_back(std::move(j));
  }
  std::vector<double> wall;
  for (const engine::FrameRecord& f : r.frames) wall.push_back(f.wallMs);
  std::sort(wall.begin(), wall.end());
  nlohmann::json out{{"frames_rendered", r.framesRendered},
                     {"window", {o.windowSize.x, o.windowSize.y}},
                     {"xr", xr},
                     {"orbit_degrees_per_frame", o.orbitDegreesPerFrame},
                     {"adaptive_quality", o.adaptiveQuality},
                     {"frame_budget_ms", o.frameBudgetMs ? nlohmann::json(*o.frameBudgetMs) : nlohmann::json(nullptr)},
                     {"gpu_timer", r.gpuTimerAvailable},
                     {"median_wall_ms", wall.empty() ? 0.0 : wall[wall.size() / 2]},
                     {"min_wall_ms", wall.empty() ? 0.0 : wall.front()},
                     {"frames", std::move(frames)}};
  writeFileAtomic(path, out.dump(1) + "\n");
}

// --near (or a scene file's camera "near") in the live views: the contract's near cut
// (RENDERING.md §3) at that distance along each view's axis, the window's and the headset's
// eyes alike, in place of each view's near plane; `--near 0` starts every ray at the eye, as a
// headless render does. Set again on each attach (a context reset brings a new renderer).
class NearCutExtension final : public engine::DesktopExtension {
 public:
  explicit NearCutExtension(float distance) : distance_(distance) {}
  void attach(engine::DesktopContext& ctx) override { ctx.renderer.volume().setNearCut(distance_); }

 private:
  float distance_;
};
}  // namespace

void addDesktopFlags(CLI::App& app, Action& action) {
  auto flags = std::make_shared<DesktopFlags>();
  // The headset mode and the panels add their own flags; each gives an extension per run.
  auto plugins = std::make_shared<std::vector<std::unique_ptr<DesktopPlugin>>>();
  plugins->push_back(makeXrPlugin());
  plugins->push_back(makeUiPlugin());
  for (auto& p : *plugins) p->addFlags(app);
  addSceneFlags(app, flags->scene, "observer camera");
  app.add_option("--frames", flags->frames, "run N frames and exit (0: until the window is closed)");
  app.add_option("--screenshot", flags->screenshot, "save the last frame as PNG");
  app.add_option("--stereo", flags->stereo, "off, sbs (side by side) or anaglyph (red-cyan)");
  app.add_option("--window", flags->window, "window size WxH");
  app.add_option("--render-scale", flags->renderScale,
                 "resolution scale of the live view, 0.25-1 (keys 9 and 0 halve and double it)");
  app.add_option("--frame-budget", flags->frameBudget,
                 "target frame time in ms while moving (default 33, in the headset its display period); 0: always "
                 "full quality");
  app.add_option("--orbit", flags->orbit, "the observer turns DEG degrees per frame (for measuring while moving)");
  app.add_option("--stats", flags->stats, "write per-frame times, GPU pass times, render scale and step as JSON");
  app.add_option("--no-display-out", flags->fallbackOut, "where the PNG goes when there is no display");
  app.callback([flags, plugins, &action, &app] {
    if (app.get_subcommands().empty()) {
      const bool xr = app.count("--xr") > 0;
      action = [flags, plugins, xr]() -> int {
        const DesktopFlags& f = *flags;
        if (f.frames < 0) throw UsageError("--frames: must be 0 (until closed) or more");
        engine::DesktopOptions options;
        options.frames = f.frames;
        options.screenshot = f.screenshot;
        options.windowSize = parseSize(f.window, "--window");
        if (!(f.renderScale >= 0.25f && f.renderScale <= 1.0f))
          throw UsageError("--render-scale: must be in [0.25, 1]");
        options.renderScale = f.renderScale;
        if (f.frameBudget) {
          if (!(std::isfinite(*f.frameBudget) && *f.frameBudget >= 0.0 && *f.frameBudget <= 10000.0))
            throw UsageError("--frame-budget: must be 0 (off) or a time in ms up to 10000");
          if (*f.frameBudget == 0.0) options.adaptiveQuality = false;
          else options.frameBudgetMs = *f.frameBudget;
        }
        if (!(std::isfinite(f.orbit) && std::abs(f.orbit) <= 180.0f))
          throw UsageError("--orbit: must be degrees per frame in [-180, 180]");
        options.orbitDegreesPerFrame = f.orbit;
        if (!f.stats.empty()) {
          if (!f.screenshot.empty() && sameOutputFile(f.stats, f.screenshot))
            throw UsageError("--screenshot and --stats name the same file '" + f.stats +
                             "'; each output needs its own");
          checkOutputPath(f.stats, "--stats");
          options.recordFrames = true;
        }
        if (!engine::parseStereoMode(f.stereo, options.stereo)) {
          throw UsageError("--stereo: expected off, sbs or anaglyph, got '" + f.stereo + "'");
        }
        Scene scene = buildScene(f.scene);
        auto volume = std::make_shared<const Volume>(loadFlagVolume(scene, f.scene));
        const float nearCut = scene.camera.nearCut;  // --near, or the scene file's
        if (f.scene.eye.empty() && f.scene.target.empty()) {
          scene.camera = engine::observerCameraFor(scene, *volume);
          scene.camera.nearCut = nearCut;
        }
        std::vector<std::unique_ptr<engine::DesktopExtension>> owned;
        std::vector<engine::DesktopExtension*> extensions;
        if (f.scene.nearCut || nearCut > 0.0f) {
          owned.push_back(std::make_unique<NearCutExtension>(nearCut));
          extensions.push_back(owned.back().get());
        }
        for (auto& p : *plugins) {
          if (auto e = p->create(scene, options)) {
            extensions.push_back(e.get());
            owned.push_back(std::move(e));
          }
        }
        const engine::DesktopResult r = engine::runDesktop(scene, volume, options, extensions);
        if (!r.opened) {
          const std::string out = f.screenshot.empty() ? f.fallbackOut : f.screenshot;
          std::cerr << "vvrt: " << r.error << " — rendering the scene to " << out << " instead\n";
          scene.imageSize = options.windowSize;
          const engine::SceneViewImage image = engine::renderSceneView(scene, volume, options.stereo);
          writePngRgb8(out, image.width, image.height, image.rgb);
          std::cout << "vvrt: wrote " << out << " (" << image.width << "x" << image.height << ")\n";
          return 0;
        }
        if (!f.stats.empty()) writeFrameStats(f.stats, r, options, xr);
        std::cout << "vvrt: " << r.framesRendered << " frames, median " << r.medianFrameMs << " ms\n";
        return 0;
      };
    }
  });
}

}  // namespace vvrt::cli
