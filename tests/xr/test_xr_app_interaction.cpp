// ctest-labels: xr unit
// The headset mode's pure parts, with no runtime, headset or GL: pose and field-of-view
// conversions, where the tracked space lies in the world, and the controller interactions
// (grab rotates the volume by the hand's rotation, two hands scale it, an aim ray picks the
// virtual-screen pixel it points at, the thumbstick changes the step size, menu toggles the panel).
#include <gtest/gtest.h>

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>
#define GLM_ENABLE_EXPERIMENTAL
#include <glm/gtx/quaternion.hpp>

#include "vvrt/engine/scene/teaching_scene.h"
#include "vvrt/engine/session/live_scene.h"
#include "vvrt/raycast/procedural.h"
#include "vvrt/raycast/scene.h"
#include "vvrt/xr/clip_tools.h"
#include "vvrt/xr/controller_models.h"
#include "vvrt/xr/interaction.h"
#include "vvrt/xr/room_placement.h"
#include "vvrt/xr/xr_check.h"
#include "vvrt/xr/xr_input.h"
#include "vvrt/xr/xr_math.h"

namespace vvrt::xr {
namespace {

engine::LiveScene smallScene() {
  Scene scene;
  scene.volume.source = "builtin:sphere";
  scene.volume.builtinDims = glm::ivec3(16);
  scene.transferFunction = TransferFunction::preset("sphere");
  return engine::LiveScene(scene, std::make_shared<const Volume>(makeBuiltinVolume("sphere", glm::ivec3(16))));
}

ControllerState handAt(glm::vec3 position, glm::quat orientation = glm::quat(1, 0, 0, 0)) {
  ControllerState s;
  s.tracked = true;
  s.grip = {position, orientation};
  s.aim = {position, orientation};
  return s;
}

// The angle between two rotations, degrees.
float angleBetween(const glm::quat& a, const glm::quat& b) {
  return glm::degrees(2.0f * std::acos(std::min(1.0f, std::abs(glm::dot(glm::normalize(a), glm::normalize(b))))));
}

// A rotation that takes −Z (OpenXR's forward) to `direction`.
glm::quat lookingAlong(glm::vec3 direction) { return glm::rotation(glm::vec3(0, 0, -1), glm::normalize(direction)); }

TEST(XrMath, PoseMatrixIsTheRigidTransformAndEyeViewItsInverse) {
  XrPosef pose{};
  const glm::quat q = glm::angleAxis(glm::radians(30.0f), glm::normalize(glm::vec3(1, 2, 3)));
  pose.orientation = {q.x, q.y, q.z, q.w};
  pose.position = {0.1f, 1.6f, -0.3f};
  const XrFovf fov{-0.8f, 0.7f, 0.75f, -0.85f};
  const glm::mat4 world = glm::translate(glm::mat4(1.0f), glm::vec3(2, -1, 3));
  const engine::View v = eyeView(pose, fov, {200, 100}, world);
  EXPECT_NEAR(glm::distance(v.eyePosition(), glm::vec3(2.1f, 0.6f, 2.7f)), 0.0f, 1e-5f);
  // The eye looks along its −Z: a point straight ahead projects to the centre of a symmetric fov.
  const glm::vec3 ahead = glm::vec3(world * toMatrix(pose) * glm::vec4(0, 0, -2, 1));
  const glm::vec4 eyeSpace = v.view * glm::vec4(ahead, 1.0f);
  EXPECT_NEAR(eyeSpace.x, 0.0f, 1e-5f);
  EXPECT_NEAR(eyeSpace.z, -2.0f, 1e-5f);
  // The projection's edges: a point on the left edge of the fov lands at NDC x = −1.
  const glm::vec4 leftEdge = v.projection * glm::vec4(std::tan(fov.angleLeft), 0.0f, -1.0f, 1.0f);
  EXPECT_NEAR(leftEdge.x / leftEdge.w, -1.0f, 1e-5f);
  const glm::vec4 top = v.projection * glm::vec4(0.0f, std::tan(fov.angleUp), -1.0f, 1.0f);
  EXPECT_NEAR(top.y / top.w, 1.0f, 1e-5f);
  EXPECT_EQ(v.viewport, glm::ivec4(0, 0, 200, 100));
}

void expectNear(glm::vec3 got, glm::vec3 want, float tolerance = 1e-5f) {
  EXPECT_NEAR(glm::distance(got, want), 0.0f, tolerance)
      << "got (" << got.x << ", " << got.y << ", " << got.z << "), want (" << want.x << ", " << want.y << ", " << want.z
      << ")";
}
glm::vec3 apply(const glm::mat4& m, glm::vec3 p) { return glm::vec3(m * glm::vec4(p, 1.0f)); }
glm::vec3 centreOf(const Scene& s) { return apply(s.model.matrix(), glm::vec3(0.0f)); }
void expectRigid(const glm::mat4& m) {
  const glm::mat3 r(m);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(glm::length(r[i]), 1.0f, 1e-5f);
    EXPECT_NEAR(glm::dot(r[i], r[(i + 1) % 3]), 0.0f, 1e-5f);
  }
  EXPECT_NEAR(glm::determinant(r), 1.0f, 1e-5f) << "a rotation, not a mirror";
}

TEST(RoomPlacement, TheVolumeStandsUpright04MTallAt11MHigh06MInFrontOfTheStandingUser) {
  // The bundled MRI's case: a Z-up scene (its up from the data's RAS orientation), a box
  // 197 × 233 × 189 mm (extent 0.85 × 1 × 0.81), seen on the desktop from (1.6, 1.9, 1.1).
  Scene scene;
  scene.camera = {glm::vec3(1.6f, 1.9f, 1.1f), glm::vec3(0.0f), glm::vec3(0, 0, 1), 26.0f};
  scene.virtualScreen.camera = {glm::vec3(0.4f, 2.0f, 0.3f), glm::vec3(0.0f), glm::vec3(0, 0, 1), 45.0f};
  const glm::vec3 extent = glm::vec3(197, 233, 189) / 233.0f, up(0, 0, 1);
  const Scene before = scene;
  const RoomLayout room;
  const glm::mat4 world = placeInRoom(scene, extent, up, room, true, true);
  expectRigid(world);
  // Up in the room is the scene's up; the floor is level.
  expectNear(glm::mat3(world) * glm::vec3(0, 1, 0), up);
  EXPECT_NEAR(standingHeight(scene.model, extent, up), 0.4f, 1e-5f);
  // The centre 1.1 m above the stage floor, 0.6 m ahead of the user at the origin.
  const glm::mat4 stage = glm::inverse(world);
  expectNear(apply(stage, centreOf(scene)), glm::vec3(0.0f, 1.1f, -0.6f));
  // Looked at from the desktop observer's side (the level part of its view direction).
  const glm::vec3 forward = glm::mat3(world) * glm::vec3(0, 0, -1);
  expectNear(forward, glm::normalize(glm::vec3(-1.6f, -1.9f, 0.0f)));
  // The virtual camera came along: beside the volume, at the same place relative to it, scaled.
  const float k = scene.model.scale / before.model.scale;
  expectNear(scene.virtualScreen.camera.eye - centreOf(scene),
             k * (before.virtualScreen.camera.eye - centreOf(before)));
  EXPECT_NEAR(scene.virtualScreen.screenDistance, k * before.virtualScreen.screenDistance, 1e-6f);
  const glm::vec3 camera = apply(stage, scene.virtualScreen.camera.eye);
  EXPECT_NEAR(camera.y, 1.1f, 0.15f) << "at about the volume's height";
  EXPECT_LT(glm::distance(camera, glm::vec3(0.0f, 1.1f, -0.6f)), 1.1f) << "within a step, beside it";
}

TEST(RoomPlacement, SeatedTheVolumeIs06MAheadOfAndALittleBelowTheHead) {
  Scene scene;
  const glm::mat4 world = placeInRoom(scene, glm::vec3(1.0f), glm::vec3(0, 1, 0), RoomLayout{}, false, true);
  expectRigid(world);
  expectNear(apply(glm::inverse(world), centreOf(scene)), glm::vec3(0.0f, -0.15f, -0.6f));
  EXPECT_NEAR(floorHeight(RoomLayout{}, false), -1.2f, 1e-6f);
  EXPECT_NEAR(floorHeight(RoomLayout{}, true), 0.0f, 1e-6f);
  // Without fitting the scene keeps its size.
  Scene kept;
  (void)placeInRoom(kept, glm::vec3(1.0f), glm::vec3(0, 1, 0), RoomLayout{}, true, false);
  EXPECT_EQ(kept.model.scale, 1.0f);
}

TEST(RoomPlacement, FittingScalesTheWholeTeachingSceneAboutTheVolumesCentre) {
  Scene scene;
  scene.model.translation = glm::vec3(0.3f, -0.2f, 0.1f);
  scene.model.rotationDegrees = glm::vec3(0, 0, 90);  // the box's x now stands along y
  scene.render.clipPlanes = {{glm::vec3(1, 0, 0), 0.35f}};
  scene.render.clipBox = ClipBox{glm::vec3(0.0f, -0.5f, -0.3f), glm::vec3(0.5f, 0.2f, 0.4f), glm::vec3(0.0f)};
  scene.render.pointLight = glm::vec3(2, 2, 2);
  const Scene before = scene;
  const glm::vec3 extent(1.0f, 0.5f, 0.25f), up(0, 1, 0);
  EXPECT_NEAR(standingHeight(scene.model, extent, up), 1.0f, 1e-5f) << "x (1.0) stands up after the turn";
  fitToHeight(scene, extent, up, 0.4f);
  EXPECT_NEAR(standingHeight(scene.model, extent, up), 0.4f, 1e-5f);
  const float k = 0.4f;
  EXPECT_NEAR(scene.model.scale, k, 1e-6f);
  expectNear(centreOf(scene), centreOf(before));
  const glm::vec3 c = centreOf(before);
  const auto scaled = [&](glm::vec3 p) { return c + k * (p - c); };
  expectNear(scene.virtualScreen.camera.eye, scaled(before.virtualScreen.camera.eye));
  expectNear(scene.virtualScreen.camera.target, scaled(before.virtualScreen.camera.target));
  expectNear(*scene.render.pointLight, scaled(*before.render.pointLight));
  expectNear(scene.render.clipBox->min, scaled(before.render.clipBox->min));
  // A point on the old clip plane, scaled, lies on the new one: the cut stays where it was on
  // the volume.
  const glm::vec3 onPlane(0.35f, 0.7f, -0.2f);
  EXPECT_NEAR(glm::dot(scene.render.clipPlanes[0].normal, scaled(onPlane)), scene.render.clipPlanes[0].offset, 1e-5f);
  // Nothing to fit: unchanged.
  Scene same = before;
  fitToHeight(same, extent, up, 0.0f);
  EXPECT_EQ(same.model.scale, before.model.scale);
}

TEST(RoomPlacement, RecentringPutsTheVolumeAheadOfWhereTheHeadIsAndLooks) {
  const RoomLayout room;
  // The user walked to (0.5, 1.7, 0.3) and turned to look along +X, a little down.
  const glm::vec3 head(0.5f, 1.7f, 0.3f), look = glm::normalize(glm::vec3(1.0f, -0.3f, 0.0f));
  const RoomAnchor standing = anchorAhead(room, true, head, look);
  expectNear(standing.centre, glm::vec3(1.1f, 1.1f, 0.3f));
  expectNear(standing.facing, glm::vec3(1, 0, 0));
  const RoomAnchor seated = anchorAhead(room, false, head, look);
  EXPECT_NEAR(seated.centre.y, 1.7f - 0.15f, 1e-6f);
  // The space is placed so that this anchor lands on the volume, seen from the same side as before.
  const glm::vec3 centre(0.2f, 0.1f, -0.3f), up(0, 0, 1), facing = glm::normalize(glm::vec3(-1, -1, 0));
  const glm::mat4 world = worldFromSpace(centre, up, facing, standing);
  expectRigid(world);
  expectNear(apply(world, standing.centre), centre);
  expectNear(glm::mat3(world) * standing.facing, facing);
  expectNear(glm::mat3(world) * glm::vec3(0, 1, 0), up);
}

// Where the fitted, placed virtual camera's eye and the middle of its screen are in the stage.
struct PlacedCamera {
  glm::vec3 centre, eye, screen, up;
};
PlacedCamera placedCamera(Scene& scene, glm::vec3 extent, glm::vec3 up) {
  const glm::mat4 stage = glm::inverse(placeInRoom(scene, extent, up, RoomLayout{}, true, true));
  const Camera& c = scene.virtualScreen.camera;
  const glm::vec3 screen = c.eye + scene.virtualScreen.screenDistance * glm::normalize(c.target - c.eye);
  return {apply(stage, centreOf(scene)), apply(stage, c.eye), apply(stage, screen), glm::mat3(stage) * c.up};
}
// Beside the volume (outside its 0.4 m box, within a step of it), at about its height (within
// the box's height), on the user's side of it (the user at the stage origin, the volume at
// z = −0.6), upright.
void expectBesideAtItsHeight(const PlacedCamera& p, const std::string& what) {
  SCOPED_TRACE(what);
  EXPECT_NEAR(p.eye.y, p.centre.y, 0.2f) << "the eye at about the volume's height";
  EXPECT_NEAR(p.screen.y, p.centre.y, 0.2f) << "the screen at about the volume's height";
  const float level = glm::length(glm::vec2(p.eye.x - p.centre.x, p.eye.z - p.centre.z));
  EXPECT_GT(level, 0.35f) << "beside the box, not over or in it";
  EXPECT_LT(level, 1.2f) << "within a step of it";
  EXPECT_GT(p.eye.z, p.centre.z) << "on the user's side, its screen's face towards the user";
  expectNear(p.up, glm::vec3(0, 1, 0));
}

TEST(RoomPlacement, EveryDefaultVirtualCameraStandsBesideTheVolumeAtItsHeight) {
  // The bundled scene's cameras (made for the Z-up MRI) with a Y-up builtin, as `vvrt --xr
  // --volume builtin:sphere` has them: the virtual camera was 0.8 m over the volume, looking down.
  Scene bundled;
  bundled.camera = {glm::vec3(1.6f, 1.9f, 1.1f), glm::vec3(0.0f), glm::vec3(0, 0, 1), 26.0f};
  bundled.virtualScreen.camera = {glm::vec3(0.4f, 2.0f, 0.3f), glm::vec3(0.0f), glm::vec3(0, 0, 1), 45.0f};
  const PlacedCamera b = placedCamera(bundled, glm::vec3(1.0f), glm::vec3(0, 1, 0));
  expectBesideAtItsHeight(b, "the bundled scene's cameras, a Y-up builtin");
  // As the MRI has it: 0.3 of its 2.04 units above (0.12 m at this size), 2.04 from the centre.
  EXPECT_NEAR(b.eye.y - b.centre.y, 0.4f * 0.3f, 1e-4f);
  EXPECT_NEAR(glm::distance(b.eye, b.centre), 0.4f * glm::length(glm::vec3(0.4f, 2.0f, 0.3f)), 1e-4f);
  // The built-in defaults (Y-up) with Z-up data (a scene file that names no cameras).
  Scene builtIn;
  const PlacedCamera z = placedCamera(builtIn, glm::vec3(1.0f), glm::vec3(0, 0, 1));
  expectBesideAtItsHeight(z, "the built-in default cameras, Z-up data");
  // ... with data whose up is another axis (a sidecar's up along −X).
  Scene sideways;
  expectBesideAtItsHeight(placedCamera(sideways, glm::vec3(1.0f), glm::vec3(-1, 0, 0)),
                          "the built-in default cameras, up −X");
  // And with Y-up data: made for this up, kept as it is (0.25 of 2.2 above, scaled).
  Scene y;
  const Scene before = y;
  const PlacedCamera p = placedCamera(y, glm::vec3(1.0f), glm::vec3(0, 1, 0));
  expectBesideAtItsHeight(p, "the built-in default cameras, Y-up data");
  expectNear(y.virtualScreen.camera.eye, 0.4f * before.virtualScreen.camera.eye);
}

TEST(RoomPlacement, AVirtualCameraMadeForTheScenesUpIsKeptAsAuthoredOneMadeForAnotherIsStoodOnIt) {
  const glm::vec3 pivot(0.1f, 0.2f, -0.3f), up(0, 1, 0);
  // A scene file's camera with the scene's up, high over the volume: kept exactly.
  const Camera high{glm::vec3(0.1f, 2.2f, 0.5f), pivot, up, 40.0f};
  const Camera kept = standingOn(high, pivot, up);
  EXPECT_EQ(kept.eye, high.eye);
  EXPECT_EQ(kept.target, high.target);
  EXPECT_EQ(kept.up, high.up);
  // A top-down camera (its up along −Z): turned about the pivot until its up is the scene's,
  // so it looks level from beside, at its distance.
  const Camera down{pivot + glm::vec3(0, 2, 0), pivot, glm::vec3(0, 0, -1), 40.0f};
  const Camera stood = standingOn(down, pivot, up);
  expectNear(stood.eye, pivot + glm::vec3(0, 0, 2));
  expectNear(stood.target, pivot);
  expectNear(stood.up, up);
  // Upside down: half a turn about its right axis, the eye as far above as it was below.
  const Camera flipped{pivot + glm::vec3(0.0f, 0.3f, 2.0f), pivot, glm::vec3(0, -1, 0), 40.0f};
  const Camera righted = standingOn(flipped, pivot, up);
  expectNear(righted.eye, pivot + glm::vec3(0.0f, -0.3f, -2.0f));
  expectNear(righted.up, up);
  EXPECT_NEAR(glm::distance(righted.eye, pivot), glm::distance(flipped.eye, pivot), 1e-5f);
}

TEST(RoomPlacement, TheFloorIsAtTheSpacesFloorAndThePlinthReachesFromItToTheBox) {
  Scene scene;
  const RoomLayout room;
  const glm::vec3 extent(1.0f);
  const glm::mat4 world = placeInRoom(scene, extent, glm::vec3(0, 1, 0), room, true, true);
  // The props' numbers, and a plinth file other than the bundled one (off centre, 2 m tall), so
  // its placement is seen to scale and move the file's bounds, not assume them.
  RoomMeshes meshes{4, 7, 9};
  meshes.plinthMin = glm::vec3(0.5f, -1.0f, 0.0f);
  meshes.plinthMax = glm::vec3(1.5f, 1.0f, 2.0f);
  std::vector<engine::PropInstance> out;
  appendRoom(world, 0.0f, scene.model, extent, room, meshes, out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].prop, 4);
  EXPECT_EQ(out[1].prop, 7);
  const glm::mat4 stage = glm::inverse(world);
  // The floor file's origin at the stage's floor (y = 0) under the volume, level and unscaled
  // (floor.glb is 6 m across in metres).
  const glm::mat4 floor = stage * out[0].model;
  const glm::vec3 floorCentre = apply(floor, glm::vec3(0.0f));
  EXPECT_NEAR(floorCentre.y, 0.0f, 1e-5f);
  EXPECT_NEAR(floorCentre.z, -0.6f, 1e-5f);
  expectNear(glm::mat3(floor) * glm::vec3(0, 1, 0), glm::vec3(0, 1, 0));
  EXPECT_NEAR(glm::length(glm::mat3(floor) * glm::vec3(1, 0, 0)), 1.0f, 1e-5f);
  // The plinth: the file's bottom on the floor, its top just under the box (centre 1.1 − 0.2 =
  // 0.9 m), its base centred under the volume, its top plinthSide across.
  const glm::mat4 plinth = stage * out[1].model;
  const float bottom = apply(plinth, glm::vec3(1.0f, -1.0f, 1.0f)).y,
              top = apply(plinth, glm::vec3(1.0f, 1.0f, 1.0f)).y;
  EXPECT_NEAR(bottom, 0.0f, 1e-4f);
  EXPECT_NEAR(top, 0.9f, 0.005f);
  EXPECT_LT(top, 0.9f) << "below the box, not into it";
  const glm::vec3 base = apply(plinth, glm::vec3(1.0f, -1.0f, 1.0f));
  EXPECT_NEAR(base.x, 0.0f, 1e-5f);
  EXPECT_NEAR(base.z, -0.6f, 1e-5f);
  EXPECT_NEAR(glm::distance(apply(plinth, glm::vec3(0.5f, 1.0f, 1.0f)), apply(plinth, glm::vec3(1.5f, 1.0f, 1.0f))),
              room.plinthSide, 1e-5f);
  // A box that reaches the floor stands on nothing; the floor is still there.
  Scene big;
  big.model.translation = apply(world, glm::vec3(0.0f, 0.2f, -0.6f));
  std::vector<engine::PropInstance> none;
  appendRoom(world, 0.0f, big.model, extent, room, meshes, none);
  ASSERT_EQ(none.size(), 1u);
  EXPECT_EQ(none[0].prop, 4);
  // Props not loaded: nothing drawn.
  std::vector<engine::PropInstance> bare;
  appendRoom(world, 0.0f, scene.model, extent, room, RoomMeshes{}, bare);
  EXPECT_TRUE(bare.empty());
}

