// Small ImGui helpers the panels share: a "(?)" tooltip, colours, a labelled value.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <imgui.h>

namespace vvrt::ui {

inline void helpMarker(const char* text) {
  ImGui::SameLine();
  ImGui::TextDisabled("(?)");
  if (ImGui::IsItemHovered()) {
    ImGui::BeginTooltip();
    ImGui::PushTextWrapPos(ImGui::GetFontSize() * 30.0f);
    ImGui::TextUnformatted(text);
    ImGui::PopTextWrapPos();
    ImGui::EndTooltip();
  }
}

// A tooltip for the last item while the mouse rests on it (not while it is being dragged).
inline void tip(const char* text) {
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled) && !ImGui::IsItemActive()) {
    ImGui::BeginTooltip();
    ImGui::PushTextWrapPos(ImGui::GetFontSize() * 30.0f);
    ImGui::TextUnformatted(text);
    ImGui::PopTextWrapPos();
    ImGui::EndTooltip();
  }
}

// The width a row of label-right widgets leaves its control when `longest` is the longest label
// in the group (plus room for a "(?)" marker): use as SetNextItemWidth(-labelRoom(...)).
inline float labelRoom(const char* longest, bool marker = true) {
  const ImGuiStyle& st = ImGui::GetStyle();
  float w = ImGui::CalcTextSize(longest).x + st.ItemInnerSpacing.x + 4.0f;
  if (marker) w += ImGui::CalcTextSize("(?)").x + st.ItemSpacing.x;
  // The control keeps at least 40 % of the row.
  return std::min(w, 0.6f * ImGui::GetContentRegionAvail().x);
}

// Text wrapped at spaces only, to the window's width. ImGui's own wrapping also breaks after
// '.' and ',', which cuts a number in two ("0." / "1600"); here a word (a number, "(0.12,") is
// never split, only moved to the next line whole.
inline void wrappedText(const std::string& text) {
  const float right = ImGui::GetCursorPosX() + ImGui::GetContentRegionAvail().x;
  const float space = ImGui::CalcTextSize(" ").x;
  const float left = ImGui::GetCursorPosX();
  std::size_t start = 0;
  bool first = true;
  ImGui::BeginGroup();
  while (start <= text.size()) {
    std::size_t end = text.find(' ', start);
    if (end == std::string::npos) end = text.size();
    if (end > start) {
      const char* b = text.data() + start;
      const char* e = text.data() + end;
      const float w = ImGui::CalcTextSize(b, e).x;
      if (!first) {
        ImGui::SameLine(0.0f, space);
        if (ImGui::GetCursorPosX() + w > right && ImGui::GetCursorPosX() > left + 1.0f) {
          ImGui::NewLine();
        }
      }
      ImGui::TextUnformatted(b, e);
      first = false;
    }
    start = end + 1;
  }
  ImGui::EndGroup();
}

// Pieces (formulas) side by side while they fit the window's width, each kept whole on one line
// (one wider than the whole line wraps at its spaces), separated by `gap` pixels.
inline void flowPieces(const std::vector<std::string>& pieces, float gap) {
  const float left = ImGui::GetCursorPosX();
  const float right = left + ImGui::GetContentRegionAvail().x;
  bool first = true;
  for (const std::string& p : pieces) {
    const float w = ImGui::CalcTextSize(p.c_str()).x;
    if (!first) {
      ImGui::SameLine(0.0f, gap);
      if (ImGui::GetCursorPosX() + w > right) ImGui::NewLine();
    }
    if (w > right - left) wrappedText(p);
    else ImGui::TextUnformatted(p.c_str());
    first = false;
  }
}

inline float clamp01(float v) { return std::isfinite(v) ? std::clamp(v, 0.0f, 1.0f) : 0.0f; }

inline ImU32 colourU32(glm::vec3 c, float alpha = 1.0f) {
  return ImGui::ColorConvertFloat4ToU32(ImVec4(clamp01(c.x), clamp01(c.y), clamp01(c.z), clamp01(alpha)));
}

inline const ImVec4 kErrorColour(1.0f, 0.45f, 0.4f, 1.0f);
inline const ImVec4 kOkColour(0.45f, 0.9f, 0.5f, 1.0f);
inline const glm::vec4 kHighlightColour(1.0f, 0.2f, 0.85f, 1.0f);  // the selected sample in the 3D view (magenta)
inline const ImVec4 kAccentColour(1.0f, 0.85f, 0.35f, 1.0f);

inline void messageLine(const std::string& text, bool error) {
  if (text.empty()) return;
  ImGui::PushStyleColor(ImGuiCol_Text, error ? kErrorColour : kOkColour);
  ImGui::TextWrapped("%s", text.c_str());
  ImGui::PopStyleColor();
}

}  // namespace vvrt::ui
