// `vvrt bench`: the speed–accuracy trade of a scene on the CPU tracer or (--backend gl) the live
// GLSL raycaster, headless. For each image size it renders a converged reference once with the
// CPU tracer (a tiny step, no early termination, everything else as the scene says), then times
// each configuration of step and early termination and measures its error against that
// reference. Owns the sweep, the timing and the report (table and CSV); the rendering is the
// tracer's or VolumePass's, the error statistics are compareImages()'s.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "vvrt/app/commands/commands.h"
#include "vvrt/app/commands/scene_flags.h"
#include "vvrt/engine/render/headless.h"
#include "vvrt/raycast/error.h"
#include "vvrt/raycast/image.h"
#include "vvrt/raycast/tracer.h"

namespace vvrt::cli {

namespace {

struct BenchFlags {
  SceneFlags scene;
  std::string steps = "0.25,0.5,1,2,4,8";
  std::string cutoffs = "0.9,0.95,0.99";
  std::string sizes;  // empty: the scene's image size
  float ertStep = 1.0f;
  float referenceStep = 0.0625f;
  int runs = 5;
  int warmup = 1;
  int threads = 0;
  bool full = false;
  std::string csv;
  std::string backend = "cpu";
  std::string glFilter = "hardware";
};

// One timed configuration: the sweep only moves step and early termination.
struct Config {
  float step = 1.0f;
  bool ert = false;
  float cutoff = 0.0f;  // meaningful only with ert
};

struct Row {
  glm::ivec2 size{0};
  Config config;
  double medianMs = 0, minMs = 0;
  std::uint64_t samples = 0;
  std::uint64_t cappedRays = 0;
  ImageError error;
};

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, ',')) parts.push_back(part);
  if (!text.empty() && text.back() == ',') parts.push_back("");
  return parts;
}

// A comma list of finite numbers in (lo, hi] (or [lo, hi] with loInclusive); the message names `flag`.
std::vector<float> parseFloatList(const std::string& text, const std::string& flag, float lo, float hi,
                                  bool loInclusive, const std::string& rangeText) {
  const auto parts = splitList(text);
  if (parts.empty()) throw UsageError(flag + ": expected a comma-separated list of numbers, got '" + text + "'");
  std::vector<float> values;
  for (const std::string& p : parts) {
    std::size_t used = 0;
    float v = 0;
    try {
      v = std::stof(p, &used);
    } catch (...) {
      used = 0;
    }
    if (used == 0 || used != p.size() || !std::isfinite(v)) {
      throw UsageError(flag + ": '" + p + "' in '" + text + "' is not a number");
    }
    const bool aboveLo = loInclusive ? v >= lo : v > lo;
    if (!aboveLo || v > hi) throw UsageError(flag + ": " + p + " is outside " + rangeText);
    values.push_back(v);
  }
  return values;
}

std::vector<glm::ivec2> parseSizeList(const std::string& text) {
  const auto parts = splitList(text);
  if (parts.empty()) throw UsageError("--sizes: expected a comma-separated list of WxH, got '" + text + "'");
  std::vector<glm::ivec2> sizes;
  for (const std::string& p : parts) sizes.push_back(parseSize(p, "--sizes"));
  return sizes;
}

