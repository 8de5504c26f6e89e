// ctest-labels: ui gl
// Issue 11's later points in the panels (headless, 1280×800): the help lists every key of the
// window's table and the panels' controls (also those of tabs not opened yet) and opens with F1's
// flag; the frame rate shows over the 3D view; a super-sampled screen's pixel shows its k² rays
// and one click puts another in the table; the voxel grid is drawn along the selected ray.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "vvrt/engine/session/live_scene.h"
#include "vvrt/raycast/procedural.h"
#include "vvrt/raycast/tracer.h"
#include "vvrt/tests/support/lsan_mesa.h"
#include "vvrt/tests/support/test_output.h"
#include "vvrt/ui/headless_ui.h"
#include "vvrt/ui/teaching_ui.h"

namespace vvrt::ui {
namespace {

Scene sphereScene() {
  Scene scene;
  scene.volume.source = "builtin:sphere";
  scene.volume.builtinDims = glm::ivec3(24);
  scene.transferFunction = TransferFunction::preset("sphere");
  scene.render.stepVoxels = 2.0f;
  return scene;
}

class HelpAndSupersample : public ::testing::Test {
 protected:
  void start(glm::ivec2 size = {1280, 800}) {
    std::string error;
    headless_ = HeadlessUi::create(size, error);
    if (!headless_) GTEST_SKIP() << "no headless GL: " << error;
    const Scene scene = sphereScene();
    live_ = std::make_unique<engine::LiveScene>(scene, std::make_shared<const Volume>(loadSceneVolume(scene.volume)));
    live_->animation.setSettings({false});
    UiOptions options;
    options.assetDir = VVRT_SOURCE_DIR "/assets";
    options.unicode = headless_->layer().unicodeFont();
    ui_ = std::make_unique<TeachingUi>(options);
    frame_ = std::make_unique<UiFrame>(UiFrame{*live_});
    frame_->displaySize = glm::vec2(size);
    idle();
  }
  void TearDown() override {
    ui_.reset();
    live_.reset();
    headless_.reset();
  }
  void idle(int frames = 3) {
    ScriptedInput in;
    for (int i = 0; i < frames; ++i) headless_->frame(*ui_, *frame_, in);
  }
  ItemRect item(const std::string& key) {
    const std::optional<ItemRect> r = ui_->item(key);
    EXPECT_TRUE(r.has_value()) << "no item " << key;
    return r.value_or(ItemRect{});
  }
  std::unique_ptr<HeadlessUi> headless_;
  std::unique_ptr<engine::LiveScene> live_;
  std::unique_ptr<TeachingUi> ui_;
  std::unique_ptr<UiFrame> frame_;
};

TEST_F(HelpAndSupersample, TheHelpOpensWithF1AndListsTheKeysAndEveryPanelsControls) {
  start();
  if (IsSkipped()) return;
  EXPECT_FALSE(ui_->panelOpen(Panel::Help));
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

}  // namespace
}  // namespace vvrt::ui
