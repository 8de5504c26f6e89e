// ctest-labels: exhibit gl window xr
// ctest-slow: ExhibitWindow.SoakHoursOfVisitorsHoldMemoryGlObjectsFilesAndFrameTime HeadsetStation.AHeadsetUnpluggedAndPluggedBackTwentyTimesIsPickedUpEachTimeWithNothingLeft
// `vvrt exhibit` run in-process under a private Xvfb as the technician runs it, with the clock
// driven by the frames (--seconds-per-frame): a broken or missing dataset in the config is logged
// and the others are shown, a config with none left is an error, a broken config names its field,
// and a visitor's session ends by the idle timeout and resets to attract mode on the accelerated
// clock. The soak test runs the exhibit's window for hours of simulated time with synthetic
// visitors and checks memory, GL objects, open files and frame time; the crash-restart test runs
// the systemd unit's ExecStart under a tiny supervisor that restarts it as Restart=always does,
// after a SIGSEGV. The headset station's tests run the project's OpenXR test runtime
// (tests/xr_runtime): the headset put on, taken off (STOPPING) and on again switching the modes,
// its wearer's view on the screen, and twenty unplug/replug cycles without growth in GL names or
// open files; the soak test puts the headset on and takes it off all along. The screenshots are
// written to the test output folder for looking at.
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
#include <malloc.h>
#include <nlohmann/json.hpp>
#include <time.h>

#include "vvrt/app/commands/exhibit_station.h"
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

// ctest runs this program's tests two at a time, and several write the same fixture files (the
// same text): each file is written whole under a name of this process's and renamed into place,
// so a test that reads one never meets another's half-written copy.
void write(const fs::path& p, const std::string& text) {
  const fs::path part = p.string() + ".part" + std::to_string(::getpid());
  std::ofstream(part) << text;
  fs::rename(part, p);
}

// The in-process exhibit's options for `cfg`: every dataset loaded and shown, its strings, the
// test's clock, in a window (not kiosk).
ui::ExhibitOptions shownExhibit(const ui::ExhibitConfig& cfg, ui::ManualExhibitClock& clock) {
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
  return eo;
}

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
      {"strings", std::string(VVRT_SOURCE_DIR "/assets/exhibit/strings")},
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

// ---- The headset station ------------------------------------------------------------------------

std::string testRuntime() {
#ifdef VVRT_XR_TEST_RUNTIME_JSON
  return VVRT_XR_TEST_RUNTIME_JSON;
#else
  return {};
#endif
}

// ---- The soak test ----------------------------------------------------------------------------

long residentKib() {
  std::ifstream in("/proc/self/statm");
  long pages = 0, resident = 0;
  in >> pages >> resident;
  return resident * (sysconf(_SC_PAGESIZE) / 1024);
}

// The heap in use (glibc's count over all its arenas, mmapped blocks included): what a leak grows.
// RSS also counts the pages glibc keeps after a free, per arena, which vary with how the threads
// happened to run.
long heapInUseKib() {
#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
  const struct mallinfo2 m = mallinfo2();
  return long((m.uordblks + m.hblkhd) / 1024);
#else
  return 0;  // the sanitizer's allocator is not glibc's (LeakSanitizer checks that build)
#endif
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
  long rssKib = 0, heapKib = 0;
  int files = 0, glNames = 0;
  std::string glKinds;
};

// CPU time of every thread of this process (the render thread's and llvmpipe's): what a frame
// costs, which other processes' load on the machine does not change as it changes wall time.
double processCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