// The configurations to time. Default: the step sweep without early termination, then the
// cutoff sweep at one step; --full: every step with every termination setting. Early termination
// only exists for Accumulate (RENDERING.md §6), so other methods get the step sweep alone.
std::vector<Config> makeConfigs(const std::vector<float>& steps, const std::vector<float>& cutoffs, float ertStep,
                                bool full, bool ertApplies) {
  std::vector<Config> configs;
  for (float s : steps) {
    configs.push_back({s, false, 0.0f});
    if (full && ertApplies)
      for (float c : cutoffs) configs.push_back({s, true, c});
  }
  if (!full && ertApplies)
    for (float c : cutoffs) configs.push_back({ertStep, true, c});
  return configs;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string sizeText(glm::ivec2 s) { return std::to_string(s.x) + "x" + std::to_string(s.y); }

// Shortest round-trip-ish text for a float flag value (0.25, not 0.250000).
std::string numberText(double v, int precision = 6) {
  std::ostringstream os;
  os << std::setprecision(precision) << v;
  return os.str();
}

std::string psnrText(double psnr) { return std::isfinite(psnr) ? numberText(psnr, 6) : "inf"; }

double samplesPerSecond(const Row& r) { return r.medianMs > 0 ? double(r.samples) / (r.medianMs / 1000.0) : 0.0; }

double fractionOver1(const Row& r) {
  return r.error.pixels ? double(r.error.pixelsOver1) / double(r.error.pixels) : 0.0;
}

const char* kCsvHeader =
    "size,step,ert,cutoff,median_ms,min_ms,samples,samples_per_second,rmse,max_abs,psnr,pixels_over_1,"
    "fraction_over_1\n";

std::string csvText(const std::vector<Row>& rows) {
  std::ostringstream os;
  os << kCsvHeader;
  for (const Row& r : rows) {
    os << sizeText(r.size) << ',' << numberText(r.config.step) << ',' << (r.config.ert ? "on" : "off") << ','
       << (r.config.ert ? numberText(r.config.cutoff) : "") << ',' << numberText(r.medianMs, 8) << ','
       << numberText(r.minMs, 8) << ',' << r.samples << ',' << numberText(samplesPerSecond(r), 8) << ','
       << numberText(r.error.rmse, 8) << ',' << numberText(r.error.maxAbs, 8) << ',' << psnrText(r.error.psnr) << ','
       << r.error.pixelsOver1 << ',' << numberText(fractionOver1(r), 8) << '\n';
  }
  return os.str();
}

void printTableHeader() {
  std::printf("%-10s %6s %5s %6s %10s %10s %12s %9s %10s %9s %8s %9s %8s\n", "size", "step", "ert", "cutoff",
              "median ms", "min ms", "samples", "Msamp/s", "rmse", "max abs", "psnr dB", "px >1/255", "fraction");
}

void printRow(const Row& r) {
  const std::string cutoff = r.config.ert ? numberText(r.config.cutoff, 4) : "-";
  std::printf("%-10s %6g %5s %6s %10.1f %10.1f %12llu %9.2f %10.3g %9.3g %8s %9zu %7.3f%%%s\n",
              sizeText(r.size).c_str(), double(r.config.step), r.config.ert ? "on" : "off", cutoff.c_str(), r.medianMs,
              r.minMs, static_cast<unsigned long long>(r.samples), samplesPerSecond(r) / 1e6, r.error.rmse,
              r.error.maxAbs, psnrText(r.error.psnr).c_str(), r.error.pixelsOver1, 100.0 * fractionOver1(r),
              r.cappedRays ? "  (capped rays)" : "");
  std::fflush(stdout);
}

// An 8-bit RGB image (row 0 at the top) as display values v/255.
Image imageFromRgb8(const std::vector<std::uint8_t>& rgb, glm::ivec2 size) {
  Image image(size.x, size.y);
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    image.pixels[i] = glm::vec3(float(rgb[3 * i]), float(rgb[3 * i + 1]), float(rgb[3 * i + 2])) / 255.0f;
  }
  return image;
}

// The reference render prints its progress in tenths: it may take many seconds.
Image renderReference(const Tracer& tracer, const Camera& camera, glm::ivec2 size, int threads, RenderStats& stats) {
  std::atomic<int> lastTenth{0};
  ImageRenderOptions options;
  options.threads = threads;
  options.progress = [&lastTenth, size](float fraction) {
    const int tenth = int(fraction * 10.0f);
    int seen = lastTenth.load();
    // Only the worker that moves the counter prints, so each tenth appears once.
    while (tenth > seen) {
      if (lastTenth.compare_exchange_weak(seen, tenth)) {
        std::fprintf(stderr, "\rvvrt bench: reference %s: %3d%%", sizeText(size).c_str(), tenth * 10);
        std::fflush(stderr);
        break;
      }
    }
  };
  Image image = tracer.render(camera, size.x, size.y, options, &stats);
  std::fprintf(stderr, "\n");
  return image;
}

