// `vvrt exhibit CONFIG.json`: the museum installation (docs/exhibit.md). Reads the config
// (strict: a broken config is an error at start, exit 1), loads every dataset it names (one that
// cannot be read is logged and left out, the others are shown; none at all is an error), and
// runs the window with the exhibit's extension (ui/exhibit_extension.h) instead of the teaching
// panels. The operator's Reload reads the config again and starts over; Quit ends the program.
#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "vvrt/app/commands/commands.h"
#include "vvrt/app/commands/exhibit_log.h"
#include "vvrt/app/commands/exhibit_station.h"
#include "vvrt/app/commands/scene_flags.h"
#include "vvrt/engine/desktop/desktop_app.h"
#include "vvrt/raycast/error.h"
#include "vvrt/raycast/image.h"
#include "vvrt/raycast/output_file.h"
#include "vvrt/ui/exhibit_extension.h"
#include "vvrt/ui/model/exhibit_counters.h"
#include "vvrt/xr/xr_extension.h"

namespace vvrt::cli {

namespace {

struct ExhibitFlags {
  std::string config;
  int frames = 0;
  std::string screenshot, stats, window;
  double secondsPerFrame = 1.0 / 30.0;
  std::string start = "attract";
  std::string log, counters;
  int logMaxKib = 1024;
  bool check = false;
  // The frame budget's first level (0 finest): coarsest, so that the first frames on software
  // GL take milliseconds, not the tens of seconds of full quality; a GPU climbs to full quality
  // within a second.
  int qualityStart = -1;          // -1: the ladder's coarsest
  ExhibitStationOptions headset;  // the station's retry backoff
};

RotatingLog* logFile = nullptr;  // --log, while the command runs

// One log line: UTC time, then the text (stderr; journald keeps it under systemd).
void logLine(const std::string& text) {
  const std::time_t t = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  const std::string line = std::string(stamp) + " vvrt exhibit: " + text;
  std::cerr << line << "\n";
  if (logFile) logFile->write(line);
}

// --counters DIR: today's counters in DIR/exhibit-YYYY-MM-DD.json, saved a minute apart and at
// the end (and when the day changes), counting on from the file a start of the same day left.
class CountersFile {
 public:
  explicit CountersFile(std::string dir) : dir_(std::move(dir)) {
    std::error_code ec;
    std::filesystem::create_directories(dir_, ec);
    load(ui::utcDay());
    counters_.start();
    save();
  }
  ui::ExhibitDailyCounters& today() {
    if (const std::string day = ui::utcDay(); day != counters_.day()) {
      save();
      load(day);  // a new day: counted from nothing (the program started on an earlier one)
    }
    return counters_;
  }
  void tick() {
    const auto now = std::chrono::steady_clock::now();
    if (now - lastSave_ < std::chrono::seconds(60)) return;
    save();
  }
  void save() {
    lastSave_ = std::chrono::steady_clock::now();
    try {
      writeFileAtomic(path(counters_.day()), counters_.toJson().dump(1) + "\n");
    } catch (const std::exception& e) {
      if (!failed_) logLine(std::string("cannot write the counters: ") + e.what());
      failed_ = true;
    }
  }

