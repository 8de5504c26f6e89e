// The transfer-function editor panel on ui/model's TransferFunctionEditor: the volume's
// histogram under the TF's opacity curve, a colour bar, control points to select (click), add
// (double-click), drag and remove (right-click), a labelled row per point (density, colour,
// alpha; in a short panel the selected point's controls on one line instead), presets and JSON
// save/load. Edits reach the session at the end of the frame (TeachingUi::endPanels).
#include <algorithm>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "vvrt/engine/session/live_scene.h"
#include "vvrt/ui/panels/panel_util.h"
#include "vvrt/ui/teaching_ui.h"

namespace vvrt::ui {

void TeachingUi::tfEditorPanel(UiFrame& frame) {
  engine::TeachingSession& s = frame.live.session;
  ImGui::Checkbox("Log scale", &tfPanel_.histogram.logScale);
  note("TF/Log scale");
  helpMarker("Histogram bar heights ∝ log(1 + count): rare densities become visible.");
  ImGui::SameLine();
  ImGui::Checkbox("Hide low densities", &tfPanel_.histogram.hideLowDensities);
  note("TF/Hide low densities");
  helpMarker("Leave out the bins below 0.07 (mostly empty space), so the rest fill the plot.");

  // The plot: x = density 0..1, y = alpha 0..1.
  const float labelWidth = 34.0f;
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float plotW = std::max(120.0f, avail.x - labelWidth - 4.0f);
  // Below the plot: the colour bar, its labels, the buttons, the file's row and the points. Where
  // the table would show fewer than its header and three rows (a short panel: the default
  // layout's bottom strip at 1280x800 and 1920x1080), the selected point's controls take one
  // line instead (selectedPointLine), and the plot the height left, so nothing needs scrolling.
  const float row = ImGui::GetFrameHeightWithSpacing();
  const float below = 12.0f + ImGui::GetStyle().ItemSpacing.y + ImGui::GetTextLineHeightWithSpacing() + 2.0f * row;
  const float tableMinimum = row * float(1 + std::min(3, int(tfPanel_.editor.size())));
  float plotH = std::clamp(avail.y * 0.38f, 64.0f, 170.0f);
  const bool pointLine = avail.y - plotH - below < tableMinimum;
  if (pointLine) plotH = std::clamp(avail.y - below - row, 48.0f, 170.0f);
  ImGui::Dummy(ImVec2(labelWidth, 0));
  ImGui::SameLine(0, 0);
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("tf plot", ImVec2(plotW, plotH),
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight);
  note("TF/plot");
  const bool hovered = ImGui::IsItemHovered();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 end(origin.x + plotW, origin.y + plotH);
  dl->AddRectFilled(origin, end, IM_COL32(28, 30, 36, 255));
  // Histogram bars.
  const HistogramView hv = histogramView(s.volume().histogram(), tfPanel_.histogram);
  const std::vector<float> bars = hv.barHeights(plotH);
  const float binW = plotW / float(std::max<std::size_t>(1, bars.size()));
  for (std::size_t i = 0; i < bars.size(); ++i) {
    if (bars[i] <= 0) continue;
    const float x0 = origin.x + float(i) * binW;
    dl->AddRectFilled(ImVec2(x0, end.y - bars[i]), ImVec2(x0 + std::max(1.0f, binW), end.y),
                      IM_COL32(95, 100, 115, 255));
  }
  if (tfPanel_.histogram.hideLowDensities && hv.firstShownBin > 0) {
    const float x = origin.x + float(hv.firstShownBin) * binW;
    dl->AddRectFilled(origin, ImVec2(x, end.y), IM_COL32(0, 0, 0, 70));
  }
  // Grid lines at quarter densities and alphas.
  for (int k = 1; k < 4; ++k) {
    const float fx = origin.x + plotW * float(k) / 4.0f, fy = origin.y + plotH * float(k) / 4.0f;
    dl->AddLine(ImVec2(fx, origin.y), ImVec2(fx, end.y), IM_COL32(255, 255, 255, 25));
    dl->AddLine(ImVec2(origin.x, fy), ImVec2(end.x, fy), IM_COL32(255, 255, 255, 25));
  }
  const TfPanel panel{plotW, plotH};
  const std::vector<ControlPoint>& pts = tfPanel_.editor.points();
  // The opacity curve through the points, extended flat to both ends (clamped outside them).
  std::vector<ImVec2> line;
  auto toScreen = [&](float d, float a) {
    const glm::vec2 p = panel.toPixels(d, a);
    return ImVec2(origin.x + p.x, origin.y + p.y);
  };
  if (!pts.empty()) line.push_back(toScreen(0.0f, pts.front().rgba.w));
  for (const ControlPoint& p : pts) line.push_back(toScreen(p.density, p.rgba.w));
  if (!pts.empty()) line.push_back(toScreen(1.0f, pts.back().rgba.w));
  dl->AddPolyline(line.data(), int(line.size()), IM_COL32(255, 255, 255, 220), 0, 2.0f);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const ImVec2 c = toScreen(pts[i].density, pts[i].rgba.w);
    const bool sel = int(i) == tfPanel_.selectedPoint;
    dl->AddCircleFilled(c, sel ? 7.0f : 6.0f, colourU32(glm::vec3(pts[i].rgba)));
    dl->AddCircle(c, sel ? 8.0f : 6.5f, sel ? IM_COL32(255, 215, 90, 255) : IM_COL32(255, 255, 255, 255), 0,
                  sel ? 2.5f : 1.5f);
    // The number above and right of its point, or left of it where it would leave the plot (a
    // point at density 1 sits on the right edge, and the panel clipped its number there).
    const std::string label = std::to_string(i + 1);
    const float labelW = ImGui::CalcTextSize(label.c_str()).x;
    const float labelX = c.x + 7.0f + labelW > end.x ? c.x - 7.0f - labelW : c.x + 7.0f;
    dl->AddText(ImVec2(labelX, c.y - 18), IM_COL32(230, 230, 230, 255), label.c_str());
  }
  dl->AddRect(origin, end, IM_COL32(120, 120, 130, 255));
  // Axis labels.
  dl->AddText(ImVec2(origin.x - labelWidth, origin.y - 2), IM_COL32(200, 200, 200, 255), "α 1");
  dl->AddText(ImVec2(origin.x - labelWidth, end.y - 14), IM_COL32(200, 200, 200, 255), "α 0");

