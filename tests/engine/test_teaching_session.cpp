// ctest-labels: unit
// The one settings model: a change reaches the tracer's records, and the tracer re-traces only
// when an input its rays depend on changed (never for the observer camera or the image size).
#include <gtest/gtest.h>

#include <memory>

#include "vvrt/engine/input/orbit_controller.h"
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
