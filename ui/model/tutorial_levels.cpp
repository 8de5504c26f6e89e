// The tutorial's content: its levels and their steps (title, teaching text accurate against
// RENDERING.md, the action, and the check that sees it done).
#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "vvrt/ui/model/tutorial.h"
#include "vvrt/ui/model/tutorial_checks.h"

namespace vvrt::ui {

namespace {

using State = TutorialState;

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

glm::ivec2 screenOf(const State& s) { return {s.scene.virtualScreen.width, s.scene.virtualScreen.height}; }
Compositing method(const State& s) { return s.scene.render.compositing; }
bool clicked(const State& start, const State& now) {
  return now.pixelSelections > start.pixelSelections && now.selectedPixel.has_value();
}

// Each step's first sentence: short and plain, what a student reads first; the text (a click
// away in the panel) gives the details.
const std::map<std::string, std::string>& leads() {
  static const std::map<std::string, std::string> m = {
      {"goal.picture", "A volume is a 3-D grid of numbers; raycasting turns it into a picture."},
      {"goal.preview", "The Render preview shows the virtual camera's picture, one pixel per ray."},
      {"volume.grid", "Each cell of the grid, a voxel, holds one density."},
      {"volume.histogram", "The histogram shows how often each density occurs."},
      {"rays.camera", "Each pixel of the screen sends one ray into the volume."},
      {"rays.animate", "Watch the rays leave the camera and take their samples."},
      {"rays.select", "Click a pixel to follow its ray, sample by sample."},
      {"sampling.step", "A ray takes a sample every few voxels."},
      {"sampling.trilinear", "A sample's density is blended from the 8 voxels around it."},
      {"tf.colour", "The transfer function gives each density a colour."},
      {"tf.opacity", "It also says how opaque each density is."},
      {"compositing.accumulate", "Accumulate blends the samples front to back, like fog."},
      {"compositing.maximum", "Maximum keeps only the densest sample on each ray."},
      {"compositing.average", "Average takes the mean density, like an X-ray."},
      {"compositing.first", "First hit stops at the first sample dense enough: a surface."},
      {"ert.cutoff", "A ray can stop once its pixel is nearly opaque."},
      {"ert.where", "A ray that stops early ends at its last sample."},
      {"lighting.toggle", "Lighting shades the samples so shapes stand out."},
      {"live.preview", "The live picture in the window uses the same math, on the graphics card."},
      {"live.fly", "Fly into the virtual camera to see what it sees."},
      {"speed.step", "Fewer samples make a ray faster."},
      {"speed.correction", "Without opacity correction, the picture changes with the step."}};
  return m;
}

TutorialStep step(std::string id, std::string title, std::string text, std::string action, StepCheck check) {
  const auto lead = leads().find(id);
  std::string first = lead != leads().end() ? lead->second : std::string();
  return TutorialStep{std::move(id),   std::move(title),  std::move(first),
                      std::move(text), std::move(action), std::move(check)};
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
  levels.back().steps.push_back(
      step("volume.histogram", "How densities are spread",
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
      "Move the virtual camera or change its field of view.", [](const State& start, const State& now) {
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
      "Change the sample distance.", [](const State& start, const State& now) {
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
      "Change the colour of a control point, or add or move one.", [](const State& start, const State& now) {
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
  levels.back().steps.push_back(
      step("compositing.first", "First hit",
           "First hit stops at the first sample whose density reaches the density matching value v, and finds the "
           "crossing more precisely by interpolating between that sample and the one before. The pixel gets the "
           "transfer function's colour at v and is fully opaque: the picture shows an iso-surface, the boundary of "
           "everything denser than v.",
           "Select First and move the density matching value.", [](const State& start, const State& now) {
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
      "the same samples, transfer function and compositing as the rays in the scene, only seen from your viewpoint "
      "(with Fine picture off; on, it samples every half voxel for a cleaner picture). "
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
  levels.back().steps.push_back(
      step("speed.correction", "Why opacity correction",
           "Without opacity correction (the per-sample mode) every sample absorbs its transfer-function opacity o, "
           "however long its segment. Then more samples make the same material more opaque, and the picture depends on "
           "the step. Compare both modes while you change the step.",
           "Switch opacity correction (off if it is on, on if it is off).", [](const State& start, const State& now) {
             return now.scene.render.opacityCorrection != start.scene.render.opacityCorrection;
           }));
  return levels;
}
}  // namespace

const std::vector<TutorialLevel>& tutorialLevels() {
  static const std::vector<TutorialLevel> levels = buildLevels();
  return levels;
}

}  // namespace vvrt::ui
