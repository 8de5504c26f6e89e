// The desktop window's single-key shortcuts, in one table: the key, its label, what it does.
// A key acts once per press (however short: desktop_input.h), and only while no extension holds the keyboard (a text
// field of the panels has focus). The help panel (ui/panels/help_panel.cpp) lists this table and the pointer table
// below as they are, so a key added here is documented there.
#pragma once

#include <string>
#include <vector>

#include "vvrt/engine/input/orbit_controller.h"
#include "vvrt/engine/scene/ray_animation.h"
#include "vvrt/engine/scene/teaching_scene.h"
#include "vvrt/engine/session/live_scene.h"
#include "vvrt/raycast/scene.h"

namespace vvrt::engine {

// What the shortcuts change in one frame. render and animationSettings are copies the window
// applies after all keys were read (the session's settings only while the keyboard is free).
struct KeyActionTarget {
  RenderSettings& render;
  RayAnimationSettings& animationSettings;
  LiveScene& live;  // its scene options and animation directly
  OrbitController& orbit;
  const Camera& startCamera;  // where Home flies back to (DesktopContext::homeCamera, else the start)
  float& renderScale;         // the live view's resolution scale
  bool& closeWindow;
};

struct KeyBinding {
  int key;             // GLFW_KEY_*
  const char* label;   // as printed on the key
  const char* action;  // what it does
  void (*apply)(KeyActionTarget&);
};

// The table; when several keys arrive in one frame they act in the order they were pressed.
const std::vector<KeyBinding>& desktopKeyTable();

// The mouse and the held keys that move the observer (WindowInput::moveCamera): what they are and
// what they do, for the help. Outside the panels only, as the keys.
struct PointerBinding {
  const char* input;
  const char* action;
};
const std::vector<PointerBinding>& desktopPointerTable();

// A key an extension reads itself (the headset's mirror, retry and recentre keys; the panels'
// gizmo keys): what the help lists beside desktopKeyTable(). Each extension appends its own to
// DesktopContext::extensionKeys in attach(), from the same table it acts on.
struct KeyHelp {
  std::string label;
  std::string action;
};

}  // namespace vvrt::engine