TEST(XrCheck, AFailureNamesTheCallTheResultAndWhere) {
  try {
    VVRT_XR(XR_ERROR_FORM_FACTOR_UNAVAILABLE);
    FAIL() << "no throw";
  } catch (const XrCallError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("XR_ERROR_FORM_FACTOR_UNAVAILABLE"), std::string::npos) << what;
    EXPECT_NE(what.find("test_xr_app_interaction.cpp:"), std::string::npos) << what;
    EXPECT_EQ(e.result(), XR_ERROR_FORM_FACTOR_UNAVAILABLE);
  }
  EXPECT_EQ(VVRT_XR(XR_SESSION_LOSS_PENDING), XR_SESSION_LOSS_PENDING);  // success codes pass through
  EXPECT_EQ(resultName(XR_ERROR_RUNTIME_UNAVAILABLE), "XR_ERROR_RUNTIME_UNAVAILABLE");
  EXPECT_EQ(resultName(XrResult(-987654)), "XrResult(-987654)");
}

TEST(XrBindings, EveryProfileBindsPosesAndSelectForBothHandsAndOnlyItsOwnComponents) {
  for (const ProfileBindings& p : bindingTable()) {
    int poses = 0, selects = 0, haptics = 0, recentres = 0, tools = 0;
    for (const SuggestedBinding& b : p.bindings) {
      const std::string path = b.path;
      const std::string kind = b.action == ActionId::Haptic ? "/output/" : "/input/";
      EXPECT_TRUE(path.rfind("/user/hand/left" + kind, 0) == 0 || path.rfind("/user/hand/right" + kind, 0) == 0)
          << path;
      haptics += b.action == ActionId::Haptic;
      recentres += b.action == ActionId::Recentre;
      tools += b.action == ActionId::Tool;
      poses += b.action == ActionId::GripPose || b.action == ActionId::AimPose;
      selects += b.action == ActionId::Select;
      // Components the spec does not list for the profile (§6.4).
      const std::string profile = p.profile;
      if (profile.find("simple") != std::string::npos) {
        EXPECT_TRUE(path.find("squeeze") == std::string::npos && path.find("thumbstick") == std::string::npos) << path;
      }
      if (profile.find("index") != std::string::npos) {
        EXPECT_EQ(path.find("/menu/"), std::string::npos) << path;
      }
      if (profile.find("touch") != std::string::npos && path.find("/right/") != std::string::npos) {
        EXPECT_EQ(path.find("/menu/"), std::string::npos) << "touch has menu on the left only: " << path;
      }
      if (profile.find("vive") != std::string::npos) {
        EXPECT_EQ(path.find("thumbstick"), std::string::npos) << path;
      }
    }
    EXPECT_EQ(poses, 4) << p.profile;
    EXPECT_EQ(selects, 2) << p.profile;
    EXPECT_EQ(haptics, 2) << p.profile << ": a pulse on select and grab, either hand";
    // Recentre on a button of each hand, but on the simple controller (select and menu only: the
    // key C does it).
    EXPECT_EQ(recentres, std::string(p.profile).find("simple") != std::string::npos ? 0 : 2) << p.profile;
    // The cutting tools on the thumbstick's click (Touch, Index); the simple and Vive controllers
    // have no button left for them.
    const bool thumbstick = std::string(p.profile).find("touch") != std::string::npos ||
                            std::string(p.profile).find("index") != std::string::npos;
    EXPECT_EQ(tools, thumbstick ? 2 : 0) << p.profile;
  }
  EXPECT_EQ(bindingTable().size(), 4u);
}

