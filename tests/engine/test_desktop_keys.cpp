// ctest-labels: unit
// The desktop window's shortcut table: one binding per key, and the bindings do what their
// labels say, within the bounds the window keeps (no GL, no window: the table's actions are
// applied to a LiveScene directly).
#include <gtest/gtest.h>

#include <memory>
#include <set>
#include <string>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "vvrt/engine/desktop/desktop_keys.h"
#include "vvrt/raycast/procedural.h"

namespace vvrt::engine {
namespace {

const KeyBinding& bindingFor(int key) {
  for (const KeyBinding& b : desktopKeyTable()) {
    if (b.key == key) return b;
  }
  throw std::runtime_error("no binding for key " + std::to_string(key));
}

// The state a frame's shortcuts change, as the window builds it.
struct Frame {
  explicit Frame(const Scene& scene)
      : live(scene, std::make_shared<const Volume>(makeBuiltinVolume("sphere", glm::ivec3(8)))), orbit(scene.camera),
        render(scene.render), animation(live.animation.settings()) {}
  void press(int key) {
    KeyActionTarget target{render, animation, live, orbit, start, renderScale, close};
    bindingFor(key).apply(target);
  }
  LiveScene live;
  OrbitController orbit;
  RenderSettings render;
  RayAnimationSettings animation;
  Camera start;
  float renderScale = 1.0f;
  bool close = false;
};

Scene smallScene() {
  Scene s;
  s.volume.source = "builtin:sphere";
  s.volume.builtinDims = glm::ivec3(8);
  s.virtualScreen.width = 2;
  s.virtualScreen.height = 2;
  return s;
}

TEST(DesktopKeys, EveryKeyIsBoundOnceAndDescribed) {
  std::set<int> keys;
  for (const KeyBinding& b : desktopKeyTable()) {
    EXPECT_TRUE(keys.insert(b.key).second) << "key " << b.label << " is bound twice";
    EXPECT_NE(std::string(b.label), "");
    EXPECT_NE(std::string(b.action), "");
    EXPECT_NE(b.apply, nullptr) << b.label;
  }
  EXPECT_TRUE(keys.count(GLFW_KEY_ESCAPE));
}

TEST(DesktopKeys, SettingsKeysChangeTheFrameCopyWithinTheirBounds) {
  Frame f(smallScene());
  f.press(GLFW_KEY_3);
  EXPECT_EQ(f.render.compositing, Compositing::Maximum);
  const bool ert = f.render.earlyTermination;
  f.press(GLFW_KEY_E);
  EXPECT_EQ(f.render.earlyTermination, !ert);
  for (int i = 0; i < 40; ++i) f.press(GLFW_KEY_EQUAL);
  EXPECT_FLOAT_EQ(f.render.stepVoxels, 64.0f);
  for (int i = 0; i < 80; ++i) f.press(GLFW_KEY_KP_SUBTRACT);
  EXPECT_FLOAT_EQ(f.render.stepVoxels, 0.0625f);
  for (int i = 0; i < 30; ++i) f.press(GLFW_KEY_RIGHT_BRACKET);
  EXPECT_FLOAT_EQ(f.render.opacityCutoff, 1.0f);
  for (int i = 0; i < 30; ++i) f.press(GLFW_KEY_COMMA);
  EXPECT_FLOAT_EQ(f.render.isoValue, 0.0f);
  // The session keeps its settings until the window applies the frame's copy.
  EXPECT_NE(f.live.session.scene().render.compositing, Compositing::Maximum);
}

TEST(DesktopKeys, ViewAnimationScaleAndCloseKeys) {
  Frame f(smallScene());
  const bool preview = f.live.sceneOptions.showPreview;
  f.press(GLFW_KEY_P);
  EXPECT_EQ(f.live.sceneOptions.showPreview, !preview);
  const RayAnimationMode mode = f.animation.mode;
  f.press(GLFW_KEY_S);
  EXPECT_NE(f.animation.mode, mode);
  f.press(GLFW_KEY_S);
  EXPECT_EQ(f.animation.mode, mode);
  f.press(GLFW_KEY_9);
  f.press(GLFW_KEY_9);
  f.press(GLFW_KEY_9);
  EXPECT_FLOAT_EQ(f.renderScale, 0.25f);
  f.press(GLFW_KEY_0);
  EXPECT_FLOAT_EQ(f.renderScale, 0.5f);
  EXPECT_FALSE(f.close);
  f.press(GLFW_KEY_ESCAPE);
  EXPECT_TRUE(f.close);
}

}  // namespace
}  // namespace vvrt::engine
