// The help: every key and mouse control of the window, read from the tables the keys act from
// (the window's, engine/desktop/desktop_keys.h; the gizmo's, gizmo_tool.h; the other extensions',
// DesktopContext::extensionKeys: the headset's M, X, C), and every control of the panels with its
// tooltip, as the panels registered them (TeachingUi::tip). Nothing here is a hand-written list, so it cannot drift
// from what the keys and controls do.
#include <map>
#include <string>
#include <vector>

#include <imgui.h>

#include "vvrt/engine/desktop/desktop_keys.h"
#include "vvrt/ui/gizmo_tool.h"
#include "vvrt/ui/panels/panel_util.h"
#include "vvrt/ui/teaching_ui.h"

namespace vvrt::ui {

namespace {

// Two columns, the first as wide as its longest entry, the second wrapped.
template <class Rows>
void twoColumns(const char* id, const char* left, const char* right, const Rows& rows) {
  if (!ImGui::BeginTable(id, 2, ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV | ImGuiTableFlags_SizingFixedFit))
    return;
  ImGui::TableSetupColumn(left, ImGuiTableColumnFlags_WidthFixed);
  ImGui::TableSetupColumn(right, ImGuiTableColumnFlags_WidthStretch);
  ImGui::TableHeadersRow();
  for (const auto& [a, b] : rows) {
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(a.c_str());
    ImGui::TableNextColumn();
    ImGui::TextWrapped("%s", b.c_str());
  }
  ImGui::EndTable();
}

// The panels' note() prefixes, as the panels' titles say them.
std::string groupTitle(const std::string& prefix) {
  static const std::map<std::string, std::string> titles = {{"Controls", "Settings ▸ Ray caster"},
                                                            {"Camera", "Settings ▸ Camera"},
                                                            {"Image", "Settings ▸ Image"},
                                                            {"Performance", "Settings ▸ Performance"},
                                                            {"Scene", "Settings ▸ Scene"},
                                                            {"TF", "Transfer function"},
                                                            {"Preview", "Render preview"},
                                                            {"Ray", "Ray calculation"},
                                                            {"Tutorial", "Tutorial"},
                                                            {"Gizmo", "3D view ▸ Gizmo"}};
  const auto it = titles.find(prefix);
  return it != titles.end() ? it->second : prefix;
}

}  // namespace

void TeachingUi::helpPanel(UiFrame& frame) {
  wrappedText(
      "Keys and the mouse act on the 3D view while the pointer is outside the panels (and no text field has "
      "the keyboard). Every panel control also explains itself when the mouse rests on it.");
  if (ImGui::CollapsingHeader("Mouse and moving the view", ImGuiTreeNodeFlags_DefaultOpen)) {
    std::vector<std::pair<std::string, std::string>> rows;
    for (const engine::PointerBinding& b : engine::desktopPointerTable()) rows.emplace_back(b.input, b.action);
    rows.emplace_back("left drag on a gizmo handle",
                      "move, turn or scale what the gizmo holds (the toolbar over the 3D view, or G, T, Z and V)");
    twoColumns("pointer", "input", "does", rows);
    note("Help/pointer table");
  }
  if (ImGui::CollapsingHeader("Keys", ImGuiTreeNodeFlags_DefaultOpen)) {
    std::vector<std::pair<std::string, std::string>> rows;
    for (const engine::KeyBinding& b : engine::desktopKeyTable()) rows.emplace_back(b.label, b.action);
    for (const GizmoKey& k : gizmoKeyTable()) rows.emplace_back(k.label, k.action);
    if (frame.extensionKeys) {
      for (const engine::KeyHelp& k : *frame.extensionKeys) rows.emplace_back(k.label, k.action);
    }
    helpKeys_ = rows;
    twoColumns("keys", "key", "does", rows);
    note("Help/key table");
  }
  if (ImGui::CollapsingHeader("Panel controls", ImGuiTreeNodeFlags_DefaultOpen)) {
    // Grouped by panel, in the order the keys sort (each group's controls by name).
    std::map<std::string, std::vector<std::pair<std::string, std::string>>> groups;
    for (const auto& [key, text] : controlHelp_) {
      const std::size_t slash = key.find('/');
      const std::string prefix = slash == std::string::npos ? key : key.substr(0, slash);
      const std::string name = slash == std::string::npos ? key : key.substr(slash + 1);
      groups[prefix].emplace_back(name, text);
    }
    for (const auto& [prefix, rows] : groups) {
      const std::string title = groupTitle(prefix);
      if (ImGui::TreeNodeEx(title.c_str(), ImGuiTreeNodeFlags_DefaultOpen)) {
        twoColumns(prefix.c_str(), "control", "does", rows);
        ImGui::TreePop();
      }
    }
    note("Help/controls");
  }
}

}  // namespace vvrt::ui