// Visitors who come, touch the screen and press its buttons for a while, and go; the exhibit's
// clock moved by uneven frames of 0.25 to 4 s; the process measured every few frames, and each
// frame's CPU time (from one beginFrame to the next) written down.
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
    const double cpuMs = processCpuMs();
    if (ctx.frame > 0) frameCpuMs.push_back(cpuMs - lastCpuMs_);
    lastCpuMs_ = cpuMs;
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
  std::vector<double> frameCpuMs;   // the process's CPU time a frame, all threads

 private:
  void sample(const engine::DesktopContext& ctx) {
    if (ctx.frame % 20 != 0) return;
    SoakSample x{clock_.now(), residentKib(), heapInUseKib(), openFiles(), 0, ""};
    x.glKinds = glNamesByKind(x.glNames);
    samples.push_back(x);
  }
  std::uint32_t next() { return (seed_ = seed_ * 1664525u + 1013904223u) >> 8; }
  ui::ManualExhibitClock& clock_;
  ui::ExhibitExtension& exhibit_;
  double end_;
  std::uint32_t seed_ = 2718;
  double lastCpuMs_ = 0;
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
  const nlohmann::json config = {{"strings", std::string(VVRT_SOURCE_DIR "/assets/exhibit/strings")},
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
  ui::ExhibitOptions eo = shownExhibit(cfg, clock);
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
      {"strings", std::string(VVRT_SOURCE_DIR "/assets/exhibit/strings")},
      {"languages", {"en", "de"}},
      {"timeouts",
       {{"idle_seconds", 20}, {"fade_seconds", 1.5}, {"countdown_seconds", 8}, {"session_limit_seconds", 120}}},
      {"datasets",
       {{{"id", "sphere"}, {"scene", "sphere.json"}, {"title", "bucky.title"}, {"tour", tour}},
        {{"id", "shells"}, {"scene", "shells.json"}, {"title", "gm.title"}, {"tour", tour}}}},
      {"story", story},
      {"headset", "auto"}};
  write(dir / "exhibit.json", config.dump(1));
  // The headset put on and taken off all along, through the test runtime: worn for 60 of its
  // frames, then taken off (STOPPING) for 40 polls of its events, over and over.
  nlohmann::json offAndOn = nlohmann::json::array();
  for (int k = 1; k <= 400; ++k)
    offAndOn.push_back({{"frame", 60 * k}, {"state", "stopping"}, {"ready_after_polls", 40}});
  write(dir / "headset_script.json", nlohmann::json{{"view", {{"size", {48, 36}}}}, {"events", offAndOn}}.dump());
  const test::ScopedEnv runtime("XR_RUNTIME_JSON", testRuntime()),
      script("VVRT_XR_SCRIPT", (dir / "headset_script.json").string()), noDumps("VVRT_XR_DUMP_DIR", nullptr),
      noLayers("XR_ENABLE_API_LAYERS", nullptr);
  const ui::ExhibitConfig cfg = ui::loadExhibitConfig((dir / "exhibit.json").string());
  ui::ManualExhibitClock clock;
  ui::ExhibitOptions eo = shownExhibit(cfg, clock);
  int sessionsEnded = 0;
  eo.onEvent = [&](const ui::ExhibitEvent& e) { sessionsEnded += e.kind == ui::ExhibitEvent::Kind::SessionEnded; };
  const Scene first = eo.datasets.front().scene;
  const std::shared_ptr<const Volume> volume = eo.datasets.front().volume;
  ExhibitStation station(cfg, {}, {0.05, 1.0});
  station.wire(eo);
  ui::ExhibitExtension exhibit(std::move(eo));
  const double hours = soakHours();
  SyntheticVisitors visitors(clock, exhibit, hours * 3600.0, cfg.datasets.size());
  engine::DesktopOptions options;
  options.windowSize = {160, 90};
  options.qualityStartLevel = int(engine::QualityController::ladder().size()) - 1;
  const auto start = std::chrono::steady_clock::now();
  std::vector<engine::DesktopExtension*> extensions{&visitors, &exhibit};
  const bool headset = !testRuntime().empty() && fs::exists(testRuntime());
  if (headset) extensions.push_back(station.extension());
  const engine::DesktopResult r = engine::runDesktop(first, volume, options, extensions);
  const double wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(r.opened) << r.error;
  const std::vector<SoakSample>& s = visitors.samples;
  ASSERT_GE(s.size(), 10u);
  // Warm-up: every combination pressed, then a fifth of the rest (every tour step drawn too).
  const std::size_t warm = visitors.scriptEndSample + (s.size() - visitors.scriptEndSample) / 5;
  long rssWarm = 0, heapWarm = 0;
  int filesWarm = 0, glWarm = 0;
  for (std::size_t i = 0; i <= warm; ++i) {
    rssWarm = std::max(rssWarm, s[i].rssKib);
    heapWarm = std::max(heapWarm, s[i].heapKib);
    filesWarm = std::max(filesWarm, s[i].files);
    glWarm = std::max(glWarm, s[i].glNames);
  }
  long rssMax = 0, heapMax = 0;
  int filesMax = 0, glMax = 0;
  for (std::size_t i = warm + 1; i < s.size(); ++i) {
    rssMax = std::max(rssMax, s[i].rssKib);
    heapMax = std::max(heapMax, s[i].heapKib);
    filesMax = std::max(filesMax, s[i].files);
    glMax = std::max(glMax, s[i].glNames);
  }
  const std::vector<double>& ms = visitors.frameCpuMs;
  const std::size_t q = ms.size() / 4;
  const double early = medianOf({ms.begin() + std::ptrdiff_t(q), ms.begin() + std::ptrdiff_t(2 * q)});
  const double late = medianOf({ms.end() - std::ptrdiff_t(q), ms.end()});
  std::printf(
      "soak: %.2f h simulated in %d frames, %.1f s wall; %d sessions, %d ended; RSS %ld KiB after warm-up, "
      "at most %ld after (%+.2f %%); heap in use %ld KiB, at most %ld after; open files %d / %d; GL names %d / %d; "
      "frame CPU time median %.3f ms "
      "early, %.3f ms late; the headset put on %d times\n",
      hours, r.framesRendered, wallSeconds, exhibit.counters().sessions, sessionsEnded, rssWarm, rssMax,
      100.0 * double(rssMax - rssWarm) / double(rssWarm), heapWarm, heapMax, filesWarm, filesMax, glWarm, glMax, early,
      late, exhibit.counters().headsetPutOn);
  {
    std::ofstream csv(outputDir() / "soak.csv");
    csv << "simulated_s,rss_kib,heap_kib,open_files,gl_names\n";
    for (const SoakSample& x : s)
      csv << x.simulatedSeconds << "," << x.rssKib << "," << x.heapKib << "," << x.files << "," << x.glNames << "\n";
  }
  EXPECT_GE(exhibit.counters().sessions, int(hours * 10)) << "the visitors came";
  EXPECT_GE(sessionsEnded, exhibit.counters().sessions - 1) << "every session ended (the last may still run)";
  EXPECT_GT(exhibit.counters().limitEnds, 0);
  EXPECT_GT(exhibit.counters().idleTimeouts, 0);
  if (headset) {
    EXPECT_GE(exhibit.counters().headsetPutOn, 3) << "the headset went on and off";
    EXPECT_GE(station.extension()->status().putOn, std::uint64_t(exhibit.counters().headsetPutOn));
  }
  // A leak shows in the heap in use, which stays within ~1 % here (53 MiB); RSS also holds pages
  // glibc keeps per arena after a free and llvmpipe's JIT code, and it grew +1 to +2 % in
  // three runs and +5.2 % once at load 9, with nothing leaked: so the heap gets the tight bound.
  EXPECT_LE(double(heapMax), 1.05 * double(heapWarm)) << "the heap in use grew by more than 5 % after the warm-up";
  EXPECT_LE(double(rssMax), 1.10 * double(rssWarm)) << "RSS grew by more than 10 % after the warm-up";
  EXPECT_LE(filesMax, filesWarm) << "open files grew";
  EXPECT_LE(glMax, glWarm) << "GL names grew: after the warm-up " << s[warm].glKinds << "; at the end "
                           << s.back().glKinds;
  EXPECT_GT(glWarm, 0) << "the GL count sees the renderer's objects";
  // Stable: the late frames cost no more than twice the early ones, in CPU time (a leak that
  // makes frames slower, a list that grows each session); wall time would fail this whenever
  // other processes load the machine. The 0.5 ms: frames of ~3 ms CPU time vary that much.
  EXPECT_LE(late, 2.0 * early + 0.5) << "frame CPU time grew: " << early << " ms early, " << late << " ms late";
}

