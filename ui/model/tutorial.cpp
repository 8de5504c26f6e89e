// The tutorial's levels (text accurate against RENDERING.md), the progress file, and the
// scenarios with their checks.
#include "vvrt/ui/model/tutorial.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "vvrt/raycast/error.h"
#include "vvrt/raycast/tracer.h"

namespace vvrt::ui {

namespace {

using State = TutorialState;

std::string num(double v, int decimals = 2) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

bool sameCamera(const Camera& a, const Camera& b) {
  return a.eye == b.eye && a.target == b.target && a.up == b.up && a.fovDegrees == b.fovDegrees;
}

// A colour edit: a point added or removed, or a point's colour or density moved.
bool tfColourChanged(const TransferFunction& a, const TransferFunction& b) {
  const auto& p = a.points();
  const auto& q = b.points();
  if (p.size() != q.size()) return true;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p[i].density != q[i].density || glm::vec3(p[i].rgba) != glm::vec3(q[i].rgba)) return true;
  }
  return false;
}

// Some density became more transparent (the exact function, on a fine grid).
bool tfMoreTransparentSomewhere(const TransferFunction& before, const TransferFunction& now) {
  for (int i = 0; i <= 1023; ++i) {
    const float d = float(i) / 1023.0f;
    if (now.evaluate(d).w < before.evaluate(d).w - 1e-3f) return true;
  }
  return false;
}

bool sameVolume(const VolumeSource& a, const VolumeSource& b) {
  return a.source == b.source && a.builtinDims == b.builtinDims;
}

glm::ivec2 screenOf(const State& s) { return {s.scene.virtualScreen.width, s.scene.virtualScreen.height}; }
Compositing method(const State& s) { return s.scene.render.compositing; }
bool clicked(const State& start, const State& now) {
  return now.pixelSelections > start.pixelSelections && now.selectedPixel.has_value();
}

TutorialStep step(std::string id, std::string title, std::string text, std::string action, StepCheck check) {
  return TutorialStep{std::move(id), std::move(title), std::move(text), std::move(action), std::move(check)};
}

