// ctest-labels: xr gl window
// The headset mode end to end against the project's OpenXR test runtime (tests/xr_runtime), loaded
// by Debian's loader through XR_RUNTIME_JSON, under the core validation layer, in a window on a
// private Xvfb: `vvrt --xr --frames N` submits its frames with no validation errors; each eye's
// submitted image equals the engine's own render of that eye's logged pose and field of view; a
// scripted grab rotates the volume by the scripted angle; a scripted aim-and-select picks the
// pixel aimed at; a builtin with the bundled scene's Z-up cameras has the virtual camera beside
// it at its height and the plinth's top at the box's bottom; scripted scissors leave the clip
// plane at the hand and drag a clip box corner; a dataset loaded mid-session stands 0.4 m tall on
// the plinth again; a scripted loss falls back to the desktop; no runtime or no headset: the
// desktop with one message. Skips when the test runtime is not built.
#include <gtest/gtest.h>

#include "vvrt/tests/support/lsan_mesa.h"

#define GLM_ENABLE_EXPERIMENTAL
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <glm/gtc/constants.hpp>
#include <glm/gtx/quaternion.hpp>

#include "vvrt/engine/desktop/desktop_app.h"
#include "vvrt/engine/gl/framebuffer.h"
#include "vvrt/engine/gl/gl_context.h"
#include "vvrt/engine/render/frame_renderer.h"
#include "vvrt/engine/scene/teaching_scene.h"
#include "vvrt/engine/session/live_scene.h"
#include "vvrt/raycast/image.h"
#include "vvrt/raycast/procedural.h"
#include "vvrt/tests/support/key_tap.h"
#include "vvrt/tests/xr/xr_app_fixture.h"
#include "vvrt/xr/clip_tools.h"
#include "vvrt/xr/room_placement.h"
#include "vvrt/xr/xr_extension.h"
#include "vvrt/xr/xr_math.h"

