// The exhibit's configuration (`vvrt exhibit CONFIG.json`, docs/exhibit.md): the datasets with
// their scenes, attract-mode tours and guided stories, the languages and their strings files, the
// monitor, the timeouts and the operator PIN. Strict like scene files: an unknown field, a wrong
// type or a value out of range is an error naming the file and the field, since a typo in a
// config a technician set up once must not silently become a default. What the config names but
// cannot be read at start (a scene file, a volume) is not an error of the config: that dataset is
// left out and logged, and the others are shown (ExhibitDatasets in app/commands/exhibit.cpp).
// No GL, no ImGui.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "vvrt/raycast/render_settings.h"

namespace vvrt::ui {

// Bounds the config is checked against (docs/exhibit.md).
constexpr int kMaxExhibitDatasets = 16;
constexpr int kMaxTourSteps = 32;
constexpr int kMaxStorySteps = 16;
constexpr int kMaxLanguages = 8;
constexpr int kMaxPointsOfInterest = 8;
constexpr double kMaxExhibitSeconds = 24.0 * 3600.0;

// One shot of the attract tour over a dataset: for `seconds` the observer turns `orbitDegrees`
// about the volume (and rises by `elevationDegrees`), drawn with the given method and transfer
// function; `caption` is a strings key shown at the foot of the screen.
struct TourStep {
  double seconds = 8.0;
  float orbitDegrees = 45.0f;
  float elevationDegrees = 0.0f;
  std::optional<Compositing> compositing;  // none: the scene's
  std::string transferFunction;            // "preset:NAME" or a file path (resolved); empty: the scene's
  bool rays = false;                       // show the virtual camera's rays, animated
  std::string cut;                         // a cut-away name (exhibitCuts()), empty: none
  std::string caption;                     // strings key
  // The story's step shown in this shot (its index into ExhibitConfig::story): its look over
  // the toured dataset, its caption unless the shot names one. -1: none.
  int storyStep = -1;
};

// One step of the guided story (exhibit_story.h): the tutorial step or scenario it is built on,
// the dataset it shows, its caption (a strings key; empty: the basis's story.<id>) and the view.
struct StoryStep {
  std::string basis;    // a storyBases() id: "compositing.maximum", "scenario:surface"
  std::string dataset;  // a dataset's id; empty: the previous step's (the first: the one shown)
  std::string caption;  // strings key; empty: the basis's captionKey()
  std::string cut;      // a cut-away over the look, empty: none
  float orbitDegrees = 0.0f, elevationDegrees = 0.0f;  // the observer about the dataset's start
};
// The caption's strings key of a step.
std::string storyCaption(const StoryStep& step);

// A point of interest of a dataset: near it a visitor's view gets more freedom (exhibit_tour.h,
// limitVisitorCamera).
struct PointOfInterest {
  glm::vec3 at{0.0f};                 // world coordinates (the volume's box is about 1 across)
  float radius = 0.2f;                // world units: "near" is the view's target within this
  float nearest = 0.2f;               // the eye's nearest distance there (fraction of the start's)
  float maxElevationDegrees = 89.0f;  // and its steepest angle
};

struct ExhibitDataset {
  std::string id;       // stable, [a-z0-9_-]
  std::string scene;    // the scene file (resolved against the config's folder)
  std::string title;    // strings key
  std::string caption;  // strings key: one line under the title
  std::string picture;  // optional PNG for its button (resolved); empty: a rendered thumbnail
  std::vector<TourStep> tour;
  std::vector<PointOfInterest> pointsOfInterest;  // at most kMaxPointsOfInterest
};

struct ExhibitTimeouts {
  double idleSeconds = 90.0;       // no input this long in visitor mode: back to attract
  double fadeSeconds = 1.5;        // the fade between the modes
  double sessionLimitSeconds = 0;  // 0: no limit; else one visitor's session ends after this
  double countdownSeconds = 20.0;  // the gentle countdown before the idle timeout or the limit
};

// The headset station (docs/exhibit.md): off (a screen only), auto (the headset when there is one:
// without a runtime or headset the station is a screen exhibit, and keeps looking), required (the
// same, but a missing headset is the technician's fault: `--check` fails without it, and attract
// mode tells visitors the headset is resting while it is not there).
enum class ExhibitHeadset { Off, Auto, Required };
const char* toString(ExhibitHeadset h);

struct ExhibitConfig {
  std::string where;  // the config's path (messages)
  std::string baseDir;
  std::string title;                   // strings key of the exhibit's title
  std::string language = "en";         // the language at start and after every reset
  std::vector<std::string> languages;  // the language button cycles through these (first: language)
  std::string stringsDir;              // folder of LANG.json (resolved)
  int monitor = 0;                     // GLFW's monitor index (0: the primary)
  bool fullscreen = true;
  glm::ivec2 windowSize{1920, 1080};  // when not full screen
  ExhibitTimeouts timeouts;
  std::string pin = "0000";  // the operator's PIN, 4 to 8 digits
  ExhibitHeadset headset = ExhibitHeadset::Off;
  std::vector<ExhibitDataset> datasets;
  std::vector<StoryStep> story;  // the one guided story, over the datasets
};

// The cut-aways a visitor can choose ("virtual scissors"), in the order of their buttons: a clip
// plane through the dataset's camera target, fixed to the dataset's starting view so that each
// means the same on every dataset whatever its axes: "front" takes away the half facing the
// viewer (a vertical cut), "top" the upper half, "side" the viewer's right half.
const std::vector<std::string>& exhibitCuts();
// The render settings with `cut` applied ("" or "none": no clip plane, no box), its directions
// from `view` (the dataset's starting camera). Throws InputError for an unknown name.
RenderSettings withCut(RenderSettings settings, const std::string& cut, const Camera& view);

// Parses a config; `where` names it in messages, `baseDir` resolves relative paths. Throws
// SceneError "WHERE: field 'datasets[1].tour[0].seconds' must be ...".
ExhibitConfig exhibitConfigFromJson(const std::string& text, const std::string& where, const std::string& baseDir);
ExhibitConfig loadExhibitConfig(const std::string& path);

}  // namespace vvrt::ui
