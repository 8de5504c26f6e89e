// ctest-labels: unit
// The desktop window's input queue (desktop_input.h) without a window: events pushed as GLFW's
// callbacks push them are the next frame's, in order, and a key that went down and up again
// between two frames still acts once; presses while a text field holds the keyboard are dropped;
// a frame that never comes does not grow the queue without bound. (The same through a real
// window and the X server: test_desktop_window.cpp.) The gizmo's math (engine/input/gizmo.h) and
// drawing (engine/scene/gizmo_geometry.h): closest points, ring angles, picking, drags, Euler
// angles; the window's drag through X is tests/ui/test_ui_gizmo_window.cpp.
#include <gtest/gtest.h>

#include <memory>
#define GLFW_INCLUDE_NONE
#include <cmath>
#include <random>

#include <GLFW/glfw3.h>
#include <glm/gtc/constants.hpp>

#include "vvrt/engine/desktop/desktop_input.h"
#include "vvrt/engine/input/gizmo.h"
#include "vvrt/engine/render/view.h"
#include "vvrt/engine/scene/gizmo_geometry.h"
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

// ---- the gizmo --------------------------------------------------------------------------------

GizmoRay rayFrom(glm::vec3 origin, glm::vec3 through) { return {origin, glm::normalize(through - origin)}; }

TEST(Gizmo, ClosestOnAxisIsTheNearestPointOfTheAxisToTheRay) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int i = 0; i < 200; ++i) {
    const glm::vec3 a0(u(rng), u(rng), u(rng)), dir = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)));
    const GizmoRay ray = rayFrom(glm::vec3(u(rng), u(rng), 3.0f + u(rng)), glm::vec3(u(rng), u(rng), u(rng)));
    const std::optional<float> s = closestOnAxis(ray, a0, dir);
    if (!s) continue;
    // The distance between the lines grows either side of s (the ray's line, t unclamped).
    const auto lineDistance = [&](float param) {
      const glm::vec3 p = a0 + param * dir;
      const float t = glm::dot(p - ray.origin, ray.direction);
      return glm::length(ray.origin + t * ray.direction - p);
    };
    EXPECT_LE(lineDistance(*s), lineDistance(*s + 0.01f) + 1e-5f);
    EXPECT_LE(lineDistance(*s), lineDistance(*s - 0.01f) + 1e-5f);
  }
  // Along the axis there is no one nearest point to drag by.
  EXPECT_FALSE(closestOnAxis({glm::vec3(0, 0, 5), glm::vec3(0, 0, -1)}, glm::vec3(0), glm::vec3(0, 0, 1)));
}

TEST(Gizmo, RingAngleIsTheAngleOfThePointTheRayMeets) {
  const glm::vec3 c(0.2f, -0.1f, 0.3f), n(0, 0, 1), u(1, 0, 0), v(0, 1, 0);
  for (float deg : {-170.0f, -90.0f, 0.0f, 30.0f, 135.0f, 179.0f}) {
    const float a = glm::radians(deg);
    const glm::vec3 p = c + 0.5f * (std::cos(a) * u + std::sin(a) * v);
    const std::optional<float> got = ringAngle(rayFrom(glm::vec3(1.0f, 2.0f, 4.0f), p), c, n, u, v);
    ASSERT_TRUE(got) << deg;
    EXPECT_NEAR(*got, a, 1e-4f) << deg;
  }
  // Parallel to the plane, or the plane behind: no angle.
  EXPECT_FALSE(ringAngle({glm::vec3(0, 0, 1), glm::vec3(1, 0, 0)}, c, n, u, v));
  EXPECT_FALSE(ringAngle({glm::vec3(0, 0, 1), glm::vec3(0, 0, 1)}, c, n, u, v));
}