int runBench(const BenchFlags& f) {
  // Check every flag before the (long) reference renders.
  if (f.threads < 0) throw UsageError("--threads: must be 0 (all cores) or more, got " + std::to_string(f.threads));
  if (f.runs < 1) throw UsageError("--runs: must be at least 1, got " + std::to_string(f.runs));
  if (f.warmup < 0) throw UsageError("--warmup: must be 0 or more, got " + std::to_string(f.warmup));
  if (f.backend != "cpu" && f.backend != "gl")
    throw UsageError("--backend: expected cpu or gl, got '" + f.backend + "'");
  if (f.glFilter != "exact" && f.glFilter != "hardware")
    throw UsageError("--gl-filter: expected exact or hardware, got '" + f.glFilter + "'");
  const bool gl = f.backend == "gl";
  const std::vector<float> steps = parseFloatList(f.steps, "--steps", 0.0f, 1e6f, false, "(0, 1e6] voxels");
  const std::vector<float> cutoffs = parseFloatList(f.cutoffs, "--cutoffs", 0.0f, 1.0f, true, "[0, 1]");
  if (!(f.ertStep > 0.0f) || !std::isfinite(f.ertStep)) {
    throw UsageError("--ert-step: must be a positive number of voxels, got " + numberText(f.ertStep));
  }
  if (!(f.referenceStep > 0.0f) || !std::isfinite(f.referenceStep)) {
    throw UsageError("--reference-step: must be a positive number of voxels, got " + numberText(f.referenceStep));
  }
  const Scene scene = buildScene(f.scene);
  const std::vector<glm::ivec2> sizes =
      f.sizes.empty() ? std::vector<glm::ivec2>{scene.imageSize} : parseSizeList(f.sizes);
  for (glm::ivec2 s : sizes) {
    if (s.x > 16384 || s.y > 16384) throw UsageError("--sizes: " + sizeText(s) + " is larger than 16384x16384");
  }
  if (f.scene.step || !f.scene.ert.empty() || f.scene.cutoff) {
    std::cerr << "vvrt bench: note: --step, --ert and --cutoff are replaced by the sweep (--steps, --cutoffs, "
                 "--ert-step)\n";
  }
  const float smallestStep = std::min(*std::min_element(steps.begin(), steps.end()), f.ertStep);
  if (f.referenceStep >= smallestStep) {
    std::cerr << "vvrt bench: warning: --reference-step " << f.referenceStep << " is not below the smallest step "
              << smallestStep << "; errors of the smallest steps mean little\n";
  }
  // Fail on an unwritable CSV now, not after the sweep.
  if (!f.csv.empty()) {
    try {
      writeFileAtomic(f.csv, kCsvHeader);
    } catch (const InputError& e) {
      throw InputError(std::string("--csv: ") + e.what());
    }
  }

  const bool ertApplies = scene.render.compositing == Compositing::Accumulate;
  const std::vector<Config> configs = makeConfigs(steps, cutoffs, f.ertStep, f.full, ertApplies);

  const Volume volume = loadFlagVolume(scene, f.scene);
  if (volume.sanitizedVoxels > 0) {
    std::cerr << "vvrt bench: " << volume.name << ": " << volume.sanitizedVoxels
              << " NaN/Inf voxels set to density 0\n";
  }
  std::printf(
      "vvrt bench: %s (%dx%dx%d %s), %s, lighting %s; %s; %d timed runs + %d warm-up per configuration; "
      "reference step %g voxels, no early termination (CPU tracer)\n",
      volume.name.c_str(), volume.dims().x, volume.dims().y, volume.dims().z, toString(volume.dtype()),
      toString(scene.render.compositing), scene.render.lighting ? "on" : "off",
      gl ? ("GL (" + f.glFilter + " reads), errors of the 8-bit images").c_str() : "CPU tracer", f.runs, f.warmup,
      double(f.referenceStep));
  if (!ertApplies) {
    std::printf("vvrt bench: early termination applies to accumulate only; sweeping the step alone\n");
  }

  std::vector<Row> rows;
  for (glm::ivec2 size : sizes) {
    // The converged reference for this size (RENDERING.md §8: step → 0, opacity correction as set).
    RenderSettings referenceSettings = scene.render;
    referenceSettings.stepVoxels = f.referenceStep;
    referenceSettings.earlyTermination = false;
    referenceSettings.validate();
    const Tracer referenceTracer(volume, scene.transferFunction, referenceSettings, scene.model);
    RenderStats referenceStats;
    Image reference = renderReference(referenceTracer, scene.camera, size, f.threads, referenceStats);
    // The GL image is 8-bit: its error is measured against the reference as 8-bit too (as
    // scripts/vtk_compare.sh measures VTK's PNGs), so a perfect GL image scores 0.
    if (gl) reference = imageFromRgb8(toRgb8(reference), size);
    std::printf("reference %s: %.1f ms, %llu samples%s\n", sizeText(size).c_str(), referenceStats.renderMs,
                static_cast<unsigned long long>(referenceStats.samples),
                referenceStats.cappedRays ? " (WARNING: rays hit the segment cap; not converged)" : "");
    printTableHeader();

    for (const Config& config : configs) {
      RenderSettings settings = scene.render;
      settings.stepVoxels = config.step;
      settings.earlyTermination = config.ert;
      if (config.ert) settings.opacityCutoff = config.cutoff;
      settings.validate();
      if (gl) {
        Scene s = scene;
        s.render = settings;
        s.imageSize = size;
        const engine::GlImage glImage =
            engine::renderVolumeHeadless(s, volume, {}, f.runs, f.glFilter == "hardware", f.warmup);
        Row row;
        row.size = size;
        row.config = config;
        row.medianMs = glImage.frameMs;
        row.minMs = glImage.frameMinMs;
        row.error = compareImages(imageFromRgb8(glImage.rgb, size), reference);
        rows.push_back(row);
        printRow(row);
        if (!f.csv.empty()) writeFileAtomic(f.csv, csvText(rows));
        continue;
      }
      const Tracer tracer(volume, scene.transferFunction, settings, scene.model);
      ImageRenderOptions options;
      options.threads = f.threads;
      Image image;
      RenderStats stats;
      for (int i = 0; i < f.warmup; ++i) image = tracer.render(scene.camera, size.x, size.y, options, &stats);
      std::vector<double> times;
      for (int i = 0; i < f.runs; ++i) {
        image = tracer.render(scene.camera, size.x, size.y, options, &stats);
        times.push_back(stats.renderMs);
      }
      Row row;
      row.size = size;
      row.config = config;
      row.medianMs = median(times);
      row.minMs = *std::min_element(times.begin(), times.end());
      row.samples = stats.samples;  // the same every run: the image is deterministic
      row.cappedRays = stats.cappedRays;
      row.error = compareImages(image, reference);
      rows.push_back(row);
      printRow(row);
      // Rewritten after each row, so an interrupted sweep keeps what it measured.
      if (!f.csv.empty()) writeFileAtomic(f.csv, csvText(rows));
    }
  }
  if (!f.csv.empty()) std::printf("vvrt bench: wrote %s (%zu rows)\n", f.csv.c_str(), rows.size());
  return 0;
}

}  // namespace

