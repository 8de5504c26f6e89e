// `vvrt` with no subcommand: the desktop window. Without a display it says so once and renders
// the same scene offscreen to a PNG instead (the observer's view of the whole teaching scene).
#include <iostream>

#include "vvrt/app/commands/commands.h"
#include "vvrt/app/commands/desktop_plugins.h"
#include "vvrt/app/commands/scene_flags.h"
#include "vvrt/engine/desktop/desktop_app.h"
#include "vvrt/engine/scene/teaching_scene.h"
#include "vvrt/raycast/error.h"
#include "vvrt/raycast/image.h"

namespace vvrt::cli {

namespace {
struct DesktopFlags {
  SceneFlags scene;
  int frames = 0;
  std::string screenshot;
  std::string stereo = "off";
  std::string window = "1280x800";
  float renderScale = 1.0f;
  std::string fallbackOut = "vvrt-scene.png";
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
  app.add_option("--no-display-out", flags->fallbackOut, "where the PNG goes when there is no display");
  app.callback([flags, plugins, &action, &app] {
    if (app.get_subcommands().empty()) {
      action = [flags, plugins]() -> int {
        const DesktopFlags& f = *flags;
        if (f.frames < 0) throw InputError("--frames: must be 0 (until closed) or more");
        engine::DesktopOptions options;
        options.frames = f.frames;
        options.screenshot = f.screenshot;
        options.windowSize = parseSize(f.window, "--window");
        if (!(f.renderScale >= 0.25f && f.renderScale <= 1.0f))
          throw InputError("--render-scale: must be in [0.25, 1]");
        options.renderScale = f.renderScale;
        if (!engine::parseStereoMode(f.stereo, options.stereo)) {
          throw InputError("--stereo: expected off, sbs or anaglyph, got '" + f.stereo + "'");
        }
        Scene scene = buildScene(f.scene);
        auto volume = std::make_shared<const Volume>(loadFlagVolume(scene, f.scene));
        if (f.scene.eye.empty() && f.scene.target.empty()) scene.camera = engine::observerCameraFor(scene, *volume);
        std::vector<std::unique_ptr<engine::DesktopExtension>> owned;
        std::vector<engine::DesktopExtension*> extensions;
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
        std::cout << "vvrt: " << r.framesRendered << " frames, median " << r.medianFrameMs << " ms\n";
        return 0;
      };
    }
  });
}

}  // namespace vvrt::cli
