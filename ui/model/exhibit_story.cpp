// The story's steps and what each shows (exhibit_story.h).
#include "vvrt/ui/model/exhibit_story.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace vvrt::ui {

std::string StoryBasis::captionKey() const { return scenario ? "story.scenario." + scenarioId() : "story." + id; }

const std::vector<StoryBasis>& storyBases() {
  // Each look does what the tutorial step's action asks (its check holds afterwards: the tests
  // run it), in a way a visitor sees at a glance: the rays drawn whenever a step is about rays,
  // changes large enough to show (three times the step, a third of the opacity).
  static const std::vector<StoryBasis> list = [] {
    std::vector<StoryBasis> b;
    const auto add = [&](std::string id, StoryLook look) {
      StoryBasis s;
      s.id = std::move(id);
      s.look = look;
      s.scenario = s.id.rfind("scenario:", 0) == 0;
      b.push_back(std::move(s));
    };
    StoryLook l;
    l = {};
    l.rays = true;
    l.virtualCameraTurnDegrees = 35.0f;
    add("rays.camera", l);
    l = {};
    l.rays = true;
    l.sequential = true;
    add("rays.animate", l);
    l = {};
    l.rays = true;
    l.selectCentrePixel = true;
    add("rays.select", l);
    l = {};
    l.stepScale = 3.0f;
    add("sampling.step", l);
    l = {};
    l.opacityScale = 0.35f;
    add("tf.opacity", l);
    l = {};
    l.compositing = Compositing::Maximum;
    l.rays = true;
    l.selectCentrePixel = true;
    add("compositing.maximum", l);
    l = {};
    l.compositing = Compositing::Average;
    l.rays = true;
    l.selectCentrePixel = true;
    add("compositing.average", l);
    l = {};
    l.compositing = Compositing::First;
    l.isoValue = 0.35f;
    add("compositing.first", l);
    l = {};
    l.compositing = Compositing::Accumulate;
    l.opacityCutoff = 0.6f;
    add("ert.cutoff", l);
    l = {};
    l.toggleLighting = true;
    add("lighting.toggle", l);
    l = {};
    l.stepScale = 2.0f;
    add("speed.step", l);
    l = {};
    l.compositing = Compositing::First;
    add("scenario:surface", l);
    return b;
  }();
  return list;
}

const StoryBasis* findStoryBasis(const std::string& id) {
  for (const StoryBasis& b : storyBases())
    if (b.id == id) return &b;
  return nullptr;
}

namespace {

Camera turnedAboutTarget(Camera c, float degrees) {
  if (degrees == 0.0f) return c;
  const glm::vec3 up = glm::length(c.up) > 0 ? glm::normalize(c.up) : glm::vec3(0, 1, 0);
  const glm::mat4 r = glm::rotate(glm::mat4(1.0f), glm::radians(degrees), up);
  c.eye = c.target + glm::vec3(r * glm::vec4(c.eye - c.target, 0.0f));
  return c;
}

}  // namespace

void applyStoryLook(const StoryLook& look, Scene& scene, StoryView& view) {
  RenderSettings& r = scene.render;
  if (look.compositing) r.compositing = *look.compositing;
  if (look.lighting) r.lighting = *look.lighting;
  if (look.toggleLighting) r.lighting = !r.lighting;
  if (look.isoValue) r.isoValue = *look.isoValue;
  r.stepVoxels = std::clamp(r.stepVoxels * look.stepScale, 0.05f, 16.0f);
  if (look.opacityCutoff) {
    r.earlyTermination = true;
    r.opacityCutoff = *look.opacityCutoff;
  }
  if (look.opacityScale != 1.0f) {
    std::vector<ControlPoint> points = scene.transferFunction.points();
    for (ControlPoint& p : points) p.rgba.w = std::clamp(p.rgba.w * look.opacityScale, 0.0f, 1.0f);
    scene.transferFunction = TransferFunction(std::move(points));
  }
  scene.virtualScreen.camera = turnedAboutTarget(scene.virtualScreen.camera, look.virtualCameraTurnDegrees);
  view.rays = look.rays;
  view.sequential = look.sequential;
  view.selectedPixel.reset();
  if (look.selectCentrePixel)
    view.selectedPixel = glm::ivec2(scene.virtualScreen.width / 2, scene.virtualScreen.height / 2);
}

TutorialState storyState(const TutorialState& start, const StoryLook& look) {
  TutorialState s = start;
  StoryView view;
  applyStoryLook(look, s.scene, view);
  s.animation.sequential = view.sequential;  // the exhibit's rays otherwise grow all together
  if (view.selectedPixel) {
    s.selectedPixel = view.selectedPixel;
    ++s.pixelSelections;
  }
  return s;
}

}  // namespace vvrt::ui