std::vector<TutorialLevel> buildLevels() {
  std::vector<TutorialLevel> levels;

  levels.push_back({"goal", "What raycasting is for", {}});
  levels.back().steps.push_back(step(
      "goal.picture", "From data to a picture",
      "Scanners and simulations produce volumes: a 3-D grid of measurements, such as the tissue density of a CT or "
      "MRI scan. Volume raycasting turns such a grid into a picture directly, without first building surfaces out "
      "of it. A virtual camera looks at the volume and casts one ray through each pixel of its screen; along the "
      "ray it takes samples, gives each a colour and an opacity, and blends them into the pixel's colour. This app "
      "shows every one of those steps, ray by ray.",
      "Press Render Image to see the finished picture from the virtual camera.",
      [](const State& start, const State& now) { return now.imagesRendered > start.imagesRendered; }));
  levels.back().steps.push_back(step(
      "goal.preview", "The render preview",
      "The small picture in the Render preview is the virtual screen: each of its pixels is the colour of exactly "
      "one of the rays you see in the scene. It is tiny on purpose, so that every ray and every sample can be drawn "
      "and inspected. Render Image casts the same kind of rays, only many more of them.",
      "Give the virtual screen more pixels (Virtual camera, screen pixels W x H).",
      [](const State& start, const State& now) {
        const glm::ivec2 a = screenOf(start), b = screenOf(now);
        return b.x * b.y > a.x * a.y;
      }));

  levels.push_back({"volume", "Volume data", {}});
  levels.back().steps.push_back(step(
      "volume.grid", "A grid of voxels",
      "A volume is a grid of nx x ny x nz voxels, each holding one number, here called density and scaled to [0, 1] "
      "(an 8-bit value v becomes v/255). The grid fills a box whose longest side is 1, centred in the scene. Between "
      "voxel centres the density is not stored: it has to be reconstructed from the neighbours, which is what "
      "sampling does later.",
      "Choose another dataset from the dataset menu.",
      [](const State& start, const State& now) { return !sameVolume(start.scene.volume, now.scene.volume); }));
  levels.back().steps.push_back(step(
      "volume.histogram", "How densities are spread",
      "The histogram under the transfer function counts how many voxels have each density, in 256 bins. Most "
      "volumes are largely empty space near density 0, whose bars would dwarf all others, so those are hidden by "
      "default. Peaks are materials: air, soft tissue, bone, each at its own density.",
      "Switch the histogram's log scale (on if it is off, off if it is on) and compare the peaks.",
      [](const State& start, const State& now) { return now.histogramLogScale != start.histogramLogScale; }));

  levels.push_back({"rays", "Rays and the virtual screen", {}});
  levels.back().steps.push_back(step(
      "rays.camera", "One ray per pixel",
      "Each ray starts at the virtual camera and passes through the centre of one pixel of the virtual screen; the "
      "field of view decides how widely the rays fan out. A ray samples only between where it enters the volume's "
      "box and where it leaves it. A ray that misses the box shows the background colour.",
      "Move the virtual camera or change its field of view.",
      [](const State& start, const State& now) {
        return !sameCamera(start.scene.virtualScreen.camera, now.scene.virtualScreen.camera);
      }));
  levels.back().steps.push_back(step(
      "rays.animate", "Watching the rays",
      "With Animate on, the rays grow from the camera and their samples appear as the ray front passes them. "
      "One pixel after another casts the rays in turn, row by row from the top left, the way a CPU raycaster "
      "works through its image; otherwise all rays grow together, as on a GPU.",
      "Switch 'one pixel after another' (on if it is off, off if it is on).",
      [](const State& start, const State& now) { return now.animation.sequential != start.animation.sequential; }));
  levels.back().steps.push_back(step(
      "rays.select", "Pick a ray",
      "Clicking a pixel in the render preview, or its ray in the scene, selects that ray, and only it is drawn. The "
      "ray calculation window then lists every sample the ray took and shows how the pixel's colour was built from "
      "them, row by row.",
      "Click a pixel in the render preview.",
      [](const State& start, const State& now) { return clicked(start, now); }));

  levels.push_back({"sampling", "Sampling and interpolation", {}});
  levels.back().steps.push_back(step(
      "sampling.step", "Distance between samples",
      "Along the ray, samples are taken at a fixed distance, the step, given in voxels. The part of the ray inside "
      "the box is cut into segments of that length and each segment is sampled at its middle; the last one may be "
      "shorter. A smaller step takes more samples: finer detail, more work. A larger step is faster but can jump "
      "over thin structures.",
      "Change the sample distance.",
      [](const State& start, const State& now) {
        return std::abs(now.scene.render.stepVoxels - start.scene.render.stepVoxels) > 1e-4f;
      }));
  levels.back().steps.push_back(step(
      "sampling.trilinear", "Trilinear interpolation",
      "A sample rarely sits on a voxel centre. Its density is blended from the 8 voxel centres around it: along x, "
      "then y, then z, each voxel weighted by how close the sample is to it. The 8 weights always add up to 1, so "
      "inside a region of equal density the sample gets exactly that density.",
      "In the ray calculation table, select a sample row to see its 8 voxels and their weights.",
      [](const State& start, const State& now) {
        return now.sampleSelections > start.sampleSelections && now.selectedSample >= 0 && now.rayCalculationOpen;
      }));

  levels.push_back({"tf", "The transfer function", {}});
  levels.back().steps.push_back(step(
      "tf.colour", "From density to colour",
      "The transfer function gives every density a colour and an opacity: control points (density, colour, "
      "opacity), joined by straight lines, and held constant beyond the first and the last point. Materials are told "
      "apart only by their density, so the transfer function decides what the picture shows. The samples' spheres "
      "in the scene are drawn in their transfer-function colour.",
      "Change the colour of a control point, or add or move one.",
      [](const State& start, const State& now) {
        return tfColourChanged(start.scene.transferFunction, now.scene.transferFunction);
      }));
  levels.back().steps.push_back(step(
      "tf.opacity", "Opacity",
      "A point's opacity says how much light a slab one voxel thick absorbs: 0 lets everything through, 1 blocks it. "
      "Giving a range of densities opacity 0 makes that material invisible however much of it there is; that is how "
      "air or skin is removed from a scan. Low opacities let you see into a material.",
      "Make some densities more transparent: lower the opacity of a control point.",
      [](const State& start, const State& now) {
        return tfMoreTransparentSomewhere(start.scene.transferFunction, now.scene.transferFunction);
      }));

  levels.push_back({"compositing", "Compositing methods", {}});
  levels.back().steps.push_back(step(
      "compositing.accumulate", "Accumulate",
      "Accumulate blends the samples front to back: each adds its colour c, weighted by its opacity alpha and by the "
      "transparency 1 - O still left in front of it, and the opacity O grows towards 1: C <- C + (1 - O)*alpha*c, "
      "O <- O + (1 - O)*alpha. Near samples hide far ones, like fog or tinted glass. At the end the background shows "
      "through what is left: P = C + (1 - O)*B.",
      "With Accumulate selected, click a pixel and follow C and O down the table.",
      [](const State& start, const State& now) {
        return method(now) == Compositing::Accumulate && clicked(start, now) && now.rayCalculationOpen;
      }));
  levels.back().steps.push_back(step(
      "compositing.maximum", "Maximum",
      "Maximum intensity projection keeps the highest density met along the ray and colours only that one. It needs "
      "no order and ignores what lies in front: bright structures such as vessels or bone show through everything, "
      "but the picture has no depth.",
      "Select Maximum and click a pixel to see the running maximum in the table.",
      [](const State& start, const State& now) { return method(now) == Compositing::Maximum && clicked(start, now); }));
  levels.back().steps.push_back(step(
      "compositing.average", "Average",
      "Average takes the mean density of all the ray's samples, empty ones included, and colours that mean. The "
      "result looks like an X-ray image: every part of the volume along the ray counts the same, wherever it is.",
      "Select Average and click a pixel to see the running mean in the table.",
      [](const State& start, const State& now) { return method(now) == Compositing::Average && clicked(start, now); }));
  levels.back().steps.push_back(step(
      "compositing.first", "First hit",
      "First hit stops at the first sample whose density reaches the density matching value v, and finds the "
      "crossing more precisely by interpolating between that sample and the one before. The pixel gets the "
      "transfer function's colour at v and is fully opaque: the picture shows an iso-surface, the boundary of "
      "everything denser than v.",
      "Select First and move the density matching value.",
      [](const State& start, const State& now) {
        return method(now) == Compositing::First &&
               std::abs(now.scene.render.isoValue - start.scene.render.isoValue) > 1e-4f;
      }));

  levels.push_back({"ert", "Early ray termination", {}});
  levels.back().steps.push_back(step(
      "ert.cutoff", "Stop when nothing more shows",
      "With Accumulate, once the opacity O is close to 1, the samples behind can add almost nothing: at O = 0.99 at "
      "most 1 % of their colour still reaches the eye. Early ray termination stops the ray after the first sample "
      "with O at or above the opacity cutoff and skips all the samples behind it. A lower cutoff saves more work "
      "but drops more of what lies behind.",
      "With Accumulate and early ray termination on, lower the opacity cutoff.",
      [](const State& start, const State& now) {
        return method(now) == Compositing::Accumulate && now.scene.render.earlyTermination &&
               now.scene.render.opacityCutoff < start.scene.render.opacityCutoff - 1e-3f;
      }));
  levels.back().steps.push_back(step(
      "ert.where", "Where the ray stops",
      "A terminated ray ends in the scene where its last sample was taken, and the ray calculation table marks that "
      "row as the one where the ray stops. Rays through empty space or thin material run to the far side of the box "
      "anyway; only rays that become opaque save work.",
      "Click a pixel whose ray stops early (early ray termination on) and find its termination row.",
      [](const State& start, const State& now) {
        return now.scene.render.earlyTermination && clicked(start, now) && now.rayCalculationOpen &&
               now.selectedRayEnd == RayEnd::EarlyTermination;
      }));

  levels.push_back({"lighting", "Lighting", {}});
  levels.back().steps.push_back(step(
      "lighting.toggle", "Shading the samples",
      "Lighting shades each sample as if it were a small piece of surface. The surface normal comes from the density "
      "gradient, measured by comparing the density one voxel to either side; a light at the eye then brightens the "
      "parts facing you (Blinn-Phong). It works with Accumulate and First and leaves opacity unchanged; it makes "
      "shape and depth much easier to read.",
      "Switch the lighting (on if it is off, off if it is on) and compare.",
      [](const State& start, const State& now) { return now.scene.render.lighting != start.scene.render.lighting; }));

  levels.push_back({"live", "The live view", {}});
  levels.back().steps.push_back(step(
      "live.preview", "The same math, live",
      "The live preview runs the same raycasting on the graphics card, for every pixel of the window, every frame: "
      "the same samples, transfer function and compositing as the rays in the scene, only seen from your viewpoint. "
      "Both are computed by one shared piece of code, and their pictures agree to within 2/255 per colour channel.",
      "Switch the live preview (off if it is on, on if it is off) and compare the grey box with the raycast.",
      [](const State& start, const State& now) { return now.livePreview != start.livePreview; }));
  levels.back().steps.push_back(step(
      "live.fly", "Through the virtual camera",
      "Fly to the virtual camera to look through it: the live view then shows what the render preview shows, at "
      "full resolution. Each pixel of the virtual screen covers a patch of that picture.",
      "Press 'Fly to the virtual camera'.",
      [](const State& start, const State& now) { return now.flightsToVirtualCamera > start.flightsToVirtualCamera; }));

  levels.push_back({"speed", "Speed against accuracy", {}});
  levels.back().steps.push_back(step(
      "speed.step", "Fewer samples, less work",
      "The work of a ray is its number of samples, so doubling the step halves it. With opacity correction on, each "
      "sample's opacity is adjusted to the length it stands for, alpha = 1 - (1 - o)^(l/delta), so a material keeps "
      "the same total opacity whatever the step. The picture then changes little until the step starts to skip "
      "detail.",
      "Make the sample distance at least twice as large and watch the frame time.",
      [](const State& start, const State& now) {
        return now.scene.render.stepVoxels >= 2.0f * start.scene.render.stepVoxels - 1e-5f;
      }));
  levels.back().steps.push_back(step(
      "speed.correction", "Why opacity correction",
      "Without opacity correction (the per-sample mode) every sample absorbs its transfer-function opacity o, "
      "however long its segment. Then more samples make the same material more opaque, and the picture depends on "
      "the step. Compare both modes while you change the step.",
      "Switch opacity correction (off if it is on, on if it is off).",
      [](const State& start, const State& now) {
        return now.scene.render.opacityCorrection != start.scene.render.opacityCorrection;
      }));
  return levels;
}