TEST(Interaction, ModelRotationRoundTripsThroughEulerDegrees) {
  ModelTransform m;
  m.rotationDegrees = glm::vec3(20, -35, 50);
  const glm::quat q = modelRotation(m);
  // The quaternion is the rotation part of ModelTransform::matrix().
  const glm::mat3 fromMatrix = glm::mat3(m.matrix());
  EXPECT_LT(angleBetween(q, glm::quat_cast(fromMatrix)), 1e-3f);
  ModelTransform back;
  back.rotationDegrees = rotationDegreesOf(q);
  EXPECT_LT(angleBetween(modelRotation(back), q), 1e-3f);
}

TEST(Interaction, AOneHandGrabRotatesTheVolumeByTheHandsRotationAboutTheHand) {
  engine::LiveScene scene = smallScene();
  Interaction interaction;
  const glm::vec3 hand(0.3f, 0.2f, 0.5f);  // away from the virtual camera (0, 0.25, 2.2)
  Controllers c{};
  c[kRightHand] = handAt(hand);
  c[kRightHand].squeeze = 1.0f;
  interaction.update(c, 1.0 / 90, scene);
  EXPECT_EQ(interaction.grabbed(kRightHand), Grabbed::Volume);
  // Turn the hand 90° about Y in ten steps.
  const glm::quat turn = glm::angleAxis(glm::radians(90.0f), glm::vec3(0, 1, 0));
  for (int i = 1; i <= 10; ++i) {
    c[kRightHand].grip.orientation = glm::slerp(glm::quat(1, 0, 0, 0), turn, float(i) / 10.0f);
    interaction.update(c, 1.0 / 90, scene);
  }
  const ModelTransform& m = scene.session.scene().model;
  EXPECT_LT(angleBetween(modelRotation(m), turn), 0.01f)
      << "rotation " << m.rotationDegrees.x << ", " << m.rotationDegrees.y << ", " << m.rotationDegrees.z;
  // The volume's centre swung about the hand: origin − hand turned by 90°.
  const glm::vec3 expected = hand + turn * (glm::vec3(0.0f) - hand);
  EXPECT_LT(glm::distance(m.translation, expected), 1e-4f);
  EXPECT_FLOAT_EQ(m.scale, 1.0f);
  // Released: moving the hand no longer moves the volume.
  c[kRightHand].squeeze = 0.0f;
  interaction.update(c, 1.0 / 90, scene);
  c[kRightHand].grip.position += glm::vec3(1, 0, 0);
  interaction.update(c, 1.0 / 90, scene);
  EXPECT_LT(glm::distance(scene.session.scene().model.translation, expected), 1e-4f);
  EXPECT_EQ(interaction.grabbed(kRightHand), Grabbed::Nothing);
}