namespace vvrt::xr {
namespace {

using nlohmann::json;
using test::pose;
using test::sphereScene;
using test::sphereVolume;

// One view of a dumped frame (the test runtime's frame_dump): the pose and field of view the app
// submitted for it.
XrPosef dumpedPose(const json& v) {
  XrPosef p{};
  p.orientation = {v["pose"]["orientation"][0], v["pose"]["orientation"][1], v["pose"]["orientation"][2],
                   v["pose"]["orientation"][3]};
  p.position = {v["pose"]["position"][0], v["pose"]["position"][1], v["pose"]["position"][2]};
  return p;
}
XrFovf dumpedFov(const json& v) { return {v["fov"]["left"], v["fov"]["right"], v["fov"]["up"], v["fov"]["down"]}; }

// Runs the window with the headset for `frames` frames (no animation: every frame is the whole
// picture, so a render of any one frame's pose can be compared).
struct HeadsetRun {
  engine::DesktopResult desktop;
  XrStatus status;
};
HeadsetRun runHeadset(const Scene& scene, int frames, XrOptions options = {}, bool frameBudget = true) {
  engine::DesktopOptions d;
  d.frames = frames;
  d.windowSize = glm::ivec2(256, 160);
  d.animate = false;
  d.adaptiveQuality = frameBudget;
  d.recordFrames = true;
  XrExtension xr(options);
  HeadsetRun r;
  r.desktop = engine::runDesktop(scene, sphereVolume(), d, {&xr});
  r.status = xr.status();
  return r;
}

json noHands() { return {{"present", false}}; }

std::size_t countContaining(const std::vector<std::string>& lines, const std::string& needle) {
  return std::size_t(std::count_if(lines.begin(), lines.end(),
                                   [&](const std::string& l) { return l.find(needle) != std::string::npos; }));
}

class XrApp : public test::XrRuntimeTest {};

TEST_F(XrApp, TheCommandLineSubmitsItsFramesWithNoValidationErrors) {
  useScript({{"keyframes", {{{"frame", 0}, {"head", pose({0, 1.6f, 0})}}}}});
  const int frames = 12;
  const std::string out = (dir_ / "out.txt").string();
  const std::string shot = (dir_ / "mirror.png").string();
  const std::string command = std::string(VVRT_BINARY_DIR "/vvrt --xr --frames ") + std::to_string(frames) +
                              " --window 200x120 --volume builtin:sphere --dims 32,32,32 --screenshot " + shot + " > " +
                              out + " 2>&1";
  const int code = std::system(command.c_str());
  const std::string text = test::readText(out);
  ASSERT_EQ(code, 0) << text;
  EXPECT_NE(text.find("headset mode: VVRT test runtime"), std::string::npos) << text;
  EXPECT_TRUE(std::filesystem::exists(shot)) << "no --screenshot of the mirror";
  const std::vector<std::string> errors = validationErrors();
  EXPECT_TRUE(errors.empty()) << errors.size() << " validation errors, the first: " << errors.front();
  EXPECT_EQ(text.find("OpenXR error"), std::string::npos) << text;
  // One frame waited per window frame; each the runtime wanted rendered has one projection layer
  // with both eyes.
  const std::vector<json> log = test::readFrames(dir_ / "dump");
  ASSERT_EQ(int(log.size()), frames) << text;
  int submitted = 0;
  for (const json& f : log) {
    if (!f.value("should_render", false)) continue;
    ASSERT_EQ(f["layers"].size(), 1u) << f.dump();
    EXPECT_EQ(f["layers"][0]["type"], "projection");
    EXPECT_EQ(f["layers"][0]["views"].size(), 2u);
    ++submitted;
  }
  EXPECT_GE(submitted, frames - 2) << "frames rendered of " << frames;
  std::cout << submitted << " of " << frames << " frames submitted; " << text;
}

TEST_F(XrApp, EachEyesSubmittedImageEqualsTheEnginesRenderOfThatEyesPose) {
  // The head walks and turns; no controllers (their models would be in the eyes too).
  const glm::quat turn = glm::angleAxis(glm::radians(20.0f), glm::vec3(0, 1, 0)) *
                         glm::angleAxis(glm::radians(-10.0f), glm::vec3(1, 0, 0));
  useScript({{"view", {{"size", {96, 80}}}},
             {"keyframes",
              {{{"frame", 0}, {"head", pose({0, 1.6f, 0})}, {"left", noHands()}, {"right", noHands()}},
               {{"frame", 6}, {"head", pose({0.3f, 1.5f, -0.4f}, turn)}}}}});
  const Scene scene = sphereScene();
  // At full quality throughout: the head moves, which would draw reduced frames (the frame
  // budget's own test is the next one).
  const HeadsetRun run = runHeadset(scene, 8, {}, false);
  ASSERT_TRUE(run.desktop.opened) << run.desktop.error;
  ASSERT_GT(run.status.framesSubmitted, 4u);
  EXPECT_EQ(run.status.debugErrors, 0u);
  EXPECT_TRUE(validationErrors().empty());

  // The reference: the same scene offscreen (OSMesa), as the app stood it in the room (fitted to
  // its height, on its plinth and floor, the teaching grid hidden), the same live-view filter,
  // the pose and field of view the runtime logged, placed in the world as the app placed its space.
  std::string error;
  auto context = gl::createContext(gl::ContextKind::OSMesa, {96, 80}, "reference", error);
  ASSERT_TRUE(context) << error;
  engine::FrameRenderer renderer;
  renderer.volume().setFilter(engine::VolumeFilter::Hardware);
  Scene placed = scene;
  placed.model = run.status.model;
  placed.virtualScreen = run.status.virtualScreen;
  engine::LiveScene live(placed, sphereVolume());
  live.animation.setSettings({false});
  live.sceneOptions.showGrid = false;
  const RoomLayout room;
  const RoomMeshes meshes = addRoomMeshes(live, defaultMeshDir());
  appendRoom(run.status.worldFromSpace, floorHeight(room, run.status.info.stage), placed.model, glm::vec3(1.0f), room,
             meshes, live.extraMeshes);
  ASSERT_EQ(live.extraMeshes.size(), 2u) << "the floor and the plinth";
  EXPECT_NEAR(run.status.model.scale, 0.4f, 1e-5f) << "the 1 m sphere box stands 0.4 m tall";
  gl::Framebuffer target({96, 80});
  ASSERT_TRUE(target.ready()) << target.error();
  int compared = 0, worst = 0;
  for (const json& f : test::readFrames(dir_ / "dump")) {
    if (f["layers"].empty()) continue;
    for (const json& v : f["layers"][0]["views"]) {
      const XrPosef p = dumpedPose(v);
      const XrFovf fov = dumpedFov(v);
      live.prepare(renderer);
      live.draw(renderer, {eyeView(p, fov, {96, 80}, run.status.worldFromSpace)}, {target.id(), {96, 80}},
                live.frameInput(true));
      const std::vector<std::uint8_t> expected = target.readPixelsRgb8();
      int w = 0, h = 0;
      const std::vector<std::uint8_t> got = readPngRgb8((dir_ / "dump" / v["image"].get<std::string>()).string(), w, h);
      ASSERT_EQ(w, 96);
      ASSERT_EQ(h, 80);
      int maxDiff = 0;
      for (std::size_t i = 0; i < got.size(); ++i)
        maxDiff = std::max(maxDiff, std::abs(int(got[i]) - int(expected[i])));
      EXPECT_LE(maxDiff, 1) << v["image"] << ": the submitted image differs from the engine's render by " << maxDiff
                            << "/255";
      worst = std::max(worst, maxDiff);
      ++compared;
    }
  }
  EXPECT_GE(compared, 8);
  std::cout << compared << " eye images compared, largest difference " << worst << "/255\n";
}

TEST_F(XrApp, TheControllerModelIsDrawnInBothEyesWhereItsPoseProjects) {
  // The right hand held still 0.25 m in front of the eyes, its aim straight ahead: the model's
  // tracking ring (controller.glb: radius 4 cm about the aim ray, orange) faces the user; the
  // left hand to the left and lower, tilted 20 degrees, so a model that did not follow its pose
  // would be missed there. (The grip, dark, may hide a point or two of the ring's bottom.)
  const glm::vec3 right(0.0f, 1.6f, -0.25f), left(-0.15f, 1.5f, -0.3f);
  const glm::quat turned = glm::angleAxis(glm::radians(20.0f), glm::vec3(1, 0, 0));
  useScript({{"view", {{"size", {160, 128}}}},
             {"keyframes",
              {{{"frame", 0},
                {"head", pose({0, 1.6f, 0})},
                {"left", {{"grip", pose(left, turned)}, {"aim", pose(left, turned)}}},
                {"right", {{"grip", pose(right)}, {"aim", pose(right)}}}}}}});
  const HeadsetRun run = runHeadset(sphereScene(), 6, {}, false);
  ASSERT_TRUE(run.status.everRan) << (run.status.messages.empty() ? "" : run.status.messages.back());
  for (const std::string& m : run.status.messages) EXPECT_EQ(m.find("models are not drawn"), std::string::npos) << m;
  // The ring's centre line, in the stage, for each hand.
  auto ringPoints = [](glm::vec3 at, glm::quat q) {
    std::vector<glm::vec3> out;
    for (int i = 0; i < 16; ++i) {
      const float u = glm::two_pi<float>() * float(i) / 16.0f;
      out.push_back(at + q * glm::vec3(0.04f * std::cos(u), 0.04f * std::sin(u), 0.0f));
    }
    return out;
  };
  const std::vector<glm::vec3> rings[2] = {ringPoints(left, turned), ringPoints(right, glm::quat(1, 0, 0, 0))};
  int images = 0, layered = 0;
  for (const json& f : test::readFrames(dir_ / "dump")) {
    if (f["layers"].empty()) continue;
    // The first frame submitted is drawn before the session is focused, when no hand is read
    // (xrSyncActions: XR_SESSION_NOT_FOCUSED); from the next the hands are there.
    if (++layered == 1) continue;
    for (const json& v : f["layers"][0]["views"]) {
      const XrPosef p = dumpedPose(v);
      const XrFovf fov = dumpedFov(v);
      // Stage poses in the eye's own space (the world's placement cancels out).
      const engine::View eye = eyeView(p, fov, {160, 128}, glm::mat4(1.0f));
      int w = 0, h = 0;
      const std::vector<std::uint8_t> rgb = readPngRgb8((dir_ / "dump" / v["image"].get<std::string>()).string(), w, h);
      ASSERT_EQ(w, 160);
      for (int hand = 0; hand < 2; ++hand) {
        int orange = 0;
        for (const glm::vec3& q : rings[hand]) {
          const glm::vec4 clip = eye.projection * eye.view * glm::vec4(q, 1.0f);
          const glm::vec2 ndc = glm::vec2(clip) / clip.w;
          const int x = int(std::floor((ndc.x * 0.5f + 0.5f) * float(w)));
          const int y = int(std::floor((0.5f - ndc.y * 0.5f) * float(h)));  // the PNG's top row first
          ASSERT_TRUE(x >= 0 && x < w && y >= 0 && y < h) << "the ring projects outside the eye";
          const std::uint8_t* c = &rgb[(std::size_t(y) * std::size_t(w) + std::size_t(x)) * 3];
          // The ring's base colour (0.85, 0.45, 0.12), lit: red well over green over blue.
          if (c[0] > 90 && c[0] > c[1] + 30 && c[1] > c[2] + 20) ++orange;
        }
        EXPECT_GE(orange, 10) << v["image"] << ": of the " << (hand == 0 ? "left" : "right")
                              << " hand's 16 ring points, " << orange << " show the ring's orange";
      }
      ++images;
    }
  }
  EXPECT_GE(images, 4);
  EXPECT_TRUE(validationErrors().empty());
}

TEST_F(XrApp, WhileTheHeadMovesTheFrameBudgetHoldsTheDisplayPeriodWithReducedFrames) {
  // The runtime's display period (no --frame-budget given) is the target, and a head that moves
  // every frame makes the frames moving ones: drawn reduced, since no frame of the window and two
  // eyes takes under 5 ms on a software GL.
  useScript({{"view", {{"size", {96, 80}}}},
             {"frame_period_ms", 5.0},
             {"keyframes",
              {{{"frame", 0}, {"head", pose({0, 1.6f, 0})}, {"left", noHands()}, {"right", noHands()}},
               {{"frame", 40}, {"head", pose({0.4f, 1.5f, -0.4f}, glm::angleAxis(0.6f, glm::vec3(0, 1, 0)))}}}}});
  const HeadsetRun run = runHeadset(sphereScene(), 10);
  ASSERT_TRUE(run.desktop.opened) << run.desktop.error;
  ASSERT_GT(run.status.framesSubmitted, 4u);
  int atPeriod = 0, moving = 0, reduced = 0;
  for (const engine::FrameRecord& f : run.desktop.frames) {
    if (std::abs(f.budgetMs - 5.0) > 1e-6) continue;  // before the session ran: the desktop's 33 ms
    ++atPeriod;
    moving += f.moved ? 1 : 0;
    reduced += f.level.full() ? 0 : 1;
  }
  EXPECT_GE(atPeriod, 4) << "the display period was not the target";
  EXPECT_GE(moving, 4) << "the head moved every frame";
  EXPECT_GE(reduced, 3);
  std::cout << atPeriod << " frames at the display period's budget, " << moving << " moving, " << reduced
            << " drawn reduced\n";
}

TEST_F(XrApp, AScriptedGrabRotatesTheVolumeByTheScriptedAngle) {
  // Right hand (Touch: squeeze/value) away from the virtual camera: squeeze, turn 90° about the
  // vertical, let go; then move the hand away (the volume stays).
  const glm::vec3 hand(0.2f, 1.3f, -0.3f);
  const glm::quat quarter = glm::angleAxis(glm::radians(90.0f), glm::vec3(0, 1, 0));
  auto right = [&](glm::quat q, double squeeze, glm::vec3 at) {
    return json{{"grip", pose(at, q)}, {"aim", pose(at, q)}, {"squeeze", squeeze}};
  };
  useScript({{"interaction_profile", "/interaction_profiles/oculus/touch_controller"},
             {"keyframes",
              {{{"frame", 0},
                {"head", pose({0, 1.6f, 0})},
                {"left", noHands()},
                {"right", right(glm::quat(1, 0, 0, 0), 0.0, hand)}},
               {{"frame", 4}, {"right", right(glm::quat(1, 0, 0, 0), 1.0, hand)}},
               {{"frame", 6}, {"right", right(glm::quat(1, 0, 0, 0), 1.0, hand)}},
               {{"frame", 16}, {"right", right(quarter, 1.0, hand)}},
               {{"frame", 18}, {"right", right(quarter, 0.0, hand)}},
               {{"frame", 22}, {"right", right(quarter, 0.0, hand + glm::vec3(0.3f, 0, 0))}}}}});
  const HeadsetRun run = runHeadset(sphereScene(), 26);
  ASSERT_TRUE(run.status.everRan) << (run.status.messages.empty() ? "" : run.status.messages.back());
  const glm::quat got = modelRotation(run.status.model);
  const float angle = glm::degrees(glm::angle(got));
  const glm::vec3 axis = glm::axis(got);
  EXPECT_NEAR(angle, 90.0f, 0.5f) << "rotation " << run.status.model.rotationDegrees.x << ", "
                                  << run.status.model.rotationDegrees.y << ", " << run.status.model.rotationDegrees.z;
  EXPECT_GT(axis.y, 0.999f) << "about the vertical";
  EXPECT_NEAR(run.status.model.scale, 0.4f, 1e-5f) << "the room's size (0.4 m), not changed by a one-hand grab";
  // The grab was felt: one pulse on the right hand, in the frame the squeeze arrived.
  int pulses = 0;
  for (const json& f : test::readFrames(dir_ / "dump")) {
    for (const json& h : f.value("haptics", json::array())) {
      EXPECT_EQ(h["subaction"], "/user/hand/right") << h.dump();
      EXPECT_NEAR(h["amplitude"].get<double>(), 0.6, 1e-6) << h.dump();
      EXPECT_GT(h["duration"].get<double>(), 0.0) << h.dump();
      ++pulses;
    }
  }
  EXPECT_EQ(pulses, 1) << "one grab, one pulse";
  EXPECT_EQ(run.status.hapticPulses, 1u);
  EXPECT_TRUE(validationErrors().empty());
}

TEST_F(XrApp, AScriptedAimAndSelectOnAVirtualScreenPixelSelectsThatPixel) {
  const Scene scene = sphereScene();
  // Where the app will put the stage (a pure function of the observer camera), and the pixel's
  // centre on the virtual screen: aim at it from beside the head.
  Scene placed = scene;
  const glm::mat4 world = placeInRoom(placed, glm::vec3(1.0f), glm::vec3(0, 1, 0), RoomLayout{}, true, true);
  const glm::mat4 stageFromWorld = glm::inverse(world);
  const glm::ivec2 pixel(2, 1);
  const glm::vec3 centre = glm::vec3(engine::screenPixelTransform(placed.virtualScreen, pixel.x, pixel.y)[3]);
  const glm::vec3 from = glm::vec3(world * glm::vec4(0.15f, 1.4f, -0.1f, 1.0f));
  const glm::vec3 direction = glm::vec3(stageFromWorld * glm::vec4(glm::normalize(centre - from), 0.0f));
  const glm::quat aim = glm::rotation(glm::vec3(0, 0, -1), glm::normalize(direction));
  const glm::vec3 at = glm::vec3(stageFromWorld * glm::vec4(from, 1.0f));
  auto right = [&](bool select) { return json{{"grip", pose(at, aim)}, {"aim", pose(at, aim)}, {"select", select}}; };
  useScript({{"interaction_profile", "/interaction_profiles/khr/simple_controller"},
             {"keyframes",
              {{{"frame", 0}, {"head", pose({0, 1.6f, 0})}, {"left", noHands()}, {"right", right(false)}},
               {{"frame", 6}, {"right", right(true)}},
               {{"frame", 9}, {"right", right(false)}}}}});
  const HeadsetRun run = runHeadset(scene, 12);
  ASSERT_TRUE(run.status.everRan);
  ASSERT_TRUE(run.status.selectedPixel) << "nothing selected";
  EXPECT_EQ(*run.status.selectedPixel, pixel);
  // The select was felt: a short light pulse on the right hand, once.
  int pulses = 0;
  for (const json& f : test::readFrames(dir_ / "dump")) {
    for (const json& h : f.value("haptics", json::array())) {
      EXPECT_EQ(h["subaction"], "/user/hand/right") << h.dump();
      EXPECT_EQ(h["action"], "haptic") << h.dump();
      EXPECT_NEAR(h["amplitude"].get<double>(), 0.35, 1e-6) << h.dump();
      ++pulses;
    }
  }
  EXPECT_EQ(pulses, 1);
  EXPECT_TRUE(validationErrors().empty());
}

TEST_F(XrApp, AZUpVolumeStandsUprightOnAPlinthAndRecentreBringsItInFrontOfTheTurnedHead) {
  // A Z-up scene (as the bundled MRI's data makes it). The user stands at the stage's origin,
  // then walks to (1, 1.6, 0.5) turning to look along −X, and presses A (Touch: recentre).
  Scene scene = sphereScene();
  scene.up = glm::vec3(0, 0, 1);
  scene.camera = {glm::vec3(1.6f, 1.9f, 1.1f), glm::vec3(0.0f), glm::vec3(0, 0, 1), 30.0f};
  scene.virtualScreen.camera = {glm::vec3(0.4f, 2.0f, 0.3f), glm::vec3(0.0f), glm::vec3(0, 0, 1), 45.0f};
  const glm::quat left = glm::angleAxis(glm::radians(90.0f), glm::vec3(0, 1, 0));
  const glm::vec3 walked(1.0f, 1.6f, 0.5f);
  auto right = [&](bool a, glm::vec3 head) {
    const glm::vec3 at = head + glm::vec3(0.2f, -0.4f, -0.2f);
    return json{{"grip", pose(at)}, {"aim", pose(at)}, {"a", a}};
  };
  useScript({{"interaction_profile", "/interaction_profiles/oculus/touch_controller"},
             {"view", {{"size", {128, 128}}}},
             {"keyframes",
              {{{"frame", 0}, {"head", pose({0, 1.6f, 0})}, {"left", noHands()}, {"right", right(false, {0, 1.6f, 0})}},
               {{"frame", 5}, {"head", pose({0, 1.6f, 0})}, {"right", right(false, {0, 1.6f, 0})}},
               {{"frame", 10}, {"head", pose(walked, left)}, {"right", right(false, walked)}},
               {{"frame", 14}, {"right", right(true, walked)}},
               {{"frame", 16}, {"right", right(false, walked)}}}}});
  Scene placed = scene;
  const glm::mat4 before = placeInRoom(placed, glm::vec3(1.0f), glm::vec3(0, 0, 1), RoomLayout{}, true, true);
  const HeadsetRun run = runHeadset(scene, 20);
  ASSERT_TRUE(run.status.everRan) << (run.status.messages.empty() ? "" : run.status.messages.back());
  EXPECT_EQ(run.status.recentres, 1u);
  const glm::mat4& world = run.status.worldFromSpace;
  // Upright: the stage's vertical is the scene's +Z, before and after.
  EXPECT_LT(glm::distance(glm::mat3(before) * glm::vec3(0, 1, 0), glm::vec3(0, 0, 1)), 1e-5f);
  EXPECT_LT(glm::distance(glm::mat3(world) * glm::vec3(0, 1, 0), glm::vec3(0, 0, 1)), 1e-5f);
  EXPECT_NEAR(run.status.model.scale, 0.4f, 1e-5f);
  // Recentred: 0.6 m ahead of where the head now looks, at the plinth's 1.1 m.
  const glm::vec3 centre = glm::vec3(glm::inverse(world) * glm::vec4(run.status.model.translation, 1.0f));
  EXPECT_LT(glm::distance(centre, glm::vec3(0.4f, 1.1f, 0.5f)), 1e-3f)
      << "(" << centre.x << ", " << centre.y << ", " << centre.z << ")";
  // Seen from the side it was first seen from: the stage's facing maps to the same world direction.
  const glm::vec3 facingBefore = glm::mat3(before) * glm::vec3(0, 0, -1);
  const glm::vec3 facingAfter = glm::mat3(world) * glm::vec3(-1, 0, 0);
  EXPECT_LT(glm::distance(facingBefore, facingAfter), 1e-4f);
  // The last eye image shows it where that eye's view puts its centre (0.5 m below the eyes,
  // ~40° down: the lower middle of the picture), not background.
  const std::vector<json> log = test::readFrames(dir_ / "dump");
  ASSERT_FALSE(log.empty());
  const json& last = log.back();
  ASSERT_FALSE(last["layers"].empty()) << last.dump();
  const json& v = last["layers"][0]["views"][0];
  const XrPosef p = dumpedPose(v);
  const XrFovf fov = dumpedFov(v);
  const engine::View eye = eyeView(p, fov, {128, 128}, world);
  const glm::vec4 clip = eye.projection * eye.view * glm::vec4(run.status.model.translation, 1.0f);
  const glm::vec2 ndc = glm::vec2(clip) / clip.w;
  ASSERT_LT(std::abs(ndc.x), 0.2f) << "the volume is in front, left-right";
  ASSERT_LT(std::abs(ndc.y), 1.0f) << "the volume is in the picture";
  int w = 0, h = 0;
  const std::vector<std::uint8_t> image = readPngRgb8((dir_ / "dump" / v["image"].get<std::string>()).string(), w, h);
  ASSERT_EQ(w, 128);
  const int px = int((ndc.x * 0.5f + 0.5f) * float(w)), py = int((0.5f - ndc.y * 0.5f) * float(h));  // top row first
  const std::size_t at = (std::size_t(py) * std::size_t(w) + std::size_t(px)) * 3;
  const glm::vec3 bg = scene.render.background * 255.0f;
  const float d =
      std::abs(float(image[at]) - bg.x) + std::abs(float(image[at + 1]) - bg.y) + std::abs(float(image[at + 2]) - bg.z);
  EXPECT_GT(d, 30.0f) << "pixel (" << px << ", " << py << ") of " << v["image"] << " is background";
  EXPECT_TRUE(validationErrors().empty());
}

TEST_F(XrApp, SeatedInLocalSpaceTheVolumeIsPlacedInFrontOfTheHeadWhereverItsOriginIs) {
  // No stage: LOCAL, whose origin the test runtime puts on the floor (the head 1.6 m above it),
  // as some runtimes do: the volume is still 0.6 m ahead of and 0.15 m below the head.
  useScript(
      {{"stage", false},
       {"view", {{"size", {64, 64}}}},
       {"keyframes", {{{"frame", 0}, {"head", pose({0.1f, 1.6f, 0.2f})}, {"left", noHands()}, {"right", noHands()}}}}});
  const HeadsetRun run = runHeadset(sphereScene(), 6);
  ASSERT_TRUE(run.status.everRan);
  EXPECT_FALSE(run.status.info.stage);
  EXPECT_EQ(run.status.recentres, 0u) << "placed by itself, not asked";
  const glm::vec3 centre =
      glm::vec3(glm::inverse(run.status.worldFromSpace) * glm::vec4(run.status.model.translation, 1));
  EXPECT_LT(glm::distance(centre, glm::vec3(0.1f, 1.45f, -0.4f)), 1e-3f)
      << "(" << centre.x << ", " << centre.y << ", " << centre.z << ")";
  // The plinth stands on a floor 1.2 m below the head (0.4 m above LOCAL's origin here).
  EXPECT_NEAR(run.status.floorHeight, 0.4f, 1e-3f);
  EXPECT_TRUE(validationErrors().empty());
}

TEST_F(XrApp, ABuiltinWithTheBundledScenesCamerasHasTheVirtualCameraBesideItAtItsHeightOnThePlinth) {
  // What `vvrt --xr --volume builtin:sphere` runs: the bundled scene's cameras, made for the Z-up
  // MRI, with a Y-up volume, which left the virtual camera 0.8 m over it looking down. In the room
  // it stands beside the volume at about its height (within the 0.4 m box's height), upright,
  // on the user's side; the plinth's top meets the box's bottom.
  Scene scene = sphereScene();
  scene.camera = {glm::vec3(1.6f, 1.9f, 1.1f), glm::vec3(0.0f), glm::vec3(0, 0, 1), 26.0f};
  scene.virtualScreen.camera = {glm::vec3(0.4f, 2.0f, 0.3f), glm::vec3(0.0f), glm::vec3(0, 0, 1), 45.0f};
  useScript({{"view", {{"size", {64, 64}}}},
             {"keyframes", {{{"frame", 0}, {"head", pose({0, 1.6f, 0})}, {"left", noHands()}, {"right", noHands()}}}}});
  const HeadsetRun run = runHeadset(scene, 6);
  ASSERT_TRUE(run.status.everRan) << (run.status.messages.empty() ? "" : run.status.messages.back());
  const glm::mat4 stage = glm::inverse(run.status.worldFromSpace);
  const auto inStage = [&](glm::vec3 p) { return glm::vec3(stage * glm::vec4(p, 1.0f)); };
  const glm::vec3 centre = inStage(run.status.model.translation);
  EXPECT_LT(glm::distance(centre, glm::vec3(0.0f, 1.1f, -0.6f)), 1e-3f);
  const VirtualScreen& vs = run.status.virtualScreen;
  const glm::vec3 eye = inStage(vs.camera.eye);
  const glm::vec3 screen =
      inStage(vs.camera.eye + vs.screenDistance * glm::normalize(vs.camera.target - vs.camera.eye));
  EXPECT_NEAR(eye.y, centre.y, 0.2f) << "the camera at " << eye.y << " m, the centre at " << centre.y << " m";
  EXPECT_NEAR(screen.y, centre.y, 0.2f) << "its screen at " << screen.y << " m";
  EXPECT_NEAR(eye.y - centre.y, 0.12f, 1e-3f) << "as high above the centre as the MRI's (0.3 of 2.04), scaled";
  const float level = glm::length(glm::vec2(eye.x - centre.x, eye.z - centre.z));
  EXPECT_GT(level, 0.35f) << "beside the box, not over it";
  EXPECT_LT(level, 1.2f);
  EXPECT_GT(eye.z, centre.z) << "on the user's side";
  EXPECT_LT(glm::distance(glm::mat3(stage) * vs.camera.up, glm::vec3(0, 1, 0)), 1e-4f) << "upright";
  // The plinth's top 3 mm under the box's bottom (centre − 0.2 m): no plinth inside the box.
  std::vector<engine::PropInstance> room;
  const RoomMeshes numbers{0, 1, 2};
  appendRoom(run.status.worldFromSpace, run.status.floorHeight, run.status.model, glm::vec3(1.0f), RoomLayout{},
             numbers, room);
  ASSERT_EQ(room.size(), 2u);
  const float top = glm::vec3(stage * room[1].model * glm::vec4(0.0f, numbers.plinthMax.y, 0.0f, 1.0f)).y;
  EXPECT_NEAR(top, centre.y - 0.2f - 0.003f, 1e-4f);
  EXPECT_TRUE(validationErrors().empty());
}

TEST_F(XrApp, ScriptedScissorsCutWithTheClipPlaneAtTheHandAndDragAClipBoxCorner) {
  // Touch controllers. The right hand clicks its thumbstick once (grab → clip plane), squeezes and
  // pushes the blade into the volume, and lets go; the left clicks twice (→ clip box), squeezes at
  // the volume box's corner nearest the user and drags it in. Where the app puts the stage is a
  // pure function of the scene (placeInRoom), so the corner's stage position is known.
  Scene placed = sphereScene();
  const glm::mat4 world = placeInRoom(placed, glm::vec3(1.0f), glm::vec3(0, 1, 0), RoomLayout{}, true, true);
  const glm::mat4 stageFromWorld = glm::inverse(world);
  const ClipBox volumeBox = boxOnVolume(placed.model, glm::vec3(1.0f));
  int corner = 0;
  glm::vec3 cornerStage(0.0f, 0.0f, -10.0f);
  for (int k = 0; k < 8; ++k) {
    const glm::vec3 c(stageFromWorld * glm::vec4(boxCorner(volumeBox, k), 1.0f));
    if (c.y > 1.2f && c.z > cornerStage.z) {
      corner = k;
      cornerStage = c;
    }
  }
  const glm::vec3 drag(-0.05f, -0.08f, -0.1f);  // in the stage
  const glm::quat ahead = glm::rotation(glm::vec3(0, 0, -1), glm::normalize(glm::vec3(0.0f, -0.3f, -1.0f)));
  const glm::vec3 bladeStart(0.15f, 1.3f, -0.3f), bladeEnd(0.05f, 1.15f, -0.55f);
  auto right = [&](glm::vec3 at, double squeeze, bool click) {
    return json{{"grip", pose(at, ahead)}, {"aim", pose(at, ahead)}, {"squeeze", squeeze}, {"thumbstick_click", click}};
  };
  auto left = [&](glm::vec3 at, double squeeze, bool click) {
    return json{{"grip", pose(at)}, {"aim", pose(at)}, {"squeeze", squeeze}, {"thumbstick_click", click}};
  };
  const glm::vec3 rest(-0.3f, 1.2f, -0.1f), atCorner = cornerStage + glm::vec3(0.01f, 0.0f, 0.0f);
  useScript({{"interaction_profile", "/interaction_profiles/oculus/touch_controller"},
             {"view", {{"size", {96, 96}}}},
             {"keyframes",
              {{{"frame", 0},
                {"head", pose({0, 1.6f, 0})},
                {"left", left(rest, 0, false)},
                {"right", right(bladeStart, 0, false)}},
               {{"frame", 3}, {"left", left(rest, 0, true)}, {"right", right(bladeStart, 0, true)}},
               {{"frame", 4}, {"left", left(rest, 0, false)}, {"right", right(bladeStart, 0, false)}},
               {{"frame", 5}, {"left", left(rest, 0, true)}},
               {{"frame", 6}, {"left", left(atCorner, 0, false)}},
               {{"frame", 8}, {"left", left(atCorner, 1, false)}, {"right", right(bladeStart, 1, false)}},
               {{"frame", 14}, {"left", left(atCorner + drag, 1, false)}, {"right", right(bladeEnd, 1, false)}},
               {{"frame", 16}, {"left", left(atCorner + drag, 0, false)}, {"right", right(bladeEnd, 0, false)}},
               {{"frame", 19}, {"left", left(rest, 0, false)}, {"right", right(bladeStart, 0, false)}}}}});
  const HeadsetRun run = runHeadset(sphereScene(), 22);
  ASSERT_TRUE(run.status.everRan) << (run.status.messages.empty() ? "" : run.status.messages.back());
  EXPECT_EQ(run.status.tools[kRightHand], HandTool::Plane);
  EXPECT_EQ(run.status.tools[kLeftHand], HandTool::Box);
  // The plane is the blade where the hand let go: through it, facing back along its aim.
  ASSERT_EQ(run.status.clipPlanes.size(), 1u);
  const ClipPlane& plane = run.status.clipPlanes[0];
  const glm::vec3 bladeWorld(run.status.worldFromSpace * glm::vec4(bladeEnd, 1.0f));
  const glm::vec3 normalWorld = glm::mat3(run.status.worldFromSpace) * (ahead * glm::vec3(0, 0, 1));
  EXPECT_LT(glm::distance(plane.normal, normalWorld), 1e-4f);
  EXPECT_NEAR(plane.offset, glm::dot(normalWorld, bladeWorld), 1e-4f);
  // The box: on the volume's box, the grabbed corner dragged with the hand, the opposite one kept.
  ASSERT_TRUE(run.status.clipBox);
  const glm::vec3 dragWorld = glm::mat3(run.status.worldFromSpace) * drag;
  EXPECT_LT(glm::distance(boxCorner(*run.status.clipBox, corner), boxCorner(volumeBox, corner) + dragWorld), 1e-4f);
  EXPECT_LT(glm::distance(boxCorner(*run.status.clipBox, 7 - corner), boxCorner(volumeBox, 7 - corner)), 1e-4f);
  EXPECT_NEAR(run.status.model.scale, 0.4f, 1e-5f) << "neither tool moved the volume";
  // Felt: each tool change faintly, each grab firmly.
  std::array<int, 2> toolPulses{0, 0}, grabPulses{0, 0};
  for (const json& f : test::readFrames(dir_ / "dump")) {
    for (const json& h : f.value("haptics", json::array())) {
      const std::size_t hand = h["subaction"] == "/user/hand/left" ? 0 : 1;
      const double a = h["amplitude"].get<double>();
      toolPulses[hand] += std::abs(a - 0.2) < 1e-6 ? 1 : 0;
      grabPulses[hand] += std::abs(a - 0.6) < 1e-6 ? 1 : 0;
    }
  }
  EXPECT_EQ(toolPulses, (std::array<int, 2>{2, 1}));
  EXPECT_EQ(grabPulses, (std::array<int, 2>{1, 1}));
  EXPECT_TRUE(validationErrors().empty());
}

// Loads another dataset at one frame, as the panels' loader does (a scene file brings its model).
class LoadAtFrame final : public engine::DesktopExtension {
 public:
  LoadAtFrame(int frame, std::shared_ptr<const Volume> volume, VolumeSource source)
      : frame_(frame), volume_(std::move(volume)), source_(std::move(source)) {}
  void beginFrame(engine::DesktopContext& ctx) override {
    if (ctx.frame != frame_) return;
    ctx.scene.session.setVolume(volume_, source_);
    ctx.scene.session.setModel(ModelTransform{});
  }

