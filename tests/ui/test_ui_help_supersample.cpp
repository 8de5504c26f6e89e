// ctest-labels: ui gl
// Issue 11's later points in the panels (headless, 1280×800): the help lists every key of the
// window's table and the panels' controls (also those of tabs not opened yet) and opens with F1's
// flag; the frame rate shows over the 3D view; a super-sampled screen's pixel shows its k² rays
// and one click puts another in the table; the voxel grid is drawn along the selected ray. The
// gizmo (ui/gizmo_tool.h) moves, turns and scales the volume, the virtual camera, a mesh, the clip
// plane and the clip box through pointer rays, and undoes a drag; its toolbar sets the mode; the
// panels grow with a forced content scale (a 4K monitor); the layout is kept and restored.
#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <set>
#include <string>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include "vvrt/engine/desktop/desktop_keys.h"
#include "vvrt/engine/session/live_scene.h"
#include "vvrt/raycast/procedural.h"
#include "vvrt/raycast/tracer.h"
#include "vvrt/tests/support/gltf_files.h"
#include "vvrt/tests/support/lsan_mesa.h"
#include "vvrt/tests/support/test_output.h"
#include "vvrt/tests/ui/headless_panels.h"
#include "vvrt/ui/gizmo_tool.h"
#include "vvrt/ui/headless_ui.h"
#include "vvrt/ui/teaching_ui.h"

