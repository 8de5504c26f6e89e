// The exhibit's guided story (docs/exhibit.md, "The story"): one story of a few steps, each
// built on a step of the tutorial or on a scenario (ui/model/tutorial.h). A step does for the
// visitor what its tutorial step asks the learner to do (Maximum selected and a pixel's ray
// followed; the opacity lowered; the virtual camera moved) and says it in one short, plain
// caption from the strings files (`story.<tutorial step id>`, `story.scenario.<id>`), so the
// story and the tutorial cannot drift apart: the tests run each tutorial step's own check, and
// each scenario's, on the state a story step leaves. Only the steps this file knows how to show
// can be named (storyBases()); their teaching text stays the tutorial's. No GL, no ImGui.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "vvrt/raycast/scene.h"
#include "vvrt/ui/model/tutorial.h"

namespace vvrt::ui {

// What a story step changes, over the dataset's own scene (steps do not add up: Back shows the
// step before exactly as Next showed it).
struct StoryLook {
  std::optional<Compositing> compositing;
  std::optional<bool> lighting;           // set to this
  bool toggleLighting = false;            // the scene's lighting switched (on where it was off)
  std::optional<float> isoValue;          // First hit's density matching value
  float stepScale = 1.0f;                 // the scene's sample distance times this
  float opacityScale = 1.0f;              // every control point's opacity times this
  std::optional<float> opacityCutoff;     // with early ray termination on
  float virtualCameraTurnDegrees = 0.0f;  // the virtual camera turned about its target
  bool rays = false;                      // the virtual camera and its rays are drawn
  bool sequential = false;                // the rays one pixel after another
  bool selectCentrePixel = false;         // the centre pixel's ray alone, as a click selects it
};

// What a step is built on: a tutorial step's id ("compositing.maximum") or a scenario's
// ("scenario:surface").
struct StoryBasis {
  std::string id;
  StoryLook look;
  bool scenario = false;  // id names a scenario (without the "scenario:" prefix)
  std::string scenarioId() const { return scenario ? id.substr(9) : std::string(); }
  // The caption's strings key when the config names none: story.<id>, story.scenario.<id>.
  std::string captionKey() const;
};

// Every basis a story step may name, in the tutorial's order, the scenarios last.
const std::vector<StoryBasis>& storyBases();
// The basis named `id`, or null.
const StoryBasis* findStoryBasis(const std::string& id);

// What the visitor sees at a step besides the scene: the exhibit draws these.
struct StoryView {
  bool rays = false;
  bool sequential = false;
  std::optional<glm::ivec2> selectedPixel;
};

// `scene` (the dataset's own) with the look applied; `view` gets the rays and the pixel.
void applyStoryLook(const StoryLook& look, Scene& scene, StoryView& view);

// The state a learner would be in after the step, from `start` (the dataset's scene shown, no
// pixel selected): the look applied, a selected pixel counted as one click. The tests give it to
// the tutorial step's check and the scenario's.
TutorialState storyState(const TutorialState& start, const StoryLook& look);

}  // namespace vvrt::ui