  // Interaction: press on a point selects it and a drag moves it; double-click on empty space adds one; right-click
  // on a point removes it.
  const ImGuiIO& io = ImGui::GetIO();
  const glm::vec2 cursor(io.MousePos.x - origin.x, io.MousePos.y - origin.y);
  if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
    const int hit = tfPanel_.editor.pickPixels(cursor, panel, 9.0f);
    if (hit >= 0) {
      tfPanel_.selectedPoint = hit;
      tfPanel_.editor.beginDrag(hit);
      tfPanel_.dragging = true;
      const ControlPoint& grabbed = pts[std::size_t(hit)];
      tfPanel_.grabOffset = panel.fromPixels(cursor) - glm::vec2(grabbed.density, grabbed.rgba.w);
    }
  }
  // Only once the mouse has moved since the press: a click selects the point and leaves it where it is.
  if (tfPanel_.dragging && ImGui::IsMouseDragging(ImGuiMouseButton_Left, 0.5f)) {
    const glm::vec2 da = panel.fromPixels(cursor) - tfPanel_.grabOffset;
    tfPanel_.editor.dragTo(da.x, da.y);
  }
  if (tfPanel_.dragging && !ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
    tfPanel_.editor.endDrag();
    tfPanel_.dragging = false;
  }
  if (hovered && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left) &&
      tfPanel_.editor.pickPixels(cursor, panel, 9.0f) < 0) {
    const glm::vec2 da = panel.fromPixels(cursor);
    const int added = tfPanel_.editor.addPoint(da.x, da.y);
    if (added >= 0) tfPanel_.selectedPoint = added;
  }
  if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Right)) {
    const int hit = tfPanel_.editor.pickPixels(cursor, panel, 9.0f);
    if (hit >= 0 && tfPanel_.editor.removePoint(hit)) tfPanel_.selectedPoint = -1;
  }
  if (hovered && !tfPanel_.dragging) {
    const glm::vec2 da = panel.fromPixels(cursor);
    const int bin = std::clamp(int(da.x * float(std::max<std::size_t>(1, s.volume().histogram().size()))), 0,
                               int(s.volume().histogram().size()) - 1);
    const std::uint64_t count = s.volume().histogram().empty() ? 0 : s.volume().histogram()[std::size_t(bin)];
    ImGui::SetTooltip(
        "density %.3f, alpha %.2f\n%llu voxels in this bin\ndouble-click: add a point, right-click a point: remove it",
        da.x, da.y, static_cast<unsigned long long>(count));
  }
  // The colour bar: TF(d).rgb over density, premultiplied-looking with its alpha over a dark strip.
  ImGui::Dummy(ImVec2(labelWidth, 0));
  ImGui::SameLine(0, 0);
  const ImVec2 barOrigin = ImGui::GetCursorScreenPos();
  ImGui::Dummy(ImVec2(plotW, 12));
  const TransferFunction& tf = tfPanel_.editor.transferFunction();
  const int steps = 128;
  for (int i = 0; i < steps; ++i) {
    const glm::vec4 c = tf.evaluate((float(i) + 0.5f) / float(steps));
    const float x0 = barOrigin.x + plotW * float(i) / float(steps),
                x1 = barOrigin.x + plotW * float(i + 1) / float(steps);
    dl->AddRectFilled(ImVec2(x0, barOrigin.y), ImVec2(x1, barOrigin.y + 12), colourU32(glm::vec3(c)));
  }
  dl->AddText(ImVec2(barOrigin.x - labelWidth, barOrigin.y - 2), IM_COL32(200, 200, 200, 255), "rgb");
  ImGui::Dummy(ImVec2(labelWidth, 0));
  ImGui::SameLine(0, 0);
  ImGui::TextDisabled("density 0");
  ImGui::SameLine(labelWidth + plotW - 50);
  ImGui::TextDisabled("1");

  // The buttons above the point table, which takes what is left: in a short panel they stay
  // in sight and the table scrolls.
  const bool addPoint = ImGui::Button("Add point");
  note("TF/Add point");
  tip("A new point after the selected one (or at density 0.5) with the colour and alpha already there; or "
      "double-click in the plot.");
  if (addPoint) {
    const int added = tfPanel_.editor.addPoint(
        tfPanel_.selectedPoint >= 0
            ? std::min(1.0f, tfPanel_.editor.points()[std::size_t(tfPanel_.selectedPoint)].density + 0.05f)
            : 0.5f);
    if (added >= 0) tfPanel_.selectedPoint = added;
  }
  ImGui::SameLine();
  ImGui::BeginDisabled(!tfPanel_.editor.canUndo());
  if (ImGui::Button("Undo")) tfPanel_.editor.undo();
  note("TF/Undo");
  tip("Take back the last change to the transfer function (a whole drag is one change).");
  ImGui::EndDisabled();
  ImGui::SameLine();
  // Presets.
  const std::vector<std::string> presets = TransferFunction::presetNames();
  if (tfPanel_.preset.empty()) tfPanel_.preset = TransferFunctionEditor::presetForDataset(s.scene().volume.source);
  // As wide as the longest preset's name needs ("Preset: sphe" was cut at 1280x800), while Reset
  // and the "(?)" still fit beside it (at 1280x800 the row fills the panel to the pixel).
  const ImGuiStyle& style = ImGui::GetStyle();
  float longest = 0.0f;
  for (const std::string& p : presets) longest = std::max(longest, ImGui::CalcTextSize(("Preset: " + p).c_str()).x);
  const float besides = ImGui::CalcTextSize("Reset").x + ImGui::CalcTextSize("(?)").x + 2.0f * style.FramePadding.x +
                        style.ItemInnerSpacing.x + style.ItemSpacing.x;
  ImGui::SetNextItemWidth(std::min(longest + 2.0f * style.FramePadding.x + ImGui::GetFrameHeight() + 2.0f,
                                   std::max(6.0f * ImGui::GetFontSize(), ImGui::GetContentRegionAvail().x - besides)));
  if (ImGui::BeginCombo("##preset", ("Preset: " + tfPanel_.preset).c_str())) {
    for (const std::string& p : presets) {
      if (ImGui::Selectable(p.c_str(), p == tfPanel_.preset)) {
        tfPanel_.preset = p;
        const EditorResult r = tfPanel_.editor.applyPreset(p);
        setMessage(r.ok ? "Preset " + p : r.message, !r.ok);
        messageOwner_ = Panel::TransferFunction;
      }
    }
    ImGui::EndCombo();
  }
  note("TF/preset");
  tip("Replace the transfer function by a preset.");
  ImGui::SameLine(0.0f, style.ItemInnerSpacing.x);  // Reset belongs to the box
  if (ImGui::Button("Reset")) tfPanel_.editor.applyPresetForDataset(s.scene().volume.source);
  note("TF/Dataset's preset");
  tip("Back to the transfer function this dataset comes with (its preset).");
  helpMarker(
      "Control points: each gives a density its colour and its alpha (the opacity of a slab one voxel thick). "
      "Between points the function is linear; outside them it keeps the first and last values. In the plot: drag "
      "a point, double-click to add one, right-click a point to remove it.");

  // One labelled row per control point where the panel has room (see pointLine above). A short
  // panel had only the table's header in sight, so a teacher scrolled it to recolour a point.
  if (pointLine) {
    selectedPointLine();
    tfFileRow();
    return;
  }
  tfFileRow();
  if (ImGui::BeginTable("points", 5, ImGuiTableFlags_SizingFixedFit | ImGuiTableFlags_RowBg | ImGuiTableFlags_ScrollY,
                        ImVec2(0, ImGui::GetContentRegionAvail().y))) {
    ImGui::TableSetupColumn("#");
    ImGui::TableSetupColumn("density", ImGuiTableColumnFlags_WidthStretch);
    ImGui::TableSetupColumn("colour");
    ImGui::TableSetupColumn("alpha", ImGuiTableColumnFlags_WidthStretch);
    ImGui::TableSetupColumn("");
    ImGui::TableSetupScrollFreeze(0, 1);
    ImGui::TableHeadersRow();
    int remove = -1;
    for (int i = 0; i < int(tfPanel_.editor.size()); ++i) {
      ImGui::PushID(i);
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      if (ImGui::Selectable(std::to_string(i + 1).c_str(), tfPanel_.selectedPoint == i)) tfPanel_.selectedPoint = i;
      tip("Select this point (its circle in the plot gets a yellow ring).");
      ImGui::TableNextColumn();
      ImGui::SetNextItemWidth(-1);
      pointDensity(i);
      ImGui::TableNextColumn();
      pointColour(i);
      ImGui::TableNextColumn();
      ImGui::SetNextItemWidth(-1);
      pointAlpha(i);
      ImGui::TableNextColumn();
      if (pointRemove(i)) remove = i;
      ImGui::PopID();
    }
    ImGui::EndTable();
    if (remove >= 0 && tfPanel_.editor.removePoint(remove)) tfPanel_.selectedPoint = -1;
  }
}