TEST(Interaction, SqueezeHasHysteresisSoATremblingFingerKeepsItsGrip) {
  engine::LiveScene scene = smallScene();
  Interaction interaction;
  Controllers c{};
  c[kLeftHand] = handAt(glm::vec3(0.5f, 0, 0));
  c[kLeftHand].squeeze = 0.5f;  // between off (0.4) and on (0.6): not yet
  interaction.update(c, 0.01, scene);
  EXPECT_EQ(interaction.grabbed(kLeftHand), Grabbed::Nothing);
  c[kLeftHand].squeeze = 0.65f;
  interaction.update(c, 0.01, scene);
  EXPECT_EQ(interaction.grabbed(kLeftHand), Grabbed::Volume);
  c[kLeftHand].squeeze = 0.45f;  // still above off
  interaction.update(c, 0.01, scene);
  EXPECT_EQ(interaction.grabbed(kLeftHand), Grabbed::Volume);
  c[kLeftHand].tracked = false;  // tracking lost: it lets go
  interaction.update(c, 0.01, scene);
  EXPECT_EQ(interaction.grabbed(kLeftHand), Grabbed::Nothing);
}

TEST(Interaction, TwoHandsScaleTheVolumeByTheChangeOfTheirDistance) {
  engine::LiveScene scene = smallScene();
  Interaction interaction;
  Controllers c{};
  c[kLeftHand] = handAt(glm::vec3(-0.2f, 0, 0.5f));
  c[kRightHand] = handAt(glm::vec3(0.2f, 0, 0.5f));
  c[kLeftHand].squeeze = c[kRightHand].squeeze = 1.0f;
  interaction.update(c, 0.01, scene);
  // Pull apart symmetrically to twice the distance.
  c[kLeftHand].grip.position.x = -0.4f;
  c[kRightHand].grip.position.x = 0.4f;
  interaction.update(c, 0.01, scene);
  const ModelTransform& m = scene.session.scene().model;
  EXPECT_NEAR(m.scale, 2.0f, 1e-5f);
  EXPECT_LT(angleBetween(modelRotation(m), glm::quat(1, 0, 0, 0)), 0.01f);
  // The centre keeps its place relative to the hands' midpoint, scaled: (0,0,0.5) + 2·(0,0,−0.5).
  EXPECT_LT(glm::distance(m.translation, glm::vec3(0, 0, -0.5f)), 1e-4f);
  // One hand lets go: the other carries on from the current state (no jump).
  c[kLeftHand].squeeze = 0.0f;
  interaction.update(c, 0.01, scene);
  EXPECT_NEAR(scene.session.scene().model.scale, 2.0f, 1e-5f);
  EXPECT_LT(glm::distance(scene.session.scene().model.translation, glm::vec3(0, 0, -0.5f)), 1e-4f);
  c[kRightHand].grip.position += glm::vec3(0, 0.1f, 0);
  interaction.update(c, 0.01, scene);
  EXPECT_LT(glm::distance(scene.session.scene().model.translation, glm::vec3(0, 0.1f, -0.5f)), 1e-4f);
}