namespace vvrt::ui {
namespace {

// The panels' sphere at a step of 2 voxels (fewer samples per ray to draw and table).
Scene sphereScene() {
  Scene scene = fixtures::sphereScene();
  scene.render.stepVoxels = 2.0f;
  return scene;
}

class HelpAndSupersample : public fixtures::HeadlessPanels {
 protected:
  void start(glm::ivec2 size = {1280, 800}) { HeadlessPanels::start(size, sphereScene()); }
};

TEST_F(HelpAndSupersample, TheHelpOpensWithF1AndListsTheKeysAndEveryPanelsControls) {
  start();
  if (IsSkipped()) return;
  EXPECT_FALSE(ui_->panelOpen(Panel::Help));
  // What the headset's extension adds in its attach (xr/xr_extension.cpp).
  const std::vector<engine::KeyHelp> headsetKeys = {
      {"M", "mirror"}, {"X", "start the headset again"}, {"C", "recentre"}};
  frame_->extensionKeys = &headsetKeys;
  live_->showHelp = true;  // what F1 does (desktop_keys.cpp)
  idle(2);
  EXPECT_TRUE(ui_->panelOpen(Panel::Help));
  const ItemRect window = item("Window/Help");
  const glm::vec4 free = ui_->freeRect();
  EXPECT_GE(window.min.x, 0.0f);
  EXPECT_LE(window.max.x, 1280.0f);
  EXPECT_GE(window.min.y, free.y - 0.5f);
  EXPECT_GE(window.max.x - window.min.x, 500.0f) << "the help is too narrow to read";
  item("Help/key table");
  item("Help/pointer table");
  // Every key: the window's table, the gizmo's, and the ones other extensions read themselves.
  std::set<std::string> labels;
  for (const auto& [label, action] : ui_->helpKeys()) labels.insert(label);
  for (const engine::KeyBinding& b : engine::desktopKeyTable()) EXPECT_TRUE(labels.count(b.label)) << b.label;
  for (const GizmoKey& k : gizmoKeyTable()) EXPECT_TRUE(labels.count(k.label)) << k.label;
  for (const char* headset : {"M", "X", "C"}) EXPECT_TRUE(labels.count(headset)) << headset << " (the headset's)";
  headless_->savePng((test::outputDir("ui") / "help_1280x800.png").string());
  // Controls of the Camera and Image tabs, which were never opened: the help drew them out of
  // sight once.
  const auto& help = ui_->controlHelp();
  for (const char* key :
       {"Camera/Super-sampling", "Camera/Position", "Image/Render", "Controls/Compositing", "Scene/Save"}) {
    const bool listed = help.count(key) > 0;
    bool prefixed = false;
    for (const auto& [k, text] : help) prefixed = prefixed || k.rfind(key, 0) == 0;
    EXPECT_TRUE(listed || prefixed) << key << " is not in the help";
  }
  for (const auto& [key, text] : help) EXPECT_FALSE(text.empty()) << key;
  EXPECT_GT(help.size(), 40u);
  // The census left the real windows' rectangles alone: Camera's controls are not "drawn".
  EXPECT_FALSE(ui_->item("Camera/Position").has_value());
  // Closing it from the Help menu's flag: F1 again.
  live_->showHelp = false;
  idle(2);
  EXPECT_FALSE(ui_->panelOpen(Panel::Help));
}

TEST_F(HelpAndSupersample, TheFrameRateShowsOverTheSceneView) {
  start();
  if (IsSkipped()) return;
  const ItemRect fps = item("View/fps");
  const glm::vec4 free = ui_->freeRect();
  EXPECT_GE(fps.min.x, free.x);
  EXPECT_LE(fps.max.x, free.z);
  EXPECT_GE(fps.min.y, free.y);
  EXPECT_LE(fps.max.y, free.w);
}

TEST_F(HelpAndSupersample, ASuperSampledPixelShowsItsRaysAndTheTableFollowsTheChosenOne) {
  start();
  if (IsSkipped()) return;
  VirtualScreen vs = live_->session.scene().virtualScreen;
  vs.supersample = 2;
  live_->session.setVirtualScreen(vs);
  ui_->selectPixel(*frame_, glm::ivec2(1, 1));
  idle(3);
  EXPECT_EQ(ui_->shownSubRay(), 0);
  item("Ray/pixel mean");
  headless_->click(*ui_, *frame_, item("Ray/sub-ray 3").centre());
  idle(2);
  EXPECT_EQ(ui_->shownSubRay(), 3);
  const RayCalculation* calc = ui_->shownCalculation();
  ASSERT_NE(calc, nullptr);
  const RayRecord& sub3 = live_->session.records()[superSampleIndex(vs.width, 1, 1, 2, 3)];
  EXPECT_EQ(calc->t0, sub3.t0);
  EXPECT_EQ(calc->segments, sub3.segments);
  EXPECT_EQ(live_->sceneOptions.selectedSubRay, 3);
  headless_->savePng((test::outputDir("ui") / "supersample_ray_table_1280x800.png").string());
  // At 1280x800 the rays' grid and the pixel's mean leave the table every column and the panel
  // no need to scroll (the O column was cut by the scrollbar).
  const ItemRect table = item("Ray/table");
  EXPECT_LE(item("Ray/column O").max.x, table.max.x + 0.5f) << "the table's last column is cut";
  EXPECT_LE(item("Ray/pixel mean").max.y, item("Window/Ray calculation").max.y - 0.5f)
      << "the pixel's mean is below the panel's bottom";
}

TEST_F(HelpAndSupersample, TheVoxelGridIsDrawnAlongTheSelectedRay) {
  start();
  if (IsSkipped()) return;
  ui_->selectPixel(*frame_, glm::ivec2(1, 1));
  idle(3);
  EXPECT_GT(ui_->voxelGridCells(), 5);
  EXPECT_GE(live_->extraGeometry.boxEdges.size(), std::size_t(ui_->voxelGridCells()));
  // The selected ray's samples are drawn smaller than a voxel, to be seen between the centres.
  const float voxel = 1.0f / 24.0f;
  EXPECT_GT(live_->sceneOptions.selectedSampleRadius, 0.0f);
  EXPECT_LT(live_->sceneOptions.selectedSampleRadius, 0.5f * voxel);
  // Off: nothing drawn.
  headless_->click(*ui_, *frame_, item("Ray/Voxel grid").centre());
  idle(2);
  EXPECT_EQ(live_->extraGeometry.boxEdges.size(), 0u);
  EXPECT_EQ(live_->sceneOptions.selectedSampleRadius, 0.0f);
}

TEST(GizmoKeys, NoKeyIsBoundTwice) {
  std::set<std::pair<int, bool>> seen;
  for (const engine::KeyBinding& b : engine::desktopKeyTable())
    EXPECT_TRUE(seen.insert({b.key, false}).second) << b.label;
  for (const GizmoKey& k : gizmoKeyTable()) EXPECT_TRUE(seen.insert({k.key, k.ctrl}).second) << k.label;
  // The headset's keys (xr/xr_extension.cpp reads them itself).
  for (int key : {GLFW_KEY_M, GLFW_KEY_X, GLFW_KEY_C}) EXPECT_TRUE(seen.insert({key, false}).second) << key;
}

// The gizmo driven by pointer rays from an observer 4 units in front of the scene, as the
// window's mouse drives it (DesktopUiExtension turns the cursor into these rays).
class Gizmo : public fixtures::HeadlessPanels {
 protected:
  void SetUp() override {
    Scene scene = sphereScene();
    if (withMesh_) {
      const std::filesystem::path dir = vvrt::test::outputDir("ui");
      vvrt::test::GltfFile plate;
      plate.meshes = {{vvrt::test::flatBox(glm::vec3(-0.1f), glm::vec3(0.1f))}};
      plate.nodes = {vvrt::test::GltfNode{}};
      plate.nodes[0].mesh = 0;
      plate.writeGlb((dir / "gizmo_plate.glb").string());
      MeshPlacement m;
      m.file = (dir / "gizmo_plate.glb").string();
      m.transform.translation = glm::vec3(0.3f, 0.0f, 0.0f);
      scene.meshes.push_back(m);
    }
    start({1280, 800}, scene);
  }
  engine::GizmoRay rayThrough(glm::vec3 p) const { return {eye_, glm::normalize(p - eye_)}; }
  engine::GizmoFrame gizmoFrame() {
    const std::optional<engine::GizmoFrame> f = ui_->gizmo().frame(*live_, view_);
    EXPECT_TRUE(f.has_value());
    return f.value_or(engine::GizmoFrame{});
  }
  // Presses on the handle at `from` (world), drags to `to` and lets go.
  void dragGizmo(glm::vec3 from, glm::vec3 to) {
    GizmoTool& g = ui_->gizmo();
    ASSERT_TRUE(g.press(*live_, view_, rayThrough(from))) << "no handle under the pointer";
    EXPECT_TRUE(g.dragging());
    for (int i = 1; i <= 4; ++i) g.drag(*live_, rayThrough(glm::mix(from, to, float(i) / 4.0f)));
    g.release();
    EXPECT_FALSE(g.dragging());
  }
  glm::vec3 onRing(const engine::GizmoFrame& f, int axis, float degrees) const {
    const float a = glm::radians(degrees), r = engine::GizmoLayout::kRingRadius * f.size;
    return f.origin + r * (std::cos(a) * f.axes[(axis + 1) % 3] + std::sin(a) * f.axes[(axis + 2) % 3]);
  }
  bool withMesh_ = false;
  glm::vec3 eye_{0.35f, 0.25f, 4.0f};
  engine::View view_ = engine::pinholeView(eye_, glm::vec3(0.0f), glm::vec3(0, 1, 0), 30.0f, glm::ivec2(640, 600));
};

TEST_F(Gizmo, ItMovesTurnsAndScalesTheVolumeAndUndoesADrag) {
  if (IsSkipped()) return;
  GizmoTool& g = ui_->gizmo();
  EXPECT_FALSE(g.frame(*live_, view_)) << "the gizmo starts off";
  g.setMode(engine::GizmoMode::Move);
  engine::GizmoFrame f = gizmoFrame();
  EXPECT_EQ(f.origin, glm::vec3(0.0f));
  // About 90 pixels long on the screen.
  EXPECT_NEAR(f.size / engine::gizmoWorldPerPixel(view_.view, view_.projection, 600.0f, f.origin), 90.0f, 1.0f);
  const std::uint64_t traces = live_->session.traceCount();
  // Along X by 0.2.
  dragGizmo(f.origin + 0.6f * f.size * f.axes[0], f.origin + (0.6f * f.size + 0.2f) * f.axes[0]);
  const ModelTransform& m = live_->session.scene().model;
  EXPECT_NEAR(m.translation.x, 0.2f, 2e-3f);
  EXPECT_NEAR(m.translation.y, 0.0f, 1e-6f);
  live_->session.records();
  EXPECT_GT(live_->session.traceCount(), traces) << "the virtual screen's rays were not traced again";
  // A scene file saves where it went.
  EXPECT_NEAR(sceneFromJson(sceneToJson(live_->session.scene()), "saved").model.translation.x, 0.2f, 2e-3f);
  // Turned a quarter about Z, then twice its size.
  g.setMode(engine::GizmoMode::Turn);
  f = gizmoFrame();
  dragGizmo(onRing(f, 2, 20.0f), onRing(f, 2, 110.0f));
  EXPECT_NEAR(live_->session.scene().model.rotationDegrees.z, 90.0f, 0.5f);
  g.setMode(engine::GizmoMode::Scale);
  f = gizmoFrame();
  dragGizmo(f.origin + 0.7f * f.size * f.axes[1], f.origin + 1.4f * f.size * f.axes[1]);
  EXPECT_NEAR(live_->session.scene().model.scale, 2.0f, 0.02f);
  EXPECT_EQ(g.undoCount(), 3u);
  // Undo, drag by drag.
  ASSERT_TRUE(g.undo(*live_));
  EXPECT_NEAR(live_->session.scene().model.scale, 1.0f, 1e-6f);
  ASSERT_TRUE(g.undo(*live_));
  EXPECT_NEAR(live_->session.scene().model.rotationDegrees.z, 0.0f, 1e-4f);
  ASSERT_TRUE(g.undo(*live_));
  EXPECT_EQ(live_->session.scene().model.translation, glm::vec3(0.0f));
  EXPECT_FALSE(g.undo(*live_));
  // A press beside every handle does not start a drag.
  g.setMode(engine::GizmoMode::Move);
  EXPECT_FALSE(g.press(*live_, view_, rayThrough(glm::vec3(0.5f, 0.5f, 0.0f))));
}

TEST_F(Gizmo, ItMovesAndTurnsTheVirtualCameraAndScalesItsScreen) {
  if (IsSkipped()) return;
  GizmoTool& g = ui_->gizmo();
  g.setTarget(GizmoTarget::VirtualCamera);
  g.setMode(engine::GizmoMode::Move);
  const Camera before = live_->session.scene().virtualScreen.camera;
  engine::GizmoFrame f = gizmoFrame();
  EXPECT_EQ(f.origin, before.eye);
  dragGizmo(f.origin + 0.6f * f.size * f.axes[1], f.origin + (0.6f * f.size + 0.1f) * f.axes[1]);
  const Camera moved = live_->session.scene().virtualScreen.camera;
  EXPECT_NEAR(moved.eye.y - before.eye.y, 0.1f, 2e-3f);
  EXPECT_NEAR(moved.target.y - before.target.y, 0.1f, 2e-3f) << "the camera moves whole, looking the same way";
  g.setMode(engine::GizmoMode::Turn);
  f = gizmoFrame();
  dragGizmo(onRing(f, 1, 30.0f), onRing(f, 1, 60.0f));  // 30° about Y, through the eye
  const Camera turned = live_->session.scene().virtualScreen.camera;
  EXPECT_NEAR(glm::length(turned.eye - moved.eye), 0.0f, 1e-5f);
  const float cosTurn = glm::dot(glm::normalize(turned.target - turned.eye), glm::normalize(moved.target - moved.eye));
  EXPECT_NEAR(glm::degrees(std::acos(std::min(1.0f, cosTurn))), 30.0f, 1.0f);
  g.setMode(engine::GizmoMode::Scale);
  f = gizmoFrame();
  const float distance = live_->session.scene().virtualScreen.screenDistance;
  dragGizmo(f.origin + 0.8f * f.size * f.axes[0], f.origin + 0.4f * f.size * f.axes[0]);
  EXPECT_NEAR(live_->session.scene().virtualScreen.screenDistance, 0.5f * distance, 0.01f * distance);
}

TEST_F(Gizmo, TheToolbarAddsAClipPlaneAndBoxWhichTheGizmoMovesTurnsAndResizes) {
  if (IsSkipped()) return;
  GizmoTool& g = ui_->gizmo();
  headless_->click(*ui_, *frame_, item("Gizmo/Move").centre());
  idle(1);
  EXPECT_EQ(g.mode(), engine::GizmoMode::Move);
  g.setTarget(GizmoTarget::ClipPlane);
  idle(2);
  EXPECT_FALSE(g.frame(*live_, view_)) << "no clip plane yet";
  headless_->click(*ui_, *frame_, item("Gizmo/Add").centre());
  idle(1);
  ASSERT_EQ(live_->session.scene().render.clipPlanes.size(), 1u);
  const std::uint64_t traces = live_->session.traceCount();
  engine::GizmoFrame f = gizmoFrame();
  const ClipPlane p0 = live_->session.scene().render.clipPlanes[0];
  EXPECT_FALSE(f.move[0] || f.move[1]) << "a plane moves along its normal only";
  // Down along its normal by 0.4: the kept half-space shrinks by as much.
  dragGizmo(f.origin + 0.6f * f.size * f.axes[2], f.origin + (0.6f * f.size - 0.4f) * f.axes[2]);
  const ClipPlane p1 = live_->session.scene().render.clipPlanes[0];
  EXPECT_NEAR(p1.offset / glm::length(p1.normal), p0.offset / glm::length(p0.normal) - 0.4f, 3e-3f);
  live_->session.records();
  EXPECT_GT(live_->session.traceCount(), traces);
  // Turned 30° about its first in-plane axis.
  g.setMode(engine::GizmoMode::Turn);
  f = gizmoFrame();
  dragGizmo(onRing(f, 0, 10.0f), onRing(f, 0, 40.0f));
  const ClipPlane p2 = live_->session.scene().render.clipPlanes[0];
  EXPECT_NEAR(glm::degrees(std::acos(glm::dot(glm::normalize(p2.normal), glm::normalize(p1.normal)))), 30.0f, 1.0f);
  // The clip box: added around the volume, then half as wide along its X.
  g.setTarget(GizmoTarget::ClipBox);
  g.setMode(engine::GizmoMode::Scale);
  idle(2);
  headless_->click(*ui_, *frame_, item("Gizmo/Add").centre());
  idle(1);
  ASSERT_TRUE(live_->session.scene().render.clipBox.has_value());
  const ClipBox b0 = *live_->session.scene().render.clipBox;
  f = gizmoFrame();
  dragGizmo(f.origin + 0.8f * f.size * f.axes[0], f.origin + 0.4f * f.size * f.axes[0]);
  const ClipBox b1 = *live_->session.scene().render.clipBox;
  EXPECT_NEAR(b1.max.x - b1.min.x, 0.5f * (b0.max.x - b0.min.x), 0.01f);
  EXPECT_NEAR(b1.max.y - b1.min.y, b0.max.y - b0.min.y, 1e-5f);
  // The gizmo is drawn with the box's outline.
  engine::GeometryList drawn;
  EXPECT_TRUE(g.geometry(*live_, view_, drawn));
  EXPECT_EQ(drawn.boxEdges.size(), 1u);
  EXPECT_EQ(drawn.boxes.size(), 3u);  // the scale cubes
  // Scene files save both.
  const Scene saved = sceneFromJson(sceneToJson(live_->session.scene()), "saved");
  EXPECT_EQ(saved.render.clipBox->max.x, b1.max.x);
  EXPECT_NEAR(saved.render.clipPlanes[0].offset, p2.offset, 1e-5f);
}

class GizmoMesh : public Gizmo {
 protected:
  void SetUp() override {
    withMesh_ = true;
    Gizmo::SetUp();
  }
};

TEST_F(GizmoMesh, ItMovesAMeshAndItsPlacementAndUndoes) {
  if (IsSkipped()) return;
  GizmoTool& g = ui_->gizmo();
  g.setMode(engine::GizmoMode::Move);
  g.nextTarget(*live_);  // the virtual camera
  g.nextTarget(*live_);  // mesh 1
  ASSERT_EQ(g.target(), GizmoTarget::Mesh);
  EXPECT_EQ(g.targetName(), "mesh 1");
  const glm::vec3 lo = live_->meshes()[0].boundsMin();
  engine::GizmoFrame f = gizmoFrame();
  EXPECT_NEAR(glm::length(f.origin - glm::vec3(0.3f, 0.0f, 0.0f)), 0.0f, 1e-5f);
  dragGizmo(f.origin + 0.6f * f.size * f.axes[2], f.origin + (0.6f * f.size + 0.15f) * f.axes[2]);
  EXPECT_NEAR(live_->meshes()[0].boundsMin().z - lo.z, 0.15f, 3e-3f);
  EXPECT_NEAR(live_->session.scene().meshes[0].transform.translation.z, 0.15f, 3e-3f) << "Save would not keep it";
  g.setMode(engine::GizmoMode::Scale);
  f = gizmoFrame();
  dragGizmo(f.origin + 0.6f * f.size * f.axes[0], f.origin + 1.2f * f.size * f.axes[0]);
  EXPECT_NEAR(live_->session.scene().meshes[0].transform.scale, 2.0f, 0.02f);
  const glm::vec3 size = live_->meshes()[0].boundsMax() - live_->meshes()[0].boundsMin();
  EXPECT_NEAR(size.x, 0.4f, 0.01f);
  ASSERT_TRUE(g.undo(*live_));
  ASSERT_TRUE(g.undo(*live_));
  EXPECT_NEAR(glm::length(live_->meshes()[0].boundsMin() - lo), 0.0f, 1e-5f);
  EXPECT_EQ(live_->session.scene().meshes[0].transform.translation, glm::vec3(0.3f, 0.0f, 0.0f));
  // Past the last mesh: the clip plane and box are skipped while there are none.
  g.nextTarget(*live_);
  EXPECT_EQ(g.target(), GizmoTarget::Volume);
}

TEST_F(HelpAndSupersample, AFourKMonitorsContentScaleMakesThePanelsLarger) {
  start();
  if (IsSkipped()) return;
  const ItemRect settings1 = item("Window/Settings");
  headless_->layer().makeCurrent();
  const float font1 = ImGui::GetFontSize();
  TearDown();
  // The same layout on a 4K-like display at a forced content scale of 2.
  HeadlessPanels::start({2560, 1600}, sphereScene(), 2.0f);
  if (IsSkipped()) return;
  headless_->layer().makeCurrent();
  EXPECT_FLOAT_EQ(ImGui::GetFontSize(), 2.0f * font1);
  EXPECT_EQ(headless_->layer().contentScale(), 2.0f);
  const ItemRect settings2 = item("Window/Settings");
  // Twice as wide within a few pixels: the column is as wide as the tab names need, and the
  // font at 30 px is not exactly twice the 15 px one, nor are the pixels of rounding.
  EXPECT_NEAR(settings2.max.x - settings2.min.x, 2.0f * (settings1.max.x - settings1.min.x), 12.0f);
  const glm::vec4 free = ui_->freeRect();
  EXPECT_GE((free.z - free.x) * (free.w - free.y), 0.2f * 2560.0f * 1600.0f);
  headless_->savePng((test::outputDir("ui") / "content_scale_2_2560x1600.png").string());
}

TEST_F(HelpAndSupersample, ThePanelLayoutIsKeptAndRestoredForTheSameDisplay) {
  start();
  if (IsSkipped()) return;
  // Move the transfer function's window up by its title bar, close the tutorial, pick a gizmo.
  const ItemRect tf = item("Window/Transfer function");
  const glm::vec2 title(tf.min.x + 80.0f, tf.min.y + 8.0f);
  headless_->drag(*ui_, *frame_, title, title + glm::vec2(-30.0f, -120.0f), 8);
  idle(2);
  const ItemRect moved = item("Window/Transfer function");
  ASSERT_LT(moved.min.y, tf.min.y - 60.0f) << "the drag did not move the window";
  ui_->setPanelOpen(Panel::Tutorial, false);
  ui_->gizmo().setMode(engine::GizmoMode::Turn);
  idle(2);
  headless_->layer().makeCurrent();
  const std::string kept = ui_->layoutState(glm::vec2(1280, 800));
  TearDown();
  start();
  if (IsSkipped()) return;
  headless_->layer().makeCurrent();
  std::string why;
  // Not for another screen: the default layout fits it better.
  EXPECT_FALSE(ui_->restoreLayoutState(kept, glm::vec2(1920, 1080), why));
  EXPECT_NE(why.find("1280x800"), std::string::npos) << why;
  EXPECT_FALSE(ui_->restoreLayoutState("{\"version\": 1, \"display\": \"big\"}", glm::vec2(1280, 800), why));
  EXPECT_FALSE(ui_->restoreLayoutState("not json", glm::vec2(1280, 800), why));
  ASSERT_TRUE(ui_->restoreLayoutState(kept, glm::vec2(1280, 800), why)) << why;
  idle(2);
  const ItemRect back = item("Window/Transfer function");
  EXPECT_NEAR(back.min.x, moved.min.x, 0.5f);
  EXPECT_NEAR(back.min.y, moved.min.y, 0.5f);
  EXPECT_FALSE(ui_->panelOpen(Panel::Tutorial));
  EXPECT_EQ(ui_->gizmo().mode(), engine::GizmoMode::Turn);
}

}  // namespace
}  // namespace vvrt::ui