 private:
  std::string path(const std::string& day) const { return dir_ + "/exhibit-" + day + ".json"; }
  void load(const std::string& day) {
    counters_ = ui::ExhibitDailyCounters(day);
    std::ifstream in(path(day));
    if (!in) return;
    const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    if (!counters_.continueFrom(j)) logLine(path(day) + ": not the counters' JSON; counting afresh");
  }
  std::string dir_;
  ui::ExhibitDailyCounters counters_;
  std::chrono::steady_clock::time_point lastSave_{};
  bool failed_ = false;
};

// The datasets that load, each with its scene and volume; the rest are logged and left out.
std::vector<ui::ExhibitShownDataset> loadDatasets(const ui::ExhibitConfig& config, std::vector<std::string>& skipped) {
  std::vector<ui::ExhibitShownDataset> shown;
  for (const ui::ExhibitDataset& d : config.datasets) {
    try {
      ui::ExhibitShownDataset s;
      s.config = &d;
      s.scene = loadScene(d.scene);
      s.volume = std::make_shared<const Volume>(loadSceneVolume(s.scene.volume));
      s.camera = s.scene.camera;
      shown.push_back(std::move(s));
      logLine("dataset '" + d.id + "': " + d.scene);
    } catch (const std::exception& e) {
      // (std::exception: a volume that does not fit in memory is bad_alloc, not an InputError.)
      const std::string why = "dataset '" + d.id + "' is left out: " + e.what();
      logLine(why);
      skipped.push_back(why);
    }
  }
  return shown;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, std::size_t(p * double(v.size() - 1) + 0.5));
  return v[i];
}

void writeStats(const std::string& path, const engine::DesktopResult& r, const ui::ExhibitExtension& exhibit,
                const ui::ExhibitConfig& config, std::size_t shown, const std::vector<std::string>& skipped) {
  std::vector<double> wall, cpu;
  nlohmann::json frames = nlohmann::json::array();
  for (const engine::FrameRecord& f : r.frames) {
    wall.push_back(f.wallMs);
    if (f.cpuMs >= 0) cpu.push_back(f.cpuMs);
    nlohmann::json gpu = nullptr;
    if (f.gpuTotalMs >= 0) {
      gpu = nlohmann::json::object();
      for (int p = 0; p < int(engine::FramePass::Count); ++p)
        gpu[engine::toString(engine::FramePass(p))] = f.gpuMs[std::size_t(p)];
      gpu["total"] = f.gpuTotalMs;
    }
    frames.push_back({{"frame", f.frame},
                      {"wall_ms", f.wallMs},
                      {"work_ms", f.workMs},
                      {"cpu_ms", f.cpuMs >= 0 ? nlohmann::json(f.cpuMs) : nlohmann::json(nullptr)},
                      {"gpu_ms", std::move(gpu)},
                      {"quality", f.phase},
                      {"render_scale", std::max(0.125f, f.level.renderScale)},
                      {"step_factor", f.level.stepFactor}});
  }
  const ui::ExhibitCounters& c = exhibit.counters();
  nlohmann::json out{{"config", config.where},
                     {"frames_rendered", r.framesRendered},
                     {"median_wall_ms", percentile(wall, 0.5)},
                     {"p90_wall_ms", percentile(wall, 0.9)},
                     {"p99_wall_ms", percentile(wall, 0.99)},
                     {"min_wall_ms", wall.empty() ? 0.0 : *std::min_element(wall.begin(), wall.end())},
                     {"median_cpu_ms", percentile(cpu, 0.5)},
                     {"datasets_shown", shown},
                     {"datasets_left_out", skipped},
                     {"mode", ui::toString(exhibit.mode())},
                     {"dataset", exhibit.currentDataset()},
                     {"sessions", c.sessions},
                     {"visitor_seconds", c.visitorSeconds},
                     {"idle_timeouts", c.idleTimeouts},
                     {"session_limit_ends", c.limitEnds},
                     {"wrong_pins", c.pinRejected},
                     {"headset", ui::toString(config.headset)},
                     {"headset_running", exhibit.headset().running},
                     {"headset_worn", exhibit.headset().worn},
                     {"headset_put_on", c.headsetPutOn},
                     {"frames", std::move(frames)}};
  writeFileAtomic(path, out.dump(1) + "\n");
}

int runExhibit(const ExhibitFlags& f) {
  if (f.frames < 0) throw UsageError("--frames: must be 0 (until the operator quits) or more");
  if (!(f.secondsPerFrame > 0 && f.secondsPerFrame <= 3600))
    throw UsageError("--seconds-per-frame: must be more than 0 and at most 3600");
  if (f.start != "attract" && f.start != "visitor")
    throw UsageError("--start: expected attract or visitor, got '" + f.start + "'");
  if (!f.stats.empty()) {
    if (!f.screenshot.empty() && sameOutputFile(f.stats, f.screenshot))
      throw UsageError("--screenshot and --stats name the same file '" + f.stats + "'; each output needs its own");
    checkOutputPath(f.stats, "--stats");
  }
  if (const int coarsest = int(engine::QualityController::ladder().size()) - 1;
      f.qualityStart < -1 || f.qualityStart > coarsest)
    throw UsageError("--quality-start: must be a level from 0 (full quality) to " + std::to_string(coarsest) +
                     " (the coarsest)");
  if (!(f.headset.retrySeconds >= 0.01 && f.headset.retrySeconds <= 3600))
    throw UsageError("--headset-retry: must be from 0.01 to 3600 seconds");
  if (!(f.headset.retryMaxSeconds >= f.headset.retrySeconds && f.headset.retryMaxSeconds <= 3600))
    throw UsageError("--headset-retry-max: must be at least --headset-retry and at most 3600 seconds");
  if (f.logMaxKib < 4 || f.logMaxKib > 1024 * 1024) throw UsageError("--log-max-kib: must be from 4 to 1048576");
  std::unique_ptr<RotatingLog> log;
  if (!f.log.empty()) log = std::make_unique<RotatingLog>(f.log, std::uint64_t(f.logMaxKib) * 1024u, 3);
  logFile = log.get();
  struct Unset {
    ~Unset() { logFile = nullptr; }
  } unset;
  std::unique_ptr<CountersFile> counters;
  if (!f.counters.empty()) counters = std::make_unique<CountersFile>(f.counters);
  for (;;) {
    const ui::ExhibitConfig config = ui::loadExhibitConfig(f.config);
    ui::ExhibitStrings strings = ui::ExhibitStrings::load(config.stringsDir, config.languages);
    std::vector<std::string> keys = ui::exhibitUiKeys();
    keys.push_back(config.title);
    for (const ui::ExhibitDataset& d : config.datasets) {
      keys.push_back(d.title);
      keys.push_back(d.caption);
      for (const ui::TourStep& s : d.tour) keys.push_back(s.caption);
    }
    for (const ui::StoryStep& s : config.story) keys.push_back(ui::storyCaption(s));
    for (const std::string& m : strings.missing(keys))
      logLine("strings: no text for " + m + " (another language's is shown)");
    std::vector<std::string> skipped;
    std::vector<ui::ExhibitShownDataset> shown = loadDatasets(config, skipped);
    if (shown.empty())
      throw InputError(f.config + ": none of its " + std::to_string(config.datasets.size()) +
                       " datasets could be loaded (see above)");
    const std::size_t shownCount = shown.size();
    if (f.check) {
      std::cout << "vvrt exhibit: " << f.config << ": " << shownCount << " of " << config.datasets.size()
                << " datasets load, languages";
      for (const std::string& l : config.languages) std::cout << " " << l;
      std::cout << "\n";
      if (config.headset == ui::ExhibitHeadset::Off) return 0;
      // A station's headset: there now or not (a required one that is not is the setup's fault).
      std::string what;
      const bool found = xr::probeHeadset(what);
      std::cout << "vvrt exhibit: headset (" << ui::toString(config.headset)
                << "): " << (found ? "found: " : "not found: ") << what << "\n";
      return found || config.headset != ui::ExhibitHeadset::Required ? 0 : 1;
    }

    engine::DesktopOptions options;
    options.frames = f.frames;
    options.screenshot = f.screenshot;
    options.windowSize = f.window.empty() ? config.windowSize : parseSize(f.window, "--window");
    options.recordFrames = !f.stats.empty();
    const int coarsest = int(engine::QualityController::ladder().size()) - 1;
    options.qualityStartLevel = f.qualityStart < 0 ? coarsest : f.qualityStart;
    const Scene first = shown.front().scene;
    const std::shared_ptr<const Volume> volume = shown.front().volume;

    ui::SteadyExhibitClock steady;
    ui::ManualExhibitClock stepped;
    ui::ExhibitOptions eo;
    eo.config = &config;
    eo.datasets = std::move(shown);
    eo.strings = std::move(strings);
    // A run of N frames is timed by its frames, so it gives the same pictures on any machine.
    eo.clock = f.frames > 0 ? static_cast<const ui::ExhibitClock*>(&stepped) : &steady;
    if (f.frames > 0) {
      eo.steppedClock = &stepped;
      eo.stepSeconds = f.secondsPerFrame;
    }
    eo.kiosk = f.window.empty();
    eo.startAsVisitor = f.start == "visitor";
    eo.log = logLine;
    if (counters) {
      CountersFile* c = counters.get();
      eo.onFrame = [c](double ms) {
        c->today().frame(ms);
        c->tick();
      };
      eo.onEvent = [c](const ui::ExhibitEvent& e) {
        if (e.kind == ui::ExhibitEvent::Kind::SessionEnded)
          c->today().sessionEnded(e.sessionSeconds, e.reason == "limit");
      };
    }
    ExhibitStation station(config, logLine, f.headset);
    station.wire(eo);
    ui::ExhibitExtension exhibit(std::move(eo));
    std::vector<engine::DesktopExtension*> extensions{&exhibit};
    if (station.extension()) extensions.push_back(station.extension());
    const engine::DesktopResult r = engine::runDesktop(first, volume, options, extensions);
    if (!r.opened) throw InputError("the exhibit needs a display: " + r.error);
    if (!f.stats.empty()) writeStats(f.stats, r, exhibit, config, shownCount, skipped);
    logLine(std::to_string(r.framesRendered) + " frames, median " + std::to_string(r.medianFrameMs) + " ms, " +
            std::to_string(exhibit.counters().sessions) + " sessions");
    if (counters) counters->save();
    if (!exhibit.counters().reloadRequested) return 0;
    logLine("reloading " + f.config);
  }
}

}  // namespace