TEST(Interaction, GrabbingAtTheVirtualCameraMovesTheCameraNotTheVolume) {
  engine::LiveScene scene = smallScene();
  Interaction interaction;
  const Camera before = scene.session.scene().virtualScreen.camera;
  Controllers c{};
  c[kRightHand] = handAt(before.eye + glm::vec3(0.02f, 0, 0));
  c[kRightHand].squeeze = 1.0f;
  interaction.update(c, 0.01, scene);
  ASSERT_EQ(interaction.grabbed(kRightHand), Grabbed::VirtualCamera);
  const std::uint64_t traces = scene.session.traceCount();
  (void)scene.session.records();
  c[kRightHand].grip.position += glm::vec3(0.3f, 0.1f, 0);
  interaction.update(c, 0.01, scene);
  const Camera& after = scene.session.scene().virtualScreen.camera;
  EXPECT_LT(glm::distance(after.eye, before.eye + glm::vec3(0.3f, 0.1f, 0)), 1e-5f);
  EXPECT_LT(glm::distance(after.target, before.target + glm::vec3(0.3f, 0.1f, 0)), 1e-5f);
  EXPECT_EQ(scene.session.scene().model.translation, glm::vec3(0.0f));
  (void)scene.session.records();
  EXPECT_GT(scene.session.traceCount(), traces) << "a moved camera re-traces its rays";
}

TEST(Interaction, AnAimRayPicksTheVirtualScreenPixelItPointsAt) {
  engine::LiveScene scene = smallScene();
  const VirtualScreen& screen = scene.session.scene().virtualScreen;
  Interaction interaction;
  // Every pixel of the 3×3 screen, aimed at from the side and in front of the screen: one
  // query of the teaching geometry's Embree scene (LiveScene::pick).
  for (int py = 0; py < screen.height; ++py) {
    for (int px = 0; px < screen.width; ++px) {
      const glm::vec3 centre = glm::vec3(engine::screenPixelTransform(screen, px, py)[3]);
      const glm::vec3 from = centre + glm::vec3(0.4f, 0.3f, -0.6f);
      const engine::ScenePick hit = scene.pick(from, glm::normalize(centre - from));
      // The quad, or the pixel's own ray just before it (each ray passes through its quad's
      // centre, picked within its pick radius): the same pixel either way.
      ASSERT_TRUE(hit.kind == engine::PickKind::ScreenPixel || hit.kind == engine::PickKind::Ray)
          << px << "," << py << ": " << toString(hit.kind);
      EXPECT_EQ(hit.pixel, glm::ivec2(px, py));
      EXPECT_NEAR(hit.distance, glm::distance(from, centre), 0.05f);
    }
  }
  // Through the interaction: a select press selects, a second press on the same pixel deselects.
  const glm::vec3 centre = glm::vec3(engine::screenPixelTransform(screen, 2, 0)[3]);
  const glm::vec3 from = centre + glm::vec3(-0.5f, 0.2f, -0.3f);
  Controllers c{};
  c[kLeftHand] = handAt(from, lookingAlong(centre - from));
  c[kLeftHand].select = true;
  scene.sceneOptions.showSamples = false;  // the screen only
  interaction.update(c, 0.01, scene);
  ASSERT_TRUE(scene.sceneOptions.selectedPixel);
  EXPECT_EQ(*scene.sceneOptions.selectedPixel, glm::ivec2(2, 0));
  EXPECT_NEAR(interaction.pointerLength(kLeftHand), glm::distance(from, centre), 0.05f);
  interaction.update(c, 0.01, scene);  // held: no second pick
  EXPECT_TRUE(scene.sceneOptions.selectedPixel);
  c[kLeftHand].select = false;
  interaction.update(c, 0.01, scene);
  c[kLeftHand].select = true;
  interaction.update(c, 0.01, scene);
  EXPECT_FALSE(scene.sceneOptions.selectedPixel) << "the selected pixel again deselects";
  // Away from the screen: no pixel.
  EXPECT_NE(scene.pick(from, -glm::normalize(centre - from)).kind, engine::PickKind::ScreenPixel);
}