void addBenchCommand(CLI::App& app, Action& action) {
  auto flags = std::make_shared<BenchFlags>();
  CLI::App* c =
      app.add_subcommand("bench",
                         "measure the speed-accuracy trade of a scene: time and error against a converged reference "
                         "for a sweep of steps and early-termination cutoffs");
  addSceneFlags(*c, flags->scene, "camera");
  c->add_option("--steps", flags->steps, "steps to sweep, in voxels (comma list)")->capture_default_str();
  c->add_option("--cutoffs", flags->cutoffs, "early-termination cutoffs to sweep (comma list)")->capture_default_str();
  c->add_option("--ert-step", flags->ertStep, "step of the cutoff sweep (without --full)")->capture_default_str();
  c->add_option("--sizes", flags->sizes, "image sizes WxH (comma list; default: the scene's size)");
  c->add_option("--runs", flags->runs, "timed runs per configuration (median and min reported)")->capture_default_str();
  c->add_option("--warmup", flags->warmup, "untimed runs before them")->capture_default_str();
  c->add_option("--reference-step", flags->referenceStep, "step of the converged reference, in voxels")
      ->capture_default_str();
  c->add_option("--threads", flags->threads, "worker threads (0: all cores)")->capture_default_str();
  c->add_flag("--full", flags->full, "every step with every termination setting (default: two separate sweeps)");
  c->add_option("--csv", flags->csv, "write the results as CSV");
  c->add_option("--backend", flags->backend,
                "cpu (the reference tracer) or gl (the live GLSL raycaster, headless; samples are not counted)")
      ->capture_default_str();
  c->add_option("--gl-filter", flags->glFilter,
                "GL volume reads: hardware (GL_LINEAR, the live view's) or exact (8 fetches, matches cpu)")
      ->capture_default_str();
  c->callback([flags, &action] { action = [flags]() -> int { return runBench(*flags); }; });
}

}  // namespace vvrt::cli
