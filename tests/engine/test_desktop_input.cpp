// ctest-labels: unit
// The desktop window's input queue (desktop_input.h) without a window: events pushed as GLFW's
// callbacks push them are the next frame's, in order, and a key that went down and up again
// between two frames still acts once; presses while a text field holds the keyboard are dropped;
// a frame that never comes does not grow the queue without bound. (The same through a real
// window and the X server: test_desktop_window.cpp.)
#include <gtest/gtest.h>

#include <memory>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "vvrt/engine/desktop/desktop_input.h"
#include "vvrt/raycast/procedural.h"

namespace vvrt::engine {
namespace {

Scene smallScene() {
  Scene s;
  s.volume.source = "builtin:sphere";
  s.volume.builtinDims = glm::ivec3(8);
  s.virtualScreen.width = 2;
  s.virtualScreen.height = 2;
  return s;
}

struct Frame {
  Frame()
      : scene(smallScene()), live(scene, std::make_shared<const Volume>(makeBuiltinVolume("sphere", glm::ivec3(8)))),
        orbit(scene.camera), render(scene.render), animation(live.animation.settings()) {}
  KeyActionTarget target() { return {render, animation, live, orbit, start, renderScale, close}; }
  Scene scene;
  LiveScene live;
  OrbitController orbit;
  RenderSettings render;
  RayAnimationSettings animation;
  Camera start;
  float renderScale = 1.0f;
  bool close = false;
};

TEST(DesktopInput, APressAndReleaseBetweenTwoFramesStillActs) {
  WindowInput input(nullptr);
  Frame f;
  ASSERT_EQ(f.render.compositing, Compositing::Accumulate);
  // Down and up again before the frame looks: the key's state is "up" by then.
  input.push(InputEvent::key(GLFW_KEY_3, GLFW_PRESS));
  input.push(InputEvent::key(GLFW_KEY_3, GLFW_RELEASE));
  input.beginFrame();
  KeyActionTarget t = f.target();
  input.applyShortcuts(t, true);
  EXPECT_EQ(f.render.compositing, Compositing::Maximum);
  // Taken once: the next frame has no events and changes nothing.
  f.render.compositing = Compositing::Accumulate;
  input.beginFrame();
  EXPECT_TRUE(input.events().empty());
  input.applyShortcuts(t, true);
  EXPECT_EQ(f.render.compositing, Compositing::Accumulate);
}

TEST(DesktopInput, PressesActInTheOrderTheyArrivedAndRepeatsDoNot) {
  WindowInput input(nullptr);
  Frame f;
  input.push(InputEvent::key(GLFW_KEY_4, GLFW_PRESS));
  input.push(InputEvent::key(GLFW_KEY_2, GLFW_PRESS));  // the later press wins
  input.push(InputEvent::key(GLFW_KEY_E, GLFW_PRESS));
  input.push(InputEvent::key(GLFW_KEY_E, GLFW_REPEAT));  // held: toggles once, not per repeat
  input.push(InputEvent::key(GLFW_KEY_E, GLFW_RELEASE));
  input.push(InputEvent::character('e'));
  input.beginFrame();
  ASSERT_EQ(input.events().size(), 6u);
  const bool ert = f.render.earlyTermination;
  KeyActionTarget t = f.target();
  input.applyShortcuts(t, true);
  EXPECT_EQ(f.render.compositing, Compositing::Average);
  EXPECT_EQ(f.render.earlyTermination, !ert);
}

TEST(DesktopInput, PressesWhileATextFieldHasTheKeyboardAreDropped) {
  WindowInput input(nullptr);
  Frame f;
  input.push(InputEvent::key(GLFW_KEY_3, GLFW_PRESS));
  input.push(InputEvent::key(GLFW_KEY_3, GLFW_RELEASE));
  input.beginFrame();
  KeyActionTarget t = f.target();
  input.applyShortcuts(t, false);
  EXPECT_EQ(f.render.compositing, Compositing::Accumulate);
  // Nor do they act later, when the field has let go.
  input.beginFrame();
  input.applyShortcuts(t, true);
  EXPECT_EQ(f.render.compositing, Compositing::Accumulate);
}

TEST(DesktopInput, MouseAndWheelEventsKeepWhatTheyCarry) {
  WindowInput input(nullptr);
  input.push(InputEvent::mouseButton(GLFW_MOUSE_BUTTON_LEFT, GLFW_PRESS, {10, 20}));
  input.push(InputEvent::mouseButton(GLFW_MOUSE_BUTTON_LEFT, GLFW_RELEASE, {11, 21}));
  input.push(InputEvent::scroll(0, -2));
  input.beginFrame();
  const std::vector<InputEvent>& e = input.events();
  ASSERT_EQ(e.size(), 3u);
  EXPECT_EQ(e[0].kind, InputEvent::Kind::MouseButton);
  EXPECT_EQ(e[0].action, GLFW_PRESS);
  EXPECT_EQ(e[1].value, glm::dvec2(11, 21));
  EXPECT_EQ(e[2].kind, InputEvent::Kind::Scroll);
  EXPECT_EQ(e[2].value.y, -2.0);
}

TEST(DesktopInput, AFrameThatNeverComesKeepsOnlyTheLatestEvents) {
  WindowInput input(nullptr);
  for (int i = 0; i < 100000; ++i) input.push(InputEvent::character(unsigned('a' + i % 26)));
  input.push(InputEvent::key(GLFW_KEY_3, GLFW_PRESS));
  input.beginFrame();
  EXPECT_LE(input.events().size(), 4096u);
  ASSERT_FALSE(input.events().empty());
  EXPECT_EQ(input.events().back().code, GLFW_KEY_3);
}

}  // namespace
}  // namespace vvrt::engine