TEST(Gizmo, APickFindsTheHandleUnderTheRayAndNothingBesideIt) {
  GizmoFrame f;  // at the origin, world axes, size 1
  const glm::vec3 eye(0.3f, 0.2f, 6.0f);
  const float tol = 0.03f;
  EXPECT_EQ(pickGizmo(f, GizmoMode::Move, rayFrom(eye, glm::vec3(0.6f, 0, 0)), tol), (GizmoHandle{GizmoMode::Move, 0}));
  EXPECT_EQ(pickGizmo(f, GizmoMode::Move, rayFrom(eye, glm::vec3(0, 0.7f, 0)), tol), (GizmoHandle{GizmoMode::Move, 1}));
  EXPECT_EQ(pickGizmo(f, GizmoMode::Move, rayFrom(eye, glm::vec3(1.0f, 0, 0)), tol), (GizmoHandle{GizmoMode::Move, 0}))
      << "the arrow's head";
  EXPECT_FALSE(pickGizmo(f, GizmoMode::Move, rayFrom(eye, glm::vec3(0.6f, 0.3f, 0)), tol).valid());
  EXPECT_FALSE(pickGizmo(f, GizmoMode::Move, rayFrom(eye, glm::vec3(1.4f, 0, 0)), tol).valid()) << "past the head";
  // Rings: the one about Z at 45°, where the others are far.
  const float r = GizmoLayout::kRingRadius;
  const glm::vec3 onZ(r * std::cos(0.785f), r * std::sin(0.785f), 0.0f);
  EXPECT_EQ(pickGizmo(f, GizmoMode::Turn, rayFrom(eye, onZ), tol), (GizmoHandle{GizmoMode::Turn, 2}));
  EXPECT_FALSE(pickGizmo(f, GizmoMode::Turn, rayFrom(eye, 0.5f * onZ), tol).valid());
  // A frame that offers only its normal (a clip plane) has no other arrow.
  GizmoFrame plane = f;
  plane.move = {false, false, true};
  EXPECT_FALSE(pickGizmo(plane, GizmoMode::Move, rayFrom(eye, glm::vec3(0.6f, 0, 0)), tol).valid());
  EXPECT_FALSE(pickGizmo(f, GizmoMode::Off, rayFrom(eye, glm::vec3(0.6f, 0, 0)), tol).valid());
}

TEST(GizmoDrag, MoveTurnAndScaleFollowTheRay) {
  GizmoFrame f;
  f.origin = glm::vec3(0.1f, 0.0f, 0.0f);
  const glm::vec3 eye(0.1f, 0.0f, 5.0f);
  GizmoDrag drag;
  // Move along X: the pointer goes 0.3 further along the axis.
  ASSERT_TRUE(drag.begin(f, {GizmoMode::Move, 0}, rayFrom(eye, f.origin + glm::vec3(0.6f, 0, 0))));
  const GizmoDelta& m = drag.update(rayFrom(eye, f.origin + glm::vec3(0.9f, 0.0f, 0)));
  EXPECT_NEAR(m.translation.x, 0.3f, 1e-4f);
  EXPECT_NEAR(m.translation.y, 0.0f, 1e-6f);
  EXPECT_NEAR(m.translation.z, 0.0f, 1e-6f);
  // Turn about Z: a quarter turn counter-clockwise, then on round to a whole turn (unwrapped).
  const auto onRing = [&](float deg) {
    const float a = glm::radians(deg);
    return rayFrom(eye, f.origin + 0.85f * glm::vec3(std::cos(a), std::sin(a), 0));
  };
  ASSERT_TRUE(drag.begin(f, {GizmoMode::Turn, 2}, onRing(45)));
  EXPECT_NEAR(drag.update(onRing(135)).angle, glm::half_pi<float>(), 1e-3f);
  for (float deg : {225.0f, 315.0f, 405.0f}) drag.update(onRing(deg));
  EXPECT_NEAR(drag.update(onRing(405)).angle, glm::two_pi<float>(), 1e-3f);
  EXPECT_EQ(drag.update(onRing(405)).axis, glm::vec3(0, 0, 1));
  // Scale along Y: from 0.8 out to 1.6 is twice the size; the factor stays within its bounds.
  ASSERT_TRUE(drag.begin(f, {GizmoMode::Scale, 1}, rayFrom(eye, f.origin + glm::vec3(0, 0.8f, 0))));
  EXPECT_NEAR(drag.update(rayFrom(eye, f.origin + glm::vec3(0, 1.6f, 0))).scale, 2.0f, 1e-4f);
  EXPECT_EQ(drag.update(rayFrom(eye, f.origin + glm::vec3(0, -1.0f, 0))).scale, GizmoDrag::kMinScale);
  drag.end();
  EXPECT_FALSE(drag.active());
  // No start: a ray along the axis.
  EXPECT_FALSE(drag.begin(f, {GizmoMode::Move, 2}, rayFrom(eye, f.origin)));
}

