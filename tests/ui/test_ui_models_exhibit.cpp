// ctest-labels: unit exhibit
// The exhibit's models (ui/model/exhibit_*.h): the config's strict reading, the strings files
// shipped, the modes and timers on an accelerated clock (attract → visitor → idle fade → reset,
// the session limit, the countdowns, the operator's PIN), and the attract tour's path.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "vvrt/raycast/error.h"
#include "vvrt/ui/model/exhibit_config.h"
#include "vvrt/ui/model/exhibit_counters.h"
#include "vvrt/ui/model/exhibit_session.h"
#include "vvrt/ui/model/exhibit_story.h"
#include "vvrt/ui/model/exhibit_strings.h"
#include "vvrt/ui/model/exhibit_tour.h"
#include "vvrt/ui/model/tutorial.h"

namespace vvrt::ui {
namespace {

namespace fs = std::filesystem;
const std::string kExhibitDir = std::string(VVRT_SOURCE_DIR "/assets/exhibit");

// A minimal config with `extra` merged in at the top level.
std::string config(const nlohmann::json& extra = nlohmann::json::object()) {
  nlohmann::json j = {{"datasets", {{{"id", "a"}, {"scene", "a.json"}, {"title", "a.title"}}}}};
  j.update(extra);
  return j.dump();
}

std::string errorOf(const std::string& text) {
  try {
    exhibitConfigFromJson(text, "x.json", "/base");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ExhibitConfig, TheShippedExampleReadsWithItsDatasetsAndPathsResolved) {
  const ExhibitConfig c = loadExhibitConfig(kExhibitDir + "/exhibit.json");
  ASSERT_EQ(c.datasets.size(), 3u);
  EXPECT_EQ(c.datasets[0].id, "brain");
  EXPECT_EQ(c.datasets[0].tour.size(), 5u);
  ASSERT_EQ(c.story.size(), 6u);
  EXPECT_EQ(c.story[0].basis, "rays.camera");
  EXPECT_EQ(c.story[0].dataset, "brain");
  EXPECT_EQ(c.story[5].basis, "scenario:surface");
  EXPECT_EQ(storyCaption(c.story[5]), "story.scenario.surface");
  // The attract tour plays the story's first two steps.
  EXPECT_EQ(c.datasets[0].tour[3].storyStep, 0);
  EXPECT_EQ(c.datasets[0].tour[4].storyStep, 1);
  EXPECT_TRUE(fs::exists(c.datasets[0].scene)) << c.datasets[0].scene;
  EXPECT_TRUE(fs::exists(c.stringsDir + "/de.json"));
  EXPECT_EQ(c.languages, (std::vector<std::string>{"en", "de"}));
  EXPECT_EQ(c.pin, "2718");
  EXPECT_EQ(c.datasets[0].tour[1].cut, "front");
  EXPECT_EQ(c.datasets[0].tour[2].compositing, Compositing::Maximum);
}

TEST(ExhibitConfig, DefaultsFillWhatIsLeftOutAndADatasetWithoutATourStillGetsOne) {
  const ExhibitConfig c = exhibitConfigFromJson(config(), "x.json", "/base");
  EXPECT_EQ(c.language, "en");
  EXPECT_EQ(c.languages, std::vector<std::string>{"en"});
  EXPECT_EQ(c.datasets[0].scene, "/base/a.json");
  EXPECT_EQ(c.stringsDir, "/base/strings");
  ASSERT_EQ(c.datasets[0].tour.size(), 1u);
  EXPECT_GT(c.datasets[0].tour[0].seconds, 0.0);
  EXPECT_DOUBLE_EQ(c.timeouts.idleSeconds, 90.0);
}

TEST(ExhibitConfig, EveryMistakeNamesTheFileAndTheField) {
  EXPECT_EQ(errorOf(config({{"colour", 1}})), "x.json: field 'colour' is not a known field");
  EXPECT_EQ(errorOf(config({{"timeouts", {{"idle_seconds", "long"}}}})),
            "x.json: field 'timeouts.idle_seconds' must be a number of seconds");
  EXPECT_NE(errorOf(config({{"timeouts", {{"idle_seconds", 2}}}})).find("'timeouts.idle_seconds' must be from 5"),
            std::string::npos);
  EXPECT_NE(errorOf(config({{"timeouts", {{"idle_seconds", 10}, {"countdown_seconds", 10}}}}))
                .find("'timeouts.countdown_seconds' must be shorter than idle_seconds"),
            std::string::npos);
  EXPECT_NE(errorOf(config({{"operator", {{"pin", "12a4"}}}})).find("'operator.pin' must be 4 to 8 digits"),
            std::string::npos);
  EXPECT_NE(errorOf(config({{"operator", nlohmann::json::object()}})).find("'operator.pin' is missing"),
            std::string::npos);
  EXPECT_NE(errorOf(config({{"display", {{"window", {100}}}}})).find("'display.window' must be [width, height]"),
            std::string::npos);
  EXPECT_NE(errorOf(config({{"language", "English"}})).find("'language' must be a language code"), std::string::npos);
  EXPECT_NE(errorOf(config({{"languages", {"de", "de"}}})).find("'languages[1]' names \"de\" twice"),
            std::string::npos);
  EXPECT_NE(errorOf(R"({"datasets": []})").find("'datasets' must hold 1 to 16 entries, got 0"), std::string::npos);
  EXPECT_NE(errorOf("{}").find("'datasets' is missing"), std::string::npos);
  EXPECT_NE(errorOf("[1]").find("'the config' must be an object"), std::string::npos);
  EXPECT_NE(errorOf("{").find("x.json: not valid JSON"), std::string::npos);

  const auto withDataset = [](const nlohmann::json& d) {
    nlohmann::json j = {{"datasets", {d}}};
    return j.dump();
  };
  const nlohmann::json ok = {{"id", "a"}, {"scene", "a.json"}, {"title", "a.title"}};
  nlohmann::json d = ok;
  d["id"] = "Brain!";
  EXPECT_NE(errorOf(withDataset(d)).find("'datasets[0].id' must be 1 to 32 of a-z"), std::string::npos);
  d = ok;
  d.erase("title");
  EXPECT_NE(errorOf(withDataset(d)).find("'datasets[0].title' is missing"), std::string::npos);
  d = ok;
  d["title"] = "has space";
  EXPECT_NE(errorOf(withDataset(d)).find("'datasets[0].title' must be a strings key"), std::string::npos);
  d = ok;
  d["tour"] = {{{"seconds", 0.1}}};
  EXPECT_NE(errorOf(withDataset(d)).find("'datasets[0].tour[0].seconds' must be from 0.5"), std::string::npos);
  d = ok;
  d["tour"] = {{{"compositing", "xray"}}};
  EXPECT_NE(errorOf(withDataset(d)).find("'datasets[0].tour[0].compositing' must be accumulate"), std::string::npos);
  d = ok;
  d["tour"] = {{{"cut", "diagonal"}}};
  EXPECT_NE(errorOf(withDataset(d)).find("'datasets[0].tour[0].cut' must be none, front, top or side"),
            std::string::npos);
  d = ok;
  d["story"] = {{{"tutorial", "rays.camera"}}};
  EXPECT_NE(errorOf(withDataset(d)).find("'datasets[0].story' is not a dataset's any more"), std::string::npos);
  d = ok;
  d["tour"] = {{{"story_step", 1}}};
  EXPECT_NE(errorOf(withDataset(d)).find("'datasets[0].tour[0].story_step' must be a step of 'story' (1 to 0), got 1"),
            std::string::npos);
  d["tour"] = {{{"story_step", 1}, {"cut", "top"}}};
  EXPECT_NE(errorOf(withDataset(d)).find("'datasets[0].tour[0].cut' must not be given with story_step"),
            std::string::npos);
  const nlohmann::json twice = {{"datasets", {ok, ok}}};
  EXPECT_NE(errorOf(twice.dump()).find("'datasets[1].id' \"a\" is used by another dataset"), std::string::npos);
}

TEST(ExhibitConfig, TheHeadsetStationIsOffUnlessTheConfigNamesIt) {
  EXPECT_EQ(exhibitConfigFromJson(config(), "x.json", "/base").headset, ExhibitHeadset::Off);
  EXPECT_EQ(exhibitConfigFromJson(config({{"headset", "auto"}}), "x.json", "/base").headset, ExhibitHeadset::Auto);
  EXPECT_EQ(exhibitConfigFromJson(config({{"headset", "required"}}), "x.json", "/base").headset,
            ExhibitHeadset::Required);
  EXPECT_EQ(errorOf(config({{"headset", "yes"}})),
            "x.json: field 'headset' must be \"auto\", \"required\" or \"off\", got \"yes\"");
  EXPECT_NE(errorOf(config({{"headset", true}})).find("'headset'"), std::string::npos);
  EXPECT_EQ(loadExhibitConfig(kExhibitDir + "/exhibit.json").headset, ExhibitHeadset::Auto);
}

TEST(ExhibitConfig, AStoryStepIsBuiltOnOneTutorialStepOrScenarioAndNamesAKnownDataset) {
  const auto story = [](const nlohmann::json& steps) { return config({{"story", steps}}); };
  const ExhibitConfig c = exhibitConfigFromJson(
      story({{{"tutorial", "compositing.maximum"}, {"dataset", "a"}, {"orbit_degrees", 30}, {"cut", "top"}},
             {{"scenario", "surface"}, {"caption", "my.caption"}}}),
      "x.json", "/base");
  ASSERT_EQ(c.story.size(), 2u);
  EXPECT_EQ(c.story[0].basis, "compositing.maximum");
  EXPECT_EQ(storyCaption(c.story[0]), "story.compositing.maximum");
  EXPECT_FLOAT_EQ(c.story[0].orbitDegrees, 30.0f);
  EXPECT_EQ(c.story[0].cut, "top");
  EXPECT_EQ(c.story[1].basis, "scenario:surface");
  EXPECT_EQ(c.story[1].dataset, "");
  EXPECT_EQ(storyCaption(c.story[1]), "my.caption");

  EXPECT_NE(errorOf(story({{{"dataset", "a"}}})).find("'story[0].tutorial' is missing: a story step is built on one"),
            std::string::npos);
  EXPECT_NE(errorOf(story({{{"tutorial", "rays.camera"}, {"scenario", "surface"}}}))
                .find("'story[0].tutorial' and 'scenario' are both given"),
            std::string::npos);
  // A tutorial step the story cannot show (it needs the learner's own click on Render Image).
  const std::string unknown = errorOf(story({{{"tutorial", "goal.picture"}}}));
  EXPECT_NE(unknown.find("'story[0].tutorial' \"goal.picture\" is not one the story can show (tutorial steps: "
                         "rays.camera, "),
            std::string::npos)
      << unknown;
  EXPECT_NE(unknown.find("; scenarios: surface)"), std::string::npos) << unknown;
  EXPECT_NE(errorOf(story({{{"scenario", "faster"}}})).find("'story[0].scenario' \"faster\" is not one"),
            std::string::npos);
  EXPECT_NE(errorOf(story({{{"tutorial", "rays.camera"}, {"dataset", "b"}}}))
                .find("'story[0].dataset' \"b\" is not the id of a dataset"),
            std::string::npos);
  EXPECT_NE(errorOf(story({{{"tutorial", "rays.camera"}, {"text", "x"}}})).find("'story[0].text' is not a known field"),
            std::string::npos);
}

// The state of a learner who has just opened `scene` (the dataset shown, nothing clicked).
TutorialState freshState(const Scene& scene) {
  TutorialState s;
  s.scene = scene;
  return s;
}

const TutorialStep* tutorialStep(const std::string& id) {
  for (const TutorialLevel& l : tutorialLevels())
    for (const TutorialStep& s : l.steps)
      if (s.id == id) return &s;
  return nullptr;
}

TEST(ExhibitStory, EveryStepDoesWhatItsTutorialStepAsksOnEveryShippedScene) {
  // The tutorial's own checks judge the story: a step built on "compositing.maximum" leaves the
  // state in which that tutorial step counts as done.
  for (const char* file : {"brain.json", "grey_matter.json", "buckyball.json"}) {
    const Scene scene = loadScene(kExhibitDir + "/scenes/" + file);
    const TutorialState start = freshState(scene);
    for (const StoryBasis& b : storyBases()) {
      if (b.scenario) continue;
      const TutorialStep* step = tutorialStep(b.id);
      ASSERT_NE(step, nullptr) << b.id << " is not a tutorial step";
      EXPECT_FALSE(step->check(start, start)) << b.id << ": done before the step did anything";
      EXPECT_TRUE(step->check(start, storyState(start, b.look))) << file << ": " << b.id;
    }
  }
}

TEST(ExhibitStory, AScenarioStepPassesTheScenariosCheck) {
  Scene scene;
  scene.volume.source = "builtin:sphere";
  scene.volume.builtinDims = glm::ivec3(24);
  scene.transferFunction = TransferFunction::preset("sphere");
  const Volume volume = loadSceneVolume(scene.volume);
  const TutorialState start = freshState(scene);
  for (const StoryBasis& b : storyBases()) {
    if (!b.scenario) continue;
    ScenarioOptions options;
    options.imageSize = 16;  // the checks' own pictures, small: this is a unit test
    const ScenarioRun run(b.scenarioId(), start, volume, options);
    const ScenarioResult r = run.check(storyState(start, b.look), volume);
    EXPECT_TRUE(r.passed) << b.id << ": " << r.message;
  }
}

TEST(ExhibitStory, StepsDoNotAddUpAndShowTheirRaysAndPixel) {
  const Scene scene = loadScene(kExhibitDir + "/scenes/brain.json");
  const StoryBasis* select = findStoryBasis("rays.select");
  const StoryBasis* opacity = findStoryBasis("tf.opacity");
  const StoryBasis* camera = findStoryBasis("rays.camera");
  ASSERT_TRUE(select && opacity && camera);
  EXPECT_EQ(findStoryBasis("goal.picture"), nullptr);
  Scene a = scene;
  StoryView view;
  applyStoryLook(select->look, a, view);
  EXPECT_TRUE(view.rays);
  ASSERT_TRUE(view.selectedPixel.has_value());
  EXPECT_EQ(*view.selectedPixel, glm::ivec2(1, 1));  // the 3x3 screen's centre
  // The same step twice, from the dataset's scene each time: the same look (Back shows exactly
  // what Next showed).
  Scene once = scene, twice = scene;
  applyStoryLook(opacity->look, once, view);
  applyStoryLook(opacity->look, twice, view);
  EXPECT_FALSE(view.selectedPixel.has_value());
  EXPECT_FALSE(view.rays);
  for (float d = 0.0f; d <= 1.0f; d += 0.125f) {
    EXPECT_FLOAT_EQ(once.transferFunction.evaluate(d).w, twice.transferFunction.evaluate(d).w);
    EXPECT_LE(once.transferFunction.evaluate(d).w, scene.transferFunction.evaluate(d).w);
  }
  Scene turned = scene;
  applyStoryLook(camera->look, turned, view);
  const Camera& v0 = scene.virtualScreen.camera;
  const Camera& v1 = turned.virtualScreen.camera;
  EXPECT_NEAR(glm::length(v1.eye - v1.target), glm::length(v0.eye - v0.target), 1e-5f);
  EXPECT_GT(glm::length(v1.eye - v0.eye), 0.1f);
}

TEST(ExhibitCuts, EachCutIsAPlaneThroughTheTargetFixedToTheStartingView) {
  Camera view;
  view.eye = {0, -3, 0};
  view.target = {0, 0, 0};
  view.up = {0, 0, 1};
  const RenderSettings base;
  EXPECT_TRUE(withCut(base, "", view).clipPlanes.empty());
  EXPECT_TRUE(withCut(base, "none", view).clipPlanes.empty());
  const RenderSettings front = withCut(base, "front", view);
  ASSERT_EQ(front.clipPlanes.size(), 1u);
  // Keeps normal·x ≤ 0: the far half (y > 0) of a viewer at −y; the near half goes.
  EXPECT_NEAR(front.clipPlanes[0].normal.y, -1.0f, 1e-6f);
  EXPECT_NEAR(withCut(base, "top", view).clipPlanes[0].normal.z, 1.0f, 1e-6f);
  EXPECT_NEAR(std::fabs(withCut(base, "side", view).clipPlanes[0].normal.x), 1.0f, 1e-6f);
  // One cut at a time: a cut replaces the scene's own clipping.
  RenderSettings clipped = base;
  clipped.clipPlanes.push_back({});
  clipped.clipBox = ClipBox{};
  const RenderSettings top = withCut(clipped, "top", view);
  EXPECT_EQ(top.clipPlanes.size(), 1u);
  EXPECT_FALSE(top.clipBox.has_value());
  EXPECT_THROW(withCut(base, "diagonal", view), InputError);
}

TEST(ExhibitStrings, TheShippedLanguagesHoldEveryTextTheUiAndTheExampleUse) {
  const ExhibitConfig c = loadExhibitConfig(kExhibitDir + "/exhibit.json");
  const ExhibitStrings s = ExhibitStrings::load(c.stringsDir, c.languages);
  std::vector<std::string> keys = exhibitUiKeys();
  keys.push_back(c.title);
  for (const ExhibitDataset& d : c.datasets) {
    keys.push_back(d.title);
    keys.push_back(d.caption);
    for (const TourStep& t : d.tour) keys.push_back(t.caption);
  }
  for (const StoryStep& t : c.story) keys.push_back(storyCaption(t));
  // Every step a story may be built on has its caption in both languages, not only the example's.
  for (const StoryBasis& b : storyBases()) keys.push_back(b.captionKey());
  EXPECT_EQ(s.missing(keys), std::vector<std::string>{});
  ExhibitStrings de = s;
  de.setLanguage("de");
  EXPECT_EQ(de.text("ui.next"), "Weiter");
  EXPECT_EQ(s.text("ui.next"), "Next");
}

TEST(ExhibitStrings, AMissingTextFallsBackAndANumberIsFilledIn) {
  ExhibitStrings s({{"en", {{"a", "A"}, {"n", "in {n} s, {n}!"}}}, {"de", {{"b", "B"}}}}, {"en", "de"});
  s.setLanguage("de");
  EXPECT_EQ(s.text("b"), "B");
  EXPECT_EQ(s.text("a"), "A");              // English's
  EXPECT_EQ(s.text("nowhere"), "nowhere");  // the key itself, never an empty button
  EXPECT_EQ(s.text("n", 7), "in 7 s, 7!");
  EXPECT_EQ(s.missing({"a", "b"}), (std::vector<std::string>{"en: b", "de: a"}));
  s.setLanguage("fr");  // not offered: stays
  EXPECT_EQ(s.language(), "de");
}

TEST(ExhibitStrings, ABrokenStringsFileIsAnErrorNamingIt) {
  const fs::path dir = fs::temp_directory_path() / "vvrt_exhibit_strings";
  fs::create_directories(dir);
  { std::ofstream(dir / "en.json") << R"({"a": 1})"; }
  try {
    ExhibitStrings::load(dir.string(), {"en"});
    FAIL() << "no error";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("en.json: field 'a' must be a string"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ExhibitStrings::load(dir.string(), {"xx"}), SceneError);  // no xx.json
}

ExhibitTimeouts timeouts(double idle = 60, double fade = 2, double limit = 0, double countdown = 10) {
  ExhibitTimeouts t;
  t.idleSeconds = idle;
  t.fadeSeconds = fade;
  t.sessionLimitSeconds = limit;
  t.countdownSeconds = countdown;
  return t;
}

std::vector<ExhibitEvent::Kind> kinds(ExhibitSession& s) {
  std::vector<ExhibitEvent::Kind> out;
  for (const ExhibitEvent& e : s.takeEvents()) out.push_back(e.kind);
  return out;
}

using Kind = ExhibitEvent::Kind;

TEST(ExhibitSession, InputStartsAVisitorSessionAndTheIdleTimeoutFadesBackAndResets) {
  ManualExhibitClock clock;
  ExhibitSession s(timeouts(), "1234", clock);
  EXPECT_EQ(s.mode(), ExhibitMode::Attract);
  clock.advance(100);
  s.update();
  EXPECT_DOUBLE_EQ(s.attractSeconds(), 100.0);
  s.visitorInput();
  EXPECT_EQ(s.mode(), ExhibitMode::Visitor);
  EXPECT_EQ(kinds(s), std::vector<Kind>{Kind::SessionStarted});
  // Input keeps it going.
  for (int i = 0; i < 10; ++i) {
    clock.advance(50);
    s.update();
    s.visitorInput();
  }
  EXPECT_EQ(s.mode(), ExhibitMode::Visitor);
  EXPECT_FALSE(s.countdown().has_value());
  // Quiet: the countdown shows in the last 10 s, then the fade, then attract mode.
  clock.advance(49.5);
  s.update();
  EXPECT_FALSE(s.countdown().has_value());  // 10.5 s left
  clock.advance(1.0);
  s.update();
  ASSERT_TRUE(s.countdown().has_value());
  EXPECT_EQ(s.countdown()->kind, ExhibitSession::Countdown::Kind::Idle);
  EXPECT_EQ(s.countdown()->secondsLeft, 10);  // 9.5 s, in whole seconds
  clock.advance(9.5);
  s.update();
  EXPECT_EQ(s.mode(), ExhibitMode::Visitor);
  EXPECT_DOUBLE_EQ(s.fade(), 0.0);
  clock.advance(1.0);
  s.update();
  EXPECT_NEAR(s.fade(), 0.5, 1e-9);
  clock.advance(1.0);
  s.update();
  EXPECT_EQ(s.mode(), ExhibitMode::Attract);
  const std::vector<ExhibitEvent> ended = s.takeEvents();
  ASSERT_EQ(ended.size(), 1u);
  EXPECT_EQ(ended[0].kind, Kind::SessionEnded);
  EXPECT_EQ(ended[0].reason, "idle");
  EXPECT_NEAR(ended[0].sessionSeconds, 500 + 60 + 2.0, 1e-9);
  // Attract mode fades in, and its tour starts from the beginning.
  EXPECT_NEAR(s.fade(), 1.0, 1e-9);
  clock.advance(1.0);
  s.update();
  EXPECT_NEAR(s.fade(), 0.5, 1e-9);
  EXPECT_DOUBLE_EQ(s.attractSeconds(), 1.0);
  EXPECT_EQ(s.sessions(), 1);
}

TEST(ExhibitSession, PuttingTheHeadsetOnStartsASessionTakingItOffLetsTheIdleTimeoutEndIt) {
  ManualExhibitClock clock;
  ExhibitSession s(timeouts(60, 2, 0, 10), "1234", clock);
  clock.advance(30);
  s.headsetWorn(false);
  s.update();
  EXPECT_EQ(s.mode(), ExhibitMode::Attract);
  s.headsetWorn(true);  // put on
  EXPECT_EQ(s.mode(), ExhibitMode::Visitor);
  EXPECT_EQ(kinds(s), std::vector<Kind>{Kind::SessionStarted});
  // Worn for ten minutes without a touch: no countdown, no timeout.
  for (int i = 0; i < 600; ++i) {
    clock.advance(1);
    s.headsetWorn(true);
    s.update();
    EXPECT_FALSE(s.countdown().has_value());
  }
  EXPECT_EQ(s.mode(), ExhibitMode::Visitor);
  // Taken off: the idle timeout runs from then (60 s, the fade 2 s) and resets everything.
  for (int i = 0; i < 55; ++i) {
    clock.advance(1);
    s.headsetWorn(false);
    s.update();
  }
  ASSERT_TRUE(s.countdown().has_value());
  EXPECT_EQ(s.countdown()->secondsLeft, 5);
  for (int i = 0; i < 7; ++i) {
    clock.advance(1);
    s.headsetWorn(false);
    s.update();
  }
  EXPECT_EQ(s.mode(), ExhibitMode::Attract);
  const std::vector<ExhibitEvent> ended = s.takeEvents();
  ASSERT_EQ(ended.size(), 1u);
  EXPECT_EQ(ended[0].reason, "idle");
  EXPECT_NEAR(ended[0].sessionSeconds, 600 + 62, 1e-9);
  // Put on again within the idle time keeps the session; after it, starts a new one.
  s.headsetWorn(true);
  EXPECT_EQ(s.mode(), ExhibitMode::Visitor);
  EXPECT_EQ(s.sessions(), 2);
  clock.advance(20);
  s.headsetWorn(false);
  s.update();
  clock.advance(20);
  s.headsetWorn(true);
  s.update();
  EXPECT_EQ(s.sessions(), 2);
  EXPECT_EQ(s.mode(), ExhibitMode::Visitor);
}

TEST(ExhibitSession, ASessionLimitUnderTheHeadsetIsNotStartedAgainUntilItIsTakenOffAndOn) {
  ManualExhibitClock clock;
  ExhibitSession s(timeouts(60, 1, 120, 10), "1234", clock);
  s.headsetWorn(true);
  ASSERT_EQ(s.mode(), ExhibitMode::Visitor);
  for (int i = 0; i < 122; ++i) {
    clock.advance(1);
    s.headsetWorn(true);
    s.update();
  }
  EXPECT_EQ(s.mode(), ExhibitMode::Attract);
  EXPECT_EQ(kinds(s), (std::vector<Kind>{Kind::SessionStarted, Kind::SessionEnded}));
  // Still worn a minute later: no new session (the same wearer does not hold the station).
  for (int i = 0; i < 60; ++i) {
    clock.advance(1);
    s.headsetWorn(true);
    s.update();
  }
  EXPECT_EQ(s.mode(), ExhibitMode::Attract);
  EXPECT_EQ(s.sessions(), 1);
  // Off and on again (the next visitor): a new session.
  s.headsetWorn(false);
  clock.advance(5);
  s.headsetWorn(true);
  EXPECT_EQ(s.mode(), ExhibitMode::Visitor);
  EXPECT_EQ(s.sessions(), 2);
}

TEST(ExhibitSession, InputDuringTheIdleFadeKeepsTheSession) {
  ManualExhibitClock clock;
  ExhibitSession s(timeouts(), "1234", clock);
  s.visitorInput();
  clock.advance(61);
  s.update();
  clock.advance(1);
  s.update();
  EXPECT_GT(s.fade(), 0.0);
  s.visitorInput();
  EXPECT_DOUBLE_EQ(s.fade(), 0.0);
  clock.advance(5);
  s.update();
  EXPECT_EQ(s.mode(), ExhibitMode::Visitor);
  EXPECT_EQ(kinds(s), std::vector<Kind>{Kind::SessionStarted});
}

TEST(ExhibitSession, TheSessionLimitEndsASessionEvenWithInputAndCountsDownFirst) {
  ManualExhibitClock clock;
  ExhibitSession s(timeouts(60, 2, 120, 10), "1234", clock);
  s.visitorInput();
  std::optional<ExhibitSession::Countdown> seen;
  for (int i = 0; i < 130 && s.mode() == ExhibitMode::Visitor; ++i) {
    clock.advance(1);
    s.update();
    if (s.countdown() && !seen) seen = s.countdown();
    s.visitorInput();
  }
  ASSERT_TRUE(seen.has_value());
  EXPECT_EQ(seen->kind, ExhibitSession::Countdown::Kind::Limit);
  EXPECT_EQ(seen->secondsLeft, 10);
  EXPECT_EQ(s.mode(), ExhibitMode::Attract);
  const std::vector<ExhibitEvent> e = s.takeEvents();
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[1].reason, "limit");
  EXPECT_NEAR(e[1].sessionSeconds, 122.0, 1e-9);
  // The same hands touching on do not start the next session at once: the queue's turn comes
  // after the hold-off.
  s.visitorInput();
  EXPECT_EQ(s.mode(), ExhibitMode::Attract);
  clock.advance(ExhibitSession::kLimitHoldOffSeconds);
  s.update();
  s.visitorInput();
  EXPECT_EQ(s.mode(), ExhibitMode::Visitor);
}

TEST(ExhibitSession, TheRightPinOpensTheOperatorMenuWhichHoldsTheTimersAndQuits) {
  ManualExhibitClock clock;
  ExhibitSession s(timeouts(), "2718", clock);
  s.requestQuit();  // not without the menu
  EXPECT_TRUE(s.takeEvents().empty());
  s.visitorInput();
  s.operatorChord();
  EXPECT_TRUE(s.pinPadOpen());
  for (const char c : std::string("271")) s.pinDigit(c);
  EXPECT_EQ(s.pinLength(), 3u);
  s.pinBackspace();
  s.pinDigit('1');
  s.pinDigit('8');
  EXPECT_FALSE(s.pinPadOpen());
  EXPECT_TRUE(s.operatorMenuOpen());
  // While the operator works the visitor's idle timeout waits.
  for (int i = 0; i < 20; ++i) {
    clock.advance(1);
    s.update();
  }
  s.requestReload();
  s.requestQuit();
  EXPECT_EQ(s.mode(), ExhibitMode::Visitor);
  EXPECT_EQ(kinds(s), (std::vector<Kind>{Kind::SessionStarted, Kind::OperatorOpened, Kind::Reload, Kind::Quit}));
  s.closeOperator();
  EXPECT_FALSE(s.operatorMenuOpen());
}

TEST(ExhibitSession, WrongPinsAreRejectedAndFiveInARowLockThePad) {
  ManualExhibitClock clock;
  ExhibitSession s(timeouts(), "2718", clock);
  s.operatorChord();
  for (int attempt = 0; attempt < ExhibitSession::kMaxPinTries; ++attempt)
    for (const char c : std::string("0000")) s.pinDigit(c);
  EXPECT_FALSE(s.pinPadOpen());
  EXPECT_FALSE(s.operatorMenuOpen());
  EXPECT_TRUE(s.pinLocked());
  EXPECT_EQ(kinds(s), std::vector<Kind>(5, Kind::PinRejected));
  s.operatorChord();
  EXPECT_FALSE(s.pinPadOpen());  // locked
  clock.advance(ExhibitSession::kPinLockSeconds);
  s.update();
  s.operatorChord();
  EXPECT_TRUE(s.pinPadOpen());
  for (const char c : std::string("2718")) s.pinDigit(c);
  EXPECT_TRUE(s.operatorMenuOpen());
}

TEST(ExhibitSession, APressHeldInTheCornerOpensThePinPadByTouchAlone) {
  ManualExhibitClock clock;
  ExhibitSession s(timeouts(), "2718", clock);
  // Lifted half a second early: nothing; the next press starts counting afresh.
  for (double t = 0; t < ExhibitSession::kCornerHoldSeconds - 0.5; t += 0.1) {
    s.cornerHeld(true);
    clock.advance(0.1);
  }
  s.cornerHeld(false);
  s.cornerHeld(true);
  clock.advance(ExhibitSession::kCornerHoldSeconds - 0.1);
  s.cornerHeld(true);
  EXPECT_FALSE(s.pinPadOpen());
  clock.advance(0.2);
  s.cornerHeld(true);
  EXPECT_TRUE(s.pinPadOpen());
  // Held on after the pad opened and its Cancel pressed: the same press opens nothing again.
  s.closeOperator();
  clock.advance(ExhibitSession::kCornerHoldSeconds * 2);
  s.cornerHeld(true);
  EXPECT_FALSE(s.pinPadOpen());
  s.cornerHeld(false);
  s.cornerHeld(true);
  clock.advance(ExhibitSession::kCornerHoldSeconds);
  s.cornerHeld(true);
  EXPECT_TRUE(s.pinPadOpen());
  for (const char c : std::string("2718")) s.pinDigit(c);
  EXPECT_TRUE(s.operatorMenuOpen());
}

TEST(ExhibitSession, AnOperatorPadLeftAloneClosesItselfAndTheTimersGoOn) {
  ManualExhibitClock clock;
  ExhibitSession s(timeouts(60, 0, 0, 10), "2718", clock);
  s.visitorInput();
  s.operatorChord();
  s.pinDigit('2');
  clock.advance(ExhibitSession::kOperatorIdleSeconds - 1);
  s.operatorActivity();  // a touch on the pad keeps it
  clock.advance(ExhibitSession::kOperatorIdleSeconds - 1);
  s.update();
  EXPECT_TRUE(s.pinPadOpen());
  clock.advance(1);
  s.update();
  EXPECT_FALSE(s.pinPadOpen());
  EXPECT_EQ(s.mode(), ExhibitMode::Visitor);
  clock.advance(60);
  s.update();
  EXPECT_EQ(s.mode(), ExhibitMode::Attract);  // no fade: at once
}

// Eight hours of visitors on the accelerated clock: every session ends, by timeout or limit,
// and the counters add up (the model's share of the soak test).
TEST(ExhibitSession, EightHoursOfVisitorsEndEverySessionAndCountThem) {
  ManualExhibitClock clock;
  ExhibitSession s(timeouts(45, 1.5, 300, 15), "2718", clock);
  int started = 0, ended = 0;
  double total = 0;
  std::uint32_t seed = 12345;
  const auto next = [&] { return (seed = seed * 1664525u + 1013904223u) >> 8; };
  while (clock.now() < 8 * 3600.0) {
    clock.advance(1.0 / 30.0 * double(1 + next() % 60));  // frames of uneven length
    s.update();
    if (next() % 100 < 3) s.visitorInput();
    for (const ExhibitEvent& e : s.takeEvents()) {
      if (e.kind == Kind::SessionStarted) ++started;
      if (e.kind == Kind::SessionEnded) {
        ++ended;
        total += e.sessionSeconds;
        // The limit and the fade's end are seen at the first frame past them (frames up to 2 s).
        EXPECT_LE(e.sessionSeconds, 300.0 + 1.5 + 2 * 2.0);
      }
    }
  }
  EXPECT_GT(started, 10);
  EXPECT_GE(ended, started - 1);
  EXPECT_EQ(s.sessions(), started);
  EXPECT_NEAR(s.visitorSecondsTotal(), total, 1e-6);
}

TEST(ExhibitTour, StepsFollowEachOtherAcrossDatasetsAndLoop) {
  ExhibitDataset a, b;
  a.tour = {TourStep{}, TourStep{}};
  a.tour[0].seconds = 4;
  a.tour[0].orbitDegrees = 40;
  a.tour[1].seconds = 6;
  a.tour[1].orbitDegrees = 60;
  b.tour = {TourStep{}};
  b.tour[0].seconds = 10;
  const ExhibitTour tour({&a, &b});
  EXPECT_DOUBLE_EQ(tour.loopSeconds(), 20.0);
  TourPosition p = tour.at(2.0);
  EXPECT_EQ(p.dataset, 0u);
  EXPECT_EQ(p.step, 0u);
  EXPECT_NEAR(p.progress, 0.5, 1e-12);
  EXPECT_NEAR(p.turnDegrees, 20.0, 1e-9);  // eased: half way at half time
  p = tour.at(7.0);
  EXPECT_EQ(p.step, 1u);
  EXPECT_NEAR(p.turnDegrees, 40.0 + 30.0, 1e-9);
  p = tour.at(15.0);
  EXPECT_EQ(p.dataset, 1u);
  EXPECT_NEAR(p.turnDegrees, 22.5, 1e-9);  // its own path (45° default turn, half way)
  p = tour.at(20.0 * 1000 + 2.0);          // a thousand loops later: the same place
  EXPECT_EQ(p.dataset, 0u);
  EXPECT_NEAR(p.turnDegrees, 20.0, 1e-6);
  EXPECT_EQ(tour.at(-5).dataset, 0u);
}

TEST(ExhibitTour, AVisitorsViewIsHeldWithinTheLimitsAboutTheStartingView) {
  Camera start;
  start.eye = {0, 0, 2};
  start.target = {0, 0, 0};
  start.up = {0, 1, 0};
  // Within the limits: unchanged.
  Camera c = touredCamera(start, 120, 30);
  Camera held = limitVisitorCamera(c, start);
  EXPECT_NEAR(glm::length(held.eye - c.eye), 0.0f, 1e-5f);
  // Zoomed through the object and far away: held at 0.5 and 1.6 of the start's distance.
  c = start;
  c.eye = {0, 0, 0.1f};
  EXPECT_NEAR(glm::length(limitVisitorCamera(c, start).eye), 1.0f, 1e-5f);
  c.eye = {0, 0, 50};
  EXPECT_NEAR(glm::length(limitVisitorCamera(c, start).eye), 3.2f, 1e-4f);
  // Over the top: held at 75° of elevation, the same way round.
  c.eye = {0, 2, 0.01f};
  held = limitVisitorCamera(c, start);
  const glm::vec3 d = glm::normalize(held.eye - held.target);
  EXPECT_NEAR(glm::degrees(std::asin(d.y)), 75.0f, 0.01f);
  EXPECT_GT(d.z, 0.0f);
  // Panned away: the target comes back to 0.35 of the distance from the start's.
  c = start;
  c.target = {5, 0, 0};
  c.eye = {5, 0, 2};
  held = limitVisitorCamera(c, start);
  EXPECT_NEAR(glm::length(held.target - start.target), 0.7f, 1e-5f);
  EXPECT_NEAR(glm::length(held.eye - held.target), 2.0f, 1e-5f);
}

TEST(ExhibitTour, NearAPointOfInterestTheViewMayComeCloserAndSteeperAndPanToIt) {
  Camera start;
  start.eye = {0, 0, 2};
  start.target = {0, 0, 0};
  start.up = {0, 1, 0};
  PointOfInterest poi;
  poi.at = {1.2f, 0, 0};  // beyond the usual pan radius (0.35 x 2 = 0.7)
  poi.radius = 0.4f;
  poi.nearest = 0.1f;
  poi.maxElevationDegrees = 88.0f;
  const std::vector<PointOfInterest> points = {poi};
  // Far from it: the usual limits, exactly as without points.
  Camera c = start;
  c.eye = {0, 0, 0.1f};
  EXPECT_NEAR(glm::length(limitVisitorCamera(c, start, points).eye), 1.0f, 1e-5f);
  EXPECT_FLOAT_EQ(pointOfInterestCloseness(start.target, points), 0.0f);
  // At the point: the target may be there, the eye as close as 0.1 x 2 and up to 88° high.
  c.target = poi.at;
  c.eye = poi.at + glm::vec3(0, 0, 0.3f);
  Camera held = limitVisitorCamera(c, start, points);
  EXPECT_NEAR(glm::length(held.target - poi.at), 0.0f, 1e-5f);
  EXPECT_NEAR(glm::length(held.eye - held.target), 0.3f, 1e-5f);
  c.eye = poi.at + glm::vec3(0, 0.1f, 0);  // straight above, closer than allowed
  held = limitVisitorCamera(c, start, points);
  const glm::vec3 d = glm::normalize(held.eye - held.target);
  EXPECT_NEAR(glm::degrees(std::asin(d.y)), 88.0f, 0.01f);
  EXPECT_NEAR(glm::length(held.eye - held.target), 0.2f, 1e-5f);
  // Without the point the same view is pulled back to the usual limits.
  held = limitVisitorCamera(c, start);
  EXPECT_NEAR(glm::length(held.target), 0.7f, 1e-5f);
  EXPECT_NEAR(glm::length(held.eye - held.target), 1.0f, 1e-5f);
  // Between half the radius and the radius the limits loosen gradually: no snap.
  const float mid = limitsNear(poi.at + glm::vec3(0.3f, 0, 0), points).nearest;
  EXPECT_GT(mid, 0.1f);
  EXPECT_LT(mid, 0.5f);
  EXPECT_FLOAT_EQ(limitsNear(poi.at + glm::vec3(0.15f, 0, 0), points).nearest, 0.1f);
  EXPECT_FLOAT_EQ(limitsNear(poi.at + glm::vec3(0.45f, 0, 0), points).nearest, 0.5f);
  // Panned past both: the target comes back to the nearest allowed place (the point's ball).
  c.target = {3, 0, 0};
  c.eye = {3, 0, 2};
  held = limitVisitorCamera(c, start, points);
  EXPECT_NEAR(held.target.x, 1.6f, 1e-5f);
  // A point never makes the view stricter than the usual limits.
  PointOfInterest strict = poi;
  strict.nearest = 0.9f;
  strict.maxElevationDegrees = 10.0f;
  const VisitorOrbitLimits l = limitsNear(poi.at, {strict});
  EXPECT_FLOAT_EQ(l.nearest, 0.5f);
  EXPECT_FLOAT_EQ(l.maxElevationDegrees, 75.0f);
}

TEST(ExhibitConfig, PointsOfInterestAreReadStrictly) {
  const auto withPoints = [](const nlohmann::json& p) {
    nlohmann::json d = {{"id", "a"}, {"scene", "a.json"}, {"title", "a.title"}, {"points_of_interest", p}};
    return nlohmann::json{{"datasets", {d}}}.dump();
  };
  const ExhibitConfig c = exhibitConfigFromJson(
      withPoints({{{"at", {0.1, 0.2, 0.3}}, {"radius", 0.25}, {"nearest", 0.15}, {"max_elevation_degrees", 85}},
                  {{"at", {0, 0, 0}}, {"radius", 0.1}}}),
      "x.json", "/base");
  ASSERT_EQ(c.datasets[0].pointsOfInterest.size(), 2u);
  EXPECT_FLOAT_EQ(c.datasets[0].pointsOfInterest[0].at.z, 0.3f);
  EXPECT_FLOAT_EQ(c.datasets[0].pointsOfInterest[0].nearest, 0.15f);
  EXPECT_FLOAT_EQ(c.datasets[0].pointsOfInterest[1].nearest, 0.2f);  // the default
  EXPECT_NE(errorOf(withPoints({{{"radius", 0.2}}})).find("'datasets[0].points_of_interest[0].at' is missing"),
            std::string::npos);
  EXPECT_NE(errorOf(withPoints({{{"at", {0, 0}}, {"radius", 0.2}}}))
                .find("'datasets[0].points_of_interest[0].at' must be [x, y, z]"),
            std::string::npos);
  EXPECT_NE(errorOf(withPoints({{{"at", {0, 0, 0}}}})).find("'datasets[0].points_of_interest[0].radius' is missing"),
            std::string::npos);
  EXPECT_NE(errorOf(withPoints({{{"at", {0, 0, 0}}, {"radius", 5}}}))
                .find("'datasets[0].points_of_interest[0].radius' must be from 0.01 to 2"),
            std::string::npos);
  EXPECT_NE(errorOf(withPoints({{{"at", {0, 0, 0}}, {"radius", 0.2}, {"max_elevation_degrees", 95}}}))
                .find("'datasets[0].points_of_interest[0].max_elevation_degrees' must be from 0 to 89"),
            std::string::npos);
  EXPECT_NE(errorOf(withPoints({{{"at", {0, 0, 0}}, {"radius", 0.2}, {"zoom", 2}}}))
                .find("'datasets[0].points_of_interest[0].zoom' is not a known field"),
            std::string::npos);
}

TEST(ExhibitTour, TheCameraTurnsAboutItsTargetAtTheSameDistance) {
  Camera c;
  c.eye = {2, 0, 0};
  c.target = {0, 0, 0};
  c.up = {0, 0, 1};
  const Camera q = touredCamera(c, 90, 0);
  EXPECT_NEAR(q.eye.x, 0.0f, 1e-5f);
  EXPECT_NEAR(q.eye.y, 2.0f, 1e-5f);
  const Camera r = touredCamera(c, 0, 30);
  EXPECT_NEAR(glm::length(r.eye), 2.0f, 1e-5f);
  EXPECT_NEAR(r.eye.z, 1.0f, 1e-5f);  // 2 sin 30°
  const Camera high = touredCamera(c, 0, 170);
  EXPECT_LT(high.eye.z, 2.0f * std::sin(glm::radians(80.0f)) + 1e-4f);  // never over the top
}

}  // namespace
}  // namespace vvrt::ui

namespace vvrt::ui {
namespace {

TEST(ExhibitDailyCounters, CountSessionsFramesAndRestartsAndGoOnFromTheDaysFile) {
  ExhibitDailyCounters c("2026-12-23");
  c.start();
  c.sessionEnded(30, false);
  c.sessionEnded(90, true);
  for (int i = 0; i < 90; ++i) c.frame(20.4);
  for (int i = 0; i < 10; ++i) c.frame(75.0);
  c.frame(1e9);  // a frame of a stalled machine: in the overflow bin, not a crash
  EXPECT_EQ(c.sessions(), 2);
  EXPECT_DOUBLE_EQ(c.meanSessionSeconds(), 60.0);
  EXPECT_EQ(c.frames(), 101u);
  EXPECT_DOUBLE_EQ(c.framePercentile(0.5), 21.0);  // the 1 ms bin's upper edge
  EXPECT_DOUBLE_EQ(c.framePercentile(0.95), 76.0);
  const nlohmann::json j = c.toJson();
  EXPECT_EQ(j["restarts"], 0);
  EXPECT_EQ(j["ended_limit"], 1);
  // The next start of the same day counts on: a restart.
  ExhibitDailyCounters again("2026-12-23");
  ASSERT_TRUE(again.continueFrom(nlohmann::json::parse(j.dump())));
  again.start();
  EXPECT_EQ(again.toJson()["restarts"], 1);
  EXPECT_EQ(again.sessions(), 2);
  EXPECT_EQ(again.frames(), 101u);
  EXPECT_DOUBLE_EQ(again.framePercentile(0.5), 21.0);
  // Another day's file, or a damaged one, is not continued.
  ExhibitDailyCounters tomorrow("2026-12-24");
  EXPECT_FALSE(tomorrow.continueFrom(j));
  EXPECT_FALSE(again.continueFrom(nlohmann::json::parse(R"({"day": "2026-12-23", "starts": "x"})")));
  EXPECT_EQ(again.sessions(), 2);  // unchanged by the damaged one
}

}  // namespace
}  // namespace vvrt::ui
