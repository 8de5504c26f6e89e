// The scenarios: open tasks with a goal, and their checks (some with the CPU tracer).
#include <algorithm>
#include <cmath>

#include "vvrt/raycast/error.h"
#include "vvrt/raycast/tracer.h"
#include "vvrt/ui/model/tutorial.h"
#include "vvrt/ui/model/tutorial_checks.h"

namespace vvrt::ui {

const std::vector<ScenarioInfo>& scenarios() {
  static const std::vector<ScenarioInfo> list = {
      {"surface", "Show only the surface",
       "Make the picture show the outer surface of the object and nothing behind or inside it.",
       "First hit draws an iso-surface. With Accumulate, a transfer function that is transparent up to the surface's "
       "density and opaque from there on stops every ray right where it meets the surface.",
       true},
      {"densest", "Show only the densest part",
       "Make everything transparent except the densest fifth of the object's voxels.",
       "Look at the histogram: the densest voxels are at the right end. Give every lower density opacity 0, or use "
       "First hit with a high density matching value.",
       false},
      {"faster", "Three times faster, no visible change",
       "Make the picture at least three times cheaper to compute (three times fewer samples) without a visible "
       "difference (RMSE at most 2/255 against the picture at the start).",
       "Early ray termination skips what cannot be seen; a larger step takes fewer samples, and opacity correction "
       "keeps the look the same.",
       true},
      {"fewer-samples-ert", "Fewer samples with early termination",
       "Take at least 1.5 times fewer samples without changing the sample distance or the look of the picture (RMSE "
       "at most 2/255).",
       "Early ray termination stops rays that are already opaque; its cutoff decides how opaque is opaque enough.",
       true},
      {"match-picture", "Recreate the picture",
       "The reference picture was made from this scene by changing one setting. Find it and reproduce the picture "
       "(RMSE at most 2/255).",
       "Try the compositing methods.", true},
  };
  return list;
}

Image scenarioImage(const TutorialState& state, const Volume& volume, const ScenarioOptions& options,
                    RenderStats* stats) {
  const VirtualScreen& vs = state.scene.virtualScreen;
  const int longSide = std::max(1, options.imageSize);
  int w = longSide, h = longSide;
  if (vs.width >= vs.height) h = std::max(1, int(std::lround(double(longSide) * vs.height / vs.width)));
  else w = std::max(1, int(std::lround(double(longSide) * vs.width / vs.height)));
  const Tracer tracer(volume, state.scene.transferFunction, state.scene.render, state.scene.model);
  ImageRenderOptions ro;
  ro.threads = options.threads;
  return tracer.render(vs.camera, w, h, ro, stats);
}

namespace {

const ScenarioInfo& findScenario(const std::string& id) {
  for (const auto& s : scenarios())
    if (s.id == id) return s;
  std::string known;
  for (const auto& s : scenarios()) known += (known.empty() ? "" : ", ") + s.id;
  throw InputError("unknown scenario '" + id + "' (known: " + known + ")");
}

// Lower edge of the density above which the densest `fraction` of the non-empty voxels lie
// (non-empty: outside the bins the histogram view hides by default).
float densestThreshold(const Volume& volume, double fraction, std::uint64_t& nonEmpty) {
  const auto& bins = volume.histogram();
  const HistogramView view = histogramView(bins);
  nonEmpty = view.totalCount - view.hiddenCount;
  if (bins.empty() || nonEmpty == 0) return 1.0f;
  const double want = fraction * double(nonEmpty);
  double sum = 0;
  for (std::size_t i = bins.size(); i-- > 0;) {
    if (view.hidden[i]) break;
    sum += double(bins[i]);
    if (sum >= want) return float(i) / float(bins.size());
  }
  return float(view.firstShownBin) / float(bins.size());
}

}  // namespace

ScenarioRun::ScenarioRun(const std::string& id, const TutorialState& start, const Volume& volume,
                         ScenarioOptions options)
    : info_(findScenario(id)), start_(start), options_(options), volumeName_(volume.name) {
  if (id == "faster" || id == "fewer-samples-ert") {
    RenderStats stats;
    reference_ = scenarioImage(start_, volume, options_, &stats);
    referenceSamples_ = stats.samples;
    referenceMs_ = stats.renderMs;
  } else if (id == "match-picture") {
    // The hidden change: another compositing method.
    targetSettings_ = start_.scene.render;
    targetSettings_.compositing =
        start_.scene.render.compositing == Compositing::Maximum ? Compositing::Average : Compositing::Maximum;
    TutorialState target = start_;
    target.scene.render = targetSettings_;
    reference_ = scenarioImage(target, volume, options_);
  }
}

ScenarioResult ScenarioRun::check(const TutorialState& now, const Volume& volume) const {
  ScenarioResult r;
  if (volume.name != volumeName_ || !sameVolume(now.scene.volume, start_.scene.volume)) {
    r.message = "the dataset changed since the scenario started: load " + start_.scene.volume.source + " again";
    return r;
  }
  const RenderSettings& s = now.scene.render;
  const TransferFunction& tf = now.scene.transferFunction;
  const std::string& id = info_.id;

  if (id == "surface") {
    if (s.compositing == Compositing::First) {
      r.passed = true;
      r.message =
          "First hit stops every ray at the density " + formatNumber(s.isoValue, 2) + ": the picture is that surface";
      return r;
    }
    if (s.compositing != Compositing::Accumulate) {
      r.message = std::string(s.compositing == Compositing::Maximum ? "Maximum" : "Average") +
                  " mixes every depth along the ray: no surface. Try First, or Accumulate with an opaque surface";
      return r;
    }
    // Accumulate: trace a grid of rays; a surface picture turns each ray that shows something
    // opaque right after the ray's first contact with visible material.
    const Tracer tracer(volume, tf, s, now.scene.model);
    const int n = std::max(2, options_.surfaceGrid);
    const float depth = options_.surfaceDepthVoxels * volume.voxelSize() * now.scene.model.scale;
    int visible = 0, surfaceLike = 0;
    for (int py = 0; py < n; ++py) {
      for (int px = 0; px < n; ++px) {
        const RayRecord rec = tracer.tracePixel(now.scene.virtualScreen.camera, n, n, px, py);
        if (rec.A <= 0.05f) continue;
        ++visible;
        float tFirst = -1.0f;
        for (const SampleRecord& sr : rec.samples) {
          if (tFirst < 0.0f && sr.alpha > 0.0f) tFirst = sr.t;
          if (sr.A >= 0.9f) {
            if (sr.t - tFirst <= depth) ++surfaceLike;
            break;
          }
        }
      }
    }
    if (visible == 0) {
      r.message = "nothing is visible: give the surface's densities some opacity";
      return r;
    }
    const double fraction = double(surfaceLike) / double(visible);
    r.passed = fraction >= options_.surfaceFraction;
    r.message =
        formatNumber(100.0 * fraction, 0) + " % of the visible rays turn opaque within " +
        formatNumber(options_.surfaceDepthVoxels, 0) +
        " voxels of the first material they meet (needed: " + formatNumber(100.0 * options_.surfaceFraction, 0) +
        " %)" +
        (r.passed ? ": only the surface shows" : ": the rays still see into the volume; make the surface opaque");
    return r;
  }

  if (id == "densest") {
    std::uint64_t nonEmpty = 0;
    const float q = densestThreshold(volume, options_.densestFraction, nonEmpty);
    const std::string part = "the densest " + formatNumber(100.0 * options_.densestFraction, 0) +
                             " % of the voxels have density ≥ " + formatNumber(q, 2);
    if (s.compositing == Compositing::First) {
      r.passed = s.isoValue >= q - 0.02f;
      r.message = part + (r.passed ? "; First hit at " + formatNumber(s.isoValue, 2) + " shows only them"
                                   : "; the density matching value " + formatNumber(s.isoValue, 2) +
                                         " also shows lighter parts");
      return r;
    }
    // The transfer function must hide every density clearly below q and show some above it.
    float worstD = -1.0f, worstA = 0.0f, shownMax = 0.0f;
    for (int i = 0; i <= 1023; ++i) {
      const float d = float(i) / 1023.0f;
      const float a = tf.evaluate(d).w;
      if (d <= q - 0.05f && a > 0.01f && a > worstA) {
        worstA = a;
        worstD = d;
      }
      if (d >= q) shownMax = std::max(shownMax, a);
    }
    if (worstD >= 0.0f) {
      r.message = part + "; the transfer function still shows density " + formatNumber(worstD, 2) + " with opacity " +
                  formatNumber(worstA, 2) + ": make it 0 below " + formatNumber(q, 2);
    } else if (shownMax < 0.05f) {
      r.message = part + "; give them some opacity (now at most " + formatNumber(shownMax, 2) + ")";
    } else {
      r.passed = true;
      r.message = part + ": only they are visible";
    }
    return r;
  }

  if (id == "faster" || id == "fewer-samples-ert") {
    RenderStats stats;
    const Image image = scenarioImage(now, volume, options_, &stats);
    r.startSamples = referenceSamples_;
    r.samples = stats.samples;
    r.startMs = referenceMs_;
    r.ms = stats.renderMs;
    r.speedup =
        stats.samples > 0 ? double(referenceSamples_) / double(stats.samples) : (referenceSamples_ > 0 ? 1e9 : 1.0);
    r.rmse = compareImages(image, reference_).rmse;
    const double needed = id == "faster" ? options_.requiredSpeedup : options_.requiredErtSpeedup;
    const bool fastEnough = r.speedup >= needed;
    const bool same = r.rmse <= options_.maxRmse;
    const bool sameStep = id == "faster" || s.stepVoxels == start_.scene.render.stepVoxels;
    r.passed = fastEnough && same && sameStep;
    std::string m = formatNumber(r.speedup, 2) + "x fewer samples (" + std::to_string(r.startSamples) + " -> " +
                    std::to_string(r.samples) + ", needed " + formatNumber(needed, 1) + "x), RMSE " +
                    formatNumber(r.rmse * 255.0, 2) + "/255 (allowed " + formatNumber(options_.maxRmse * 255.0, 1) +
                    "/255)";
    if (!sameStep) m += "; the sample distance must stay " + formatNumber(start_.scene.render.stepVoxels, 2);
    else if (!fastEnough) m += ": not fast enough yet";
    else if (!same) m += ": faster, but the picture changed visibly";
    else m += ": faster with no visible change";
    r.message = m;
    return r;
  }

  // match-picture
  const Image image = scenarioImage(now, volume, options_);
  r.rmse = compareImages(image, reference_).rmse;
  r.passed = r.rmse <= options_.maxRmse;
  r.message = "RMSE " + formatNumber(r.rmse * 255.0, 2) + "/255 against the reference (allowed " +
              formatNumber(options_.maxRmse * 255.0, 1) + "/255)" +
              (r.passed ? ": the same picture" : ": not the same yet");
  return r;
}

}  // namespace vvrt::ui