TEST(Interaction, AnAimRayPicksTheNearestSampleSphere) {
  engine::LiveScene scene = smallScene();
  const std::vector<RayRecord>& rays = scene.session.records();
  // The middle pixel's ray (1,1) passes through the sphere: aim at its third sample from the side.
  const RayRecord& ray = rays[4];
  ASSERT_GT(ray.samples.size(), 3u);
  const glm::vec3 target = ray.samples[2].position;
  // From halfway to the next ray (pixel (2, 1)'s, about 0.6 to the side): one query sees every
  // ray too, and the nearest thing along the aim is what it picks.
  const glm::vec3 from = target + glm::vec3(0.3f, 0.0f, 0.0f);
  const engine::ScenePick hit = scene.pick(from, glm::vec3(-1, 0, 0));
  ASSERT_EQ(hit.kind, engine::PickKind::Sample) << toString(hit.kind);
  EXPECT_EQ(hit.pixel, glm::ivec2(1, 1));
  EXPECT_EQ(hit.tag.ray, 4);
  // The nearest sphere along the ray: sample 2 of ray 4 unless another ray's sample is in front.
  EXPECT_LE(hit.distance, 0.3f);
  if (hit.tag.sample == 2) {
    EXPECT_NEAR(hit.distance, 0.3f - scene.sceneOptions.sampleRadius, 1e-3f);
  }
  // Through the interaction: a press selects the sample's pixel and the sample.
  Interaction interaction;
  Controllers c{};
  c[kLeftHand] = handAt(from, lookingAlong(glm::vec3(-1, 0, 0)));
  c[kLeftHand].select = true;
  interaction.update(c, 0.01, scene);
  ASSERT_TRUE(scene.sceneOptions.selectedPixel);
  EXPECT_EQ(*scene.sceneOptions.selectedPixel, glm::ivec2(1, 1));
  EXPECT_EQ(interaction.selectedSample(), hit.tag.sample);
}

TEST(Interaction, TheThumbstickStepsTheStepSizeOncePerPushAndRepeatsWhileHeld) {
  engine::LiveScene scene = smallScene();
  Interaction interaction;
  const float start = scene.session.scene().render.stepVoxels;
  Controllers c{};
  c[kRightHand] = handAt(glm::vec3(1, 0, 0));
  c[kRightHand].thumbstick = glm::vec2(0, 1);
  interaction.update(c, 0.01, scene);  // pushed: one step
  EXPECT_NEAR(scene.session.scene().render.stepVoxels, start * 1.25f, 1e-4f);
  interaction.update(c, 0.1, scene);  // held 0.1 s: no repeat yet
  EXPECT_NEAR(scene.session.scene().render.stepVoxels, start * 1.25f, 1e-4f);
  interaction.update(c, 0.2, scene);  // held 0.3 s in all: one repeat (every 0.25 s)
  EXPECT_NEAR(scene.session.scene().render.stepVoxels, start * 1.25f * 1.25f, 1e-4f);
  c[kRightHand].thumbstick = glm::vec2(0, 0);
  interaction.update(c, 0.01, scene);
  c[kRightHand].thumbstick = glm::vec2(0.1f, -0.9f);  // down
  interaction.update(c, 0.01, scene);
  EXPECT_NEAR(scene.session.scene().render.stepVoxels, start * 1.25f, 1e-4f);
  const std::uint64_t settings = scene.session.settingsRevision();
  c[kRightHand].thumbstick = glm::vec2(0.3f, 0.3f);  // inside the dead zone: nothing changes
  for (int i = 0; i < 50; ++i) interaction.update(c, 0.1, scene);
  EXPECT_EQ(scene.session.settingsRevision(), settings);
}

TEST(Interaction, MenuTogglesThePanelOncePerPressAndPointersFollowTheAim) {
  engine::LiveScene scene = smallScene();
  Interaction interaction;
  Controllers c{};
  c[kLeftHand] = handAt(glm::vec3(0, 1, 0), lookingAlong(glm::vec3(1, 0, 0)));
  c[kLeftHand].menu = true;
  interaction.update(c, 0.01, scene);
  EXPECT_TRUE(interaction.panelVisible());
  interaction.update(c, 0.01, scene);
  EXPECT_TRUE(interaction.panelVisible()) << "held, not toggled again";
  c[kLeftHand].menu = false;
  interaction.update(c, 0.01, scene);
  c[kLeftHand].menu = true;
  interaction.update(c, 0.01, scene);
  EXPECT_FALSE(interaction.panelVisible());
  const XrPointer& p = interaction.pointers()[kLeftHand];
  EXPECT_TRUE(p.active);
  EXPECT_LT(glm::distance(p.direction, glm::vec3(1, 0, 0)), 1e-5f);
  EXPECT_FALSE(interaction.pointers()[kRightHand].active);
}

TEST(Interaction, AGrabAndAPickAreFeltOnceOnTheirHandAndRecentreFiresOncePerPress) {
  engine::LiveScene scene = smallScene();
  Interaction interaction;
  Controllers c{};
  c[kRightHand] = handAt(glm::vec3(0.3f, 0.2f, 0.5f));  // away from the virtual camera
  c[kRightHand].squeeze = 1.0f;
  interaction.update(c, 0.01, scene);
  ASSERT_EQ(interaction.pulses().size(), 1u) << "the grab starts: one pulse";
  EXPECT_EQ(interaction.pulses()[0].hand, int(kRightHand));
  EXPECT_FLOAT_EQ(interaction.pulses()[0].amplitude, interaction.settings().grabPulse.amplitude);
  interaction.update(c, 0.01, scene);
  EXPECT_TRUE(interaction.pulses().empty()) << "held: no more";
  c[kRightHand].squeeze = 0.0f;

  // A select on a pixel: a lighter pulse on the left hand; a select at nothing: none.
  const VirtualScreen& screen = scene.session.scene().virtualScreen;
  const glm::vec3 centre = glm::vec3(engine::screenPixelTransform(screen, 1, 1)[3]);
  const glm::vec3 from = centre + glm::vec3(-0.5f, 0.2f, -0.3f);
  scene.sceneOptions.showSamples = false;
  c[kLeftHand] = handAt(from, lookingAlong(centre - from));
  c[kLeftHand].select = true;
  interaction.update(c, 0.01, scene);
  ASSERT_EQ(interaction.pulses().size(), 1u);
  EXPECT_EQ(interaction.pulses()[0].hand, int(kLeftHand));
  EXPECT_FLOAT_EQ(interaction.pulses()[0].amplitude, interaction.settings().selectPulse.amplitude);
  c[kLeftHand].select = false;
  interaction.update(c, 0.01, scene);
  c[kLeftHand] = handAt(from, lookingAlong(from - centre));  // away from the screen
  c[kLeftHand].select = true;
  interaction.update(c, 0.01, scene);
  EXPECT_TRUE(interaction.pulses().empty()) << "a select that hits nothing is not felt";

  // Recentre: on the press of either hand, once.
  EXPECT_FALSE(interaction.recentreRequested());
  c[kRightHand].recentre = true;
  interaction.update(c, 0.01, scene);
  EXPECT_TRUE(interaction.recentreRequested());
  interaction.update(c, 0.01, scene);
  EXPECT_FALSE(interaction.recentreRequested()) << "held: not again";
}

