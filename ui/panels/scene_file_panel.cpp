// The scene file tab: the whole state saved to or loaded from a scene file (the volume loads on
// the dataset's worker; the rest applies once it is there, TeachingUi::pollWorkers).
#include <imgui.h>
#include <imgui_stdlib.h>

#include "vvrt/engine/input/orbit_controller.h"
#include "vvrt/engine/session/live_scene.h"
#include "vvrt/ui/panels/panel_util.h"
#include "vvrt/ui/teaching_ui.h"

namespace vvrt::ui {

void TeachingUi::sceneFilePanel(UiFrame& frame) {
  engine::LiveScene& live = frame.live;
  ImGui::TextWrapped("The whole state (volume, transfer function, settings, cameras, virtual screen) as a scene file.");
  ImGui::SetNextItemWidth(-1);
  ImGui::InputText("##scene path", &sceneFile_.path);
  note("Scene/Path");
  tip("The scene file to save to or load from (JSON, docs/scene-format.md).");
  if (ImGui::Button("Save scene")) {
    try {
      Scene s = live.session.scene();
      if (frame.orbit) s.camera = frame.orbit->camera();
      saveScene(sceneFile_.path, s);
      setMessage("Saved " + sceneFile_.path, false);
    } catch (const std::exception& e) {
      setMessage(e.what(), true);
    }
  }
  note("Scene/Save");
  tip("Write the whole state to the file.");
  ImGui::SameLine();
  ImGui::BeginDisabled(dataset_.task.active());
  if (ImGui::Button("Load scene")) {
    try {
      Scene s = loadScene(sceneFile_.path);
      dataset_.pendingScene = s;
      loadVolume(s.volume);
    } catch (const std::exception& e) {
      setMessage(e.what(), true);
    }
  }
  note("Scene/Load");
  tip("Read the file and load its volume on the worker; its settings apply once the volume is there.");
  ImGui::EndDisabled();
  if (dataset_.task.active()) {
    ImGui::ProgressBar(dataset_.task.progress(), ImVec2(-70, 0));
    ImGui::SameLine();
    if (ImGui::Button("Cancel##scene")) dataset_.task.cancel();
    tip("Stop loading; the current scene stays.");
  }
  messageLine(message_, messageIsError_);
}

}  // namespace vvrt::ui