[[noreturn]] void fail(const std::string& where, const std::string& what) { throw SceneError(where + ": " + what); }

}  // namespace

const std::vector<TutorialLevel>& tutorialLevels() {
  static const std::vector<TutorialLevel> levels = buildLevels();
  return levels;
}

// ---------------------------------------------------------------------------------------------
// Tutorial

Tutorial::Tutorial() : levels_(&tutorialLevels()) {}

const TutorialLevel& Tutorial::currentLevel() const { return (*levels_)[std::size_t(level_)]; }
const TutorialStep& Tutorial::currentStep() const { return currentLevel().steps[std::size_t(step_)]; }

std::size_t Tutorial::stepCount() const {
  std::size_t n = 0;
  for (const auto& l : *levels_) n += l.steps.size();
  return n;
}

std::size_t Tutorial::completedCount() const { return completed_.size(); }

void Tutorial::begin(const TutorialState& now) { start_ = std::make_unique<TutorialState>(now); }

bool Tutorial::update(const TutorialState& now) {
  if (!start_) {
    begin(now);
    return false;
  }
  if (currentCompleted()) return false;
  if (!currentStep().check(*start_, now)) return false;
  completed_.insert(currentStep().id);
  return true;
}

bool Tutorial::goTo(int level, int stepIndex, const TutorialState& now) {
  if (level < 0 || std::size_t(level) >= levels_->size()) return false;
  const auto& steps = (*levels_)[std::size_t(level)].steps;
  if (stepIndex < 0 || std::size_t(stepIndex) >= steps.size()) return false;
  level_ = level;
  step_ = stepIndex;
  begin(now);
  return true;
}