 private:
  int frame_;
  std::shared_ptr<const Volume> volume_;
  VolumeSource source_;
};

TEST_F(XrApp, ADatasetLoadedInTheHeadsetStands04MTallOnThePlinthAgain) {
  useScript({{"view", {{"size", {64, 64}}}},
             {"keyframes", {{{"frame", 0}, {"head", pose({0, 1.6f, 0})}, {"left", noHands()}, {"right", noHands()}}}}});
  // A flatter box (1 × 0.5 × 1) at the scene file's size: 0.5 m tall before the refit.
  VolumeSource source;
  source.source = "builtin:shells";
  source.builtinDims = glm::ivec3(32, 16, 32);
  auto flat = std::make_shared<const Volume>(makeBuiltinVolume("shells", source.builtinDims));
  LoadAtFrame load(6, flat, source);
  XrExtension xr;
  engine::DesktopOptions d;
  d.frames = 12;
  d.windowSize = glm::ivec2(160, 120);
  d.animate = false;
  const engine::DesktopResult desktop = engine::runDesktop(sphereScene(), sphereVolume(), d, {&load, &xr});
  ASSERT_TRUE(desktop.opened) << desktop.error;
  const XrStatus& status = xr.status();
  ASSERT_TRUE(status.everRan);
  EXPECT_EQ(status.refits, 1u);
  const glm::vec3 extent = flat->worldExtent(), up(0, 1, 0);
  EXPECT_NEAR(standingHeight(status.model, extent, up), 0.4f, 1e-5f);
  EXPECT_NEAR(status.model.scale, 0.8f, 1e-5f);
  // Where the first one stood: 1.1 m up, 0.6 m in front of the user; the plinth under it again.
  const glm::mat4 stage = glm::inverse(status.worldFromSpace);
  const glm::vec3 centre(stage * glm::vec4(status.model.translation, 1.0f));
  EXPECT_LT(glm::distance(centre, glm::vec3(0.0f, 1.1f, -0.6f)), 1e-3f)
      << "(" << centre.x << ", " << centre.y << ", " << centre.z << ")";
  std::vector<engine::PropInstance> room;
  const RoomMeshes numbers{0, 1, 2};
  appendRoom(status.worldFromSpace, status.floorHeight, status.model, extent, RoomLayout{}, numbers, room);
  ASSERT_EQ(room.size(), 2u);
  const glm::mat4 plinth = stage * room[1].model;
  EXPECT_NEAR(glm::vec3(plinth * glm::vec4(0.0f, numbers.plinthMax.y, 0.0f, 1.0f)).y, 0.9f, 0.005f)
      << "its top just under the new box";
  EXPECT_TRUE(validationErrors().empty());
}

TEST_F(XrApp, TheHeadsetKeysActOnATapShorterThanAFrame) {
  // M (mirror) and C (recentre) go down and up while one frame runs (support/key_tap.h): read
  // from the frame's key events, as the window's own keys, they act; polled, they were lost.
  if (!std::filesystem::exists("/usr/bin/xdotool")) GTEST_SKIP() << "xdotool is not installed";
  useScript({{"keyframes", {{{"frame", 0}, {"head", pose({0, 1.6f, 0})}}}}});
  XrExtension xr;
  // Without a window manager the keyboard follows the pointer: into the window first.
  test::TapDuringAFrame tap("/usr/bin/xdotool mousemove 40 40 sleep 0.05 key m c", 4);
  engine::DesktopOptions d;
  d.frames = 8;
  d.windowSize = glm::ivec2(160, 120);
  d.animate = false;
  const engine::DesktopResult desktop = engine::runDesktop(sphereScene(), sphereVolume(), d, {&tap, &xr});
  ASSERT_TRUE(desktop.opened) << desktop.error;
  ASSERT_EQ(tap.tapExit, 0) << "xdotool failed";
  ASSERT_TRUE(xr.status().everRan);
  EXPECT_EQ(xr.mirror(), MirrorMode::BothEyes) << "the tap of M was lost";
  EXPECT_EQ(xr.status().recentres, 1u) << "the tap of C was lost";
}

TEST_F(XrApp, AScriptedLossFallsBackToTheDesktopSaysSoOnceAndComesBack) {
  useScript({{"keyframes", {{{"frame", 0}, {"head", pose({0, 1.6f, 0})}}}},
             {"events", {{{"frame", 5}, {"state", "loss_pending"}}}}});
  XrOptions options;
  options.retrySeconds = 0.0;  // no automatic retry: the desktop carries on alone
  const HeadsetRun run = runHeadset(sphereScene(), 20, options);
  ASSERT_TRUE(run.desktop.opened);
  EXPECT_EQ(run.desktop.framesRendered, 20) << "the window ran on after the loss";
  EXPECT_TRUE(run.status.lost);
  EXPECT_FALSE(run.status.running);
  EXPECT_GT(run.status.framesSubmitted, 0u);
  EXPECT_EQ(countContaining(run.status.messages, "session was lost"), 1u);
  EXPECT_TRUE(validationErrors().empty());

  // With a retry, the headset comes back by itself after the loss (and, the script being the
  // same for every instance, is lost again five frames into each new session).
  XrOptions retry;
  retry.retrySeconds = 0.01;
  const HeadsetRun again = runHeadset(sphereScene(), 30, retry);
  EXPECT_GE(again.status.sessionsStarted, 2u);
  EXPECT_GT(again.status.framesSubmitted, run.status.framesSubmitted);
  EXPECT_EQ(again.desktop.framesRendered, 30);
}

TEST_F(XrApp, NoHeadsetIsSaidOnceWhileRetryingAndTheHeadsetStartsWhenItAppears) {
  useScript({{"headset_available_after_attempts", 4}, {"keyframes", {{{"frame", 0}, {"head", pose({0, 1.6f, 0})}}}}});
  XrOptions options;
  options.retrySeconds = 0.001;
  const HeadsetRun run = runHeadset(sphereScene(), 16, options);
  ASSERT_TRUE(run.desktop.opened);
  EXPECT_EQ(countContaining(run.status.messages, "no headset"), 1u);
  EXPECT_TRUE(run.status.everRan) << "the headset never started";
}

TEST_F(XrApp, ARuntimeExitRequestEndsTheSessionAndQuitsTheApp) {
  useScript({{"keyframes", {{{"frame", 0}, {"head", pose({0, 1.6f, 0})}}}},
             {"events", {{{"frame", 4}, {"request_exit", true}}}}});
  const HeadsetRun run = runHeadset(sphereScene(), 40);
  EXPECT_TRUE(run.status.exitRequested);
  EXPECT_LT(run.desktop.framesRendered, 40);
  EXPECT_TRUE(validationErrors().empty());
}

TEST_F(XrApp, NoRuntimeRunsTheDesktopWithOneMessage) {
  env_.emplace_back(std::make_unique<test::ScopedEnv>("XR_RUNTIME_JSON", (dir_ / "missing.json").string()));
  const std::string out = (dir_ / "out.txt").string();
  const std::string command = std::string(VVRT_BINARY_DIR) +
                              "/vvrt --xr --frames 3 --window 160x100 --volume builtin:sphere --dims 32,32,32 > " +
                              out + " 2>&1";
  const int code = std::system(command.c_str());
  const std::string text = test::readText(out);
  EXPECT_EQ(code, 0) << text;
  const std::string needle = "no OpenXR runtime (xrEnumerateInstanceExtensionProperties: XR_ERROR_RUNTIME_UNAVAILABLE)";
  const std::size_t first = text.find(needle);
  EXPECT_NE(first, std::string::npos) << text;
  EXPECT_EQ(text.find(needle, first + 1), std::string::npos) << "said more than once:\n" << text;
  EXPECT_NE(text.find("3 frames"), std::string::npos) << "the desktop ran its frames:\n" << text;
}

}  // namespace
}  // namespace vvrt::xr