// The selected point's controls on one line (a short panel's stand-in for the table), or how to
// select one.
void TeachingUi::selectedPointLine() {
  const int i = tfPanel_.selectedPoint;
  if (i < 0 || i >= int(tfPanel_.editor.size())) {
    ImGui::TextDisabled("Click a point in the plot to edit it here.");
    note("TF/select a point");
    tip("The table of every point needs a taller panel: drag the panel's top edge up.");
    return;
  }
  const ImGuiStyle& style = ImGui::GetStyle();
  const std::string label = "Point " + std::to_string(i + 1);
  ImGui::AlignTextToFramePadding();
  ImGui::TextUnformatted(label.c_str());
  ImGui::SameLine();
  // The two sliders share what the label, the colour swatch and the remove button leave.
  const float fixed = ImGui::GetFrameHeight() + ImGui::CalcTextSize("remove").x + 2.0f * style.FramePadding.x +
                      3.0f * style.ItemSpacing.x;
  const float slider = std::max(3.0f * ImGui::GetFontSize(), (ImGui::GetContentRegionAvail().x - fixed) * 0.5f);
  ImGui::PushID(i);
  ImGui::SetNextItemWidth(slider);
  pointDensity(i);
  ImGui::SameLine();
  pointColour(i);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(slider);
  pointAlpha(i);
  ImGui::SameLine();
  const bool remove = pointRemove(i);
  ImGui::PopID();
  if (remove && tfPanel_.editor.removePoint(i)) tfPanel_.selectedPoint = -1;
}

