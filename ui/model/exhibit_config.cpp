// The exhibit's config: strict JSON in, with every field's path in the messages.
#include "vvrt/ui/model/exhibit_config.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include <nlohmann/json.hpp>

#include "vvrt/raycast/error.h"
#include "vvrt/raycast/json_input.h"
#include "vvrt/ui/model/exhibit_story.h"

namespace vvrt::ui {

using nlohmann::json;

namespace {

// The config's reader: the shared strict one (json_input.h, as scene files) with seconds,
// degrees, strings keys, methods, cut-aways and arrays of objects.
class Reader : public json_input::ObjectReader {
 public:
  Reader(const json& object, const std::string& where, std::string path)
      : json_input::ObjectReader(object, where, std::move(path), "the config") {}

  void seconds(const std::string& key, double& out, double lo) {
    if (!has(key)) return;
    const json& v = at(key);
    if (!v.is_number()) fail(field(key), "must be a number of seconds");
    const double d = v.get<double>();
    if (!(std::isfinite(d) && d >= lo && d <= kMaxExhibitSeconds))
      fail(field(key),
           "must be from " + number(lo) + " to " + number(kMaxExhibitSeconds) + " seconds, got " + v.dump());
    out = d;
  }
  void degrees(const std::string& key, float& out) {
    if (!has(key)) return;
    const json& v = at(key);
    if (!v.is_number()) fail(field(key), "must be a number of degrees");
    const double d = v.get<double>();
    if (!(std::isfinite(d) && std::fabs(d) <= 3600.0)) fail(field(key), "must be degrees from -3600 to 3600");
    out = float(d);
  }
  // A strings key: letters, digits, '.', '_' and '-' (what the strings files use).
  void key(const std::string& name, std::string& out) {
    if (!has(name)) return;
    string(name, out);
    if (out.empty() || out.size() > 64) fail(field(name), "must be a strings key of 1 to 64 characters");
    for (const char c : out) {
      const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
                      c == '_' || c == '-';
      if (!ok) fail(field(name), "must be a strings key (letters, digits, '.', '_', '-'), got \"" + out + "\"");
    }
  }
  void compositing(const std::string& key, std::optional<Compositing>& out) {
    if (!has(key)) return;
    std::string text;
    string(key, text);
    Compositing c{};
    if (!parseCompositing(text, c))
      fail(field(key), "must be accumulate, average, maximum or first, got \"" + text + "\"");
    out = c;
  }
  void cut(const std::string& key, std::string& out) {
    if (!has(key)) return;
    string(key, out);
    if (out == "none") out.clear();
    if (out.empty()) return;
    for (const std::string& c : exhibitCuts())
      if (c == out) return;
    fail(field(key), "must be none, front, top or side, got \"" + out + "\"");
  }
  // An array of objects, each read by `each(reader, index)`; at most `max` of them.
  template <typename F>
  void array(const std::string& key, std::size_t min, std::size_t max, F each) {
    if (!has(key)) {
      if (min > 0) fail(field(key), "is missing");
      return;
    }
    const json& v = at(key);
    if (!v.is_array()) fail(field(key), "must be an array");
    if (v.size() < min || v.size() > max)
      fail(field(key), "must hold " + std::to_string(min) + " to " + std::to_string(max) + " entries, got " +
                           std::to_string(v.size()));
    for (std::size_t i = 0; i < v.size(); ++i) {
      Reader r(v[i], where(), field(key) + "[" + std::to_string(i) + "]");
      each(r, i);
      r.finish();
    }
  }
  Reader object(const std::string& key) { return Reader(at(key), where(), field(key)); }