// ---- The headset station: its switches and the unplug/replug cycle --------------------------

// The test runtime selected (no dumps, no validation layer: these tests count states and
// objects, not pixels of the eyes) with `script`.
class HeadsetStation : public test::DisplayTest {
 protected:
  void SetUp() override {
    if (testRuntime().empty() || !fs::exists(testRuntime())) GTEST_SKIP() << "the OpenXR test runtime is not built";
    useDisplay();
  }
  void useScript(const nlohmann::json& script) {
    const fs::path path =
        outputDir() / (std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_script.json");
    write(path, script.dump(1));
    env_.clear();
    env_.emplace_back(std::make_unique<test::ScopedEnv>("XR_RUNTIME_JSON", testRuntime()));
    env_.emplace_back(std::make_unique<test::ScopedEnv>("VVRT_XR_SCRIPT", path.string()));
    env_.emplace_back(std::make_unique<test::ScopedEnv>("VVRT_XR_DUMP_DIR", nullptr));
    env_.emplace_back(std::make_unique<test::ScopedEnv>("XR_ENABLE_API_LAYERS", nullptr));
  }
  std::vector<std::unique_ptr<test::ScopedEnv>> env_;
};

// makeExhibit's config as a station (its headset "auto").
fs::path makeStation() {
  const fs::path plain = makeExhibit();
  nlohmann::json config = readJson(plain);
  config["headset"] = "auto";
  const fs::path path = plain.parent_path() / "station.json";
  write(path, config.dump(1));
  return path;
}

std::size_t at(const std::string& text, const std::string& what, std::size_t from = 0) {
  const std::size_t i = text.find(what, from);
  return i == std::string::npos ? std::string::npos - 1 : i;
}

TEST_F(HeadsetStation, TheHeadsetPutOnStartsAVisitorTakenOffTheIdleTimeoutEndsItAndOnAgainStartsTheNext) {
  // Worn from its first frames (the runtime focuses the session at its second wait); taken off at
  // frame 12 (STOPPING, then IDLE); put on again after 60 polls of its events.
  useScript({{"view", {{"size", {64, 48}}}},
             {"events", {{{"frame", 12}, {"state", "stopping"}, {"ready_after_polls", 60}}}}});
  const fs::path config = makeStation(), stats = outputDir() / "station_cycle.json";
  const test::CliResult r = test::runCli({"exhibit", config.string(), "--window", "320x180", "--frames", "100",
                                          "--seconds-per-frame", "0.5", "--stats", stats.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json s = readJson(stats);
  EXPECT_EQ(s["headset"], "auto");
  EXPECT_EQ(s["mode"], "visitor") << r.err;
  EXPECT_EQ(s["sessions"], 2) << r.err;
  EXPECT_EQ(s["idle_timeouts"], 1) << r.err;
  EXPECT_EQ(s["headset_put_on"], 2) << r.err;
  EXPECT_EQ(s["headset_worn"], true);
  // In this order: found, put on, the session, taken off, the idle timeout (6 s + 1 s fade after
  // it came off), put on, the next session.
  const std::string& e = r.err;
  const std::size_t found = at(e, "headset: found: VVRT test runtime"), on = at(e, "headset: put on", found),
                    started = at(e, "visitor: session 1 started", on), off = at(e, "headset: taken off", started),
                    ended = at(e, "attract: session ended (idle)", off), again = at(e, "headset: put on", ended),
                    next = at(e, "visitor: session 2 started", again);
  EXPECT_LT(found, on) << e;
  EXPECT_LT(on, started) << e;
  EXPECT_LT(started, off) << e;
  EXPECT_LT(off, ended) << e;
  EXPECT_LT(ended, again) << e;
  EXPECT_LT(again, next) << e;
  EXPECT_NE(next, std::string::npos - 1) << e;
}

TEST_F(HeadsetStation, TheScreenShowsTheWearersViewWithTheQueuesCaptions) {
  useScript({{"view", {{"size", {64, 48}}}}});
  const fs::path config = makeStation();
  const fs::path worn = outputDir() / "station_worn.png", plain = outputDir() / "station_plain.png";
  test::CliResult r =
      test::runCli({"exhibit", config.string(), "--window", "480x270", "--frames", "6", "--screenshot", worn.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_NE(r.err.find("headset: put on"), std::string::npos) << r.err;
  // The same frames without a headset (the plain config): the exhibit's own view.
  r = test::runCli({"exhibit", makeExhibit().string(), "--window", "480x270", "--frames", "6", "--start", "visitor",
                    "--screenshot", plain.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  int w = 0, h = 0;
  const std::vector<std::uint8_t> a = readPngRgb8(worn.string(), w, h);
  ASSERT_EQ(w, 480);
  // The 4:3 eye letterboxed in 16:9: black bars left and right at mid-height (the exhibit's own
  // view has its buttons there), and the captions' white text.
  const auto pixel = [&](const std::vector<std::uint8_t>& rgb, int x, int y) {
    const std::size_t i = (std::size_t(y) * std::size_t(w) + std::size_t(x)) * 3;
    return glm::ivec3(rgb[i], rgb[i + 1], rgb[i + 2]);
  };
  for (int y = 90; y < 180; y += 10) {
    EXPECT_EQ(pixel(a, 5, y), glm::ivec3(0)) << y;
    EXPECT_EQ(pixel(a, 474, y), glm::ivec3(0)) << y;
  }
  std::size_t white = 0;
  for (std::size_t i = 0; i + 2 < a.size(); i += 3) white += a[i] > 230 && a[i + 1] > 230 && a[i + 2] > 230;
  EXPECT_GT(white, 200u) << worn;
  const std::vector<std::uint8_t> b = readPngRgb8(plain.string(), w, h);
  EXPECT_NE(pixel(b, 5, 135), glm::ivec3(0)) << "the plain exhibit's left column is not black";
}

// The scene's model each frame (the probe runs first: what the last frame left).
class ModelProbe final : public engine::DesktopExtension {
 public:
  void beginFrame(engine::DesktopContext& ctx) override {
    scales.push_back(ctx.scene.session.scene().model.scale);
    room.push_back(ctx.scene.extraMeshes.size());  // the room's floor, plinth and controllers
    if (ctx.frame >= 110) ctx.quit = true;
  }
  std::vector<float> scales;
  std::vector<std::size_t> room;
};

TEST_F(HeadsetStation, EachWearerGetsTheRoomFittedAfreshAndTheScreenKeepsTheExhibitsSizes) {
  // Worn from frame 2, taken off at 10 (STOPPING), on again after 80 polls.
  useScript({{"view", {{"size", {48, 36}}}},
             {"events", {{{"frame", 10}, {"state", "stopping"}, {"ready_after_polls", 80}}}}});
  const ui::ExhibitConfig cfg = ui::loadExhibitConfig(makeStation().string());
  ui::ManualExhibitClock clock;
  ui::ExhibitOptions eo;
  eo.config = &cfg;
  ui::ExhibitShownDataset shown;
  shown.config = &cfg.datasets[1];  // the sphere
  shown.scene = loadScene(shown.config->scene);
  shown.volume = std::make_shared<const Volume>(loadSceneVolume(shown.scene.volume));
  shown.camera = shown.scene.camera;
  eo.datasets.push_back(shown);
  eo.strings = ui::ExhibitStrings::load(cfg.stringsDir, cfg.languages);
  eo.clock = &clock;
  eo.steppedClock = &clock;
  eo.stepSeconds = 0.5;
  eo.kiosk = false;
  ExhibitStation station(cfg, {}, {0.01, 0.02});
  station.wire(eo);
  ui::ExhibitExtension exhibit(std::move(eo));
  ModelProbe probe;
  engine::DesktopOptions options;
  options.windowSize = {160, 90};
  const engine::DesktopResult r =
      engine::runDesktop(shown.scene, shown.volume, options, {&probe, &exhibit, station.extension()});
  ASSERT_TRUE(r.opened) << r.error;
  const xr::XrStatus& st = station.extension()->status();
  EXPECT_EQ(st.putOn, 2u);
  EXPECT_EQ(st.stationFits, 2u) << "fitted for each wearer";
  EXPECT_EQ(exhibit.counters().sessions, 2);
  EXPECT_EQ(exhibit.counters().idleTimeouts, 1);
  const std::vector<float>& k = probe.scales;
  ASSERT_GT(k.size(), 100u);
  const float own = shown.scene.model.scale;
  // Worn: the object stood 0.4 m tall (its box is 1 unit tall: a scale of 0.4).
  EXPECT_NEAR(k[8], 0.4f * own, 1e-3f) << "fitted while worn";
  // After the idle timeout (about 7 s after it came off at 5.5 s): the exhibit's reset, its own
  // size on the screen, and nobody wears it until the next puts it on.
  EXPECT_FLOAT_EQ(k[40], own);
  EXPECT_FLOAT_EQ(k[60], own);
  // The room (its floor, the plinth, the controllers) is in the scene only while worn: the
  // screen's exhibit has none of it.
  EXPECT_GT(probe.room[8], 0u);
  EXPECT_EQ(probe.room[40], 0u);
  EXPECT_GT(probe.room.back(), 0u);
  EXPECT_NEAR(k.back(), 0.4f * own, 1e-3f) << "fitted afresh for the next wearer";
}

TEST_F(HeadsetStation, ARequiredHeadsetThatIsNotThereFailsTheCheck) {
  useScript(nlohmann::json::object());
  nlohmann::json config = readJson(makeStation());
  config["headset"] = "required";
  const fs::path path = outputDir() / "exhibit" / "required.json";
  write(path, config.dump(1));
  test::CliResult r = test::runCli({"exhibit", path.string(), "--check"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("headset (required): found: VVRT test runtime"), std::string::npos) << r.out;
  const test::ScopedEnv none("XR_RUNTIME_JSON", (outputDir() / "no_runtime.json").string());
  r = test::runCli({"exhibit", path.string(), "--check"});
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("headset (required): not found: no OpenXR runtime"), std::string::npos) << r.out;
}

// Samples GL names and open files each time the headset is found again, and says whether the
// screen stayed in attract mode throughout.
class StationProbe final : public engine::DesktopExtension {
 public:
  StationProbe(xr::XrExtension& xr, ui::ExhibitExtension& exhibit, std::uint64_t cycles)
      : xr_(xr), exhibit_(exhibit), cycles_(cycles) {}
  void beginFrame(engine::DesktopContext& ctx) override {
    attractThroughout = attractThroughout && exhibit_.mode() == ui::ExhibitMode::Attract;
    const std::uint64_t started = xr_.status().sessionsStarted;
    if (started != lastStarted_) {
      lastStarted_ = started;
      int names = 0;
      glNamesByKind(names);
      glNames.push_back(names);
      files.push_back(openFiles());
    }
    if (started > cycles_ || ctx.frame > 4000) ctx.quit = true;
  }
  std::vector<int> glNames, files;
  bool attractThroughout = true;

 private:
  xr::XrExtension& xr_;
  ui::ExhibitExtension& exhibit_;
  std::uint64_t cycles_, lastStarted_ = 0;
};

TEST_F(HeadsetStation, AHeadsetUnpluggedAndPluggedBackTwentyTimesIsPickedUpEachTimeWithNothingLeft) {
  // Each instance: the session runs 6 frames, then the instance is lost (the headset's cable
  // pulled: XR_ERROR_INSTANCE_LOST); the next instance finds no headset twice (still unplugged),
  // then it is there again. Nobody wears it (the runtime holds focus): the screen stays in attract
  // mode all along.
  useScript({{"view", {{"size", {64, 48}}}},
             {"headset_available_after_attempts", 2},
             {"events", {{{"frame", 0}, {"state", "visible"}}, {{"frame", 6}, {"instance_loss", true}}}}});
  const ui::ExhibitConfig cfg = ui::loadExhibitConfig(makeStation().string());
  ui::ManualExhibitClock clock;
  ui::ExhibitOptions eo;
  eo.config = &cfg;
  const ui::ExhibitDataset& d = cfg.datasets[1];  // the sphere (the others do not load)
  ui::ExhibitShownDataset shown;
  shown.config = &d;
  shown.scene = loadScene(d.scene);
  shown.volume = std::make_shared<const Volume>(loadSceneVolume(shown.scene.volume));
  shown.camera = shown.scene.camera;
  eo.datasets.push_back(shown);
  eo.strings = ui::ExhibitStrings::load(cfg.stringsDir, cfg.languages);
  eo.clock = &clock;
  eo.steppedClock = &clock;
  eo.kiosk = false;
  std::vector<std::string> log;
  ExhibitStation station(cfg, [&](const std::string& line) { log.push_back(line); }, {0.005, 0.02});
  ASSERT_NE(station.extension(), nullptr);
  station.wire(eo);
  ui::ExhibitExtension exhibit(std::move(eo));
  const std::uint64_t cycles = 21;  // the first start and twenty replugs
  StationProbe probe(*station.extension(), exhibit, cycles);
  engine::DesktopOptions options;
  options.windowSize = {160, 90};
  // The frame budget off: adaptive quality, steered by wall time, makes its reduced target (a
  // texture, a framebuffer) and a program variant whenever the machine's load first makes a frame
  // late, which can be after the second start and read as a cycle's leftovers: 360 or 361 names
  // by that program from run to run, and very likely the one failure in a full run. The soak test
  // covers adaptive quality's objects after its warm-up.
  options.adaptiveQuality = false;
  const engine::DesktopResult r =
      engine::runDesktop(shown.scene, shown.volume, options, {&probe, &exhibit, station.extension()});
  ASSERT_TRUE(r.opened) << r.error;
  const xr::XrStatus& st = station.extension()->status();
  EXPECT_GE(st.sessionsStarted, cycles) << "picked up again each time";
  EXPECT_GE(st.retries, 2 * (cycles - 1)) << "each replug found no headset twice first";
  EXPECT_TRUE(probe.attractThroughout);
  EXPECT_EQ(exhibit.counters().sessions, 0);
  ASSERT_GE(probe.glNames.size(), std::size_t(cycles));
  // Nothing left behind by a cycle: the names and files at the last start no more than at the
  // second (the first made what every later one reuses).
  EXPECT_LE(probe.glNames.back(), probe.glNames[1]);
  EXPECT_LE(probe.files.back(), probe.files[1]);
  std::printf("unplug/replug: %llu starts in %d frames, %llu retries; GL names %d then %d, open files %d then %d\n",
              static_cast<unsigned long long>(st.sessionsStarted), r.framesRendered,
              static_cast<unsigned long long>(st.retries), probe.glNames[1], probe.glNames.back(), probe.files[1],
              probe.files.back());
  // Logged, each time, and never more than a line per change.
  const auto count = [&](const std::string& what) {
    return std::count_if(log.begin(), log.end(),
                         [&](const std::string& l) { return l.find(what) != std::string::npos; });
  };
  EXPECT_GE(count("headset: found"), std::ptrdiff_t(cycles));
  EXPECT_GE(count("the headset session was lost (XR_TYPE_EVENT_DATA_INSTANCE_LOSS_PENDING"),
            std::ptrdiff_t(cycles - 1));
  EXPECT_LE(log.size(), std::size_t(4 * cycles));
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
  std::ifstream unitFile(std::string(VVRT_SOURCE_DIR "/packaging/exhibit/vvrt-exhibit.service"));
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
           {"@VVRT@", std::string(VVRT_BINARY_DIR "/vvrt")}, {"@CONFIG@", config.string()}, {"%h", home.string()}})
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
