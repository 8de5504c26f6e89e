// ctest-labels: exhibit gl window
// ctest-slow: ExhibitWindow.SoakHoursOfVisitorsHoldMemoryGlObjectsFilesAndFrameTime
// `vvrt exhibit` run in-process under a private Xvfb as the technician runs it, with the clock
// driven by the frames (--seconds-per-frame): a broken or missing dataset in the config is logged
// and the others are shown, a config with none left is an error, a broken config names its field,
// and a visitor's session ends by the idle timeout and resets to attract mode on the accelerated
// clock. The soak test runs the exhibit's window for hours of simulated time with synthetic
// visitors and checks memory, GL objects, open files and frame time; the crash-restart test runs
// the systemd unit's ExecStart under a tiny supervisor that restarts it as Restart=always does,
// after a SIGSEGV. The screenshots are written to the test output folder for looking at.
#include <gtest/gtest.h>

#include <glad/gl.h>
#define GLFW_INCLUDE_NONE
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>

#include <GLFW/glfw3.h>
#include <nlohmann/json.hpp>

#include "vvrt/engine/desktop/desktop_app.h"
#include "vvrt/engine/desktop/desktop_input.h"
#include "vvrt/raycast/image.h"
#include "vvrt/raycast/procedural.h"
#include "vvrt/raycast/scene.h"
#include "vvrt/tests/app/cli_capture.h"
#include "vvrt/tests/support/display_test.h"
#include "vvrt/tests/support/lsan_mesa.h"
#include "vvrt/tests/support/scoped_env.h"
#include "vvrt/tests/support/test_output.h"
#include "vvrt/ui/exhibit_extension.h"

