// ctest-labels: unit
// The one settings model: a change reaches the tracer's records, and the tracer re-traces only
// when an input its rays depend on changed (never for the observer camera or the image size).
#include <gtest/gtest.h>

#include <memory>

#include "vvrt/engine/input/orbit_controller.h"
#include "vvrt/engine/scene/teaching_scene.h"
#include "vvrt/engine/session/teaching_session.h"
#include "vvrt/raycast/procedural.h"

namespace vvrt::engine {
namespace {

Scene smallScene() {
  Scene s;
  s.volume.source = "builtin:sphere";
  s.volume.builtinDims = glm::ivec3(24);
  s.transferFunction = TransferFunction::preset("sphere");
  s.virtualScreen.width = 3;
  s.virtualScreen.height = 2;
  return s;
}

TEST(TeachingSession, RetracesOnlyWhenARayInputChanges) {
  const Scene scene = smallScene();
  TeachingSession session(scene, std::make_shared<const Volume>(makeBuiltinVolume("sphere", glm::ivec3(24))));
  ASSERT_EQ(session.records().size(), 6u);
  EXPECT_EQ(session.traceCount(), 1u);
  session.records();
  EXPECT_EQ(session.traceCount(), 1u) << "reading the records again must not re-trace";

  // Inputs the rays do not depend on.
  Camera observer = scene.camera;
  observer.eye += glm::vec3(0.3f, 0.1f, 0.0f);
  session.setObserverCamera(observer);
  session.setImageSize({64, 48});
  session.setRenderSettings(scene.render);  // unchanged values
  VirtualScreen moved = scene.virtualScreen;
  moved.screenDistance = 0.5f;  // only where the quads are drawn
  session.setVirtualScreen(moved);
  session.records();
  EXPECT_EQ(session.traceCount(), 1u);

  // Inputs they do depend on: each re-traces once, and the records change accordingly.
  const float before = session.records()[4].A;
  RenderSettings r = scene.render;
  r.stepVoxels = 0.5f;
  session.setRenderSettings(r);
  const auto& afterStep = session.records();
  EXPECT_EQ(session.traceCount(), 2u);
  EXPECT_GT(afterStep[4].samples.size(), 0u);

  r.compositing = Compositing::Maximum;
  session.setRenderSettings(r);
  session.records();
  EXPECT_EQ(session.traceCount(), 3u);

  session.setTransferFunction(TransferFunction::preset("grey"));
  const float afterTf = session.records()[4].A;
  EXPECT_EQ(session.traceCount(), 4u);
  EXPECT_NE(before, afterTf);

  VirtualScreen bigger = moved;
  bigger.width = 4;
  session.setVirtualScreen(bigger);
  EXPECT_EQ(session.records().size(), 8u);
  EXPECT_EQ(session.traceCount(), 5u);

  ModelTransform m;
  m.rotationDegrees = glm::vec3(0, 30, 0);
  session.setModel(m);
  session.records();
  EXPECT_EQ(session.traceCount(), 6u);
}

TEST(TeachingSession, SettingsReachTheLiveRaycasterRevisions) {
  const Scene scene = smallScene();
  TeachingSession session(scene, std::make_shared<const Volume>(makeBuiltinVolume("sphere", glm::ivec3(24))));
  const auto settings0 = session.settingsRevision(), tf0 = session.tfRevision();
  RenderSettings r = scene.render;
  r.lighting = true;
  session.setRenderSettings(r);
  EXPECT_GT(session.settingsRevision(), settings0);
  EXPECT_EQ(session.tfRevision(), tf0);
  EXPECT_TRUE(session.scene().render.lighting);
  session.setTransferFunction(TransferFunction::preset("grey"));
  EXPECT_GT(session.tfRevision(), tf0);
}

TEST(OrbitController, OrbitKeepsDistanceAndFlightArrives) {
  Camera c;
  c.eye = glm::vec3(0, 0, 3);
  c.target = glm::vec3(0);
  OrbitController orbit(c);
  EXPECT_NEAR(glm::length(orbit.camera().eye - orbit.camera().target), 3.0f, 1e-4f);
  orbit.orbit(0.7f, 0.3f);
  EXPECT_NEAR(glm::length(orbit.camera().eye - orbit.camera().target), 3.0f, 1e-4f);
  orbit.orbit(0.0f, 10.0f);  // clamped short of the pole: up never parallel to the view
  EXPECT_NO_THROW(orbit.camera().validate());
  orbit.zoom(2.0f);
  EXPECT_NEAR(glm::length(orbit.camera().eye - orbit.camera().target), 3.0f * 0.81f, 1e-3f);
  Camera to;
  to.eye = glm::vec3(1, 2, 3);
  to.target = glm::vec3(0.5f, 0, 0);
  orbit.flyTo(to, 1.0f);
  orbit.advance(0.5f);
  EXPECT_TRUE(orbit.flying());
  orbit.advance(0.6f);
  EXPECT_FALSE(orbit.flying());
  EXPECT_NEAR(glm::length(orbit.camera().eye - to.eye), 0.0f, 1e-4f);
}

TEST(OrbitController, ItTurnsAboutTheWorldsUpAndLandsFlightsUpright) {
  // A Z-up world (the bundled MRI's); a start camera whose own up hint is tilted.
  Camera start;
  start.eye = glm::vec3(2, 0, 0.5f);
  start.target = glm::vec3(0);
  start.up = glm::normalize(glm::vec3(0.3f, 0, 1));
  OrbitController orbit(start, glm::vec3(0, 0, 1));
  EXPECT_EQ(orbit.camera().up, glm::vec3(0, 0, 1)) << "upright under the world's up, not the hint";
  const float height = orbit.camera().eye.z;
  orbit.orbit(1.2f, 0.0f);  // a yaw: the eye stays at its height above the floor
  EXPECT_NEAR(orbit.camera().eye.z, height, 1e-5f);
  EXPECT_NEAR(glm::length(orbit.camera().eye), glm::length(start.eye), 1e-4f);
  // Flying to a rolled camera (the virtual camera's up leans) lands at its eye, upright.
  Camera rolled;
  rolled.eye = glm::vec3(0, 1.5f, 0.3f);
  rolled.target = glm::vec3(0.1f, 0, 0);
  rolled.up = glm::normalize(glm::vec3(1, 0, 1));
  orbit.flyTo(rolled, 1.0f);
  orbit.advance(1.1f);
  EXPECT_NEAR(glm::distance(orbit.camera().eye, rolled.eye), 0.0f, 1e-4f);
  EXPECT_EQ(orbit.camera().up, glm::vec3(0, 0, 1));
  // A new dataset with another up: the eye and target stay, the orbit turns about the new up.
  orbit.setWorldUp(glm::vec3(0, 1, 0));
  EXPECT_NEAR(glm::distance(orbit.camera().eye, rolled.eye), 0.0f, 1e-4f);
  const float y = orbit.camera().eye.y;
  orbit.orbit(0.7f, 0.0f);
  EXPECT_NEAR(orbit.camera().eye.y, y, 1e-5f);
}

TEST(TeachingSession, TheUpAxisComesFromTheDataAndTheFloorGridLiesAcrossIt) {
  // A volume whose RAS orientation makes index z superior: the world's up is +z.
  auto volume = std::make_shared<Volume>(makeBuiltinVolume("sphere", glm::ivec3(16)));
  volume->orientation.known = true;
  volume->orientation.space = "RAS";
  Scene scene;
  scene.volume.source = "builtin:sphere";
  scene.virtualScreen.camera = {glm::vec3(0.3f, 2.0f, 0.2f), glm::vec3(0.0f), glm::vec3(0, 0, 1), 45.0f};
  TeachingSession session(scene, volume);
  EXPECT_EQ(session.up(), glm::vec3(0, 0, 1));
  const std::vector<RayRecord> rays;
  const TeachingSceneInput input{session.scene(), volume->worldExtent(), rays, session.up()};
  TeachingSceneOptions options;
  const GeometryList list = buildTeachingScene(input, options);
  ASSERT_EQ(list.grids.size(), 1u);
  const glm::mat4& grid = list.grids[0].transform;
  // The grid's normal (its y column) is up; it lies just below the box's bottom (z = −0.5),
  // under the box's centre; it reaches past the virtual camera (2 from the centre).
  EXPECT_NEAR(glm::distance(glm::normalize(glm::vec3(grid[1])), glm::vec3(0, 0, 1)), 0.0f, 1e-6f);
  EXPECT_NEAR(grid[3].z, -0.52f, 1e-5f);
  EXPECT_NEAR(grid[3].x, 0.0f, 1e-6f);
  EXPECT_NEAR(grid[3].y, 0.0f, 1e-6f);
  EXPECT_NEAR(glm::dot(glm::vec3(grid[0]), glm::vec3(0, 0, 1)), 0.0f, 1e-6f);
  EXPECT_GT(glm::length(glm::vec3(grid[0])), 2.0f);
  EXPECT_NEAR(glm::determinant(glm::mat3(grid)) / (glm::length(glm::vec3(grid[0])) * glm::length(glm::vec3(grid[2]))),
              1.0f, 1e-5f)
      << "right-handed: the grid's lines face the same way as for Y-up";
  // The observer's framing stands upright under the data's up.
  EXPECT_EQ(observerCameraFor(session.scene(), *volume).up, glm::vec3(0, 0, 1));
  // A model turn made later (a grab) does not tip the floor: up was resolved when the data came.
  ModelTransform m;
  m.rotationDegrees = glm::vec3(40, 0, 0);
  session.setModel(m);
  EXPECT_EQ(session.up(), glm::vec3(0, 0, 1));
  // A Y-up default scene keeps the grid it always had.
  const Scene yUp;  // named: a temporary Scene{} trips GCC 12's -Wmaybe-uninitialized
  TeachingSession plainSession(yUp, std::make_shared<const Volume>(makeBuiltinVolume("sphere", glm::ivec3(8))));
  EXPECT_EQ(plainSession.up(), glm::vec3(0, 1, 0));
}

// The virtual screen's rays stop at the scene's meshes (RENDERING.md §10): each ray's marched
// interval ends at its triangle, the mesh's colour stands behind, and removing the meshes
// re-traces the rays through.
TEST(TeachingSession, VirtualScreenRaysStopAtTheMeshes) {
  const Scene scene = smallScene();
  TeachingSession session(scene, std::make_shared<const Volume>(makeBuiltinVolume("sphere", glm::ivec3(24))));
  const std::vector<RayRecord> before = session.records();
  // A plane across the box at z = 0 (two big triangles, red), facing the virtual camera at z = 2.2.
  MeshPart plane;
  plane.positions = {glm::vec3(-2, -2, 0), glm::vec3(2, -2, 0), glm::vec3(2, 2, 0), glm::vec3(-2, 2, 0)};
  plane.normals.assign(4, glm::vec3(0, 0, 1));
  plane.indices = {0, 1, 2, 0, 2, 3};
  plane.baseColour = glm::vec4(1.0f, 0.0f, 0.0f, 1.0f);
  MeshAsset asset;
  asset.parts.push_back(plane);
  session.setMeshes(std::make_shared<const std::vector<MeshAsset>>(std::vector<MeshAsset>{asset}));
  const std::vector<RayRecord> cut = session.records();
  ASSERT_EQ(cut.size(), before.size());
  EXPECT_EQ(session.traceCount(), 2u);
  std::size_t inBox = 0;
  for (std::size_t i = 0; i < cut.size(); ++i) {
    // Every ray meets the plane, inside the box or beside it (§10: then it shows the mesh alone).
    EXPECT_GT(cut[i].pixel.x, cut[i].pixel.z + 0.2f) << "the red plane stands behind ray " << i;
    if (!before[i].hitBox) continue;
    ++inBox;
    EXPECT_NEAR(cut[i].exit.z, 0.0f, 1e-4f) << "ray " << i << " should end on the plane";
    EXPECT_LT(cut[i].segments, before[i].segments);
  }
  EXPECT_GE(inBox, 2u);
  session.setMeshes(nullptr);
  const std::vector<RayRecord> again = session.records();
  for (std::size_t i = 0; i < again.size(); ++i) EXPECT_EQ(again[i].segments, before[i].segments);
}

}  // namespace
}  // namespace vvrt::engine
