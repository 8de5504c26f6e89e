// The render preview (the virtual screen's image from the session's records, point-filtered:
// one rectangle per pixel, hover outline, click selects) and the ray calculation panel on
// ui/model's RayCalculation: the formula and its symbols, the termination rule, the table of
// samples with the termination row, and for a selected row its trilinear interpolation.
#include <algorithm>
#include <array>
#include <cstdio>

#include <imgui.h>

#include "vvrt/engine/session/live_scene.h"
#include "vvrt/ui/panels/panel_util.h"
#include "vvrt/ui/teaching_ui.h"

namespace vvrt::ui {

std::array<float, kRayTableColumns> rayTableColumnWidths() {
  // The numbers are never negative (densities are normalised to [0, 1]; t is ahead of the camera).
  const float pad = 2.0f * ImGui::GetStyle().CellPadding.x;
  const float swatch = 12.0f + ImGui::GetStyle().ItemSpacing.x;
  const float num4 = ImGui::CalcTextSize("0.0000").x;
  return {ImGui::CalcTextSize("000").x + pad,
          ImGui::CalcTextSize("00.000").x,
          num4,
          12.0f,
          num4,
          num4,
          swatch + ImGui::CalcTextSize("0.000 0.000 0.000").x,
          num4};
}

float rayTableWidth() {
  float w = 0.0f;
  for (float c : rayTableColumnWidths()) w += c + 2.0f * ImGui::GetStyle().CellPadding.x + 1.0f;  // + the border
  return w;
}

namespace {
std::string fmt3(glm::vec3 v, int digits = 3) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.*f, %.*f, %.*f", digits, double(v.x), digits, double(v.y), digits, double(v.z));
  return buf;
}
}  // namespace

void TeachingUi::previewPanel(UiFrame& frame) {
  engine::LiveScene& live = frame.live;
  engine::TeachingSession& s = live.session;
  const std::vector<RayRecord>& records = s.records();
  const VirtualScreen& vs = s.scene().virtualScreen;
  const int k = vs.supersample;
  if (k == 1)
    ImGui::TextWrapped("The virtual camera's image, %d×%d pixels, one ray each. Click a pixel to follow its ray.",
                       vs.width, vs.height);
  else
    ImGui::TextWrapped(
        "The virtual camera's image, %d×%d pixels, %d×%d rays each (their mean). Click a pixel to "
        "follow its rays.",
        vs.width, vs.height, k, k);
  // As large as the panel allows (a 3×3 screen gets big cells), the selection beside it when
  // the panel is wide, else below.
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float sideInfo = 150.0f;
  const bool beside = avail.x - sideInfo > avail.y - ImGui::GetFrameHeightWithSpacing();
  const float room = std::max(32.0f, beside ? std::min(avail.x - sideInfo, avail.y - 4.0f)
                                            : std::min(avail.x, avail.y - ImGui::GetFrameHeightWithSpacing() - 4.0f));
  const float cell = std::max(2.0f, std::floor(room / float(std::max(vs.width, vs.height))));
  const ImVec2 size(cell * float(vs.width), cell * float(vs.height));
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("preview", size);
  note("Preview/image");
  const bool hovered = ImGui::IsItemHovered();
  const bool clicked = ImGui::IsItemClicked(ImGuiMouseButton_Left);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const bool complete =
      records.size() == std::size_t(vs.width) * std::size_t(vs.height) * std::size_t(superSampleCount(k));
  const auto pixelColour = [&](int px, int py) {
    return complete ? superSampledPixel(records, superSampleIndex(vs.width, px, py, k, 0), k) : glm::vec3(0.1f);
  };
  for (int py = 0; py < vs.height; ++py) {
    for (int px = 0; px < vs.width; ++px) {
      const glm::vec3 c = pixelColour(px, py);
      const ImVec2 a(origin.x + float(px) * cell, origin.y + float(py) * cell);
      dl->AddRectFilled(a, ImVec2(a.x + cell, a.y + cell), colourU32(c));
      // Each pixel's coordinates where there is room: which pixel is which, at a glance.
      if (cell >= 36.0f) {
        char xy[24];
        std::snprintf(xy, sizeof xy, "%d,%d", px, py);
        const float lum = 0.3f * c.x + 0.59f * c.y + 0.11f * c.z;
        dl->AddText(ImVec2(a.x + 3, a.y + 2), lum > 0.55f ? IM_COL32(0, 0, 0, 150) : IM_COL32(255, 255, 255, 130), xy);
      }
      items_["Preview/pixel " + std::to_string(px) + "," + std::to_string(py)] =
          ItemRect{{a.x, a.y}, {a.x + cell, a.y + cell}};
    }
  }
  // The grid between the pixels: a screen of 3×3 dark pixels still shows its 9 cells.
  if (cell >= 6.0f) {
    const ImU32 gridColour = IM_COL32(128, 128, 140, 160);
    for (int px = 0; px <= vs.width; ++px) {
      const float x = origin.x + float(px) * cell;
      dl->AddLine(ImVec2(x, origin.y), ImVec2(x, origin.y + size.y), gridColour);
    }
    for (int py = 0; py <= vs.height; ++py) {
      const float y = origin.y + float(py) * cell;
      dl->AddLine(ImVec2(origin.x, y), ImVec2(origin.x + size.x, y), gridColour);
    }
  }
  if (hovered) {
    const ImVec2 m = ImGui::GetIO().MousePos;
    const int px = std::clamp(int((m.x - origin.x) / cell), 0, vs.width - 1);
    const int py = std::clamp(int((m.y - origin.y) / cell), 0, vs.height - 1);
    const ImVec2 a(origin.x + float(px) * cell, origin.y + float(py) * cell);
    dl->AddRect(a, ImVec2(a.x + cell, a.y + cell), IM_COL32(255, 255, 255, 255), 0, 0, 2.0f);
    if (complete) {
      const glm::vec3 p = pixelColour(px, py);
      ImGui::SetTooltip("pixel (%d, %d)\nP = (%.3f, %.3f, %.3f)%s\nclick: show how its colour is computed", px, py,
                        double(p.x), double(p.y), double(p.z), k > 1 ? ", the mean of its rays" : "");
    }
    if (clicked) selectPixel(frame, glm::ivec2(px, py));
  }
  if (beside) {
    ImGui::SameLine();
    ImGui::BeginGroup();
    ImGui::PushTextWrapPos(ImGui::GetCursorPosX() + std::max(60.0f, ImGui::GetContentRegionAvail().x));
  }
  if (const auto sel = live.sceneOptions.selectedPixel) {
    const ImVec2 a(origin.x + float(sel->x) * cell, origin.y + float(sel->y) * cell);
    dl->AddRect(ImVec2(a.x - 1, a.y - 1), ImVec2(a.x + cell + 1, a.y + cell + 1), IM_COL32(255, 215, 90, 255), 0, 0,
                3.0f);
    ImGui::Text("Selected pixel (%d, %d)", sel->x, sel->y);
    if (!beside) ImGui::SameLine();
    if (ImGui::SmallButton("Show all rays")) selectPixel(frame, std::nullopt);
    note("Preview/Show all rays");
    tip("Deselect the pixel: every ray is drawn again.");
  } else {
    ImGui::TextWrapped("No pixel selected: every ray is drawn.");
  }
  if (beside) {
    ImGui::PopTextWrapPos();
    ImGui::EndGroup();
  }
}