// One control of point i each (the table's columns and the one-line editor share them, with
// the same note keys, so a test or the help finds them in either).
void TeachingUi::pointDensity(int i) {
  ControlPoint p = tfPanel_.editor.points()[std::size_t(i)];
  if (ImGui::SliderFloat("##d", &p.density, 0.0f, 1.0f, "d %.3f")) tfPanel_.editor.setDensity(i, p.density);
  note("TF/point " + std::to_string(i + 1) + "/density");
  tip("The density this point sits at (it never passes its neighbours). Ctrl+click to type.");
}

void TeachingUi::pointColour(int i) {
  glm::vec3 rgb(tfPanel_.editor.points()[std::size_t(i)].rgba);
  if (ImGui::ColorEdit3("##c", &rgb.x, ImGuiColorEditFlags_NoInputs | ImGuiColorEditFlags_NoTooltip))
    tfPanel_.editor.setColor(i, rgb);
  note("TF/point " + std::to_string(i + 1) + "/colour");
  tip("The colour c at this density: click to change it.");
}

void TeachingUi::pointAlpha(int i) {
  ControlPoint p = tfPanel_.editor.points()[std::size_t(i)];
  if (ImGui::SliderFloat("##a", &p.rgba.w, 0.0f, 1.0f, "α %.3f")) tfPanel_.editor.setAlpha(i, p.rgba.w);
  note("TF/point " + std::to_string(i + 1) + "/alpha");
  tip("The opacity o at this density: of a slab one voxel thick. Ctrl+click to type.");
}