namespace vvrt::cli {
namespace {

namespace fs = std::filesystem;

fs::path outputDir() { return test::outputDir("app_exhibit"); }

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

// A folder with a small scene that loads, and a config naming it, a scene file that is not there
// and a scene whose volume file is broken.
fs::path makeExhibit(const nlohmann::json& timeouts = {
                         {"idle_seconds", 6}, {"fade_seconds", 1}, {"countdown_seconds", 3}}) {
  const fs::path dir = outputDir() / "exhibit";
  fs::create_directories(dir);
  write(dir / "sphere.json", R"({"version": 1, "volume": {"source": "builtin:sphere", "dims": [24, 24, 24]},
    "transfer_function": {"preset": "sphere"}, "camera": {"eye": [1.5, 1, 1.8], "target": [0, 0, 0], "up": [0, 1, 0]}})");
  write(dir / "broken.raw", "not a volume");
  write(dir / "broken_volume.json", R"({"version": 1, "volume": {"source": "broken.raw"}})");
  const nlohmann::json config = {
      {"strings", std::string(VVRT_SOURCE_DIR) + "/assets/exhibit/strings"},
      {"languages", {"en", "de"}},
      {"timeouts", timeouts},
      {"operator", {{"pin", "2718"}}},
      {"datasets",
       {{{"id", "missing"}, {"scene", "nowhere.json"}, {"title", "brain.title"}},
        {{"id", "sphere"},
         {"scene", "sphere.json"},
         {"title", "bucky.title"},
         {"tour", {{{"seconds", 2}, {"caption", "bucky.tour.look"}}, {{"seconds", 2}, {"cut", "front"}}}}},
        {{"id", "broken"}, {"scene", "broken_volume.json"}, {"title", "gm.title"}}}}};
  write(dir / "exhibit.json", config.dump(1));
  return dir / "exhibit.json";
}

nlohmann::json readJson(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

class ExhibitWindow : public test::DisplayTest {};

TEST_F(ExhibitWindow, ABrokenDatasetIsLoggedAndTheOthersAreShown) {
  const fs::path config = makeExhibit();
  const fs::path png = outputDir() / "exhibit_attract.png", stats = outputDir() / "exhibit_attract.json";
  fs::remove(png);
  const test::CliResult r = test::runCli({"exhibit", config.string(), "--window", "480x270", "--frames", "3",
                                          "--screenshot", png.string(), "--stats", stats.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("dataset 'missing' is left out"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("nowhere.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("dataset 'broken' is left out"), std::string::npos) << r.err;
  const nlohmann::json s = readJson(stats);
  EXPECT_EQ(s["datasets_shown"], 1);
  EXPECT_EQ(s["datasets_left_out"].size(), 2u);
  EXPECT_EQ(s["frames_rendered"], 3);
  EXPECT_EQ(s["mode"], "attract");
  int w = 0, h = 0;
  const std::vector<std::uint8_t> rgb = readPngRgb8(png.string(), w, h);
  EXPECT_EQ(w, 480);
  EXPECT_EQ(h, 270);
  // The caption's white text is on the picture.
  std::size_t white = 0;
  for (std::size_t i = 0; i + 2 < rgb.size(); i += 3) white += rgb[i] > 230 && rgb[i + 1] > 230 && rgb[i + 2] > 230;
  EXPECT_GT(white, 100u) << png;
}

TEST_F(ExhibitWindow, AVisitorsSessionEndsByTheIdleTimeoutOnTheAcceleratedClockAndAttractModeReturns) {
  const fs::path config = makeExhibit();
  const fs::path png = outputDir() / "exhibit_visitor.png", stats = outputDir() / "exhibit_timeout.json";
  // In visitor mode after 2 frames of 1 s: still there.
  test::CliResult r =
      test::runCli({"exhibit", config.string(), "--window", "640x360", "--frames", "2", "--seconds-per-frame", "1",
                    "--start", "visitor", "--screenshot", png.string(), "--stats", stats.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  nlohmann::json s = readJson(stats);
  EXPECT_EQ(s["mode"], "visitor");
  EXPECT_EQ(s["sessions"], 1);
  EXPECT_EQ(s["idle_timeouts"], 0);
  // 6 s idle and 1 s of fade later: back in attract mode, one session of about 7 s counted.
  r = test::runCli({"exhibit", config.string(), "--window", "320x180", "--frames", "9", "--seconds-per-frame", "1",
                    "--start", "visitor", "--stats", stats.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  s = readJson(stats);
  EXPECT_EQ(s["mode"], "attract");
  EXPECT_EQ(s["idle_timeouts"], 1);
  EXPECT_NEAR(s["visitor_seconds"].get<double>(), 7.0, 1.01);
  EXPECT_NE(r.err.find("attract: session ended (idle)"), std::string::npos) << r.err;
}

TEST_F(ExhibitWindow, AConfigWithNoDatasetLeftOrABrokenFieldIsAnErrorAtStart) {
  const fs::path dir = outputDir() / "exhibit_none";
  fs::create_directories(dir);
  write(dir / "none.json",
        R"({"strings": ")" + std::string(VVRT_SOURCE_DIR) +
            R"(/assets/exhibit/strings", "datasets": [{"id": "a", "scene": "gone.json", "title": "t"}]})");
  test::CliResult r = test::runCli({"exhibit", (dir / "none.json").string(), "--window", "320x180", "--frames", "1"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("none of its 1 datasets could be loaded"), std::string::npos) << r.err;
  write(dir / "typo.json", R"({"datasets": [{"id": "a", "scene": "a.json", "title": "t", "captoin": "c"}]})");
  r = test::runCli({"exhibit", (dir / "typo.json").string(), "--frames", "1"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("field 'datasets[0].captoin' is not a known field"), std::string::npos) << r.err;
  r = test::runCli({"exhibit", (dir / "typo.json").string(), "--start", "sleep"});
  EXPECT_EQ(r.code, 2);
}

// ---- The soak test ----------------------------------------------------------------------------

long residentKib() {
  std::ifstream in("/proc/self/statm");
  long pages = 0, resident = 0;
  in >> pages >> resident;
  return resident * (sysconf(_SC_PAGESIZE) / 1024);
}

int openFiles() {
  int n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator("/proc/self/fd")) ++n;
  return n;
}

// GL names alive in the current context, of every kind the renderer makes (names are small
// integers handed out from 1; a leak shows as names that keep being taken), as "textures 12,
// buffers 30, ..." for the messages.
std::string glNamesByKind(int& total) {
  using IsName = GLboolean (*)(GLuint);
  const std::pair<const char*, IsName> kinds[] = {{"textures", glIsTexture},
                                                  {"buffers", glIsBuffer},
                                                  {"framebuffers", glIsFramebuffer},
                                                  {"renderbuffers", glIsRenderbuffer},
                                                  {"vertex arrays", glIsVertexArray},
                                                  {"programs", glIsProgram},
                                                  {"shaders", glIsShader},
                                                  {"queries", glIsQuery},
                                                  {"samplers", glIsSampler}};
  std::string text;
  total = 0;
  for (const auto& [name, is] : kinds) {
    int n = 0;
    for (GLuint id = 1; id <= 4096; ++id) n += is(id) ? 1 : 0;
    total += n;
    text += std::string(text.empty() ? "" : ", ") + name + " " + std::to_string(n);
  }
  return text;
}

struct SoakSample {
  double simulatedSeconds = 0;
  long rssKib = 0;
  int files = 0, glNames = 0;
  std::string glKinds;
};

// Visitors who come, touch the screen and press its buttons for a while, and go; the exhibit's
// clock moved by uneven frames of 0.25 to 4 s; the process measured every few frames.
class SyntheticVisitors final : public engine::DesktopExtension {
 public:
  SyntheticVisitors(ui::ManualExhibitClock& clock, ui::ExhibitExtension& exhibit, double seconds, std::size_t datasets)
      : clock_(clock), exhibit_(exhibit), end_(seconds) {
    // First one visitor who presses every combination of dataset, method, cut-away and rays once
    // (what the renderer compiles and allocates on first use is then made), a press a frame.
    using K = ui::VisitorAction::Kind;
    for (std::size_t d = 0; d < datasets; ++d) {
      script_.push_back({K::Dataset, d});
      for (std::size_t m = 0; m < 4; ++m)
        for (std::size_t c = 0; c < 4; ++c)
          for (int rays = 0; rays < 2; ++rays) {
            script_.push_back({K::Method, m});
            script_.push_back({K::Cut, c});
            script_.push_back({K::Rays});
          }
    }
  }

  void beginFrame(engine::DesktopContext& ctx) override {
    events_.clear();
    if (ctx.frame > 0) frameMs.push_back(ctx.dt * 1000.0);
    if (scriptAt_ < script_.size()) {
      clock_.advance(0.1);
      const glm::dvec2 at(100.0, 50.0);
      events_.push_back(engine::InputEvent::mouseButton(GLFW_MOUSE_BUTTON_LEFT, GLFW_PRESS, at));
      events_.push_back(engine::InputEvent::mouseButton(GLFW_MOUSE_BUTTON_LEFT, GLFW_RELEASE, at));
      if (ctx.frame > 0) exhibit_.press(script_[scriptAt_++]);  // (frame 0 starts the session)
      if (scriptAt_ == script_.size()) scriptEndSample = samples.size();
      ctx.inputEvents = &events_;
      sample(ctx);
      return;
    }
    clock_.advance(0.25 * double(1 + next() % 16));
    if (clock_.now() >= end_) ctx.quit = true;
    if (!present_ && next() % 100 < 5) {
      present_ = true;
      leaves_ = clock_.now() + 10.0 + double(next() % 200);  // some stay past the session limit
    }
    if (present_ && clock_.now() > leaves_) present_ = false;
    if (present_ && next() % 3 == 0) {
      const glm::dvec2 at(80.0 + double(next() % 60), 40.0 + double(next() % 40));  // not the corner
      events_.push_back(engine::InputEvent::mouseButton(GLFW_MOUSE_BUTTON_LEFT, GLFW_PRESS, at));
      events_.push_back(engine::InputEvent::mouseButton(GLFW_MOUSE_BUTTON_LEFT, GLFW_RELEASE, at));
      using K = ui::VisitorAction::Kind;
      static const K kinds[] = {K::Dataset, K::Method,    K::Cut,       K::Rays,
                                K::Story,   K::StoryNext, K::StoryBack, K::Language};
      exhibit_.press({kinds[next() % 8], std::size_t(next() % 4)});
    }
    ctx.inputEvents = &events_;
    sample(ctx);
  }

  std::vector<SoakSample> samples;
  std::size_t scriptEndSample = 0;  // the first sample after every combination was pressed
  std::vector<double> frameMs;

 private:
  void sample(const engine::DesktopContext& ctx) {
    if (ctx.frame % 20 != 0) return;
    SoakSample x{clock_.now(), residentKib(), openFiles(), 0, ""};
    x.glKinds = glNamesByKind(x.glNames);
    samples.push_back(x);
  }
  std::uint32_t next() { return (seed_ = seed_ * 1664525u + 1013904223u) >> 8; }
  ui::ManualExhibitClock& clock_;
  ui::ExhibitExtension& exhibit_;
  double end_;
  std::uint32_t seed_ = 2718;
  bool present_ = false;
  double leaves_ = 0;
  std::vector<engine::InputEvent> events_;
  std::vector<ui::VisitorAction> script_;
  std::size_t scriptAt_ = 0;
};

// Presses the story's buttons one a frame and writes down what each left on the screen.
class StoryVisitor final : public engine::DesktopExtension {
 public:
  StoryVisitor(ui::ExhibitExtension& exhibit, std::vector<ui::VisitorAction> presses)
      : exhibit_(exhibit), presses_(std::move(presses)) {}
  struct Seen {
    std::size_t dataset, step;
    bool open;
    Compositing compositing;
    std::optional<glm::ivec2> pixel;
    float firstOpacity;  // the transfer function's opacity at density 0.6
    engine::RayAnimationMode mode;
  };
  void beginFrame(engine::DesktopContext& ctx) override {
    if (ctx.frame > 1)
      seen.push_back({exhibit_.currentDataset(), exhibit_.storyStep(), exhibit_.storyOpen(),
                      ctx.scene.session.scene().render.compositing, ctx.scene.sceneOptions.selectedPixel,
                      ctx.scene.session.scene().transferFunction.evaluate(0.6f).w,
                      ctx.scene.animation.settings().mode});
    if (ctx.frame >= 1 && std::size_t(ctx.frame - 1) < presses_.size())
      exhibit_.press(presses_[std::size_t(ctx.frame - 1)]);
    if (std::size_t(ctx.frame) > presses_.size() + 1) ctx.quit = true;
  }
  std::vector<Seen> seen;

 private:
  ui::ExhibitExtension& exhibit_;
  std::vector<ui::VisitorAction> presses_;
};

TEST_F(ExhibitWindow, TheStoryShowsEachStepsTutorialLookAndItsDatasetAndBackShowsTheStepBefore) {
  const fs::path dir = outputDir() / "story";
  fs::create_directories(dir);
  write(dir / "sphere.json", R"({"version": 1, "volume": {"source": "builtin:sphere", "dims": [24, 24, 24]},
    "transfer_function": {"preset": "sphere"}, "camera": {"eye": [1.5, 1, 1.8], "target": [0, 0, 0], "up": [0, 1, 0]}})");
  write(dir / "shells.json", R"({"version": 1, "volume": {"source": "builtin:shells", "dims": [24, 24, 24]},
    "transfer_function": {"preset": "sphere"}, "camera": {"eye": [0, 1, 2.2], "target": [0, 0, 0], "up": [0, 1, 0]}})");
  const nlohmann::json config = {{"strings", std::string(VVRT_SOURCE_DIR) + "/assets/exhibit/strings"},
                                 {"datasets",
                                  {{{"id", "sphere"}, {"scene", "sphere.json"}, {"title", "bucky.title"}},
                                   {{"id", "shells"}, {"scene", "shells.json"}, {"title", "gm.title"}}}},
                                 {"story",
                                  {{{"tutorial", "rays.animate"}},
                                   {{"tutorial", "tf.opacity"}},
                                   {{"tutorial", "compositing.maximum"}, {"dataset", "shells"}},
                                   {{"scenario", "surface"}}}}};
  write(dir / "exhibit.json", config.dump(1));
  const ui::ExhibitConfig cfg = ui::loadExhibitConfig((dir / "exhibit.json").string());
  ui::ManualExhibitClock clock;
  ui::ExhibitOptions eo;
  eo.config = &cfg;
  for (const ui::ExhibitDataset& d : cfg.datasets) {
    ui::ExhibitShownDataset shown;
    shown.config = &d;
    shown.scene = loadScene(d.scene);
    shown.volume = std::make_shared<const Volume>(loadSceneVolume(shown.scene.volume));
    shown.camera = shown.scene.camera;
    eo.datasets.push_back(std::move(shown));
  }
  eo.strings = ui::ExhibitStrings::load(cfg.stringsDir, cfg.languages);
  eo.clock = &clock;
  eo.kiosk = false;
  eo.startAsVisitor = true;
  const Scene first = eo.datasets.front().scene;
  const std::shared_ptr<const Volume> volume = eo.datasets.front().volume;
  const float sceneOpacity = first.transferFunction.evaluate(0.6f).w;
  ui::ExhibitExtension exhibit(std::move(eo));
  using K = ui::VisitorAction::Kind;
  StoryVisitor visitor(exhibit, {{K::Story},
                                 {K::StoryNext},
                                 {K::StoryNext},
                                 {K::StoryNext},
                                 {K::StoryBack},
                                 {K::StoryBack},
                                 {K::StoryNext},
                                 {K::StoryNext},
                                 {K::StoryNext}});
  engine::DesktopOptions options;
  options.windowSize = {160, 90};
  options.qualityStartLevel = int(engine::QualityController::ladder().size()) - 1;
  const engine::DesktopResult r = engine::runDesktop(first, volume, options, {&visitor, &exhibit});
  ASSERT_TRUE(r.opened) << r.error;
  ASSERT_EQ(exhibit.storySteps(), 4u);
  const auto& s = visitor.seen;
  ASSERT_GE(s.size(), 9u);
  // 1: rays one pixel after another, on the dataset shown when the story opened.
  EXPECT_TRUE(s[0].open);
  EXPECT_EQ(s[0].step, 0u);
  EXPECT_EQ(s[0].dataset, 0u);
  EXPECT_EQ(s[0].mode, engine::RayAnimationMode::Sequential);
  // 2: the transfer function more see-through, the rays all at once again.
  EXPECT_EQ(s[1].step, 1u);
  EXPECT_LT(s[1].firstOpacity, sceneOpacity);
  EXPECT_EQ(s[1].mode, engine::RayAnimationMode::AllAtOnce);
  // 3: Maximum on the other dataset, its centre pixel's ray selected (3x3: pixel 1, 1).
  EXPECT_EQ(s[2].dataset, 1u);
  EXPECT_EQ(s[2].compositing, Compositing::Maximum);
  ASSERT_TRUE(s[2].pixel.has_value());
  EXPECT_EQ(*s[2].pixel, glm::ivec2(1, 1));
  // 4: the surface scenario: First hit, on the previous step's dataset; no pixel.
  EXPECT_EQ(s[3].step, 3u);
  EXPECT_EQ(s[3].dataset, 1u);
  EXPECT_EQ(s[3].compositing, Compositing::First);
  EXPECT_FALSE(s[3].pixel.has_value());
  // Back twice: step 3 exactly as Next showed it, then step 2 (back on the first dataset).
  EXPECT_EQ(s[4].step, 2u);
  EXPECT_EQ(s[4].compositing, Compositing::Maximum);
  EXPECT_TRUE(s[4].pixel.has_value());
  EXPECT_EQ(s[5].step, 1u);
  EXPECT_EQ(s[5].dataset, 0u);
  EXPECT_FLOAT_EQ(s[5].firstOpacity, s[1].firstOpacity);
  // Next past the last step: the story closes and the last picture stays.
  EXPECT_FALSE(s[8].open);
  EXPECT_EQ(s[8].compositing, Compositing::First);
}

double medianOf(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Simulated hours from VVRT_EXHIBIT_SOAK_HOURS (the 8-hour run, by hand: docs/exhibit.md);
// without it a quarter of an hour (CI), less in the sanitizer build.
double soakHours() {
  if (const char* h = std::getenv("VVRT_EXHIBIT_SOAK_HOURS"); h && *h) return std::max(0.05, std::atof(h));
  return 0.25 / double(VVRT_TEST_TIME_SCALE);
}

TEST_F(ExhibitWindow, SoakHoursOfVisitorsHoldMemoryGlObjectsFilesAndFrameTime) {
  const fs::path dir = outputDir() / "soak";
  fs::create_directories(dir);
  write(dir / "sphere.json", R"({"version": 1, "volume": {"source": "builtin:sphere", "dims": [24, 24, 24]},
    "transfer_function": {"preset": "sphere"}, "camera": {"eye": [1.5, 1, 1.8], "target": [0, 0, 0], "up": [0, 1, 0]}})");
  write(dir / "shells.json", R"({"version": 1, "volume": {"source": "builtin:shells", "dims": [24, 24, 24]},
    "camera": {"eye": [0, 1, 2.2], "target": [0, 0, 0], "up": [0, 1, 0]}})");
  const nlohmann::json tour = {{{"seconds", 6}, {"caption", "bucky.tour.look"}},
                               {{"seconds", 6}, {"cut", "front"}, {"compositing", "maximum"}},
                               {{"seconds", 6}, {"rays", true}, {"transfer_function", "preset:shells"}},
                               {{"seconds", 6}, {"story_step", 2}}};
  const nlohmann::json story = {{{"tutorial", "rays.camera"}},
                                {{"tutorial", "tf.opacity"}, {"dataset", "shells"}, {"cut", "top"}},
                                {{"scenario", "surface"}, {"dataset", "sphere"}, {"orbit_degrees", 40}}};
  const nlohmann::json config = {
      {"strings", std::string(VVRT_SOURCE_DIR) + "/assets/exhibit/strings"},
      {"languages", {"en", "de"}},
      {"timeouts",
       {{"idle_seconds", 20}, {"fade_seconds", 1.5}, {"countdown_seconds", 8}, {"session_limit_seconds", 120}}},
      {"datasets",
       {{{"id", "sphere"}, {"scene", "sphere.json"}, {"title", "bucky.title"}, {"tour", tour}},
        {{"id", "shells"}, {"scene", "shells.json"}, {"title", "gm.title"}, {"tour", tour}}}},
      {"story", story}};
  write(dir / "exhibit.json", config.dump(1));
  const ui::ExhibitConfig cfg = ui::loadExhibitConfig((dir / "exhibit.json").string());
  ui::ManualExhibitClock clock;
  ui::ExhibitOptions eo;
  eo.config = &cfg;
  for (const ui::ExhibitDataset& d : cfg.datasets) {
    ui::ExhibitShownDataset shown;
    shown.config = &d;
    shown.scene = loadScene(d.scene);
    shown.volume = std::make_shared<const Volume>(loadSceneVolume(shown.scene.volume));
    shown.camera = shown.scene.camera;
    eo.datasets.push_back(std::move(shown));
  }
  eo.strings = ui::ExhibitStrings::load(cfg.stringsDir, cfg.languages);
  eo.clock = &clock;
  eo.kiosk = false;
  int sessionsEnded = 0;
  eo.onEvent = [&](const ui::ExhibitEvent& e) { sessionsEnded += e.kind == ui::ExhibitEvent::Kind::SessionEnded; };
  const Scene first = eo.datasets.front().scene;
  const std::shared_ptr<const Volume> volume = eo.datasets.front().volume;
  ui::ExhibitExtension exhibit(std::move(eo));
  const double hours = soakHours();
  SyntheticVisitors visitors(clock, exhibit, hours * 3600.0, cfg.datasets.size());
  engine::DesktopOptions options;
  options.windowSize = {160, 90};
  options.qualityStartLevel = int(engine::QualityController::ladder().size()) - 1;
  const auto start = std::chrono::steady_clock::now();
  const engine::DesktopResult r = engine::runDesktop(first, volume, options, {&visitors, &exhibit});
  const double wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(r.opened) << r.error;
  const std::vector<SoakSample>& s = visitors.samples;
  ASSERT_GE(s.size(), 10u);
  // Warm-up: every combination pressed, then a fifth of the rest (every tour step drawn too).
  const std::size_t warm = visitors.scriptEndSample + (s.size() - visitors.scriptEndSample) / 5;
  long rssWarm = 0;
  int filesWarm = 0, glWarm = 0;
  for (std::size_t i = 0; i <= warm; ++i) {
    rssWarm = std::max(rssWarm, s[i].rssKib);
    filesWarm = std::max(filesWarm, s[i].files);
    glWarm = std::max(glWarm, s[i].glNames);
  }
  long rssMax = 0;
  int filesMax = 0, glMax = 0;
  for (std::size_t i = warm + 1; i < s.size(); ++i) {
    rssMax = std::max(rssMax, s[i].rssKib);
    filesMax = std::max(filesMax, s[i].files);
    glMax = std::max(glMax, s[i].glNames);
  }
  const std::vector<double>& ms = visitors.frameMs;
  const std::size_t q = ms.size() / 4;
  const double early = medianOf({ms.begin() + std::ptrdiff_t(q), ms.begin() + std::ptrdiff_t(2 * q)});
  const double late = medianOf({ms.end() - std::ptrdiff_t(q), ms.end()});
  std::printf(
      "soak: %.2f h simulated in %d frames, %.1f s wall; %d sessions, %d ended; RSS %ld KiB after warm-up, "
      "at most %ld after (%+.2f %%); open files %d / %d; GL names %d / %d; frame median %.2f ms early, %.2f ms "
      "late\n",
      hours, r.framesRendered, wallSeconds, exhibit.counters().sessions, sessionsEnded, rssWarm, rssMax,
      100.0 * double(rssMax - rssWarm) / double(rssWarm), filesWarm, filesMax, glWarm, glMax, early, late);
  {
    std::ofstream csv(outputDir() / "soak.csv");
    csv << "simulated_s,rss_kib,open_files,gl_names\n";
    for (const SoakSample& x : s)
      csv << x.simulatedSeconds << "," << x.rssKib << "," << x.files << "," << x.glNames << "\n";
  }
  EXPECT_GE(exhibit.counters().sessions, int(hours * 10)) << "the visitors came";
  EXPECT_GE(sessionsEnded, exhibit.counters().sessions - 1) << "every session ended (the last may still run)";
  EXPECT_GT(exhibit.counters().limitEnds, 0);
  EXPECT_GT(exhibit.counters().idleTimeouts, 0);
  EXPECT_LE(double(rssMax), 1.05 * double(rssWarm)) << "RSS grew by more than 5 % after the warm-up";
  EXPECT_LE(filesMax, filesWarm) << "open files grew";
  EXPECT_LE(glMax, glWarm) << "GL names grew: after the warm-up " << s[warm].glKinds << "; at the end "
                           << s.back().glKinds;
  EXPECT_GT(glWarm, 0) << "the GL count sees the renderer's objects";
  // Stable: the late frames no slower than twice the early ones (and 5 ms of other load).
  EXPECT_LE(late, 2.0 * early + 5.0);
}

// ---- The crash and its restart ------------------------------------------------------------------

// The unit's [Service] value of `key` (the first), or "".
std::string unitValue(const std::string& unit, const std::string& key) {
  std::istringstream in(unit);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key + "=", 0) == 0) return line.substr(key.size() + 1);
  return "";
}

std::vector<std::string> splitWords(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

pid_t spawn(const std::vector<std::string>& argv) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  return pid;
}

// The day's counters, or null while the file is not there (or half written: it is replaced
// atomically, so not that).
nlohmann::json countersIn(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().rfind("exhibit-", 0) == 0 && e.path().extension() == ".json") {
      std::ifstream in(e.path());
      return nlohmann::json::parse(in, nullptr, false);
    }
  return nullptr;
}

bool waitFor(const std::function<bool()>& done, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return done();
}

TEST_F(ExhibitWindow, ACrashIsRestartedAsTheUnitSaysAndTheCountersCountTheRestart) {
  std::ifstream unitFile(std::string(VVRT_SOURCE_DIR) + "/packaging/exhibit/vvrt-exhibit.service");
  const std::string unit((std::istreambuf_iterator<char>(unitFile)), std::istreambuf_iterator<char>());
  ASSERT_EQ(unitValue(unit, "Restart"), "always");
  ASSERT_EQ(unitValue(unit, "StartLimitIntervalSec"), "0");
  ASSERT_FALSE(unitValue(unit, "RestartSec").empty());
  // The unit's ExecStart with its placeholders filled in as the install script and systemd do.
  const fs::path home = outputDir() / "crash_home";
  fs::remove_all(home);
  fs::create_directories(home);
  const fs::path config = makeExhibit();
  std::string exec = unitValue(unit, "ExecStart");
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"@VVRT@", std::string(VVRT_BINARY_DIR) + "/vvrt"}, {"@CONFIG@", config.string()}, {"%h", home.string()}})
    for (std::size_t at; (at = exec.find(from)) != std::string::npos;) exec.replace(at, from.size(), to);
  std::vector<std::string> argv = splitWords(exec);
  argv.insert(argv.end(), {"--window", "160x90"});  // the unit's full screen, small for the test
  const fs::path state = home / ".local/state/vvrt-exhibit";
#if defined(VVRT_TEST_HAS_ASAN)
  // The sanitizer build's vvrt: Mesa's leaks at its exit are not this test's (the in-process
  // window tests suppress them); its exit code must say how it ended.
  const test::ScopedEnv noLeakCheck("ASAN_OPTIONS", "detect_leaks=0");
#endif
  // The tiny supervisor: start; once it runs (its counters are written), SIGSEGV it; it died,
  // so Restart=always starts it again (RestartSec shortened to nothing here).
  pid_t pid = spawn(argv);
  ASSERT_GT(pid, 0);
  const bool running = waitFor(
      [&] {
        if (!fs::exists(state)) return false;
        const nlohmann::json c = countersIn(state);
        return c.is_object() && c.value("starts", 0) == 1;
      },
      60.0 * VVRT_TEST_TIME_SCALE);
  kill(pid, SIGSEGV);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(running) << "the first start wrote no counters";
  // A signal's death (ASan's handler exits non-zero instead): either is a crash to systemd.
  EXPECT_TRUE((WIFSIGNALED(status) && WTERMSIG(status) == SIGSEGV) || (WIFEXITED(status) && WEXITSTATUS(status) != 0))
      << status;
  std::vector<std::string> again = argv;
  again.insert(again.end(), {"--frames", "2"});
  pid = spawn(again);
  waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  const nlohmann::json c = countersIn(state);
  ASSERT_TRUE(c.is_object());
  EXPECT_EQ(c["starts"], 2);
  EXPECT_EQ(c["restarts"], 1);
  std::ifstream log(state / "exhibit.log");
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("2 frames"), std::string::npos) << text;
}

}  // namespace
}  // namespace vvrt::cli
