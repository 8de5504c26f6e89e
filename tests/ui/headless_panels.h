// The fixture the headless panel tests share (test_ui_panels, test_ui_classroom,
// test_ui_help_supersample): an OSMesa context with the panels (HeadlessUi), a LiveScene on a
// small builtin sphere (or a given scene), the TeachingUi and its UiFrame; idle frames, and the
// rectangles of the widgets by their keys. Header-only, for tests (ctest builds test_*.cpp only).
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <optional>
#include <string>

#include "vvrt/engine/session/live_scene.h"
#include "vvrt/raycast/scene.h"
#include "vvrt/ui/headless_ui.h"
#include "vvrt/ui/teaching_ui.h"

namespace vvrt::ui::fixtures {

// The 24³ builtin sphere with its TF (the panels' tests' default scene).
inline Scene sphereScene() {
  Scene scene;
  scene.volume.source = "builtin:sphere";
  scene.volume.builtinDims = glm::ivec3(24);
  scene.transferFunction = TransferFunction::preset("sphere");
  return scene;
}

class HeadlessPanels : public ::testing::Test {
 protected:
  // Skips (GTEST_SKIP) without headless GL: check IsSkipped() after it. `uiScale` is the
  // monitor's content scale the panels are laid out for (1: none).
  void start(glm::ivec2 size, const Scene& scene = sphereScene(), float uiScale = 1.0f) {
    std::string error;
    headless_ = HeadlessUi::create(size, error, uiScale);
    if (!headless_) GTEST_SKIP() << "no headless GL: " << error;
    live_ = std::make_unique<engine::LiveScene>(scene, std::make_shared<const Volume>(loadSceneVolume(scene.volume)));
    live_->animation.setSettings({false});
    UiOptions options;
    options.assetDir = VVRT_SOURCE_DIR "/assets";
    options.unicode = headless_->layer().unicodeFont();
    ui_ = std::make_unique<TeachingUi>(options);
    frame_ = std::make_unique<UiFrame>(UiFrame{*live_});
    frame_->displaySize = glm::vec2(size);
    frame_->renderScale = &renderScale_;
    idle();
  }
  void TearDown() override {
    ui_.reset();  // its texture before the context
    live_.reset();
    headless_.reset();
  }

  void idle(int frames = 3, std::optional<Panel> single = std::nullopt) {
    ScriptedInput in;
    for (int i = 0; i < frames; ++i) headless_->frame(*ui_, *frame_, in, single);
  }
  ItemRect item(const std::string& key) {
    const std::optional<ItemRect> r = ui_->item(key);
    EXPECT_TRUE(r.has_value()) << "no item " << key;
    return r.value_or(ItemRect{});
  }
  glm::vec2 at(const std::string& key) {
    const std::optional<ItemRect> r = ui_->item(key);
    EXPECT_TRUE(r.has_value()) << "no item " << key;
    return r ? r->centre() : glm::vec2(-1);
  }

  float renderScale_ = 1.0f;
  std::unique_ptr<HeadlessUi> headless_;
  std::unique_ptr<engine::LiveScene> live_;
  std::unique_ptr<TeachingUi> ui_;
  std::unique_ptr<UiFrame> frame_;
};

}  // namespace vvrt::ui::fixtures
