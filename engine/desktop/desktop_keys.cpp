#include "vvrt/engine/desktop/desktop_keys.h"

#include <algorithm>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

namespace vvrt::engine {

namespace {
void longerStep(KeyActionTarget& t) { t.render.stepVoxels = std::min(64.0f, t.render.stepVoxels * 1.25f); }
void shorterStep(KeyActionTarget& t) { t.render.stepVoxels = std::max(0.0625f, t.render.stepVoxels / 1.25f); }
}  // namespace

const std::vector<KeyBinding>& desktopKeyTable() {
  using T = KeyActionTarget;
  static const std::vector<KeyBinding> table = {
      {GLFW_KEY_1, "1", "compositing: accumulate", [](T& t) { t.render.compositing = Compositing::Accumulate; }},
      {GLFW_KEY_2, "2", "compositing: average", [](T& t) { t.render.compositing = Compositing::Average; }},
      {GLFW_KEY_3, "3", "compositing: maximum", [](T& t) { t.render.compositing = Compositing::Maximum; }},
      {GLFW_KEY_4, "4", "compositing: first hit", [](T& t) { t.render.compositing = Compositing::First; }},
      {GLFW_KEY_EQUAL, "=", "longer step between samples (x1.25, up to 64 voxels)", longerStep},
      {GLFW_KEY_KP_ADD, "keypad +", "longer step between samples", longerStep},
      {GLFW_KEY_MINUS, "-", "shorter step between samples (/1.25, down to 1/16 voxel)", shorterStep},
      {GLFW_KEY_KP_SUBTRACT, "keypad -", "shorter step between samples", shorterStep},
      {GLFW_KEY_E, "E", "early ray termination on/off",
       [](T& t) { t.render.earlyTermination = !t.render.earlyTermination; }},
      {GLFW_KEY_L, "L", "lighting on/off", [](T& t) { t.render.lighting = !t.render.lighting; }},
      {GLFW_KEY_O, "O", "opacity correction on/off",
       [](T& t) { t.render.opacityCorrection = !t.render.opacityCorrection; }},
      {GLFW_KEY_LEFT_BRACKET, "[", "opacity cutoff - 0.05",
       [](T& t) { t.render.opacityCutoff = std::max(0.0f, t.render.opacityCutoff - 0.05f); }},
      {GLFW_KEY_RIGHT_BRACKET, "]", "opacity cutoff + 0.05",
       [](T& t) { t.render.opacityCutoff = std::min(1.0f, t.render.opacityCutoff + 0.05f); }},
      {GLFW_KEY_COMMA, ",", "density matching value - 0.05",
       [](T& t) { t.render.isoValue = std::max(0.0f, t.render.isoValue - 0.05f); }},
      {GLFW_KEY_PERIOD, ".", "density matching value + 0.05",
       [](T& t) { t.render.isoValue = std::min(1.0f, t.render.isoValue + 0.05f); }},
      {GLFW_KEY_P, "P", "live preview on/off",
       [](T& t) { t.live.sceneOptions.showPreview = !t.live.sceneOptions.showPreview; }},
      {GLFW_KEY_H, "H", "hide the rays that miss on/off",
       [](T& t) { t.live.sceneOptions.hideMissedRays = !t.live.sceneOptions.hideMissedRays; }},
      {GLFW_KEY_A, "A", "ray animation on/off",
       [](T& t) { t.animationSettings.enabled = !t.animationSettings.enabled; }},
      {GLFW_KEY_S, "S", "animate the rays one pixel after another / all at once",
       [](T& t) {
         RayAnimationMode& m = t.animationSettings.mode;
         m = m == RayAnimationMode::Sequential ? RayAnimationMode::AllAtOnce : RayAnimationMode::Sequential;
       }},
      {GLFW_KEY_R, "R", "restart the ray animation", [](T& t) { t.live.animation.reset(); }},
      {GLFW_KEY_F, "F", "fly to the virtual camera",
       [](T& t) { t.orbit.flyTo(t.live.session.scene().virtualScreen.camera, 1.2f); }},
      {GLFW_KEY_HOME, "Home", "fly back to the start view (the whole scene in view)",
       [](T& t) { t.orbit.flyTo(t.startCamera, 0.8f); }},
      {GLFW_KEY_9, "9", "halve the live view's resolution (down to 1/4)",
       [](T& t) { t.renderScale = std::max(0.25f, t.renderScale * 0.5f); }},
      {GLFW_KEY_0, "0", "double the live view's resolution (up to 1)",
       [](T& t) { t.renderScale = std::min(1.0f, t.renderScale * 2.0f); }},
      {GLFW_KEY_F1, "F1", "help: every key and control (with the panels)",
       [](T& t) { t.live.showHelp = !t.live.showHelp; }},
      {GLFW_KEY_ESCAPE, "Esc", "close the window", [](T& t) { t.closeWindow = true; }},
  };
  return table;
}

const std::vector<PointerBinding>& desktopPointerTable() {
  // In step with WindowInput::moveCamera (desktop_input.cpp) and the panels' scene click.
  static const std::vector<PointerBinding> table = {
      {"left drag", "orbit the view about its target"},
      {"middle or right drag", "pan (move the view sideways)"},
      {"wheel", "zoom in and out"},
      {"click a ray or a screen pixel", "select that pixel's ray (the Ray calculation panel shows it)"},
      {"arrows", "pan"},
      {"Ctrl + arrows", "orbit"},
  };
  return table;
}

}  // namespace vvrt::engine