bool TeachingUi::pointRemove(int i) {
  ImGui::BeginDisabled(tfPanel_.editor.size() <= TransferFunctionEditor::kMinPoints);
  const bool pressed = ImGui::SmallButton("remove");
  note("TF/point " + std::to_string(i + 1) + "/remove");
  tip("Remove this point (or right-click it in the plot); at least one point stays.");
  ImGui::EndDisabled();
  return pressed;
}

// The JSON file's path with Save and Load, and the panel's own messages.
void TeachingUi::tfFileRow() {
  ImGui::SetNextItemWidth(std::max(80.0f, ImGui::GetContentRegionAvail().x - 110));
  ImGui::InputText("##tf path", &tfPanel_.path);
  note("TF/path");
  tip("The JSON file Save writes and Load reads.");
  // A button that runs the editor's file action and says what came of it in this panel.
  const auto fileButton = [&](const char* label, const char* done, auto action, const char* what) {
    ImGui::SameLine();
    if (ImGui::Button(label)) {
      const EditorResult r = action(tfPanel_.path);
      setMessage(r.ok ? done + tfPanel_.path : r.message, !r.ok);
      messageOwner_ = Panel::TransferFunction;
    }
    note(std::string("TF/") + label);
    tip(what);
  };
  fileButton(
      "Save", "Saved ", [&](const std::string& path) { return tfPanel_.editor.save(path); },
      "Write the transfer function to the file as JSON.");
  fileButton(
      "Load", "Loaded ", [&](const std::string& path) { return tfPanel_.editor.load(path); },
      "Read a transfer function from the file (a bad file keeps the current one and says why).");
  // Only its own messages (a load elsewhere reports in the settings).
  if (messageOwner_ == Panel::TransferFunction) messageLine(message_, messageIsError_);
}

}  // namespace vvrt::ui