 private:
  static std::string number(double v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%g", v);
    return buffer;
  }
};

bool isLanguageCode(const std::string& s) {
  if (s.size() < 2 || s.size() > 8) return false;
  for (const char c : s)
    if (!((c >= 'a' && c <= 'z') || c == '-')) return false;
  return true;
}

bool isId(const std::string& s) {
  if (s.empty() || s.size() > 32) return false;
  for (const char c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-')) return false;
  return true;
}

void readTourStep(Reader& r, TourStep& s, const std::string& baseDir) {
  r.seconds("seconds", s.seconds, 0.5);
  r.degrees("orbit_degrees", s.orbitDegrees);
  r.degrees("elevation_degrees", s.elevationDegrees);
  r.compositing("compositing", s.compositing);
  if (r.has("transfer_function")) {
    r.string("transfer_function", s.transferFunction);
    if (s.transferFunction.empty()) r.fail(r.field("transfer_function"), "must name a preset or a file");
    s.transferFunction = json_input::resolvePath(s.transferFunction, baseDir);
  }
  r.boolean("rays", s.rays);
  r.cut("cut", s.cut);
  r.key("caption", s.caption);
  if (r.has("story_step")) {
    // The step sets the look: a shot that also sets one would say two things at once.
    for (const char* k : {"compositing", "transfer_function", "rays", "cut"})
      if (r.has(k)) r.fail(r.field(k), "must not be given with story_step (the story's step sets the look)");
    int n = 0;
    r.integer("story_step", n, 1, kMaxStorySteps);
    s.storyStep = n - 1;
  }
}

// A number in [lo, hi] (a float field of a point of interest).
void boundedNumber(Reader& r, const std::string& key, float& out, double lo, double hi, const std::string& what) {
  if (!r.has(key)) return;
  const json& v = r.at(key);
  const double d = v.is_number() ? v.get<double>() : std::nan("");
  if (!(std::isfinite(d) && d >= lo && d <= hi)) r.fail(r.field(key), "must be " + what);
  out = float(d);
}

void readPointOfInterest(Reader& r, PointOfInterest& p) {
  if (!r.has("at")) r.fail(r.field("at"), "is missing");
  const json& at = r.at("at");
  if (!at.is_array() || at.size() != 3) r.fail(r.field("at"), "must be [x, y, z] in world coordinates");
  for (int i = 0; i < 3; ++i) {
    const double v = at[std::size_t(i)].is_number() ? at[std::size_t(i)].get<double>() : std::nan("");
    if (!(std::isfinite(v) && std::fabs(v) <= 10.0))
      r.fail(r.field("at") + "[" + std::to_string(i) + "]", "must be a number from -10 to 10");
    p.at[i] = float(v);
  }
  if (!r.has("radius")) r.fail(r.field("radius"), "is missing");
  boundedNumber(r, "radius", p.radius, 0.01, 2.0, "from 0.01 to 2 (world units; the volume's box is about 1 across)");
  boundedNumber(r, "nearest", p.nearest, 0.05, 1.0, "from 0.05 to 1 (a fraction of the starting view's distance)");
  boundedNumber(r, "max_elevation_degrees", p.maxElevationDegrees, 0.0, 89.0, "from 0 to 89 degrees");
}

std::string knownBases() {
  std::string tutorial, scenarios;
  for (const StoryBasis& b : storyBases()) {
    std::string& list = b.scenario ? scenarios : tutorial;
    list += (list.empty() ? "" : ", ") + (b.scenario ? b.scenarioId() : b.id);
  }
  return "tutorial steps: " + tutorial + "; scenarios: " + scenarios;
}

void readStoryStep(Reader& r, StoryStep& s) {
  const bool tutorial = r.has("tutorial"), scenario = r.has("scenario");
  if (tutorial == scenario)
    r.fail(r.field("tutorial"), std::string(tutorial ? "and 'scenario' are both given" : "is missing") +
                                    ": a story step is built on one tutorial step or one scenario (" + knownBases() +
                                    ")");
  std::string id;
  r.string(tutorial ? "tutorial" : "scenario", id);
  s.basis = tutorial ? id : "scenario:" + id;
  if (!findStoryBasis(s.basis))
    r.fail(r.field(tutorial ? "tutorial" : "scenario"),
           "\"" + id + "\" is not one the story can show (" + knownBases() + ")");
  r.string("dataset", s.dataset);
  r.key("caption", s.caption);
  r.cut("cut", s.cut);
  r.degrees("orbit_degrees", s.orbitDegrees);
  r.degrees("elevation_degrees", s.elevationDegrees);
}

}  // namespace

const std::vector<std::string>& exhibitCuts() {
  static const std::vector<std::string> cuts = {"front", "top", "side"};
  return cuts;
}

RenderSettings withCut(RenderSettings settings, const std::string& cut, const Camera& view) {
  settings.clipPlanes.clear();
  settings.clipBox.reset();
  if (cut.empty() || cut == "none") return settings;
  const glm::vec3 up = glm::length(view.up) > 0 ? glm::normalize(view.up) : glm::vec3(0, 1, 0);
  glm::vec3 toEye = view.eye - view.target;
  toEye -= glm::dot(toEye, up) * up;  // horizontal: the front cut is vertical
  if (glm::length(toEye) < 1e-6f) toEye = glm::abs(up.z) < 0.9f ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0);
  toEye = glm::normalize(toEye - glm::dot(toEye, up) * up);
  const glm::vec3 right = glm::normalize(glm::cross(-toEye, up));
  glm::vec3 normal;
  if (cut == "front") normal = toEye;  // keeps n·x ≤ n·target: the far half
  else if (cut == "top") normal = up;
  else if (cut == "side") normal = right;
  else throw InputError("unknown cut-away '" + cut + "' (expected none, front, top or side)");
  settings.clipPlanes.push_back({normal, glm::dot(normal, view.target)});
  return settings;
}

const char* toString(ExhibitHeadset h) {
  switch (h) {
    case ExhibitHeadset::Off: return "off";
    case ExhibitHeadset::Auto: return "auto";
    case ExhibitHeadset::Required: return "required";
  }
  return "?";
}

ExhibitConfig exhibitConfigFromJson(const std::string& text, const std::string& where, const std::string& baseDir) {
  const json root = json_input::parse(text, where);
  ExhibitConfig c;
  c.where = where;
  c.baseDir = baseDir;
  Reader r(root, c.where, "");
  int version = 1;
  r.integer("version", version, 1, 1);
  r.key("title", c.title);
  r.string("language", c.language);
  if (!isLanguageCode(c.language))
    r.fail("language", "must be a language code such as \"en\", got \"" + c.language + "\"");
  if (r.has("languages")) {
    const json& v = r.at("languages");
    if (!v.is_array() || v.empty() || v.size() > std::size_t(kMaxLanguages))
      r.fail("languages", "must be an array of 1 to " + std::to_string(kMaxLanguages) + " language codes");
    for (std::size_t i = 0; i < v.size(); ++i) {
      const std::string name = "languages[" + std::to_string(i) + "]";
      if (!v[i].is_string() || !isLanguageCode(v[i].get<std::string>()))
        r.fail(name, "must be a language code such as \"de\"");
      for (const std::string& l : c.languages)
        if (l == v[i].get<std::string>()) r.fail(name, "names \"" + l + "\" twice");
      c.languages.push_back(v[i].get<std::string>());
    }
  }
  // The start language leads the button's cycle.
  std::erase(c.languages, c.language);
  c.languages.insert(c.languages.begin(), c.language);
  std::string strings = "strings";
  r.string("strings", strings);
  c.stringsDir = json_input::resolvePath(strings, baseDir);
  if (r.has("display")) {
    Reader d = r.object("display");
    d.integer("monitor", c.monitor, 0, 15);
    d.boolean("fullscreen", c.fullscreen);
    if (d.has("window")) {
      const json& v = d.at("window");
      if (!v.is_array() || v.size() != 2) d.fail(d.field("window"), "must be [width, height]");
      c.windowSize.x = d.checkedInteger(v[0], d.field("window") + "[0]", 64, 16384);
      c.windowSize.y = d.checkedInteger(v[1], d.field("window") + "[1]", 64, 16384);
    }
    d.finish();
  }
  if (r.has("timeouts")) {
    Reader t = r.object("timeouts");
    t.seconds("idle_seconds", c.timeouts.idleSeconds, 5.0);
    t.seconds("fade_seconds", c.timeouts.fadeSeconds, 0.0);
    t.seconds("session_limit_seconds", c.timeouts.sessionLimitSeconds, 0.0);
    t.seconds("countdown_seconds", c.timeouts.countdownSeconds, 0.0);
    t.finish();
    if (c.timeouts.sessionLimitSeconds > 0 && c.timeouts.sessionLimitSeconds < 10.0)
      t.fail(t.field("session_limit_seconds"), "must be 0 (no limit) or at least 10 seconds");
    if (c.timeouts.countdownSeconds >= c.timeouts.idleSeconds)
      t.fail(t.field("countdown_seconds"), "must be shorter than idle_seconds");
  }
  if (r.has("operator")) {
    Reader o = r.object("operator");
    if (!o.has("pin")) o.fail(o.field("pin"), "is missing");
    o.string("pin", c.pin);
    bool digits = c.pin.size() >= 4 && c.pin.size() <= 8;
    for (const char ch : c.pin) digits = digits && ch >= '0' && ch <= '9';
    if (!digits) o.fail(o.field("pin"), "must be 4 to 8 digits (the operator types it on the screen's keypad)");
    o.finish();
  }
  std::string headset = "off";
  r.string("headset", headset);
  if (headset == "auto") c.headset = ExhibitHeadset::Auto;
  else if (headset == "required") c.headset = ExhibitHeadset::Required;
  else if (headset == "off") c.headset = ExhibitHeadset::Off;
  else r.fail(r.field("headset"), "must be \"auto\", \"required\" or \"off\", got \"" + headset + "\"");
  std::set<std::string> ids;
  r.array("datasets", 1, std::size_t(kMaxExhibitDatasets), [&](Reader& d, std::size_t) {
    ExhibitDataset ds;
    if (!d.has("id")) d.fail(d.field("id"), "is missing");
    d.string("id", ds.id);
    if (!isId(ds.id)) d.fail(d.field("id"), "must be 1 to 32 of a-z, 0-9, '_', '-', got \"" + ds.id + "\"");
    if (!ids.insert(ds.id).second) d.fail(d.field("id"), "\"" + ds.id + "\" is used by another dataset");
    if (!d.has("scene")) d.fail(d.field("scene"), "is missing");
    d.string("scene", ds.scene);
    if (ds.scene.empty()) d.fail(d.field("scene"), "must name a scene file");
    ds.scene = json_input::resolvePath(ds.scene, baseDir);
    if (!d.has("title")) d.fail(d.field("title"), "is missing");
    d.key("title", ds.title);
    d.key("caption", ds.caption);
    d.string("picture", ds.picture);
    ds.picture = json_input::resolvePath(ds.picture, baseDir);
    d.array("tour", 0, std::size_t(kMaxTourSteps), [&](Reader& s, std::size_t) {
      TourStep step;
      readTourStep(s, step, baseDir);
      ds.tour.push_back(step);
    });
    // A dataset without a tour is still toured: one slow turn with its caption.
    if (ds.tour.empty()) {
      TourStep step;
      step.seconds = 12.0;
      step.orbitDegrees = 60.0f;
      step.caption = ds.caption;
      ds.tour.push_back(step);
    }
    d.array("points_of_interest", 0, std::size_t(kMaxPointsOfInterest), [&](Reader& p, std::size_t) {
      PointOfInterest poi;
      readPointOfInterest(p, poi);
      ds.pointsOfInterest.push_back(poi);
    });
    if (d.has("story"))
      d.fail(d.field("story"),
             "is not a dataset's any more: the exhibit has one story, the top-level 'story', whose steps name "
             "their datasets (docs/exhibit.md)");
    c.datasets.push_back(std::move(ds));
  });
  r.array("story", 0, std::size_t(kMaxStorySteps), [&](Reader& s, std::size_t) {
    StoryStep step;
    readStoryStep(s, step);
    if (!step.dataset.empty() && !ids.count(step.dataset))
      s.fail(s.field("dataset"), "\"" + step.dataset + "\" is not the id of a dataset");
    c.story.push_back(step);
  });
  for (std::size_t i = 0; i < c.datasets.size(); ++i)
    for (std::size_t t = 0; t < c.datasets[i].tour.size(); ++t)
      if (const int n = c.datasets[i].tour[t].storyStep; n >= int(c.story.size()))
        r.fail("datasets[" + std::to_string(i) + "].tour[" + std::to_string(t) + "].story_step",
               "must be a step of 'story' (1 to " + std::to_string(c.story.size()) + "), got " + std::to_string(n + 1));
  r.finish();
  return c;
}

std::string storyCaption(const StoryStep& step) {
  if (!step.caption.empty()) return step.caption;
  const StoryBasis* b = findStoryBasis(step.basis);
  return b ? b->captionKey() : step.basis;
}

ExhibitConfig loadExhibitConfig(const std::string& path) {
  const std::string text = json_input::readFile(path, "exhibit config");
  std::string base = std::filesystem::path(path).parent_path().string();
  if (base.empty()) base = ".";
  return exhibitConfigFromJson(text, path, base);
}

}  // namespace vvrt::ui
