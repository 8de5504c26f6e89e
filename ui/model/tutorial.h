// The tutorial and the scenarios. The tutorial is a list of levels that follow the
// steps of raycasting (what it is for, volume data, rays and the virtual screen, sampling and
// interpolation, the transfer function, each compositing method, early termination, lighting,
// the live view, speed against accuracy); each step has a title, teaching text, an action and a
// check. Scenarios are open tasks with a goal ("show only the surface") checked on request,
// some of them with the CPU tracer.
//
// Checks read a TutorialState: a snapshot of the app that the caller (TeachingUi, from
// engine::TeachingSession and the panels) fills each frame. A step's check compares the state
// now with the state when the step began, so a step never completes before its action is done.
// No GL, no ImGui, no clock: the state carries everything.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "vvrt/raycast/image.h"
#include "vvrt/raycast/scene.h"
#include "vvrt/raycast/volume.h"
#include "vvrt/ui/model/ray_calculation.h"
#include "vvrt/ui/model/tf_editor.h"

namespace vvrt::ui {

// The ray animation as the controls set it (engine::RayAnimationSettings, copied: this library
// does not link the engine).
struct AnimationSnapshot {
  bool enabled = true;
  bool sequential = false;  // "one pixel after another"
  bool loop = false;
  float speed = 2.0f / 3.0f;
};

// Frame and timing figures of the live view (the Performance panel's numbers).
struct FrameStatsSnapshot {
  double frameMs = 0;           // last frame's time
  double samplesPerSecond = 0;  // of the live raycaster
  double cpuRenderMs = 0;       // the last Render Image's time
};

// What a tutorial step or a scenario looks at. Fill it from the session and the panels each
// frame (or whenever something changed). The counters only ever grow: they record events a
// snapshot cannot otherwise see (the same pixel clicked twice, an image rendered).
struct TutorialState {
  Scene scene;              // volume source, TF, render settings, cameras, virtual screen
  bool livePreview = true;  // the live GPU raycast is shown
  bool hideMissRays = false;
  std::optional<glm::ivec2> selectedPixel;  // the virtual-screen pixel selected, if any
  std::optional<RayEnd> selectedRayEnd;     // how that pixel's ray ended (rayEnd(record, method))
  int selectedSample = -1;                  // the selected row of the ray calculation table, −1: none
  bool rayCalculationOpen = false;          // the ray calculation panel is shown
  bool histogramLogScale = false;           // the TF editor's histogram toggle
  AnimationSnapshot animation;
  FrameStatsSnapshot stats;
  std::uint64_t pixelSelections = 0;         // clicks that selected a pixel (preview or 3D view)
  std::uint64_t sampleSelections = 0;        // clicks on a row of the ray calculation table
  std::uint64_t imagesRendered = 0;          // finished "Render Image" runs
  std::uint64_t flightsToVirtualCamera = 0;  // "Fly to the virtual camera" presses
};

// A step's check: true when its action is done, given the state when the step began and now.
using StepCheck = std::function<bool(const TutorialState& start, const TutorialState& now)>;

struct TutorialStep {
  std::string id;  // stable, "level.step" (saved in the progress file)
  std::string title;
  std::string lead;    // the first thing read: one short, plain sentence
  std::string text;    // the details (a click away in the panel), 2–6 sentences
  std::string action;  // what the learner must do, one sentence
  StepCheck check;
};

struct TutorialLevel {
  std::string id;
  std::string title;
  std::vector<TutorialStep> steps;
};

// The tutorial's levels, in order (the same list every call).
const std::vector<TutorialLevel>& tutorialLevels();

// Where the learner is, and what is done. Drive it with update(state) every frame.
class Tutorial {
 public:
  Tutorial();

  const std::vector<TutorialLevel>& levels() const { return *levels_; }
  int levelIndex() const { return level_; }
  int stepIndex() const { return step_; }
  const TutorialLevel& currentLevel() const;
  const TutorialStep& currentStep() const;
  std::size_t stepCount() const;       // steps in all levels
  std::size_t completedCount() const;  // of those, completed
  bool isCompleted(const std::string& stepId) const { return completed_.count(stepId) != 0; }
  bool currentCompleted() const { return isCompleted(currentStep().id); }
  bool finished() const { return completedCount() == stepCount(); }