TEST(ClipTools, TheBladeKeepsWhatLiesAheadOfTheHandAndTheBoxCornersDragAndCarry) {
  // The blade: through the aim's origin, keeping what the hand points into.
  const Pose aim{glm::vec3(0.1f, 1.2f, -0.3f), lookingAlong(glm::vec3(0, 0, -1))};
  const ClipPlane blade = planeAtHand(aim);
  EXPECT_NEAR(glm::dot(blade.normal, aim.position), blade.offset, 1e-6f);
  EXPECT_LE(glm::dot(blade.normal, aim.position + 0.1f * aim.forward()), blade.offset) << "ahead: kept";
  EXPECT_GT(glm::dot(blade.normal, aim.position - 0.1f * aim.forward()), blade.offset) << "behind: cut";

  // A box on a turned, scaled volume: the same centre, turn and size as the volume's box.
  ModelTransform model;
  model.translation = glm::vec3(0.2f, 1.0f, -0.5f);
  model.rotationDegrees = glm::vec3(0, 30, 0);
  model.scale = 0.4f;
  const glm::vec3 extent(1.0f, 0.5f, 0.8f);
  const ClipBox box = boxOnVolume(model, extent);
  for (int k = 0; k < 8; ++k) {
    const glm::vec3 local((k & 1) ? 0.5f : -0.5f, (k & 2) ? 0.5f : -0.5f, (k & 4) ? 0.5f : -0.5f);
    expectNear(boxCorner(box, k), apply(model.matrix(), local * extent), 1e-5f);
  }
  EXPECT_EQ(cornerNear(box, boxCorner(box, 5) + glm::vec3(0.01f, 0, 0), 0.05f), std::optional<int>(5));
  EXPECT_FALSE(cornerNear(box, boxCentre(box), 0.05f));

  // Dragging corner 7 (+x +y +z) by an offset: corner 0 stays, 7 lands at its new place.
  const glm::vec3 offset(0.05f, -0.03f, 0.02f);
  const ClipBox dragged = dragCorner(box, 7, offset, 0.01f);
  expectNear(boxCorner(dragged, 0), boxCorner(box, 0), 1e-5f);
  expectNear(boxCorner(dragged, 7), boxCorner(box, 7) + offset, 1e-5f);
  EXPECT_LT(angleBetween(boxRotation(dragged), boxRotation(box)), 0.01f) << "the turn stays";
  // Dragged through the opposite corner: never thinner than the minimum on any side.
  const ClipBox flat = dragCorner(box, 7, boxCorner(box, 0) - boxCorner(box, 7), 0.01f);
  EXPECT_NO_THROW({
    RenderSettings r;
    r.clipBox = flat;
    r.validate();
  });
  EXPECT_NEAR(boxHalfSize(flat).x, 0.005f, 1e-5f);

  // Carried by the hand: a turn of the hand about itself turns the box about the hand.
  const Pose from{glm::vec3(0.3f, 1.1f, -0.4f), glm::quat(1, 0, 0, 0)};
  const Pose to{from.position + glm::vec3(0.0f, 0.1f, 0.0f), glm::angleAxis(glm::radians(40.0f), glm::vec3(0, 0, 1))};
  const ClipBox carried = carryBox(box, from, to);
  for (int k = 0; k < 8; ++k) {
    expectNear(boxCorner(carried, k), to.position + to.orientation * (boxCorner(box, k) - from.position), 1e-4f);
  }
  EXPECT_EQ(nextTool(HandTool::Grab), HandTool::Plane);
  EXPECT_EQ(nextTool(HandTool::Plane), HandTool::Box);
  EXPECT_EQ(nextTool(HandTool::Box), HandTool::Grab);
}