void TeachingUi::superSampleChooser(engine::TeachingSession& s, glm::ivec2 pixel) {
  // The pixel's k×k rays as a small grid of their colours, laid out as they cross the pixel: one
  // click shows that ray in the table (and its samples in the scene).
  const VirtualScreen& vs = s.scene().virtualScreen;
  const int k = vs.supersample;
  const std::vector<RayRecord>& records = s.records();
  ImGui::TextUnformatted("Its rays:");
  ImGui::SameLine();
  const float cell = ImGui::GetTextLineHeight();
  ImGui::BeginGroup();
  for (int j = 0; j < k; ++j) {
    for (int i = 0; i < k; ++i) {
      const int sub = j * k + i;
      const std::size_t index = superSampleIndex(vs.width, pixel.x, pixel.y, k, sub);
      if (index >= records.size()) continue;
      const glm::vec3 c = records[index].pixel;
      if (i > 0) ImGui::SameLine(0, 2);
      ImGui::PushID(sub);
      const bool chosen = sub == ray_.subRay;
      if (chosen) ImGui::PushStyleVar(ImGuiStyleVar_FrameBorderSize, 2.0f);
      if (ImGui::ColorButton("##sub", ImVec4(clamp01(c.x), clamp01(c.y), clamp01(c.z), 1.0f),
                             ImGuiColorEditFlags_NoTooltip, ImVec2(cell, cell))) {
        ray_.subRay = sub;
        ray_.selectedRow = -1;
      }
      if (chosen) ImGui::PopStyleVar();
      note("Ray/sub-ray " + std::to_string(sub));
      if (ImGui::IsItemHovered())
        ImGui::SetTooltip("ray %d through (%.2f, %.2f) of the pixel\nP = (%s)", sub + 1, double(subPixelOffset(k, i)),
                          double(subPixelOffset(k, j)), fmt3(c).c_str());
      ImGui::PopID();
    }
  }
  ImGui::EndGroup();
}