bool Tutorial::next(const TutorialState& now) {
  if (std::size_t(step_) + 1 < currentLevel().steps.size()) return goTo(level_, step_ + 1, now);
  return goTo(level_ + 1, 0, now);
}

bool Tutorial::previous(const TutorialState& now) {
  if (step_ > 0) return goTo(level_, step_ - 1, now);
  if (level_ == 0) return false;
  return goTo(level_ - 1, int((*levels_)[std::size_t(level_ - 1)].steps.size()) - 1, now);
}

std::string Tutorial::progressJson() const {
  nlohmann::json done = nlohmann::json::array();
  // In tutorial order, so the file reads like the tutorial.
  for (const auto& l : *levels_)
    for (const auto& s : l.steps)
      if (isCompleted(s.id)) done.push_back(s.id);
  return nlohmann::json{{"version", 1}, {"level", currentLevel().id}, {"step", currentStep().id}, {"completed", done}}
             .dump(1);
}

EditorResult Tutorial::loadProgressJson(const std::string& text, const std::string& where) {
  try {
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
      fail(where, std::string("not valid JSON (") + e.what() + ")");
    }
    if (!j.is_object()) fail(where, "expected an object {\"version\": 1, \"level\": ..., \"step\": ..., \"completed\": [...]}");
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string& k = it.key();
      if (k != "version" && k != "level" && k != "step" && k != "completed") fail(where, "unknown field '" + k + "'");
    }
    if (!j.contains("version") || !j["version"].is_number_integer()) fail(where, "field 'version' must be the number 1");
    if (j["version"].get<int>() != 1) fail(where, "field 'version' is " + j["version"].dump() + ", this build reads 1");
    for (const char* k : {"level", "step"}) {
      if (!j.contains(k) || !j[k].is_string()) fail(where, std::string("field '") + k + "' must be a string (an id)");
    }
    const std::string levelId = j["level"].get<std::string>(), stepId = j["step"].get<std::string>();
    int li = -1, si = -1;
    for (std::size_t l = 0; l < levels_->size(); ++l) {
      if ((*levels_)[l].id != levelId) continue;
      li = int(l);
      const auto& steps = (*levels_)[l].steps;
      for (std::size_t s = 0; s < steps.size(); ++s)
        if (steps[s].id == stepId) si = int(s);
    }
    if (li < 0) fail(where, "field 'level': no level '" + levelId + "'");
    if (si < 0) fail(where, "field 'step': level '" + levelId + "' has no step '" + stepId + "'");
    std::set<std::string> done;
    if (j.contains("completed")) {
      const auto& c = j["completed"];
      if (!c.is_array()) fail(where, "field 'completed' must be an array of step ids");
      for (std::size_t i = 0; i < c.size(); ++i) {
        if (!c[i].is_string()) fail(where, "field 'completed[" + std::to_string(i) + "]' must be a string");
        const std::string id = c[i].get<std::string>();
        for (const auto& l : *levels_)
          for (const auto& s : l.steps)
            if (s.id == id) done.insert(id);  // steps that no longer exist are dropped
      }
    }
    level_ = li;
    step_ = si;
    completed_ = std::move(done);
    start_.reset();
    return {};
  } catch (const InputError& e) {
    return {false, e.what()};
  }
}