TEST(Interaction, TheScissorsHoldTheClipPlaneAtTheHandAndTheBoxToolGrabsTheClipBox) {
  engine::LiveScene scene = smallScene();
  scene.sceneOptions.showSamples = false;
  Interaction interaction;
  Controllers c{};
  const glm::vec3 hand(0.3f, 0.2f, 0.5f);  // away from the virtual camera
  c[kRightHand] = handAt(hand, lookingAlong(glm::vec3(-1, 0, -1)));
  // The tool button: one press, one step (Grab → Plane), felt faintly.
  c[kRightHand].tool = true;
  interaction.update(c, 0.01, scene);
  EXPECT_EQ(interaction.tool(kRightHand), HandTool::Plane);
  ASSERT_EQ(interaction.pulses().size(), 1u);
  EXPECT_FLOAT_EQ(interaction.pulses()[0].amplitude, interaction.settings().toolPulse.amplitude);
  interaction.update(c, 0.01, scene);
  EXPECT_EQ(interaction.tool(kRightHand), HandTool::Plane) << "held: not again";
  c[kRightHand].tool = false;
  // Squeezed: the first clip plane is the blade, and follows the hand while held; the volume stays.
  ASSERT_TRUE(scene.session.scene().render.clipPlanes.empty());
  c[kRightHand].squeeze = 1.0f;
  interaction.update(c, 0.01, scene);
  EXPECT_EQ(interaction.grabbed(kRightHand), Grabbed::ClipPlane);
  ASSERT_EQ(interaction.pulses().size(), 1u) << "the grab is felt";
  EXPECT_FLOAT_EQ(interaction.pulses()[0].amplitude, interaction.settings().grabPulse.amplitude);
  const Pose moved{glm::vec3(0.1f, 0.0f, 0.2f), lookingAlong(glm::vec3(0, -1, -1))};
  c[kRightHand].grip = c[kRightHand].aim = moved;
  const std::uint64_t traces = scene.session.traceCount();
  (void)scene.session.records();
  interaction.update(c, 0.01, scene);
  ASSERT_EQ(scene.session.scene().render.clipPlanes.size(), 1u);
  const ClipPlane& plane = scene.session.scene().render.clipPlanes[0];
  expectNear(plane.normal, -moved.forward());
  EXPECT_NEAR(plane.offset, glm::dot(plane.normal, moved.position), 1e-5f);
  EXPECT_EQ(scene.session.scene().model.translation, glm::vec3(0.0f)) << "the volume did not move";
  (void)scene.session.records();
  EXPECT_GT(scene.session.traceCount(), traces) << "the virtual screen's rays are cut too (re-traced)";
  // Let go: the cut stays where the hand left it, and is saved with the scene.
  c[kRightHand].squeeze = 0.0f;
  interaction.update(c, 0.01, scene);
  c[kRightHand].grip.position += glm::vec3(0.2f, 0, 0);
  c[kRightHand].aim = c[kRightHand].grip;
  interaction.update(c, 0.01, scene);
  EXPECT_NEAR(scene.session.scene().render.clipPlanes[0].offset, glm::dot(plane.normal, moved.position), 1e-5f);
  const Scene saved = sceneFromJson(sceneToJson(scene.session.scene()), "test");
  ASSERT_EQ(saved.render.clipPlanes.size(), 1u);
  expectNear(saved.render.clipPlanes[0].normal, scene.session.scene().render.clipPlanes[0].normal, 1e-6f);

  // The box tool: the first squeeze makes a clip box on the volume's box, at a corner it drags it.
  c[kRightHand].tool = true;
  interaction.update(c, 0.01, scene);
  EXPECT_EQ(interaction.tool(kRightHand), HandTool::Box);
  c[kRightHand].tool = false;
  const ClipBox onVolume = boxOnVolume(scene.session.scene().model, scene.session.volume().worldExtent());
  c[kRightHand].grip.position = boxCorner(onVolume, 7) + glm::vec3(0.02f, 0.0f, 0.0f);
  c[kRightHand].aim = c[kRightHand].grip;
  c[kRightHand].squeeze = 1.0f;
  interaction.update(c, 0.01, scene);
  EXPECT_EQ(interaction.grabbed(kRightHand), Grabbed::ClipBoxCorner);
  ASSERT_TRUE(scene.session.scene().render.clipBox);
  c[kRightHand].grip.position += glm::vec3(-0.3f, -0.2f, -0.1f);
  interaction.update(c, 0.01, scene);
  const ClipBox& cropped = *scene.session.scene().render.clipBox;
  expectNear(boxCorner(cropped, 7), boxCorner(onVolume, 7) + glm::vec3(-0.3f, -0.2f, -0.1f), 1e-5f);
  expectNear(boxCorner(cropped, 0), boxCorner(onVolume, 0), 1e-5f);
  c[kRightHand].squeeze = 0.0f;
  interaction.update(c, 0.01, scene);
  // Squeezed away from the corners: the box is carried.
  const ClipBox before = *scene.session.scene().render.clipBox;
  c[kRightHand].grip.position = boxCentre(before);
  c[kRightHand].squeeze = 1.0f;
  interaction.update(c, 0.01, scene);
  EXPECT_EQ(interaction.grabbed(kRightHand), Grabbed::ClipBox);
  c[kRightHand].grip.position += glm::vec3(0.0f, 0.1f, 0.0f);
  interaction.update(c, 0.01, scene);
  expectNear(boxCentre(*scene.session.scene().render.clipBox), boxCentre(before) + glm::vec3(0, 0.1f, 0), 1e-5f);
  c[kRightHand].squeeze = 0.0f;
  interaction.update(c, 0.01, scene);
  // Select with a cutting tool removes its cut (felt), and picks no pixel.
  c[kRightHand].select = true;
  interaction.update(c, 0.01, scene);
  EXPECT_FALSE(scene.session.scene().render.clipBox);
  EXPECT_EQ(scene.session.scene().render.clipPlanes.size(), 1u) << "the box tool removes the box only";
  EXPECT_EQ(interaction.pulses().size(), 1u);
  EXPECT_FALSE(scene.sceneOptions.selectedPixel);
  // Back to grab: the next squeeze holds the volume again.
  c[kRightHand].select = false;
  c[kRightHand].tool = true;
  interaction.update(c, 0.01, scene);
  c[kRightHand].tool = false;
  c[kRightHand].squeeze = 1.0f;
  interaction.update(c, 0.01, scene);
  EXPECT_EQ(interaction.tool(kRightHand), HandTool::Grab);
  EXPECT_EQ(interaction.grabbed(kRightHand), Grabbed::Volume);

  // Drawn: the blade at a hand with the plane tool, the box's edges and handles with the box tool.
  engine::GeometryList list;
  const ClipBox shown = boxOnVolume(ModelTransform{}, glm::vec3(1.0f));
  appendClipTools({true, true}, {Pose{}, Pose{}}, {HandTool::Plane, HandTool::Grab}, shown, list);
  EXPECT_EQ(list.quads.size(), 1u);
  EXPECT_EQ(list.boxEdges.size(), 1u) << "the blade's outline; no box without the box tool";
  engine::GeometryList boxList;
  appendClipTools({true, false}, {Pose{}, Pose{}}, {HandTool::Box, HandTool::Grab}, shown, boxList);
  EXPECT_EQ(boxList.boxEdges.size(), 1u);
  EXPECT_EQ(boxList.spheres.size(), 8u);
}

TEST(ControllerModels, EachTrackedHandGetsItsModelAndAnAimRayAndTheHeadsetAFrustumPerEye) {
  engine::LiveScene scene = smallScene();
  Interaction interaction;
  Controllers c{};
  c[kRightHand] = handAt(glm::vec3(0.2f, 1.0f, 0.0f), lookingAlong(glm::vec3(0, 0, -1)));
  interaction.update(c, 0.01, scene);
  engine::GeometryList list;
  std::vector<engine::PropInstance> bodies;
  const RoomMeshes meshes{0, 1, 2};
  appendControllers(c, interaction, meshes, bodies, list);
  ASSERT_EQ(bodies.size(), 1u);
  EXPECT_EQ(bodies[0].prop, 2);
  EXPECT_EQ(bodies[0].model, c[kRightHand].aim.matrix()) << "the model at the aim pose, moved every frame";
  EXPECT_FALSE(bodies[0].colour) << "its own colours while it grabs nothing";
  EXPECT_TRUE(list.boxes.empty()) << "no hand-built body";
  ASSERT_EQ(list.cylinders.size(), 1u);
  EXPECT_LT(glm::distance(list.cylinders[0].end, glm::vec3(0.2f, 1.0f, -interaction.pointerLength(kRightHand))), 1e-4f);
  std::array<engine::View, 2> eyes;
  for (int e = 0; e < 2; ++e) {
    XrPosef pose{};
    pose.orientation.w = 1.0f;
    pose.position = {e == 0 ? -0.032f : 0.032f, 1.6f, 0.0f};
    eyes[std::size_t(e)] = eyeView(pose, XrFovf{-0.7f, 0.7f, 0.7f, -0.7f}, {64, 64}, glm::mat4(1.0f));
  }
  engine::GeometryList headset;
  appendHeadset(eyes, headset, 0.25f);
  EXPECT_EQ(headset.boxes.size(), 1u);
  ASSERT_EQ(headset.boxEdges.size(), 2u);
  // The frustum's far corners lie 0.25 in front of the eye.
  const glm::vec4 corner = headset.boxEdges[0].transform * glm::vec4(1, 1, 1, 1);
  EXPECT_NEAR(corner.z / corner.w, -0.25f, 1e-4f);
}

}  // namespace
}  // namespace vvrt::xr