void addExhibitCommand(CLI::App& app, Action& action) {
  auto flags = std::make_shared<ExhibitFlags>();
  CLI::App* cmd = app.add_subcommand("exhibit",
                                     "the museum installation: attract mode, visitor mode, operator menu "
                                     "(docs/exhibit.md)");
  cmd->add_option("config", flags->config, "the exhibit's config (JSON, docs/exhibit.md)")->required();
  cmd->add_option("--frames", flags->frames, "run N frames and exit (0: until the operator quits)");
  cmd->add_option("--screenshot", flags->screenshot, "save the last frame as PNG");
  cmd->add_option("--stats", flags->stats, "write frame times, modes and counters as JSON");
  cmd->add_option("--window", flags->window,
                  "an ordinary window of WxH instead of full screen (cursor shown; for setting up and tests)");
  cmd->add_option("--seconds-per-frame", flags->secondsPerFrame,
                  "with --frames: the exhibit's clock moves this far each frame (default 1/30)");
  cmd->add_option("--start", flags->start, "attract (default) or visitor: the mode at start");
  cmd->add_option("--quality-start", flags->qualityStart,
                  "the frame budget's first level, 0 (full quality) to 8 (coarsest, the default): where "
                  "it starts before it has measured a frame");
  cmd->add_flag("--check", flags->check,
                "read the config, its strings and datasets, say what loads, and exit (1 when none does)");
  cmd->add_option("--log", flags->log, "also log to FILE, rotated at --log-max-kib (FILE.1 .. FILE.3 kept)");
  cmd->add_option("--headset-retry", flags->headset.retrySeconds,
                  "a station's headset: seconds before the first look again after it went or was not found "
                  "(default 2; doubling from there)");
  cmd->add_option("--headset-retry-max", flags->headset.retryMaxSeconds,
                  "a station's headset: the longest wait between looks (default 30)");
  cmd->add_option("--log-max-kib", flags->logMaxKib, "the log file's size cap in KiB (default 1024)");
  cmd->add_option("--counters", flags->counters,
                  "keep daily counters (sessions, mean length, restarts, frame-time percentiles) in "
                  "DIR/exhibit-YYYY-MM-DD.json");
  cmd->callback([flags, &action] { action = [flags] { return runExhibit(*flags); }; });
}

}  // namespace vvrt::cli