EditorResult Tutorial::saveProgress(const std::string& path) const {
  try {
    writeFileAtomic(path, progressJson() + "\n");
    return {};
  } catch (const InputError& e) {
    return {false, e.what()};
  }
}

EditorResult Tutorial::loadProgress(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {false, path + ": cannot open the tutorial progress file"};
  std::ostringstream ss;
  ss << in.rdbuf();
  return loadProgressJson(ss.str(), path);
}

// ---------------------------------------------------------------------------------------------
// Scenarios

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
      r.message = "First hit stops every ray at the density " + num(s.isoValue, 2) + ": the picture is that surface";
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
    r.message = num(100.0 * fraction, 0) + " % of the visible rays turn opaque within " +
                num(options_.surfaceDepthVoxels, 0) + " voxels of the first material they meet (needed: " +
                num(100.0 * options_.surfaceFraction, 0) + " %)" +
                (r.passed ? ": only the surface shows" : ": the rays still see into the volume; make the surface opaque");
    return r;
  }

  if (id == "densest") {
    std::uint64_t nonEmpty = 0;
    const float q = densestThreshold(volume, options_.densestFraction, nonEmpty);
    const std::string part = "the densest " + num(100.0 * options_.densestFraction, 0) + " % of the voxels have density ≥ " +
                             num(q, 2);
    if (s.compositing == Compositing::First) {
      r.passed = s.isoValue >= q - 0.02f;
      r.message = part + (r.passed ? "; First hit at " + num(s.isoValue, 2) + " shows only them"
                                   : "; the density matching value " + num(s.isoValue, 2) + " also shows lighter parts");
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
      r.message = part + "; the transfer function still shows density " + num(worstD, 2) + " with opacity " +
                  num(worstA, 2) + ": make it 0 below " + num(q, 2);
    } else if (shownMax < 0.05f) {
      r.message = part + "; give them some opacity (now at most " + num(shownMax, 2) + ")";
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
    r.speedup = stats.samples > 0 ? double(referenceSamples_) / double(stats.samples)
                                  : (referenceSamples_ > 0 ? 1e9 : 1.0);
    r.rmse = compareImages(image, reference_).rmse;
    const double needed = id == "faster" ? options_.requiredSpeedup : options_.requiredErtSpeedup;
    const bool fastEnough = r.speedup >= needed;
    const bool same = r.rmse <= options_.maxRmse;
    const bool sameStep = id == "faster" || s.stepVoxels == start_.scene.render.stepVoxels;
    r.passed = fastEnough && same && sameStep;
    std::string m = num(r.speedup, 2) + "x fewer samples (" + std::to_string(r.startSamples) + " -> " +
                    std::to_string(r.samples) + ", needed " + num(needed, 1) + "x), RMSE " + num(r.rmse * 255.0, 2) +
                    "/255 (allowed " + num(options_.maxRmse * 255.0, 1) + "/255)";
    if (!sameStep) m += "; the sample distance must stay " + num(start_.scene.render.stepVoxels, 2);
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
  r.message = "RMSE " + num(r.rmse * 255.0, 2) + "/255 against the reference (allowed " +
              num(options_.maxRmse * 255.0, 1) + "/255)" + (r.passed ? ": the same picture" : ": not the same yet");
  return r;
}

}  // namespace vvrt::ui
