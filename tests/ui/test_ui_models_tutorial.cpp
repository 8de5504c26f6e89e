// ctest-labels: ui unit
// The tutorial and scenario models (ui/model/tutorial.h): every step stays open on the state it
// began with and on half-done actions, and completes once its action is done, from two quite
// different starting states; progress saves and loads; the scenarios' checks pass and fail on
// measured cases ("three times faster" fails for a faster change that is visibly different).
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <string>

#include "vvrt/raycast/error.h"
#include "vvrt/raycast/procedural.h"
#include "vvrt/tests/support/test_volumes.h"
#include "vvrt/ui/model/tutorial.h"

namespace vvrt {
namespace {

using ui::TutorialState;

// Start A: the app's defaults.
TutorialState startA() {
  TutorialState s;
  s.scene.volume.source = "builtin:buckyball";
  s.scene.transferFunction = TransferFunction::preset("grey");
  return s;
}

// Start B: everything the other way round (another method, ERT and lighting on, a pixel and a
// row already selected, ...), so that checks cannot pass by reading absolute settings.
TutorialState startB() {
  TutorialState s;
  s.scene.volume.source = "builtin:shells";
  s.scene.transferFunction = TransferFunction::preset("engine");
  RenderSettings& r = s.scene.render;
  r.compositing = Compositing::Maximum;
  r.stepVoxels = 0.5f;
  r.earlyTermination = true;
  r.opacityCutoff = 0.9f;
  r.lighting = true;
  r.opacityCorrection = false;
  r.isoValue = 0.3f;
  s.scene.virtualScreen.width = 8;
  s.scene.virtualScreen.height = 8;
  s.livePreview = false;
  s.histogramLogScale = true;
  s.animation.sequential = true;
  s.selectedPixel = glm::ivec2(2, 3);
  s.selectedRayEnd = ui::RayEnd::EarlyTermination;
  s.selectedSample = 2;
  s.rayCalculationOpen = true;
  s.pixelSelections = 5;
  s.sampleSelections = 3;
  s.imagesRendered = 2;
  s.flightsToVirtualCamera = 1;
  return s;
}

void click(TutorialState& s, glm::ivec2 pixel = glm::ivec2(1, 1)) {
  ++s.pixelSelections;
  s.selectedPixel = pixel;
  s.rayCalculationOpen = true;
}

void lowerSomeOpacity(TutorialState& s) {
  ui::TransferFunctionEditor e(s.scene.transferFunction);
  for (std::size_t i = 0; i < e.size(); ++i) {
    if (e.points()[i].rgba.w > 0.05f) {
      e.setAlpha(int(i), e.points()[i].rgba.w * 0.5f);
      break;
    }
  }
  s.scene.transferFunction = e.transferFunction();
}

using Action = std::function<void(TutorialState&)>;

// What a learner does for each step.
const std::map<std::string, Action>& actions() {
  static const std::map<std::string, Action> a = {
      {"goal.picture", [](TutorialState& s) { ++s.imagesRendered; }},
      {"goal.preview", [](TutorialState& s) { s.scene.virtualScreen.width += 1; }},
      {"volume.grid",
       [](TutorialState& s) {
         s.scene.volume.source = s.scene.volume.source == "builtin:sphere" ? "builtin:shells" : "builtin:sphere";
       }},
      {"volume.histogram", [](TutorialState& s) { s.histogramLogScale = !s.histogramLogScale; }},
      {"rays.camera", [](TutorialState& s) { s.scene.virtualScreen.camera.fovDegrees += 5.0f; }},
      {"rays.animate", [](TutorialState& s) { s.animation.sequential = !s.animation.sequential; }},
      {"rays.select", [](TutorialState& s) { click(s, glm::ivec2(0, 0)); }},
      {"sampling.step", [](TutorialState& s) { s.scene.render.stepVoxels *= 1.5f; }},
      {"sampling.trilinear",
       [](TutorialState& s) {
         s.rayCalculationOpen = true;
         ++s.sampleSelections;
         s.selectedSample = 1;
       }},
      {"tf.colour",
       [](TutorialState& s) {
         ui::TransferFunctionEditor e(s.scene.transferFunction);
         e.setColor(0, glm::vec3(0.123f, 0.456f, 0.789f));
         s.scene.transferFunction = e.transferFunction();
       }},
      {"tf.opacity", lowerSomeOpacity},
      {"compositing.accumulate",
       [](TutorialState& s) {
         s.scene.render.compositing = Compositing::Accumulate;
         click(s);
       }},
      {"compositing.maximum",
       [](TutorialState& s) {
         s.scene.render.compositing = Compositing::Maximum;
         click(s);
       }},
      {"compositing.average",
       [](TutorialState& s) {
         s.scene.render.compositing = Compositing::Average;
         click(s);
       }},
      {"compositing.first",
       [](TutorialState& s) {
         s.scene.render.compositing = Compositing::First;
         s.scene.render.isoValue += 0.1f;
       }},
      {"ert.cutoff",
       [](TutorialState& s) {
         s.scene.render.compositing = Compositing::Accumulate;
         s.scene.render.earlyTermination = true;
         s.scene.render.opacityCutoff -= 0.1f;
       }},
      {"ert.where",
       [](TutorialState& s) {
         s.scene.render.compositing = Compositing::Accumulate;
         s.scene.render.earlyTermination = true;
         click(s, glm::ivec2(1, 0));
         s.selectedRayEnd = ui::RayEnd::EarlyTermination;
       }},
      {"lighting.toggle", [](TutorialState& s) { s.scene.render.lighting = !s.scene.render.lighting; }},
      {"live.preview", [](TutorialState& s) { s.livePreview = !s.livePreview; }},
      {"live.fly", [](TutorialState& s) { ++s.flightsToVirtualCamera; }},
      {"speed.step", [](TutorialState& s) { s.scene.render.stepVoxels *= 2.0f; }},
      {"speed.correction",
       [](TutorialState& s) { s.scene.render.opacityCorrection = !s.scene.render.opacityCorrection; }},
  };
  return a;
}

// Half-done or wrong actions that must not complete a step.
const std::multimap<std::string, Action>& nearMisses() {
  static const std::multimap<std::string, Action> m = {
      {"goal.preview",
       [](TutorialState& s) { s.scene.virtualScreen.width = std::max(1, s.scene.virtualScreen.width - 1); }},
      {"rays.select", [](TutorialState& s) { s.selectedPixel = glm::ivec2(0, 0); }},  // no click
      {"sampling.trilinear", [](TutorialState& s) { s.selectedSample = 4; }},         // not clicked in the table
      {"tf.opacity",
       [](TutorialState& s) {
         ui::TransferFunctionEditor e(s.scene.transferFunction);
         e.setAlpha(0, 1.0f);  // more opaque, not less
         s.scene.transferFunction = e.transferFunction();
       }},
      {"compositing.maximum", [](TutorialState& s) { s.scene.render.compositing = Compositing::Maximum; }},
      {"compositing.maximum",
       [](TutorialState& s) {
         s.scene.render.compositing = Compositing::Average;
         click(s);
       }},
      {"compositing.average", [](TutorialState& s) { s.scene.render.compositing = Compositing::Average; }},
      {"compositing.first", [](TutorialState& s) { s.scene.render.compositing = Compositing::First; }},
      {"ert.cutoff",
       [](TutorialState& s) {
         s.scene.render.compositing = Compositing::Accumulate;
         s.scene.render.earlyTermination = true;
         s.scene.render.opacityCutoff = std::min(1.0f, s.scene.render.opacityCutoff + 0.05f);
       }},
      {"ert.cutoff",
       [](TutorialState& s) {
         s.scene.render.compositing = Compositing::Accumulate;
         s.scene.render.earlyTermination = false;
         s.scene.render.opacityCutoff -= 0.1f;
       }},
      {"ert.where",
       [](TutorialState& s) {
         s.scene.render.earlyTermination = true;
         click(s);
         s.selectedRayEnd = ui::RayEnd::LeftVolume;  // this ray ran through
       }},
      {"speed.step", [](TutorialState& s) { s.scene.render.stepVoxels *= 1.5f; }},
  };
  return m;
}

int sentences(const std::string& text) {
  int n = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if ((text[i] == '.' || text[i] == '!' || text[i] == '?') && (i + 1 == text.size() || text[i + 1] == ' ')) ++n;
  }
  return n;
}

TEST(Tutorial, LevelsFollowTheStepsOfRaycasting) {
  const auto& levels = ui::tutorialLevels();
  std::vector<std::string> ids;
  for (const auto& l : levels) ids.push_back(l.id);
  EXPECT_EQ(ids, (std::vector<std::string>{"goal", "volume", "rays", "sampling", "tf", "compositing", "ert", "lighting",
                                           "live", "speed"}));
  std::set<std::string> stepIds;
  for (const auto& l : levels) {
    EXPECT_FALSE(l.title.empty());
    ASSERT_FALSE(l.steps.empty()) << l.id;
    for (const auto& s : l.steps) {
      SCOPED_TRACE(s.id);
      EXPECT_TRUE(stepIds.insert(s.id).second) << "duplicate id";
      EXPECT_EQ(s.id.rfind(l.id + ".", 0), 0u) << "ids are level.step";
      EXPECT_FALSE(s.title.empty());
      EXPECT_FALSE(s.action.empty());
      EXPECT_TRUE(bool(s.check));
      const int n = sentences(s.text);
      EXPECT_GE(n, 2) << s.text;
      EXPECT_LE(n, 6) << s.text;
    }
  }
  // Each compositing method has its step.
  for (const char* id : {"compositing.accumulate", "compositing.maximum", "compositing.average", "compositing.first"}) {
    EXPECT_EQ(stepIds.count(id), 1u) << id;
  }
}

TEST(Tutorial, EveryStepCompletesAfterItsActionAndNotBefore) {
  const auto& levels = ui::tutorialLevels();
  for (const TutorialState& start : {startA(), startB()}) {
    SCOPED_TRACE(start.scene.volume.source == "builtin:buckyball" ? "start A" : "start B");
    for (int li = 0; li < int(levels.size()); ++li) {
      for (int si = 0; si < int(levels[std::size_t(li)].steps.size()); ++si) {
        const ui::TutorialStep& step = levels[std::size_t(li)].steps[std::size_t(si)];
        SCOPED_TRACE(step.id);
        const auto action = actions().find(step.id);
        ASSERT_NE(action, actions().end()) << "no action in this test for step " << step.id;
        ui::Tutorial t;
        ASSERT_TRUE(t.goTo(li, si, start));
        EXPECT_EQ(t.currentStep().id, step.id);
        // Not on the state it began with, however often it is checked.
        EXPECT_FALSE(t.update(start));
        EXPECT_FALSE(t.update(start));
        EXPECT_FALSE(t.currentCompleted());
        // Not on a near miss.
        const auto misses = nearMisses().equal_range(step.id);
        for (auto it = misses.first; it != misses.second; ++it) {
          TutorialState almost = start;
          it->second(almost);
          EXPECT_FALSE(t.update(almost)) << "a near miss completed it";
        }
        EXPECT_FALSE(t.currentCompleted());
        // After its action: completed, reported once.
        TutorialState done = start;
        action->second(done);
        EXPECT_TRUE(t.update(done));
        EXPECT_TRUE(t.currentCompleted());
        EXPECT_TRUE(t.isCompleted(step.id));
        EXPECT_FALSE(t.update(done));
        EXPECT_EQ(t.completedCount(), 1u);
      }
    }
  }
}

TEST(Tutorial, WalksThroughAllStepsAndBeginsEachFromTheStateThen) {
  ui::Tutorial t;
  TutorialState s = startA();
  EXPECT_FALSE(t.begun());
  EXPECT_FALSE(t.update(s));  // begins
  EXPECT_TRUE(t.begun());
  std::size_t steps = 0;
  do {
    ++steps;
    const std::string id = t.currentStep().id;
    EXPECT_FALSE(t.update(s)) << id;
    actions().at(id)(s);
    EXPECT_TRUE(t.update(s)) << id;
  } while (t.next(s));
  EXPECT_EQ(steps, t.stepCount());
  EXPECT_TRUE(t.finished());
  EXPECT_EQ(t.levelIndex(), int(t.levels().size()) - 1);
  EXPECT_FALSE(t.next(s));
  // Back one step: the state now is its new start, so it stays completed but is re-begun.
  EXPECT_TRUE(t.previous(s));
  EXPECT_EQ(t.stepStart()->scene.render.stepVoxels, s.scene.render.stepVoxels);
  EXPECT_FALSE(t.goTo(99, 0, s));
  EXPECT_FALSE(t.goTo(0, 99, s));
  EXPECT_TRUE(t.goTo(0, 0, s));
  EXPECT_FALSE(t.previous(s));
}

TEST(Tutorial, ProgressSavesAndLoads) {
  test::ScratchDir dir;
  ui::Tutorial t;
  TutorialState s = startA();
  t.update(s);
  for (int i = 0; i < 4; ++i) {
    actions().at(t.currentStep().id)(s);
    ASSERT_TRUE(t.update(s));
    ASSERT_TRUE(t.next(s));
  }
  const std::string path = dir.file("progress.json");
  ASSERT_TRUE(t.saveProgress(path));
  ui::Tutorial loaded;
  const ui::EditorResult r = loaded.loadProgress(path);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(loaded.levelIndex(), t.levelIndex());
  EXPECT_EQ(loaded.stepIndex(), t.stepIndex());
  EXPECT_EQ(loaded.completedCount(), 4u);
  for (const char* id : {"goal.picture", "goal.preview", "volume.grid", "volume.histogram"})
    EXPECT_TRUE(loaded.isCompleted(id));
  EXPECT_FALSE(loaded.begun());
  EXPECT_EQ(loaded.progressJson(), t.progressJson());
}

TEST(Tutorial, ABadProgressFileKeepsTheProgressAndNamesTheField) {
  ui::Tutorial t;
  TutorialState s = startA();
  t.update(s);
  actions().at(t.currentStep().id)(s);
  ASSERT_TRUE(t.update(s));
  ASSERT_TRUE(t.next(s));
  const std::string before = t.progressJson();
  struct Bad {
    std::string text, mustMention;
  };
  const Bad cases[] = {
      {R"({"version": 1, "level": "goal", "step": "goal.nope", "completed": []})", "'step'"},
      {R"({"version": 1, "level": "nowhere", "step": "goal.picture"})", "'level'"},
      {R"({"version": 2, "level": "goal", "step": "goal.picture"})", "'version'"},
      {R"({"version": 1, "level": "goal", "step": "goal.picture", "completed": [3]})", "completed[0]"},
      {R"({"version": 1, "level": "goal", "step": "goal.picture", "extra": true})", "extra"},
      {R"({"version": 1, "level": "goal")", "not valid JSON"},
  };
  for (const Bad& b : cases) {
    const ui::EditorResult r = t.loadProgressJson(b.text, "progress.json");
    EXPECT_FALSE(r.ok) << b.text;
    EXPECT_NE(r.message.find("progress.json"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find(b.mustMention), std::string::npos) << r.message;
    EXPECT_EQ(t.progressJson(), before);
    EXPECT_TRUE(t.begun());
  }
  // Ids of steps that no longer exist are dropped, not an error.
  const ui::EditorResult ok = t.loadProgressJson(
      R"({"version": 1, "level": "rays", "step": "rays.select", "completed": ["goal.picture", "old.step"]})", "p.json");
  ASSERT_TRUE(ok.ok) << ok.message;
  EXPECT_EQ(t.completedCount(), 1u);
  EXPECT_EQ(t.currentStep().id, "rays.select");
  EXPECT_FALSE(t.loadProgress("/no/such/progress.json").ok);
}

// ---------------------------------------------------------------------------------------------
// Scenarios

// The "three times faster" case measured for this test: Marschner-Lobb 32³, a TF that turns
// opaque between 0.35 and 0.5, step 0.25 voxels, no early termination. Step 1 with early
// termination takes ~7.7x fewer samples at an RMSE of ~0.6/255 (invisible); step 4 takes ~14x
// fewer at ~6.4/255, early termination with a cutoff of 0.3 and step 3 ~27x fewer at ~10/255.
struct FasterCase {
  TutorialState start;
  Volume volume;
};

FasterCase fasterCase() {
  FasterCase c;
  c.start.scene.volume.source = "builtin:marschner-lobb";
  c.start.scene.volume.builtinDims = glm::ivec3(32);
  c.volume = loadSceneVolume(c.start.scene.volume);
  c.start.scene.transferFunction =
      TransferFunction({ControlPoint{0.0f, {1, 1, 1, 0}}, ControlPoint{0.35f, {1, 1, 1, 0}},
                        ControlPoint{0.5f, {1, 0.8f, 0.6f, 1}}, ControlPoint{1.0f, {1, 0.8f, 0.6f, 1}}});
  c.start.scene.render.stepVoxels = 0.25f;
  return c;
}

TEST(Scenario, ThreeTimesFasterPassesOnlyWithoutVisibleChange) {
  FasterCase c = fasterCase();
  const ui::ScenarioRun run("faster", c.start, c.volume);
  ASSERT_EQ(run.referenceImage().width, 64);
  {
    const ui::ScenarioResult r = run.check(c.start, c.volume);
    EXPECT_FALSE(r.passed) << r.message;
    EXPECT_DOUBLE_EQ(r.speedup, 1.0);
    EXPECT_EQ(r.rmse, 0.0);
  }
  {
    SCOPED_TRACE("step 1 + early termination: faster and invisible");
    TutorialState s = c.start;
    s.scene.render.stepVoxels = 1.0f;
    s.scene.render.earlyTermination = true;
    const ui::ScenarioResult r = run.check(s, c.volume);
    EXPECT_TRUE(r.passed) << r.message;
    EXPECT_GE(r.speedup, 3.0);
    EXPECT_LE(r.rmse, 2.0 / 255.0);
    EXPECT_GT(r.startSamples, r.samples);
  }
  {
    SCOPED_TRACE("step 4: faster, visibly different");
    TutorialState s = c.start;
    s.scene.render.stepVoxels = 4.0f;
    const ui::ScenarioResult r = run.check(s, c.volume);
    EXPECT_FALSE(r.passed) << r.message;
    EXPECT_GE(r.speedup, 3.0) << "the failing case must be fast enough, so that the image check fails it";
    EXPECT_GT(r.rmse, 2.0 / 255.0);
    EXPECT_NE(r.message.find("changed visibly"), std::string::npos) << r.message;
  }
  {
    SCOPED_TRACE("a low cutoff: faster, visibly different");
    TutorialState s = c.start;
    s.scene.render.stepVoxels = 3.0f;
    s.scene.render.earlyTermination = true;
    s.scene.render.opacityCutoff = 0.3f;
    const ui::ScenarioResult r = run.check(s, c.volume);
    EXPECT_FALSE(r.passed) << r.message;
    EXPECT_GE(r.speedup, 3.0);
  }
  {
    SCOPED_TRACE("early termination alone: invisible but not fast enough");
    TutorialState s = c.start;
    s.scene.render.earlyTermination = true;
    const ui::ScenarioResult r = run.check(s, c.volume);
    EXPECT_FALSE(r.passed) << r.message;
    EXPECT_LT(r.speedup, 3.0);
    EXPECT_LE(r.rmse, 2.0 / 255.0);
  }
  {
    SCOPED_TRACE("another dataset");
    TutorialState s = c.start;
    s.scene.volume.source = "builtin:sphere";
    s.scene.render.stepVoxels = 1.0f;
    s.scene.render.earlyTermination = true;
    const Volume other = makeBuiltinVolume("sphere", glm::ivec3(32));
    const ui::ScenarioResult r = run.check(s, other);
    EXPECT_FALSE(r.passed);
    EXPECT_NE(r.message.find("dataset changed"), std::string::npos) << r.message;
  }
}

TEST(Scenario, FewerSamplesWithEarlyTerminationKeepsTheStep) {
  // Measured: early termination alone (cutoff 0.99) takes ~1.95x fewer samples at ~0.1/255; a
  // cutoff of 0.3 ~2.4x fewer at ~20/255 (what lies behind the front layers goes missing).
  FasterCase c = fasterCase();
  const ui::ScenarioRun run("fewer-samples-ert", c.start, c.volume);
  EXPECT_FALSE(run.check(c.start, c.volume).passed);
  TutorialState s = c.start;
  s.scene.render.earlyTermination = true;
  const ui::ScenarioResult ok = run.check(s, c.volume);
  EXPECT_TRUE(ok.passed) << ok.message;
  EXPECT_GE(ok.speedup, 1.5);
  TutorialState low = s;
  low.scene.render.opacityCutoff = 0.3f;
  const ui::ScenarioResult visible = run.check(low, c.volume);
  EXPECT_FALSE(visible.passed) << visible.message;
  EXPECT_GE(visible.speedup, 1.5);
  s.scene.render.stepVoxels = 0.5f;
  const ui::ScenarioResult stepChanged = run.check(s, c.volume);
  EXPECT_FALSE(stepChanged.passed) << stepChanged.message;
  EXPECT_NE(stepChanged.message.find("sample distance must stay"), std::string::npos) << stepChanged.message;
}

TEST(Scenario, ShowOnlyTheSurface) {
  // A solid sphere and a TF that turns opaque between 0.35 and 0.5: rays stop right at its surface.
  FasterCase c = fasterCase();
  c.start.scene.volume.source = "builtin:sphere";
  c.volume = loadSceneVolume(c.start.scene.volume);
  TutorialState translucent = c.start;
  translucent.scene.transferFunction = test::rampTF(glm::vec4(1, 1, 1, 0), glm::vec4(1, 1, 1, 0.05f));
  const ui::ScenarioRun run("surface", translucent, c.volume);
  const ui::ScenarioResult start = run.check(translucent, c.volume);
  EXPECT_FALSE(start.passed) << start.message;

  TutorialState first = translucent;
  first.scene.render.compositing = Compositing::First;
  EXPECT_TRUE(run.check(first, c.volume).passed);

  TutorialState maximum = translucent;
  maximum.scene.render.compositing = Compositing::Maximum;
  EXPECT_FALSE(run.check(maximum, c.volume).passed);

  TutorialState opaqueTf = translucent;
  opaqueTf.scene.transferFunction = c.start.scene.transferFunction;
  const ui::ScenarioResult opaque = run.check(opaqueTf, c.volume);
  EXPECT_TRUE(opaque.passed) << opaque.message;

  TutorialState invisible = translucent;
  invisible.scene.transferFunction = test::constantTF(glm::vec3(1), 0.0f);
  const ui::ScenarioResult none = run.check(invisible, c.volume);
  EXPECT_FALSE(none.passed);
  EXPECT_NE(none.message.find("nothing is visible"), std::string::npos) << none.message;
}

// The density above which the densest `fraction` of the voxels above 0.07 lie, recomputed here
// from the histogram.
float densestFrom(const Volume& v, double fraction) {
  const auto& h = v.histogram();
  std::uint64_t total = 0;
  for (std::size_t i = 0; i < h.size(); ++i)
    if (double(i + 1) / 256.0 > 0.07) total += h[i];
  std::uint64_t sum = 0;
  for (std::size_t i = h.size(); i-- > 0;) {
    sum += h[i];
    if (double(sum) >= fraction * double(total)) return float(i) / 256.0f;
  }
  return 0.0f;
}

TEST(Scenario, ShowOnlyTheDensestPart) {
  TutorialState s;
  s.scene.volume.source = "builtin:shells";
  s.scene.volume.builtinDims = glm::ivec3(32);
  s.scene.transferFunction = TransferFunction::preset("grey");
  const Volume volume = loadSceneVolume(s.scene.volume);
  const float q = densestFrom(volume, 0.2);
  ASSERT_GT(q, 0.15f);
  ASSERT_LT(q, 0.9f);
  const ui::ScenarioRun run("densest", s, volume);
  const ui::ScenarioResult grey = run.check(s, volume);
  EXPECT_FALSE(grey.passed) << grey.message;
  EXPECT_NE(grey.message.find("still shows density"), std::string::npos) << grey.message;

  TutorialState hidden = s;
  hidden.scene.transferFunction =
      TransferFunction({ControlPoint{0.0f, {1, 1, 1, 0}}, ControlPoint{q - 0.03f, {1, 1, 1, 0}},
                        ControlPoint{q, {1, 0.5f, 0.2f, 0.8f}}, ControlPoint{1.0f, {1, 1, 1, 1}}});
  const ui::ScenarioResult ok = run.check(hidden, volume);
  EXPECT_TRUE(ok.passed) << ok.message;

  TutorialState tooLow = s;
  tooLow.scene.transferFunction =
      TransferFunction({ControlPoint{0.0f, {1, 1, 1, 0}}, ControlPoint{q - 0.2f, {1, 1, 1, 0}},
                        ControlPoint{q - 0.15f, {1, 0.5f, 0.2f, 0.8f}}});
  EXPECT_FALSE(run.check(tooLow, volume).passed);

  TutorialState transparent = s;
  transparent.scene.transferFunction = test::constantTF(glm::vec3(1), 0.0f);
  EXPECT_FALSE(run.check(transparent, volume).passed);

  TutorialState first = s;
  first.scene.render.compositing = Compositing::First;
  first.scene.render.isoValue = q + 0.05f;
  EXPECT_TRUE(run.check(first, volume).passed);
  first.scene.render.isoValue = q - 0.2f;
  EXPECT_FALSE(run.check(first, volume).passed);
}

TEST(Scenario, RecreateThePicture) {
  FasterCase c = fasterCase();
  c.start.scene.transferFunction = TransferFunction::preset("ml");
  const ui::ScenarioRun run("match-picture", c.start, c.volume);
  EXPECT_GT(run.referenceImage().width, 0);
  EXPECT_FALSE(run.check(c.start, c.volume).passed);
  TutorialState average = c.start;
  average.scene.render.compositing = Compositing::Average;
  EXPECT_FALSE(run.check(average, c.volume).passed);
  TutorialState maximum = c.start;
  maximum.scene.render.compositing = Compositing::Maximum;
  const ui::ScenarioResult r = run.check(maximum, c.volume);
  EXPECT_TRUE(r.passed) << r.message;
  EXPECT_EQ(r.rmse, 0.0);
}

TEST(Scenario, ListAndUnknownIds) {
  std::set<std::string> ids;
  for (const auto& s : ui::scenarios()) {
    EXPECT_FALSE(s.title.empty());
    EXPECT_FALSE(s.goal.empty());
    EXPECT_FALSE(s.hint.empty());
    ids.insert(s.id);
  }
  for (const char* id : {"surface", "densest", "faster"}) EXPECT_EQ(ids.count(id), 1u) << id;
  const Volume v = makeBuiltinVolume("sphere", glm::ivec3(8));
  const TutorialState start;  // named: GCC 12 at -O2 takes a temporary's strings for uninitialised
  try {
    ui::ScenarioRun run("nope", start, v);
    FAIL() << "an unknown id must throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nope"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("faster"), std::string::npos);
  }
}

}  // namespace
}  // namespace vvrt
