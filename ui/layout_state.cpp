// The panel layout kept between runs (issue 11: "the layout is saved with the state"): where
// the user put and sized each panel window (Dear ImGui's own ini text, which it writes and reads
// from memory), which panels are open, and the display size and content scale it was made for. A
// layout made for another size or scale is not restored: the default layout for the new one fits
// it better than windows placed for another screen. The gizmo's mode and target go with it.
#include <cmath>

#include <imgui.h>
#include <nlohmann/json.hpp>

#include "vvrt/ui/teaching_ui.h"

namespace vvrt::ui {

namespace {
constexpr int kLayoutVersion = 1;
float layoutScale() { return ImGui::GetStyle().WindowPadding.x / 8.0f; }  // as teaching_ui.cpp's uiScale
}  // namespace

void TeachingUi::setPanelOpen(Panel p, bool open) { open_[p] = open; }

std::string TeachingUi::layoutState(glm::vec2 display) const {
  nlohmann::json j;
  j["version"] = kLayoutVersion;
  j["display"] = {display.x, display.y};
  j["scale"] = layoutScale();
  nlohmann::json open = nlohmann::json::object();
  for (Panel p : allPanels()) {
    if (p != Panel::Help) open[toString(p)] = panelOpen(p);  // the help is asked for, not kept
  }
  j["open"] = open;
  j["gizmo"] = {
      {"mode", engine::toString(gizmo_.mode())}, {"target", toString(gizmo_.target())}, {"mesh", gizmo_.meshIndex()}};
  j["imgui"] = ImGui::SaveIniSettingsToMemory();
  return j.dump(1);
}

bool TeachingUi::restoreLayoutState(const std::string& text, glm::vec2 display, std::string& why) {
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    why = "not JSON";
    return false;
  }
  if (j.value("version", 0) != kLayoutVersion) {
    why = "version " + std::to_string(j.value("version", 0)) + ", not " + std::to_string(kLayoutVersion);
    return false;
  }
  const nlohmann::json& d = j.contains("display") ? j["display"] : nlohmann::json();
  if (!d.is_array() || d.size() != 2 || !d[0].is_number() || !d[1].is_number() || !j["imgui"].is_string() ||
      !j.value("open", nlohmann::json()).is_object() || !j.value("scale", nlohmann::json()).is_number()) {
    why = "a field is missing or of the wrong type (display, scale, open, imgui)";
    return false;
  }
  if (std::abs(d[0].get<float>() - display.x) > 0.5f || std::abs(d[1].get<float>() - display.y) > 0.5f) {
    why = "made for " + std::to_string(d[0].get<int>()) + "x" + std::to_string(d[1].get<int>()) + ", not " +
          std::to_string(int(display.x)) + "x" + std::to_string(int(display.y));
    return false;
  }
  if (std::abs(j["scale"].get<float>() - layoutScale()) > 1e-3f) {
    why = "made for another content scale";
    return false;
  }
  const std::string ini = j["imgui"].get<std::string>();
  ImGui::LoadIniSettingsFromMemory(ini.c_str(), ini.size());
  for (Panel p : allPanels()) {
    const nlohmann::json& open = j["open"];
    if (p != Panel::Help && open.contains(toString(p)) && open[toString(p)].is_boolean())
      open_[p] = open[toString(p)].get<bool>();
  }
  if (j.contains("gizmo") && j["gizmo"].is_object()) {
    const nlohmann::json& g = j["gizmo"];
    const std::string mode = g.value("mode", std::string()), target = g.value("target", std::string());
    for (engine::GizmoMode m :
         {engine::GizmoMode::Off, engine::GizmoMode::Move, engine::GizmoMode::Turn, engine::GizmoMode::Scale}) {
      if (mode == engine::toString(m)) gizmo_.setMode(m);
    }
    for (GizmoTarget t : {GizmoTarget::Volume, GizmoTarget::VirtualCamera, GizmoTarget::Mesh, GizmoTarget::ClipPlane,
                          GizmoTarget::ClipBox}) {
      const nlohmann::json& mesh = g.contains("mesh") ? g["mesh"] : nlohmann::json();
      if (target == toString(t)) gizmo_.setTarget(t, mesh.is_number_integer() ? mesh.get<int>() : 0);
    }
  }
  return true;
}

}  // namespace vvrt::ui
