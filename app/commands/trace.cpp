// `vvrt trace`: the per-ray records of the virtual screen (RENDERING.md §4–§6) as JSON — every
// sample's position, density, TF colour, corrected alpha and the composited state after it.
#include <cstdint>
#include <iostream>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "vvrt/app/commands/commands.h"
#include "vvrt/app/commands/scene_flags.h"
#include "vvrt/raycast/error.h"
#include "vvrt/raycast/image.h"
#include "vvrt/raycast/output_file.h"
#include "vvrt/raycast/tracer.h"

namespace vvrt::cli {

namespace {
// The most samples one trace may hold (docs/limits.md): about 90 MB of records in memory and
// 400 MB of JSON. Beyond it the trace is refused before anything is written.
constexpr std::uint64_t kMaxTraceSamples = 1000000;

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
  // What an image render of this ray skips as empty space (sample indices [from, to)).
  json skipped = json::array();
  for (const SkippedInterval& k : r.skipped) {
    skipped.push_back(
        {{"from", k.from},
         {"to", k.to},
         {"t0", k.t0},
         {"t1", k.t1},
         {"cells", {{k.cellLow.x, k.cellLow.y, k.cellLow.z}, {k.cellHigh.x, k.cellHigh.y, k.cellHigh.z}}}});
  }
  const glm::vec3 p = r.pixel;
  return json{{"pixel", {px, py}},
              {"origin", v3(r.origin)},
              {"direction", v3(r.direction)},
              {"hit", r.hitBox},
              {"clipped", r.clipped},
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
              {"samples", samples},
              {"skipped", skipped}};
}
void parsePixel(const std::string& text, int W, int H, int& px, int& py) {
  const auto comma = text.find(',');
  try {
    if (comma == std::string::npos) throw std::invalid_argument("");
    std::size_t a = 0, b = 0;
    px = std::stoi(text.substr(0, comma), &a);
    py = std::stoi(text.substr(comma + 1), &b);
    if (a != comma || b != text.size() - comma - 1) throw std::invalid_argument("");
  } catch (const std::exception&) {
    throw UsageError("--pixel: expected X,Y, got '" + text + "'");
  }
  if (px < 0 || py < 0 || px >= W || py >= H) {
    throw UsageError("--pixel: " + text + " is outside the " + std::to_string(W) + "x" + std::to_string(H) +
                     " virtual screen");
  }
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
        try {
          scene.virtualScreen.validate();
        } catch (const SceneError& e) {
          throw UsageError(std::string("--virtual-screen: ") + e.what());
        }
      }
      if (f.out.empty()) throw UsageError("--out: must not be empty (- is standard output)");
      const int W = scene.virtualScreen.width, H = scene.virtualScreen.height;
      int px = -1, py = -1;
      if (!f.pixel.empty()) parsePixel(f.pixel, W, H, px, py);
      if (f.out != "-") checkOutputPath(f.out, "--out");
      const Volume volume = loadFlagVolume(scene, f.scene);
      const Tracer tracer(volume, scene.transferFunction, scene.render, scene.model);
      const Camera& cam = scene.virtualScreen.camera;
      // Traced ray by ray with the samples counted, so that a trace beyond the limit is refused
      // before anything is written and memory stays bounded by the limit, not by the request.
      struct Traced {
        RayRecord record;
        int px, py, sub;
      };
      std::vector<Traced> rays;
      std::uint64_t samples = 0;
      const int k = scene.virtualScreen.supersample;
      const auto traceSub = [&](int x, int y, int sub) {
        rays.push_back({tracer.traceSubPixel(cam, W, H, x, y, k, sub), x, y, sub});
        samples += rays.back().record.samples.size();
        if (samples > kMaxTraceSamples) {
          throw InputError("trace: more than " + std::to_string(kMaxTraceSamples) +
                           " samples (the limit, docs/limits.md) at " + std::to_string(W) + "x" + std::to_string(H) +
                           " rays with step " + std::to_string(scene.render.stepVoxels) +
                           " voxels; trace one ray (--pixel), fewer rays (--virtual-screen) or a larger --step");
        }
      };
      // Super-sampled: the pixel's k² rays one after another (Tracer::traceScreen's order).
      const auto traceOne = [&](int x, int y) {
        for (int sub = 0; sub < superSampleCount(k); ++sub) traceSub(x, y, sub);
      };
      cam.validate();
      if (px >= 0) traceOne(px, py);
      else
        for (int y = 0; y < H; ++y)
          for (int x = 0; x < W; ++x) traceOne(x, y);
      json head{{"screen", {{"width", W}, {"height", H}}},
                {"camera",
                 {{"eye", v3(cam.eye)},
                  {"target", v3(cam.target)},
                  {"up", v3(cam.up)},
                  {"fov", cam.fovDegrees},
                  {"near", cam.nearCut}}},
                {"compositing", toString(scene.render.compositing)},
                {"step_voxels", scene.render.stepVoxels},
                {"voxel_size", volume.voxelSize() * scene.model.scale},
                {"volume", volume.name}};
      // With k > 1 each ray says which of its pixel's rays it is, and "pixels" holds each pixel's
      // P, the mean of its rays' (RENDERING.md §3). k = 1 writes what it always did.
      if (k > 1) head["supersample"] = k;
      // The document is written a ray at a time: {head fields..., "rays": [ray, ray, ...]}.
      const auto produce = [&](const ByteSink& sink) {
        std::string text = head.dump(1);
        text.pop_back();  // the closing brace; "rays" follows
        sink(text + ",\n \"rays\": [\n");
        for (std::size_t i = 0; i < rays.size(); ++i) {
          json ray = rayJson(rays[i].record, rays[i].px, rays[i].py);
          if (k > 1) {
            const int sub = rays[i].sub;
            ray["sub"] = sub;
            ray["through"] = {float(rays[i].px) + subPixelOffset(k, sub % k),
                              float(rays[i].py) + subPixelOffset(k, sub / k)};
          }
          sink(ray.dump(1) + (i + 1 < rays.size() ? ",\n" : "\n"));
        }
        if (k > 1) {
          const std::size_t n = std::size_t(superSampleCount(k));
          json pixels = json::array();
          for (std::size_t i = 0; i + n <= rays.size(); i += n) {
            // As superSampledPixel: summed in sub-ray order, then divided by k².
            glm::vec3 sum(0.0f);
            for (std::size_t s = 0; s < n; ++s) sum += rays[i + s].record.pixel;
            const glm::vec3 p = sum / float(n);
            pixels.push_back({{"pixel", {rays[i].px, rays[i].py}},
                              {"color", v3(p)},
                              {"rgb8", {toByte(p.x), toByte(p.y), toByte(p.z)}}});
          }
          sink("], \"pixels\": " + pixels.dump(1) + "}\n");
        } else {
          sink("]}\n");
        }
      };
      if (f.out == "-") produce([](std::string_view bytes) { std::cout << bytes; });
      else replaceFileStreaming(f.out, produce);
      return 0;
    };
  });
}

}  // namespace vvrt::cli