TEST(Gizmo, EulerAnglesRoundTripAsTheSceneTurnsItsVolumeAndClipBox) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> any(-179.0f, 179.0f), pitch(-89.0f, 89.0f);
  for (int i = 0; i < 200; ++i) {
    const glm::vec3 a(any(rng), pitch(rng), any(rng));
    const glm::mat3 r = rotationXYZ(a);
    ModelTransform m;
    m.rotationDegrees = a;
    ClipBox b;
    b.rotationDegrees = a;
    const glm::mat3 model(m.matrix()), box = b.rotation();
    const glm::mat3 back = rotationXYZ(eulerDegreesXYZ(r));
    for (int c = 0; c < 3; ++c) {
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(r[c][k], model[c][k], 1e-5f);
        EXPECT_NEAR(r[c][k], box[c][k], 1e-5f);
        EXPECT_NEAR(r[c][k], back[c][k], 1e-4f);
      }
    }
    EXPECT_NEAR(glm::length(eulerDegreesXYZ(r) - a), 0.0f, 2e-2f);
  }
  // Gimbal lock (pitch ±90°): the matrix still comes back.
  const glm::mat3 locked = rotationXYZ(glm::vec3(30, 90, 0));
  const glm::mat3 back = rotationXYZ(eulerDegreesXYZ(locked));
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(locked[c][k], back[c][k], 1e-3f);
}

TEST(Gizmo, ItKeepsItsSizeOnTheScreen) {
  const View v = pinholeView(glm::vec3(0, 0, 4), glm::vec3(0), glm::vec3(0, 1, 0), 60.0f, glm::ivec2(800, 600));
  // 4 units away, a 60° view 600 pixels tall is 2·4·tan 30° tall.
  EXPECT_NEAR(gizmoWorldPerPixel(v.view, v.projection, 600.0f, glm::vec3(0)),
              2.0f * 4.0f * std::tan(glm::radians(30.0f)) / 600.0f, 1e-5f);
  EXPECT_NEAR(gizmoWorldPerPixel(v.view, v.projection, 600.0f, glm::vec3(0, 0, -4)),
              2.0f * gizmoWorldPerPixel(v.view, v.projection, 600.0f, glm::vec3(0)), 1e-5f);
}

TEST(GizmoGeometry, EachModeDrawsItsHandlesInTheAxisColoursAndTheHoveredOneLighter) {
  GizmoDrawing d;
  d.mode = GizmoMode::Move;
  GeometryList move;
  EXPECT_EQ(appendGizmo(d, 0.01f, move), 3);
  EXPECT_EQ(move.cylinders.size(), 3u);
  EXPECT_EQ(move.spheres.size(), 4u);  // three heads and the centre
  EXPECT_EQ(move.cylinders[0].colour, gizmoAxisColour(0, false, false));
  d.hovered = {GizmoMode::Move, 1};
  GeometryList hovered;
  appendGizmo(d, 0.01f, hovered);
  EXPECT_NE(hovered.cylinders[1].colour, move.cylinders[1].colour);
  EXPECT_EQ(hovered.cylinders[0].colour, move.cylinders[0].colour);
  d.mode = GizmoMode::Turn;
  GeometryList turn;
  EXPECT_EQ(appendGizmo(d, 0.01f, turn), 3);
  EXPECT_EQ(turn.cylinders.size(), std::size_t(3 * GizmoLayout::kRingSegments));
  d.mode = GizmoMode::Scale;
  d.frame.scale = {true, false, false};
  GeometryList scale;
  EXPECT_EQ(appendGizmo(d, 0.01f, scale), 1);
  EXPECT_EQ(scale.boxes.size(), 1u);
  d.mode = GizmoMode::Off;
  GeometryList off;
  EXPECT_EQ(appendGizmo(d, 0.01f, off), 0);
  EXPECT_EQ(off.instanceCount(), 0u);
}

}  // namespace
}  // namespace vvrt::engine
