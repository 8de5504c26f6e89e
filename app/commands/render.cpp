// `vvrt render`: the image from the scene's camera (CPU tracer), as PNG, with optional stats.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "vvrt/app/commands/commands.h"
#include "vvrt/app/commands/scene_flags.h"
#include "vvrt/app/commands/terminal_text.h"
#include "vvrt/engine/desktop/scene_view.h"
#include "vvrt/engine/render/headless.h"
#include "vvrt/engine/scene/cpu_scene_view.h"
#include "vvrt/engine/scene/teaching_scene.h"
#include "vvrt/raycast/error.h"
#include "vvrt/raycast/image.h"
#include "vvrt/raycast/mesh_scene.h"
#include "vvrt/raycast/output_file.h"
#include "vvrt/raycast/tracer.h"

namespace vvrt::cli {

namespace {
struct RenderFlags {
  SceneFlags scene;
  std::string backend = "cpu";
  std::string out = "vvrt.png";
  std::string stats;
  std::string saveScene;
  int threads = 0;
  int frames = 1;
  int warmup = 0;
  std::string view = "volume";
  std::string stereo = "off";
  std::string glFilter = "exact";
  std::string selectPixel;  // --select-pixel X,Y (the scene view)
};
// Every flag and every output path is checked before any work (and before the GL engine
// prints its first line): a mistake costs nothing and leaves no file behind.
void checkRenderFlags(const RenderFlags& f) {
  if (f.backend != "cpu" && f.backend != "gl")
    throw UsageError("--backend: expected cpu or gl, got '" + f.backend + "'");
  if (f.threads < 0) throw UsageError("--threads: must be 0 (all cores) or more");
  if (f.frames < 1) throw UsageError("--frames: must be at least 1");
  if (f.warmup < 0) throw UsageError("--warmup: must be 0 or more");
  if (f.warmup > 0 && (f.backend != "cpu" || f.view != "volume" || f.stereo != "off"))
    throw UsageError("--warmup: only for the CPU tracer's image (--backend cpu, --view volume)");
  if (f.view != "volume" && f.view != "scene")
    throw UsageError("--view: expected volume or scene, got '" + f.view + "'");
  engine::StereoMode stereo;
  if (!engine::parseStereoMode(f.stereo, stereo))
    throw UsageError("--stereo: expected off, sbs or anaglyph, got '" + f.stereo + "'");
  if (f.glFilter != "exact" && f.glFilter != "hardware")
    throw UsageError("--gl-filter: expected exact or hardware, got '" + f.glFilter + "'");
  if (!f.selectPixel.empty() && f.view != "scene")
    throw UsageError("--select-pixel: only with --view scene (it picks a pixel of the virtual screen)");
  if (f.out.empty()) throw UsageError("--out: must not be empty");
  const std::vector<std::pair<std::string, std::string>> outputs = {
      {"--out", f.out}, {"--stats", f.stats}, {"--save-scene", f.saveScene}};
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    if (outputs[i].second.empty()) continue;
    for (std::size_t j = 0; j < i; ++j) {
      if (!outputs[j].second.empty() && sameOutputFile(outputs[i].second, outputs[j].second)) {
        throw UsageError(outputs[j].first + " and " + outputs[i].first + " name the same file '" + outputs[i].second +
                         "'; each output needs its own");
      }
    }
    checkOutputPath(outputs[i].second, outputs[i].first);
  }
}

// The volume as --stats reports it: what was loaded, and what the file says about it that the
// render does not use yet (which frame of several, the orientation in patient space).
nlohmann::json volumeStats(const Volume& volume) {
  nlohmann::json v{{"name", volume.name},
                   {"dims", {volume.dims().x, volume.dims().y, volume.dims().z}},
                   {"spacing", {volume.spacing().x, volume.spacing().y, volume.spacing().z}},
                   {"dtype", toString(volume.dtype())},
                   {"bytes", volume.bytes()},
                   {"sanitized_voxels", volume.sanitizedVoxels},
                   {"frame", volume.frame},
                   {"frame_count", volume.frameCount}};
  const VolumeOrientation& o = volume.orientation;
  if (o.known) {
    nlohmann::json axes = nlohmann::json::array();
    for (int i = 0; i < 3; ++i) axes.push_back({o.axes[i].x, o.axes[i].y, o.axes[i].z});
    v["orientation"] = {
        {"space", o.space}, {"source", o.source}, {"axes", axes}, {"origin", {o.origin.x, o.origin.y, o.origin.z}}};
  } else {
    v["orientation"] = nullptr;
  }
  return v;
}

// --select-pixel X,Y: a pixel of the virtual screen.
glm::ivec2 selectedPixel(const std::string& text, const VirtualScreen& screen) {
  int x = 0, y = 0;
  char comma = 0, rest = 0;
  if (std::sscanf(text.c_str(), " %d %c %d %c", &x, &comma, &y, &rest) != 3 || comma != ',')
    throw UsageError("--select-pixel: expected X,Y, got '" + text + "'");
  if (x < 0 || y < 0 || x >= screen.width || y >= screen.height)
    throw UsageError("--select-pixel: " + text + " is outside the " + std::to_string(screen.width) + "x" +
                     std::to_string(screen.height) + " virtual screen");
  return {x, y};
}

int renderWithGl(const RenderFlags& f, const Scene& scene, const Volume& volume, const std::vector<MeshAsset>& meshes,
                 double loadMs) {
  engine::HeadlessGeometry geometry;
  geometry.meshes = &meshes;
  const engine::GlImage image =
      engine::renderVolumeHeadless(scene, volume, geometry, f.frames, f.glFilter == "hardware");
  writePngRgb8(f.out, image.width, image.height, image.rgb);
  if (!f.saveScene.empty()) saveScene(f.saveScene, scene);
  if (!f.stats.empty()) {
    nlohmann::json j{{"backend", "gl"},
                     {"render_ms", image.frameMs},
                     {"render_cpu_ms", image.frameCpuMs},
                     {"load_ms", loadMs},
                     {"rays", std::uint64_t(image.width) * std::uint64_t(image.height)},
                     {"gl", image.glInfo},
                     {"volume", volumeStats(volume)},
                     {"image", {{"width", image.width}, {"height", image.height}, {"path", f.out}}}};
    writeFileAtomic(f.stats, j.dump(2) + "\n");
  }
  std::cout << "vvrt: wrote " << terminalSafe(f.out) << " (" << image.width << "x" << image.height << ", "
            << terminalSafe(volume.name) << ", gl " << image.frameMs << " ms on " << image.glInfo << ")\n";
  return 0;
}

}  // namespace