  // (Re)starts the current step: `now` becomes the state its check compares with.
  void begin(const TutorialState& now);
  bool begun() const { return start_ != nullptr; }
  const TutorialState* stepStart() const { return start_.get(); }
  // Checks the current step; the first time its check holds, marks it completed and returns
  // true (false otherwise, and on later calls). Not begun yet (a fresh tutorial, or progress
  // just loaded): begins with `now` and returns false. Does not advance: the UI shows "done" and
  // the learner presses Next.
  bool update(const TutorialState& now);

  // Move to the next/previous step (across levels) or to (level, step); each begins the step
  // with `now`. Return false (and stay) at the ends or for an index out of range.
  bool next(const TutorialState& now);
  bool previous(const TutorialState& now);
  bool goTo(int level, int step, const TutorialState& now);

  // Progress as JSON: {"version": 1, "level": "<level id>", "step": "<step id>",
  // "completed": ["<step id>", ...]}. Loading an unknown level/step id or a bad field gives a
  // message naming `where` and the field and keeps the current progress; ids of steps that no
  // longer exist are dropped from "completed". After a load the current step is not begun.
  std::string progressJson() const;
  EditorResult loadProgressJson(const std::string& text, const std::string& where);
  EditorResult saveProgress(const std::string& path) const;  // atomic
  EditorResult loadProgress(const std::string& path);

 private:
  const std::vector<TutorialLevel>* levels_;
  int level_ = 0;
  int step_ = 0;
  std::set<std::string> completed_;
  std::unique_ptr<TutorialState> start_;
};

// ---------------------------------------------------------------------------------------------
// Scenarios.

struct ScenarioInfo {
  std::string id;
  std::string title;
  std::string goal;  // what to achieve, for the panel
  std::string hint;  // a nudge, shown on request
  bool usesTracer;   // its check renders with the CPU tracer (call it on a button press, not per frame)
};
const std::vector<ScenarioInfo>& scenarios();

struct ScenarioOptions {
  int imageSize = 64;               // images are rendered from the virtual camera, this many pixels
                                    // on the long side (the virtual screen's aspect)
  double maxRmse = 2.0 / 255.0;     // "no visible change": RMSE over all channels at most this
  double requiredSpeedup = 3.0;     // "three times faster": start samples / samples now at least this
  double requiredErtSpeedup = 1.5;  // "fewer samples with early termination" (same step): at least this
  int threads = 0;                  // tracer threads, 0: all cores
  int surfaceGrid = 16;             // "show only the surface": rays traced on a grid this size
  float surfaceDepthVoxels = 4.0f;  // ... must turn opaque within this many voxels of first contact
  double surfaceFraction = 0.85;    // ... for at least this fraction of the rays that show something
  double densestFraction = 0.2;     // "the densest part": the densest 20 % of the non-empty voxels
};

struct ScenarioResult {
  bool passed = false;
  std::string message;  // why it passed or what is still missing, with the numbers
  // Measurements where the check made them (0 otherwise).
  std::uint64_t startSamples = 0, samples = 0;
  double speedup = 0;          // startSamples / samples
  double rmse = 0;             // of the image now against the reference
  double startMs = 0, ms = 0;  // render times (reported, never part of a check)
};

// One attempt at a scenario: begin remembers the start (and renders its reference images),
// check judges the state now.
class ScenarioRun {
 public:
  // Throws InputError naming the id and listing the known ones for an unknown id.
  ScenarioRun(const std::string& id, const TutorialState& start, const Volume& volume, ScenarioOptions options = {});

  const ScenarioInfo& info() const { return info_; }
  const TutorialState& start() const { return start_; }
  // The picture to reproduce ("recreate the picture"), or the reference rendered at the start;
  // empty for scenarios without one.
  const Image& referenceImage() const { return reference_; }

  // Judges `now` on `volume` (the volume loaded now: a different dataset than at the start fails).
  ScenarioResult check(const TutorialState& now, const Volume& volume) const;

 private:
  ScenarioInfo info_;
  TutorialState start_;
  ScenarioOptions options_;
  std::string volumeName_;
  Image reference_;
  std::uint64_t referenceSamples_ = 0;
  double referenceMs_ = 0;
  RenderSettings targetSettings_;  // "recreate the picture": the hidden change
};

// The image a scenario compares: `state.scene` rendered with the CPU tracer from the virtual
// camera at the options' size. Returns the samples taken and the time through stats.
Image scenarioImage(const TutorialState& state, const Volume& volume, const ScenarioOptions& options,
                    RenderStats* stats = nullptr);

}  // namespace vvrt::ui
