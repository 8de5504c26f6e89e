// The gizmo's toolbar over the 3D view's bottom left corner: its mode (off, move, turn, scale, as
// the keys G, T and Z), what it holds (the volume, the virtual camera, each mesh, the clip plane,
// the clip box; V steps through them), Add for a clip plane or box not there yet, and Undo of the
// last drag (Ctrl+Z). The gizmo itself is ui/gizmo_tool.h; the window feeds it the mouse.
#include <string>

#include <imgui.h>

#include "vvrt/engine/session/live_scene.h"
#include "vvrt/ui/panels/panel_util.h"
#include "vvrt/ui/teaching_ui.h"

namespace vvrt::ui {

void TeachingUi::gizmoToolbar(UiFrame& frame) {
  engine::LiveScene& live = frame.live;
  // The bottom left corner: the frame rate has the top right, and a narrow view has no room for
  // both along its top.
  ImGui::SetNextWindowPos(ImVec2(freeRect_.x + 8.0f, freeRect_.w - 8.0f), ImGuiCond_Always, ImVec2(0.0f, 1.0f));
  ImGui::SetNextWindowBgAlpha(0.75f);
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove |
                                 ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings |
                                 ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav;
  if (!ImGui::Begin("##gizmo toolbar", nullptr, flags)) {
    ImGui::End();
    return;
  }
  using engine::GizmoMode;
  const std::pair<GizmoMode, const char*> modes[] = {
      {GizmoMode::Off, "Off"}, {GizmoMode::Move, "Move"}, {GizmoMode::Turn, "Turn"}, {GizmoMode::Scale, "Scale"}};
  const char* tips[] = {"No gizmo: a left drag in the 3D view orbits.",
                        "Arrows: drag one to move what the gizmo holds along it (G).",
                        "Rings: drag one to turn what the gizmo holds about its axis (T).",
                        "Cubes: drag one to scale what the gizmo holds; the clip box along that axis (Z)."};
  ImGui::TextUnformatted("Gizmo");
  for (int i = 0; i < 4; ++i) {
    ImGui::SameLine();
    if (ImGui::RadioButton(modes[i].second, gizmo_.mode() == modes[i].first)) gizmo_.setMode(modes[i].first);
    note(std::string("Gizmo/") + modes[i].second);
    tip(tips[i]);
  }
  // What it holds.
  ImGui::SetNextItemWidth(ImGui::CalcTextSize("virtual camera__").x + ImGui::GetFrameHeight());
  const std::string current = gizmo_.targetName();
  if (ImGui::BeginCombo("##gizmo target", current.c_str())) {
    const auto option = [&](GizmoTarget t, int mesh, const std::string& name) {
      const bool selected = gizmo_.target() == t && (t != GizmoTarget::Mesh || gizmo_.meshIndex() == mesh);
      if (ImGui::Selectable(name.c_str(), selected)) gizmo_.setTarget(t, mesh);
      note("Gizmo/target " + name);
    };
    option(GizmoTarget::Volume, 0, "volume");
    option(GizmoTarget::VirtualCamera, 0, "virtual camera");
    for (int m = 0; m < int(live.meshes().size()); ++m) option(GizmoTarget::Mesh, m, "mesh " + std::to_string(m + 1));
    option(GizmoTarget::ClipPlane, 0, "clip plane");
    option(GizmoTarget::ClipBox, 0, "clip box");
    ImGui::EndCombo();
  }
  note("Gizmo/Target");
  tip("What the gizmo holds: the volume, the virtual camera, a mesh, the clip plane or the clip box (V: the next).");
  ImGui::SameLine();
  ImGui::BeginDisabled(gizmo_.undoCount() == 0);
  if (ImGui::Button("Undo")) gizmo_.undo(live);
  note("Gizmo/Undo");
  tip("Put back what the last gizmo drag moved (Ctrl+Z).");
  ImGui::EndDisabled();
  if (!gizmo_.targetExists(live)) {
    const GizmoTarget t = gizmo_.target();
    if (t == GizmoTarget::ClipPlane || t == GizmoTarget::ClipBox) {
      if (ImGui::Button(t == GizmoTarget::ClipPlane ? "Add a clip plane" : "Add a clip box")) {
        RenderSettings r = live.session.scene().render;
        // Above the volume (facing the scene's up), or around the whole volume: nothing is cut yet.
        const glm::vec3 c = live.session.scene().model.translation;
        const glm::vec3 half = 0.5f * live.session.volume().worldExtent() * live.session.scene().model.scale;
        const glm::vec3 up = live.session.up();
        if (t == GizmoTarget::ClipPlane)
          r.clipPlanes.insert(r.clipPlanes.begin(), ClipPlane{up, glm::dot(up, c) + glm::length(half)});
        else r.clipBox = ClipBox{c - half, c + half, glm::vec3(0.0f)};
        if (r.clipPlanes.size() > std::size_t(kMaxClipPlanes)) r.clipPlanes.pop_back();
        applySettings(frame, r);
      }
      note("Gizmo/Add");
      tip("Add it where it cuts nothing yet; then drag the gizmo to cut into the volume.");
    } else {
      ImGui::TextDisabled("no %s", current.c_str());
    }
  }
  noteWindow("Gizmo");
  ImGui::End();
}

}  // namespace vvrt::ui