void addRenderCommand(CLI::App& app, Action& action) {
  auto flags = std::make_shared<RenderFlags>();
  CLI::App* c = app.add_subcommand("render", "render the scene's camera view to a PNG");
  addSceneFlags(*c, flags->scene, "camera");
  c->add_option("--backend", flags->backend, "cpu (the reference tracer) or gl (the live GLSL raycaster, headless)");
  c->add_option("--threads", flags->threads, "worker threads (0: all cores)");
  c->add_option("--out", flags->out, "output PNG");
  c->add_option("--frames", flags->frames, "render N times and report the median time (benchmarks)");
  c->add_option("--warmup", flags->warmup,
                "render N untimed frames first, so the timed ones are warm (caches, the image's pages), as a "
                "benchmark's frames in one process are (--backend cpu)");
  c->add_option("--view", flags->view,
                "volume (the camera's image) or scene (an observer's view of the whole teaching scene; cpu: Embree and "
                "the tracer)");
  c->add_option("--stereo", flags->stereo, "off, sbs (side by side) or anaglyph (red-cyan); GL");
  c->add_option("--gl-filter", flags->glFilter,
                "GL volume reads: exact (8 fetches, matches cpu) or hardware (GL_LINEAR, fast)");
  c->add_option("--select-pixel", flags->selectPixel,
                "--view scene: show only this virtual-screen pixel's ray, X,Y (0,0 the top left), with its samples and "
                "the empty space skipping jumps over");
  c->add_option("--stats", flags->stats, "write timing and counts as JSON");
  c->add_option("--save-scene", flags->saveScene, "also write the effective scene as JSON");
  c->callback([flags, &action] {
    action = [flags]() -> int {
      const RenderFlags& f = *flags;
      checkRenderFlags(f);
      Scene scene = buildScene(f.scene);
      const auto loadStart = std::chrono::steady_clock::now();
      Volume volume = loadFlagVolume(scene, f.scene);
      const double loadMs =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - loadStart).count();
      engine::StereoMode stereo;
      engine::parseStereoMode(f.stereo, stereo);  // checked above
      if (f.view == "scene" && f.scene.eye.empty() && f.scene.target.empty()) {
        scene.camera = engine::observerCameraFor(scene, volume);
      }
      std::optional<glm::ivec2> selected;
      if (!f.selectPixel.empty()) selected = selectedPixel(f.selectPixel, scene.virtualScreen);
      if (f.view == "scene" && f.backend == "cpu") {
        if (stereo != engine::StereoMode::Off)
          throw UsageError("--stereo: the CPU scene view is one view; use --backend gl for stereo");
        // The teaching scene through Embree and the tracer (cpu_scene_view.h).
        const auto shared = std::make_shared<const Volume>(std::move(volume));
        engine::CpuSceneView view;
        std::vector<double> times;
        for (int i = 0; i < f.frames; ++i) {
          engine::CpuSceneViewOptions options;
          options.threads = f.threads;
          options.scene.selectedPixel = selected;
          view = engine::renderSceneViewCpu(scene, shared, options);
          times.push_back(view.totalMs);
        }
        std::sort(times.begin(), times.end());
        writePng(f.out, view.image);
        if (!f.saveScene.empty()) saveScene(f.saveScene, scene);
        if (!f.stats.empty()) {
          nlohmann::json j{{"backend", "cpu"},
                           {"view", f.view},
                           {"render_ms", times[times.size() / 2]},
                           {"load_ms", loadMs},
                           {"shapes", view.shapes},
                           {"bvh_ms", view.bvhMs},
                           {"geometry_pixels", view.geometryPixels},
                           {"image", {{"width", view.image.width}, {"height", view.image.height}, {"path", f.out}}}};
          writeFileAtomic(f.stats, j.dump(2) + "\n");
        }
        std::cout << "vvrt: wrote " << terminalSafe(f.out) << " (" << view.image.width << "x" << view.image.height
                  << ", scene view, cpu " << times[times.size() / 2] << " ms, " << view.shapes << " shapes)\n";
        return 0;
      }
      if (f.view == "scene" || stereo != engine::StereoMode::Off) {
        const auto shared = std::make_shared<const Volume>(std::move(volume));
        const engine::SceneViewImage image =
            engine::renderSceneView(scene, shared, stereo, 0.064f, f.frames, f.view == "scene", selected);
        writePngRgb8(f.out, image.width, image.height, image.rgb);
        if (!f.stats.empty()) {
          nlohmann::json j{
              {"backend", "gl"},    {"view", f.view},
              {"stereo", f.stereo}, {"render_ms", image.frameMs},
              {"load_ms", loadMs},  {"image", {{"width", image.width}, {"height", image.height}, {"path", f.out}}}};
          writeFileAtomic(f.stats, j.dump(2) + "\n");
        }
        std::cout << "vvrt: wrote " << terminalSafe(f.out) << " (" << image.width << "x" << image.height << ", "
                  << f.view << " view, " << image.frameMs << " ms)\n";
        return 0;
      }
      // The meshes (RENDERING.md §10): the scene's, and --mesh files.
      const std::vector<MeshAsset> meshes = loadSceneMeshes(scene.meshes);
      if (f.backend == "gl") {
        if (scene.virtualScreen.supersample > 1)
          std::cerr << "vvrt: --backend gl casts one ray per pixel; super-sampling (--supersample) is the CPU "
                       "tracer's\n";
        return renderWithGl(f, scene, volume, meshes, loadMs);
      }
      const Tracer tracer(volume, scene.transferFunction, scene.render, scene.model);
      ImageRenderOptions options;
      options.threads = f.threads;
      options.supersample = scene.virtualScreen.supersample;
      // On the CPU, Embree finds each pixel's nearest triangle: t_g cuts the ray, G stands behind.
      std::unique_ptr<MeshScene> meshScene;
      MeshLayer meshLayer;
      double layerMs = 0;
      if (!meshes.empty()) {
        if (options.supersample > 1) {
          // The mesh layer holds one t_g and G per pixel, not per sub-ray.
          std::cerr << "vvrt: super-sampling an image with meshes is not supported yet; one ray per pixel\n";
          options.supersample = 1;
        }
        meshScene = std::make_unique<MeshScene>(meshes);
        const auto layerStart = std::chrono::steady_clock::now();
        meshLayer = meshScene->layer(scene.camera, scene.imageSize.x, scene.imageSize.y, scene.render, f.threads);
        layerMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - layerStart).count();
        options.geometry = meshLayer.view();
      }
      RenderStats stats;
      Image image;
      // Each frame's wall time and the process's CPU time over it (the tracer's clocks; neither
      // counts the first render's macro-cell grid, prepare_ms).
      std::vector<double> times, cpuTimes;
      double prepareMs = 0;
      for (int i = 0; i < f.warmup + f.frames; ++i) {
        image = tracer.render(scene.camera, scene.imageSize.x, scene.imageSize.y, options, &stats);
        prepareMs += stats.prepareMs;
        if (i < f.warmup) continue;
        times.push_back(stats.renderMs);
        cpuTimes.push_back(stats.renderCpuMs);
      }
      const std::vector<double> frameMs = times, frameCpuMs = cpuTimes;
      std::sort(times.begin(), times.end());
      std::sort(cpuTimes.begin(), cpuTimes.end());
      stats.renderMs = times[times.size() / 2];
      writePng(f.out, image);
      if (!f.saveScene.empty()) saveScene(f.saveScene, scene);
      if (stats.cappedRays > 0) {
        std::cerr << "vvrt: " << stats.cappedRays << " rays hit the cap of " << scene.render.maxSegments
                  << " samples; their step was widened to cover the volume\n";
      }
      if (!f.stats.empty()) {
        nlohmann::json j{
            {"render_ms", stats.renderMs},
            {"render_cpu_ms", cpuTimes[cpuTimes.size() / 2]},
            {"frames_ms", frameMs},
            {"frames_cpu_ms", frameCpuMs},
            {"prepare_ms", prepareMs},
            {"load_ms", loadMs},
            {"rays", stats.rays},
            {"samples", stats.samples},
            {"samples_per_second", stats.renderMs > 0 ? double(stats.samples) / (stats.renderMs / 1000.0) : 0.0},
            {"capped_rays", stats.cappedRays},
            {"threads", stats.threads},
            {"bytes", stats.bytes},
            {"simd", toString(stats.simdPath)},
            {"volume", volumeStats(volume)},
            {"image", {{"width", image.width}, {"height", image.height}, {"path", f.out}}}};
        if (meshScene) {
          j["meshes"] = {{"count", meshes.size()},
                         {"triangles", meshScene->triangleCount()},
                         {"bvh_ms", meshScene->buildMs()},
                         {"layer_ms", layerMs},
                         {"pixels_hit", meshLayer.hits}};
        }
        writeFileAtomic(f.stats, j.dump(2) + "\n");
      }
      std::cout << "vvrt: wrote " << terminalSafe(f.out) << " (" << image.width << "x" << image.height << ", "
                << terminalSafe(volume.name) << ", " << stats.renderMs << " ms)\n";
      return 0;
    };
  });
}

}  // namespace vvrt::cli
