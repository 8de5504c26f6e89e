// ctest-labels: xr gl window
// The panels in the headset: the menu button shows the UI on a quad in the world, in front of the
// viewer; it is drawn into the submitted eye images; and while the pointing hand aims at it, its
// select belongs to the panel, not to the virtual screen behind it (the same aim without the
// panel selects that pixel). Against the project's OpenXR test runtime, under the validation
// layer, with the window's UI extension and the headset extension in one frame loop.
#include <gtest/gtest.h>

#include "vvrt/tests/support/lsan_mesa.h"

#define GLM_ENABLE_EXPERIMENTAL
#include <cstdio>

#include <glm/gtx/quaternion.hpp>

#include "vvrt/engine/desktop/desktop_app.h"
#include "vvrt/engine/scene/teaching_scene.h"
#include "vvrt/raycast/image.h"
#include "vvrt/raycast/procedural.h"
#include "vvrt/tests/xr/xr_app_fixture.h"
#include "vvrt/ui/desktop_ui_extension.h"
#include "vvrt/xr/room_placement.h"
#include "vvrt/xr/xr_extension.h"
#include "vvrt/xr/xr_math.h"

namespace vvrt::xr {
namespace {

using nlohmann::json;
using test::pose;
using test::sphereScene;
using test::sphereVolume;

struct PanelRun {
  XrStatus status;
  bool panelShown = false;
};

class XrWorldPanel : public test::XrRuntimeTest {
 protected:
  // The right hand (and the head, looking the same way) 1.5 m in front of virtual-screen pixel
  // `pixel`, aiming at it; select held over frames 8–10; the menu button pressed at frame 3 when
  // `menu`. 14 frames.
  PanelRun run(const Scene& scene, glm::ivec2 pixel, bool menu) {
    // Where the app will stand the scene in the room (a pure function of the scene).
    Scene placed = scene;
    const glm::mat4 world = placeInRoom(placed, glm::vec3(1.0f), glm::vec3(0, 1, 0), RoomLayout{}, true, true);
    const glm::mat4 stageFromWorld = glm::inverse(world);
    const glm::vec3 centre = glm::vec3(engine::screenPixelTransform(placed.virtualScreen, pixel.x, pixel.y)[3]);
    const glm::vec3 beside = glm::vec3(world * glm::vec4(0.15f, 1.4f, -0.1f, 1.0f));
    const glm::vec3 dirWorld = glm::normalize(centre - beside);
    const glm::vec3 from = centre - 1.5f * dirWorld;  // the panel (0.75 m away) lies between
    const glm::vec3 direction = glm::vec3(stageFromWorld * glm::vec4(dirWorld, 0.0f));
    const glm::quat aim = glm::rotation(glm::vec3(0, 0, -1), glm::normalize(direction));
    const glm::vec3 at = glm::vec3(stageFromWorld * glm::vec4(from, 1.0f));
    auto right = [&](bool select, bool menuDown) {
      return json{{"grip", pose(at, aim)}, {"aim", pose(at, aim)}, {"select", select}, {"menu", menuDown}};
    };
    useScript(
        {{"interaction_profile", "/interaction_profiles/khr/simple_controller"},
         {"view", {{"size", {160, 120}}}},
         {"keyframes",
          {{{"frame", 0}, {"head", pose(at, aim)}, {"left", {{"present", false}}}, {"right", right(false, false)}},
           {{"frame", 3}, {"right", right(false, menu)}},
           {{"frame", 4}, {"right", right(false, false)}},
           {{"frame", 8}, {"right", right(true, false)}},
           {{"frame", 11}, {"right", right(false, false)}}}}});
    engine::DesktopOptions d;
    d.frames = 14;
    d.windowSize = glm::ivec2(320, 200);
    d.animate = false;
    XrExtension xr;
    ui::DesktopUiExtension panels(ui::UiOptions{});
    PanelRun r;
    const engine::DesktopResult desktop = engine::runDesktop(scene, sphereVolume(), d, {&xr, &panels});
    EXPECT_TRUE(desktop.opened) << desktop.error;
    r.status = xr.status();
    r.panelShown = panels.worldPanelShown();
    return r;
  }
};

TEST_F(XrWorldPanel, TheMenuButtonShowsThePanelInTheEyesAndItTakesTheSelectFromTheSceneBehindIt) {
  const Scene scene = sphereScene();
  const glm::ivec2 pixel(1, 1);

  // Without the panel the aim selects the pixel (the control).
  const PanelRun bare = run(scene, pixel, false);
  ASSERT_TRUE(bare.status.everRan);
  EXPECT_FALSE(bare.panelShown);
  ASSERT_TRUE(bare.status.selectedPixel) << "the control selected nothing";
  EXPECT_EQ(*bare.status.selectedPixel, pixel);
  int w = 0, h = 0;
  const std::string last = (dir_ / "dump" / "frame_0013_eye_0.png").string();
  const std::vector<std::uint8_t> before = readPngRgb8(last, w, h);
  ASSERT_EQ(w, 160);

  // With it: shown, in the eye images, and the select is the panel's.
  std::filesystem::remove_all(dir_ / "dump");
  std::filesystem::create_directories(dir_ / "dump");
  const PanelRun shown = run(scene, pixel, true);
  ASSERT_TRUE(shown.status.everRan);
  EXPECT_TRUE(shown.status.panelVisible);
  EXPECT_TRUE(shown.panelShown);
  EXPECT_FALSE(shown.status.selectedPixel.has_value()) << "the select went through the panel to the screen";
  const std::vector<std::uint8_t> after = readPngRgb8(last, w, h);
  ASSERT_EQ(after.size(), before.size());
  // The panel faces the viewer 0.75 m ahead: it covers the middle of the eye image.
  int changed = 0, total = 0;
  for (int y = h / 3; y < 2 * h / 3; ++y) {
    for (int x = w / 3; x < 2 * w / 3; ++x) {
      const std::size_t i = (std::size_t(y) * std::size_t(w) + std::size_t(x)) * 3;
      const int d = std::abs(int(after[i]) - int(before[i])) + std::abs(int(after[i + 1]) - int(before[i + 1])) +
                    std::abs(int(after[i + 2]) - int(before[i + 2]));
      changed += d > 30 ? 1 : 0;
      ++total;
    }
  }
  EXPECT_GT(changed, total * 6 / 10) << changed << " of " << total << " middle pixels changed";
  EXPECT_TRUE(validationErrors().empty());
}

}  // namespace
}  // namespace vvrt::xr