void TeachingUi::rayCalculationPanel(UiFrame& frame) {
  engine::TeachingSession& s = frame.live.session;
  const RayCalculation* calc = currentCalculation(frame);
  if (!calc) {
    ImGui::TextWrapped(
        "Click a pixel in the Render preview, or a ray or a screen pixel in the 3D view, to see how its colour is "
        "computed.");
    return;
  }
  const CompositingFormula& f = calc->formula;
  const VirtualScreen& screen = s.scene().virtualScreen;
  const int k = screen.supersample;
  ImGui::PushStyleColor(ImGuiCol_Text, kAccentColour);
  if (k == 1) ImGui::Text("Pixel (%d, %d) — %s", calc->pixel.x, calc->pixel.y, f.name.c_str());
  else
    ImGui::Text("Pixel (%d, %d), ray %d of %d — %s", calc->pixel.x, calc->pixel.y, ray_.calculationSubRay + 1, k * k,
                f.name.c_str());
  ImGui::PopStyleColor();
  if (k > 1) {
    // The pixel's rays beside its title where they fit: at 1280x800 the rows saved keep the
    // table's last column and the lines below it in sight without scrolling.
    const ImGuiStyle& style = ImGui::GetStyle();
    const float chooser = ImGui::CalcTextSize("Its rays:").x + style.ItemSpacing.x +
                          float(k) * (ImGui::GetTextLineHeight() + 2.0f) + 2.0f * style.ItemSpacing.x;
    if (ImGui::GetItemRectMax().x + chooser <= ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x)
      ImGui::SameLine(0.0f, 2.0f * style.ItemSpacing.x);
    superSampleChooser(s, calc->pixel);
  }
  wrappedText(f.summary);
  // The formulas side by side (as many per line as fit), so the table below keeps its room.
  const std::vector<std::string>& lines = options_.unicode ? f.prettyLines : f.plainLines;
  ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(0.80f, 0.90f, 1.0f, 1.0f));
  flowPieces(lines, 2.5f * ImGui::GetFontSize());
  ImGui::PopStyleColor();
  note("Ray/formula");
  if (ImGui::TreeNode("What the symbols mean")) {
    for (const FormulaSymbol& sym : f.symbols) {
      ImGui::Text("%s", (options_.unicode ? sym.pretty : sym.plain).c_str());
      ImGui::SameLine(60);
      ImGui::TextWrapped("%s", sym.meaning.c_str());
    }
    ImGui::TreePop();
  }
  if (ImGui::TreeNode("When the ray stops, and opacity correction")) {
    wrappedText("Termination: " + calc->terminationRule);
    wrappedText(calc->opacityCorrection);
    ImGui::TreePop();
  }
  note("Ray/termination and correction");
  if (calc->hitVolume) {
    char span[160];
    std::snprintf(span, sizeof span, "Enters at t0 = %.3f, leaves at t1 = %.3f; N = %d samples, %s = %.4f",
                  double(calc->t0), double(calc->t1), calc->segments, options_.unicode ? "Δ" : "step",
                  double(calc->stepWorld));
    wrappedText(span);
    // Empty-space skipping: what the image render jumps over on this ray (the 3D view draws the
    // jumps along the ray and their macro cells; the table tints those rows).
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(0.55f, 0.95f, 0.75f, 1.0f));
    wrappedText(calc->skippingText);
    ImGui::PopStyleColor();
    note("Ray/skipped");
    tip("Empty-space skipping: the volume is divided into macro cells of 4x4x4 voxels; where the transfer function "
        "shows nothing in a cell, the image render jumps to where the ray leaves it (green dashes along the ray, the "
        "cells as faint green boxes). The picture is the same bit for bit; the samples saved are the speed-up.");
  }

  ImGui::Checkbox("Voxel grid along the ray", &ray_.showVoxelGrid);
  note("Ray/Voxel grid");
  tip("Draw the cells the ray crosses: blue lines between voxel centres, the centres as small blue dots, and the "
      "ray's samples small. Each sample's density is interpolated from the 8 voxel centres of its cell; zoom in "
      "(wheel) to see where the samples fall.");
  if (ray_.showVoxelGrid && ray_.gridCells > 0) {
    ImGui::SameLine();
    ImGui::TextDisabled("%d cells%s", ray_.gridCells, ray_.gridTruncated ? " (the first ones)" : "");
  }

  // The table: one row per sample, with the termination row where the ray stops; the empty
  // samples before the first that matters folded into one row that opens them.
  const int columns = kRayTableColumns;
  // At least 8 samples in sight (the panel scrolls instead), the rest of the panel minus the
  // lines below the table (why it ends, P; with a selected row its interpolation).
  const float rowH = ImGui::GetTextLineHeight() + 2.0f * ImGui::GetStyle().CellPadding.y;
  const float below = ImGui::GetTextLineHeightWithSpacing() * (ray_.selectedRow >= 0 ? 14.0f : 4.0f);
  const float tableHeight = std::max(9.0f * rowH, ImGui::GetContentRegionAvail().y - below);
  // Each column as wide as its widest number (so none wraps or is cut), from the text widths.
  const std::array<float, kRayTableColumns> widths = rayTableColumnWidths();
  if (ImGui::BeginTable("samples", columns,
                        ImGuiTableFlags_RowBg | ImGuiTableFlags_ScrollY | ImGuiTableFlags_ScrollX |
                            ImGuiTableFlags_BordersInnerV | ImGuiTableFlags_SizingFixedFit,
                        ImVec2(0, tableHeight))) {
    ImGui::TableSetupScrollFreeze(0, 1);
    const char* headers[columns] = {"k", "t", "d", "c", "o", options_.unicode ? "α" : "alpha", "C", "O"};
    for (int c = 0; c < columns; ++c)
      ImGui::TableSetupColumn(headers[c], ImGuiTableColumnFlags_WidthFixed,
                              std::max(widths[std::size_t(c)], ImGui::CalcTextSize(headers[c]).x));
    ImGui::TableHeadersRow();
    // Where each column's numbers go (tests: none runs past the table's right edge).
    for (int c = 0; c < columns; ++c) {
      ImGui::TableSetColumnIndex(c);
      const ImVec2 at = ImGui::GetCursorScreenPos();
      items_[std::string("Ray/column ") + headers[c]] =
          ItemRect{{at.x, at.y}, {at.x + widths[std::size_t(c)], at.y + 1.0f}};
    }
    const int rows = int(calc->rows.size());
    const bool terminationLine = calc->terminationRow >= 0 && calc->end != RayEnd::LeftVolume;
    const int lead = calc->leadingEmptyRows;
    const int firstShown = lead > 0 && !ray_.showEmptyLeadIn ? lead : 0;
    const int toggleLines = lead > 0 ? 1 : 0;
    ImGuiListClipper clipper;
    clipper.Begin(toggleLines + rows - firstShown + (terminationLine ? 1 : 0));
    while (clipper.Step()) {
      for (int line = clipper.DisplayStart; line < clipper.DisplayEnd; ++line) {
        if (toggleLines && line == 0) {
          ImGui::TableNextRow();
          ImGui::TableSetBgColor(ImGuiTableBgTarget_RowBg0, IM_COL32(50, 60, 80, 200));
          ImGui::TableNextColumn();
          if (ImGui::Selectable(ray_.showEmptyLeadIn ? "▾##fold" : "▸##fold", false,
                                ImGuiSelectableFlags_SpanAllColumns))
            ray_.showEmptyLeadIn = !ray_.showEmptyLeadIn;
          note("Ray/empty rows");
          tip("Before it reaches the tissue the ray samples air: density 0 (or opacity 0), so C and O stay 0. Click "
              "to show or fold these rows.");
          ImGui::TableNextColumn();
          ImGui::Text("%d–%d", 0, lead - 1);
          ImGui::TableSetColumnIndex(kRayTableColumns - 2);
          ImGui::TextDisabled("%d empty samples", lead);
          continue;
        }
        // The index in the full list (samples, then the termination line right after the last
        // sample used).
        const int q = line - toggleLines + firstShown;
        if (terminationLine && q == calc->terminationRow + 1) {
          ImGui::TableNextRow();
          ImGui::TableSetBgColor(ImGuiTableBgTarget_RowBg0, IM_COL32(120, 40, 40, 200));
          ImGui::TableNextColumn();
          ImGui::TextUnformatted("■");
          ImGui::TableNextColumn();
          ImGui::TextUnformatted("Ray termination");
          note("Ray/termination row");
          continue;
        }
        const int r = terminationLine && q > calc->terminationRow + 1 ? q - 1 : q;
        if (r >= rows) continue;
        const RayCalculationRow& row = calc->rows[std::size_t(r)];
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        char label[32];
        std::snprintf(label, sizeof label, "%d", row.index);
        if (ImGui::Selectable(label, ray_.selectedRow == r, ImGuiSelectableFlags_SpanAllColumns)) {
          ray_.selectedRow = ray_.selectedRow == r ? -1 : r;
          if (ray_.selectedRow >= 0) ++ray_.sampleSelections;
        }
        note("Ray/row " + std::to_string(r));
        tip("Click: show this sample's trilinear interpolation and highlight it in the 3D view (a magenta sphere, its "
            "8 "
            "voxels and their cell). Click again to deselect.");
        if (r > calc->terminationRow && calc->terminationRow >= 0)
          ImGui::TableSetBgColor(ImGuiTableBgTarget_RowBg0, IM_COL32(60, 60, 60, 120));
        else if (row.skipped)
          ImGui::TableSetBgColor(ImGuiTableBgTarget_RowBg0, IM_COL32(30, 70, 50, 150));  // jumped: empty space
        ImGui::TableNextColumn();
        ImGui::Text("%.3f", double(row.t));
        ImGui::TableNextColumn();
        ImGui::Text("%.4f", double(row.density));
        ImGui::TableNextColumn();
        ImGui::ColorButton("##c", ImVec4(clamp01(row.color.x), clamp01(row.color.y), clamp01(row.color.z), 1.0f),
                           ImGuiColorEditFlags_NoTooltip, ImVec2(12, 12));
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("c = (%s)", fmt3(row.color).c_str());
        ImGui::TableNextColumn();
        ImGui::Text("%.4f", double(row.opacity));
        ImGui::TableNextColumn();
        ImGui::Text("%.4f", double(row.alpha));
        ImGui::TableNextColumn();
        ImGui::ColorButton("##C", ImVec4(clamp01(row.C.x), clamp01(row.C.y), clamp01(row.C.z), 1.0f),
                           ImGuiColorEditFlags_NoTooltip, ImVec2(12, 12));
        ImGui::SameLine();
        ImGui::Text("%.3f %.3f %.3f", double(row.C.x), double(row.C.y), double(row.C.z));
        ImGui::TableNextColumn();
        ImGui::Text("%.4f", double(row.O));
      }
    }
    ImGui::EndTable();
    note("Ray/table");
  }
  wrappedText("Ends: " + calc->endReason);
  wrappedText(calc->resultText);
  note("Ray/result");
  if (k > 1) {
    const glm::vec3 mean =
        superSampledPixel(s.records(), superSampleIndex(screen.width, calc->pixel.x, calc->pixel.y, k, 0), k);
    wrappedText("The pixel: the mean of its " + std::to_string(k * k) + " rays' colours, P = (" + fmt3(mean) + ").");
    note("Ray/pixel mean");
  }

  // The selected row's trilinear interpolation.
  if (ray_.selectedRow >= 0 && ray_.selectedRow < int(calc->rows.size())) {
    const RayRecord& record =
        s.records()[superSampleIndex(screen.width, calc->pixel.x, calc->pixel.y, k, ray_.calculationSubRay)];
    try {
      const TrilinearBreakdown t =
          trilinearBreakdown(record, ray_.selectedRow, s.scene().render, s.volume(), s.scene().model);
      ImGui::Separator();
      ImGui::Text("Sample %d: trilinear interpolation at g = (%s)", ray_.selectedRow, fmt3(t.voxelCoord, 2).c_str());
      helpMarker(
          "The density at a sample is a weighted mean of the 8 voxels around it; each weight is a product of "
          "(1 − f) or f along x, y and z. The sample is the magenta sphere in the scene, its 8 voxels the small blue "
          "ones.");
      if (ImGui::BeginTable("trilinear", 4, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingFixedFit)) {
        for (const char* h : {"voxel", "value", "weight", "weight·value"}) ImGui::TableSetupColumn(h);
        ImGui::TableHeadersRow();
        for (const TrilinearCorner& c : t.corners) {
          ImGui::TableNextRow();
          ImGui::TableNextColumn();
          ImGui::Text("(%d, %d, %d)", c.voxel.x, c.voxel.y, c.voxel.z);
          ImGui::TableNextColumn();
          ImGui::Text("%.4f", double(c.value));
          ImGui::TableNextColumn();
          ImGui::Text("%.4f", double(c.weight));
          ImGui::TableNextColumn();
          ImGui::Text("%.4f", double(c.weight * c.value));
        }
        ImGui::EndTable();
      }
      note("Ray/trilinear");
      ImGui::Text("Σ = %.4f (recorded d = %.4f) %s", double(t.reconstructed), double(t.recordedDensity),
                  t.matchesRecord ? (options_.unicode ? "✓" : "ok") : "differs");
    } catch (const std::exception& e) {
      ImGui::TextWrapped("No interpolation for this row: %s", e.what());
    }
  }
}

}  // namespace vvrt::ui
