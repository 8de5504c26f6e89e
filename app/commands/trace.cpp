// `vvrt trace`: the per-ray records of the virtual screen (RENDERING.md §4–§6) as JSON — every
// sample's position, density, TF colour, corrected alpha and the composited state after it.
#include <iostream>

#include <nlohmann/json.hpp>

#include "vvrt/app/commands/commands.h"
#include "vvrt/app/commands/scene_flags.h"
#include "vvrt/raycast/error.h"
#include "vvrt/raycast/image.h"
#include "vvrt/raycast/tracer.h"

namespace vvrt::cli {

namespace {
struct TraceFlags {
  SceneFlags scene;
  std::string screen;
  std::string pixel;
  std::string out = "-";
};

using nlohmann::json;
json v3(glm::vec3 v) { return json::array({v.x, v.y, v.z}); }
json v4(glm::vec4 v) { return json::array({v.x, v.y, v.z, v.w}); }

json rayJson(const RayRecord& r, int px, int py) {
  json samples = json::array();
  for (std::size_t k = 0; k < r.samples.size(); ++k) {
    const SampleRecord& s = r.samples[k];
    samples.push_back({{"k", k},
                       {"t", s.t},
                       {"position", v3(s.position)},
                       {"voxel", v3(s.voxelCoord)},
                       {"length", s.segmentLength},
                       {"density", s.density},
                       {"tf", v4(s.tfColor)},
                       {"shaded", v3(s.shadedColor)},
                       {"alpha", s.alpha},
                       {"C", v3(s.C)},
                       {"A", s.A}});
  }
  const glm::vec3 p = r.pixel;
  return json{{"pixel", {px, py}},
              {"origin", v3(r.origin)},
              {"direction", v3(r.direction)},
              {"hit", r.hitBox},
              {"t0", r.t0},
              {"t1", r.t1},
              {"entry", v3(r.entry)},
              {"exit", v3(r.exit)},
              {"segments", r.segments},
              {"terminated_at", r.terminatedAt},
              {"capped", r.capped},
              {"surface_hit", r.surfaceHit},
              {"t_hit", r.tHit},
              {"C", v3(r.C)},
              {"A", r.A},
              {"color", v3(p)},
              {"rgb8", {toByte(p.x), toByte(p.y), toByte(p.z)}},
              {"samples", samples}};
}
}  // namespace

void addTraceCommand(CLI::App& app, Action& action) {
  auto flags = std::make_shared<TraceFlags>();
  CLI::App* c = app.add_subcommand("trace", "write the virtual screen's rays, sample by sample, as JSON");
  addSceneFlags(*c, flags->scene, "virtual camera");
  c->add_option("--virtual-screen", flags->screen, "virtual screen pixels WxH (1..64 each)");
  c->add_option("--pixel", flags->pixel, "only the ray of pixel X,Y (0,0 is the top left)");
  c->add_option("--out", flags->out, "output JSON file, or - for standard output");
  c->callback([flags, &action] {
    action = [flags]() -> int {
      const TraceFlags& f = *flags;
      Scene scene = buildScene(f.scene, /*flagsMoveVirtualCamera=*/true);
      if (!f.screen.empty()) {
        const glm::ivec2 s = parseSize(f.screen, "--virtual-screen");
        scene.virtualScreen.width = s.x;
        scene.virtualScreen.height = s.y;
        scene.virtualScreen.validate();
      }
      const int W = scene.virtualScreen.width, H = scene.virtualScreen.height;
      const Volume volume = loadSceneVolume(scene.volume);
      const Tracer tracer(volume, scene.transferFunction, scene.render, scene.model);
      const Camera& cam = scene.virtualScreen.camera;
      json rays = json::array();
      if (!f.pixel.empty()) {
        const auto parts = f.pixel.find(',');
        int px = -1, py = -1;
        try {
          if (parts == std::string::npos) throw std::invalid_argument("");
          std::size_t a = 0, b = 0;
          px = std::stoi(f.pixel.substr(0, parts), &a);
          py = std::stoi(f.pixel.substr(parts + 1), &b);
          if (a != parts || b != f.pixel.size() - parts - 1) throw std::invalid_argument("");
        } catch (const std::exception&) {
          throw InputError("--pixel: expected X,Y, got '" + f.pixel + "'");
        }
        if (px < 0 || py < 0 || px >= W || py >= H) {
          throw InputError("--pixel: " + f.pixel + " is outside the " + std::to_string(W) + "x" + std::to_string(H) +
                           " virtual screen");
        }
        rays.push_back(rayJson(tracer.tracePixel(cam, W, H, px, py), px, py));
      } else {
        const auto records = tracer.traceScreen(cam, W, H);
        for (int py = 0; py < H; ++py)
          for (int px = 0; px < W; ++px) rays.push_back(rayJson(records[std::size_t(py * W + px)], px, py));
      }
      json out{{"screen", {{"width", W}, {"height", H}}},
               {"camera", {{"eye", v3(cam.eye)}, {"target", v3(cam.target)}, {"up", v3(cam.up)}, {"fov", cam.fovDegrees}}},
               {"compositing", toString(scene.render.compositing)},
               {"step_voxels", scene.render.stepVoxels},
               {"voxel_size", volume.voxelSize() * scene.model.scale},
               {"volume", volume.name},
               {"rays", rays}};
      const std::string text = out.dump(1) + "\n";
      if (f.out == "-") std::cout << text;
      else writeFileAtomic(f.out, text);
      return 0;
    };
  });
}

}  // namespace vvrt::cli
