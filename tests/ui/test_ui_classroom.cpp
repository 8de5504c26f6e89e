// ctest-labels: ui gl
// ctest-slow: Classroom.ThePanelsLeaveTheSceneViewFreeAndEverySettingsTabReadsWhole
// The panels as a class sees them at 1280×800 (headless, the default layout): every glyph the
// panels can show is in the loaded font (no formula falls back to "?"), the ray table fits every
// column without wrapping a number and starts at the first sample that matters, and the
// tutorial's step reads at a glance with its details a click away.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <imgui.h>

#include "vvrt/engine/session/live_scene.h"
#include "vvrt/raycast/procedural.h"
#include "vvrt/raycast/tracer.h"
#include "vvrt/tests/support/lsan_mesa.h"
#include "vvrt/tests/support/test_output.h"
#include "vvrt/tests/ui/headless_panels.h"
#include "vvrt/ui/headless_ui.h"
#include "vvrt/ui/model/ray_calculation.h"
#include "vvrt/ui/model/teaching_defaults.h"
#include "vvrt/ui/model/tf_editor.h"
#include "vvrt/ui/model/tutorial.h"
#include "vvrt/ui/scene_framing.h"
#include "vvrt/ui/teaching_ui.h"

namespace vvrt::ui {
namespace {

namespace fs = std::filesystem;

// The code points of a UTF-8 string (invalid bytes become U+FFFD, which no font here has).
std::vector<unsigned> codepoints(const std::string& s) {
  std::vector<unsigned> out;
  for (std::size_t i = 0; i < s.size();) {
    const auto b = static_cast<unsigned char>(s[i]);
    int n = b < 0x80 ? 1 : (b >> 5) == 0x6 ? 2 : (b >> 4) == 0xE ? 3 : (b >> 3) == 0x1E ? 4 : 0;
    if (n == 0 || i + std::size_t(n) > s.size()) {
      out.push_back(0xFFFD);
      ++i;
      continue;
    }
    unsigned c = n == 1 ? b : n == 2 ? (b & 0x1Fu) : n == 3 ? (b & 0x0Fu) : (b & 0x07u);
    for (int k = 1; k < n; ++k) c = (c << 6) | (static_cast<unsigned char>(s[i + std::size_t(k)]) & 0x3Fu);
    out.push_back(c);
    i += std::size_t(n);
  }
  return out;
}

// The string literals of a C++ source file (what the panels print), escapes left as they are.
std::vector<std::string> stringLiterals(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string src = ss.str();
  std::vector<std::string> out;
  for (std::size_t i = 0; i < src.size(); ++i) {
    if (src[i] == '/' && i + 1 < src.size() && src[i + 1] == '/') {  // a comment: to the line's end
      i = src.find('\n', i);
      if (i == std::string::npos) break;
      continue;
    }
    if (src[i] == '\'' && i + 2 < src.size()) {  // a character literal ('"' included)
      const std::size_t close = src.find('\'', i + (src[i + 1] == '\\' ? 3 : 2));
      if (close != std::string::npos && close - i <= 4) {
        i = close;
        continue;
      }
    }
    if (src[i] != '"') continue;
    std::string lit;
    for (++i; i < src.size() && src[i] != '"'; ++i) {
      if (src[i] == '\\' && i + 1 < src.size()) lit += src[i++];
      lit += src[i];
    }
    out.push_back(lit);
  }
  return out;
}

// Every text the models give the panels: formulas for every method and option, a ray's
// calculation for each way a ray ends, the tutorial and the scenarios.
std::vector<std::string> modelTexts() {
  std::vector<std::string> out;
  const Volume volume = makeBuiltinVolume("sphere", glm::ivec3(16));
  for (Compositing m : {Compositing::Accumulate, Compositing::Average, Compositing::Maximum, Compositing::First}) {
    for (int options = 0; options < 8; ++options) {
      RenderSettings s;
      s.compositing = m;
      s.lighting = options & 1;
      s.opacityCorrection = options & 2;
      s.earlyTermination = options & 4;
      s.opacityCutoff = 0.3f;
      const CompositingFormula f = compositingFormula(s);
      out.insert(out.end(), {f.name, f.summary, f.pretty, terminationRule(s)});
      out.insert(out.end(), f.prettyLines.begin(), f.prettyLines.end());
      for (const FormulaSymbol& sym : f.symbols) out.insert(out.end(), {sym.pretty, sym.meaning});
      const Tracer tracer(volume, TransferFunction::preset("sphere"), s);
      for (const glm::vec3 from : {glm::vec3(0, 0, 2), glm::vec3(0.48f, 0.48f, 2), glm::vec3(3, 3, 2)}) {
        const RayRecord rec = tracer.trace(from, glm::vec3(0, 0, -1));
        const RayCalculation rc = buildRayCalculation(rec, s, volume);
        out.insert(out.end(), {rc.terminationRule, rc.opacityCorrection, rc.endReason, rc.resultText, rc.skippingText});
        if (!rec.samples.empty()) out.push_back(trilinearBreakdown(rec, 0, s, volume).text);
      }
    }
  }
  for (const TutorialLevel& l : tutorialLevels()) {
    out.push_back(l.title);
    for (const TutorialStep& st : l.steps) out.insert(out.end(), {st.title, st.lead, st.text, st.action});
  }
  for (const ScenarioInfo& sc : scenarios()) out.insert(out.end(), {sc.title, sc.goal, sc.hint});
  return out;
}

using Classroom = fixtures::HeadlessPanels;

TEST_F(Classroom, EveryGlyphThePanelsShowIsInTheFont) {
  start({1280, 800});
  if (IsSkipped()) return;
  ASSERT_TRUE(headless_->layer().unicodeFont()) << "DejaVu Sans is not installed (fonts-dejavu-core)";
  headless_->layer().makeCurrent();
  const ImFont* font = ImGui::GetFont();
  ASSERT_NE(font, nullptr);
  std::vector<std::string> texts = modelTexts();
  std::size_t literals = 0;
  for (const auto& e : fs::recursive_directory_iterator(VVRT_SOURCE_DIR "/ui")) {
    const std::string ext = e.path().extension().string();
    if (ext != ".cpp" && ext != ".h") continue;
    for (std::string& s : stringLiterals(e.path())) {
      texts.push_back(std::move(s));
      ++literals;
    }
  }
  ASSERT_GT(literals, 200u) << "the panels' sources were not found";
  std::set<unsigned> missing, checked;
  for (const std::string& t : texts) {
    for (unsigned c : codepoints(t)) {
      if (c < 0x20 || !checked.insert(c).second) continue;
      if (font->FindGlyphNoFallback(ImWchar(c)) == nullptr) missing.insert(c);
    }
  }
  std::ostringstream names;
  for (unsigned c : missing) names << " U+" << std::hex << std::uppercase << c;
  EXPECT_TRUE(missing.empty()) << "not in the font (they would show as '?'):" << names.str();
  EXPECT_TRUE(checked.count(0x0304)) << "d̄'s combining macron was not among the texts checked";
  std::cout << checked.size() << " distinct code points in " << texts.size() << " texts, all in the font\n";
}

// The bundled MRI as the window opens it: its teaching step, a pixel selected.
Scene bundledScene() {
  Scene scene = defaultScene(VVRT_SOURCE_DIR "/assets");
  return scene;
}

bool overlaps(const ItemRect& a, glm::vec4 r) {
  return a.min.x < r.z - 0.5f && a.max.x > r.x + 0.5f && a.min.y < r.w - 0.5f && a.max.y > r.y + 0.5f;
}

TEST_F(Classroom, TheRayTableShowsEveryColumnAndStartsWhereTheRayMeetsTissue) {
  start({1280, 800}, bundledScene());
  if (IsSkipped()) return;
  RenderSettings r = live_->session.scene().render;
  r.stepVoxels = teachingStepVoxels(live_->session.volume().dims());
  live_->session.setRenderSettings(r);
  ui_->selectPixel(*frame_, glm::ivec2(1, 1));
  idle(4);
  headless_->savePng((test::outputDir("ui") / "classroom_ray_table_1280x800.png").string());
  const RayCalculation* calc = ui_->shownCalculation();
  ASSERT_NE(calc, nullptr);
  std::cout << calc->rows.size() << " samples, " << calc->leadingEmptyRows << " empty before the first that matters\n";
  EXPECT_GE(calc->rows.size(), 8u);
  EXPECT_LE(calc->rows.size(), 40u);
  const ItemRect table = item("Ray/table");
  for (const char* c : {"k", "t", "d", "c", "o", "α", "C", "O"}) {
    const ItemRect col = item(std::string("Ray/column ") + c);
    EXPECT_LE(col.max.x, table.max.x + 0.5f)
        << "column " << c << " runs past the table's edge (" << col.max.x << " > " << table.max.x << ")";
  }
  // Above the table: what empty-space skipping jumps over on this ray, with the record's count.
  const ItemRect skipped = item("Ray/skipped");
  EXPECT_LE(skipped.max.y, table.min.y + 0.5f) << "the skipping line is not above the table";
  const auto counted = [](int n, const std::string& noun) {
    return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
  };
  EXPECT_EQ(calc->skippingText.rfind("skipped: " + counted(calc->skippedSamples, "sample") + " in " +
                                         counted(calc->skippedIntervals, "interval"),
                                     0),
            0u)
      << calc->skippingText;
  EXPECT_GT(calc->skippedSamples, 0) << "the bundled MRI's pixel (1, 1) crosses empty space before the head";
  // The table opens on the first sample that adds something, the empty ones folded above it.
  if (calc->leadingEmptyRows > 0) {
    EXPECT_TRUE(ui_->item("Ray/empty rows").has_value());
    EXPECT_FALSE(ui_->item("Ray/row 0").has_value()) << "the empty lead-in is not folded";
    EXPECT_TRUE(ui_->item("Ray/row " + std::to_string(calc->leadingEmptyRows)).has_value());
    // One click opens it.
    headless_->click(*ui_, *frame_, item("Ray/empty rows").centre());
    idle(2);
    EXPECT_TRUE(ui_->item("Ray/row 0").has_value()) << "the folded rows did not open";
  }
}

TEST_F(Classroom, EveryTutorialStepShowsWholeInItsPanel) {
  start({1280, 800});
  if (IsSkipped()) return;
  const std::vector<TutorialLevel>& levels = tutorialLevels();
  for (int l = 0; l < int(levels.size()); ++l) {
    for (int k = 0; k < int(levels[std::size_t(l)].steps.size()); ++k) {
      const TutorialStep& step = levels[std::size_t(l)].steps[std::size_t(k)];
      EXPECT_FALSE(step.lead.empty()) << step.id << " has no first sentence";
      EXPECT_LE(step.lead.size(), 90u) << step.id << ": the first sentence is long: " << step.lead;
      ui_->tutorial().goTo(l, k, ui_->tutorialState(*frame_));
      idle(2);
      const ItemRect window = item("Window/Tutorial");
      const ItemRect action = item("Tutorial/action");
      const ItemRect details = item("Tutorial/details button");
      EXPECT_LE(action.max.y, window.max.y) << step.id << ": the action is cut off";
      EXPECT_LE(details.max.y, window.max.y) << step.id << ": the details button is cut off";
    }
  }
}

TEST_F(Classroom, ThePanelsLeaveTheSceneViewFreeAndEverySettingsTabReadsWhole) {
  // The two classroom sizes and a 4K monitor's content scale of 2 on 2560x1600 (the 1280x800
  // layout at twice the size). No panel covers the 3D view; in the left column each tab's name
  // reads whole (not "Performa...") and each tab's controls are in sight as the tab opens (no
  // scrolling), none past the column's right edge.
  struct Display {
    glm::ivec2 size;
    float scale;
  };
  for (const Display d : {Display{{1280, 800}, 1.0f}, Display{{1920, 1080}, 1.0f}, Display{{2560, 1600}, 2.0f}}) {
    start(d.size, fixtures::sphereScene(), d.scale);
    if (IsSkipped()) return;
    const std::string at =
        std::to_string(d.size.x) + "x" + std::to_string(d.size.y) + " at scale " + std::to_string(int(d.scale));
    ui_->selectPixel(*frame_, glm::ivec2(1, 1));
    idle(3);
    if (d.scale == 1.0f) {
      headless_->savePng(
          (test::outputDir("ui") / ("classroom_" + std::to_string(d.size.x) + "x" + std::to_string(d.size.y) + ".png"))
              .string());
    }
    const glm::vec4 free = ui_->freeRect();
    const float w = free.z - free.x, h = free.w - free.y;
    std::cout << at << ": the 3D view gets " << w << "x" << h << "\n";
    EXPECT_GE(w * h, 0.2f * float(d.size.x * d.size.y)) << "the 3D view is a small part of the window at " << at;
    for (const char* name : {"Settings", "Tutorial", "Render preview", "Ray calculation", "Transfer function"}) {
      const ItemRect r = item(std::string("Window/") + name);
      EXPECT_FALSE(overlaps(r, free)) << name << " covers the 3D view at " << at;
    }
    for (const char* tab : {"Ray caster", "Camera", "Image", "Performance", "Scene"}) {
      // Its content is drawn in the click's last frame (the press picks the tab for the next).
      headless_->click(*ui_, *frame_, item(std::string("Settings/tab ") + tab).centre());
      headless_->layer().makeCurrent();
      const float padding = ImGui::GetStyle().FramePadding.x;
      const ItemRect label = item(std::string("Settings/tab ") + tab);
      EXPECT_GE(label.max.x - label.min.x, ImGui::CalcTextSize(tab).x + 2.0f * padding - 0.5f)
          << "the tab " << tab << " is too narrow for its name at " << at;
      const ItemRect room = item("Window/Settings content");
      const ItemRect content = item("Settings/content");
      EXPECT_LE(content.max.y, room.max.y + 0.5f) << tab << " needs scrolling at " << at << ": its content ends at "
                                                  << content.max.y << ", the tab at " << room.max.y;
      EXPECT_LE(content.max.x, room.max.x + 0.5f) << tab << " runs past the column's right edge at " << at;
      std::cout << at << " " << tab << ": " << room.max.y - content.max.y << " px to spare below\n";
      if (std::string(tab) != "Ray caster") continue;
      // With the clip plane on, its three sliders too.
      headless_->click(*ui_, *frame_, item("Controls/Clip plane").centre());
      ASSERT_FALSE(live_->session.scene().render.clipPlanes.empty()) << "the click did not turn the clip plane on";
      ASSERT_TRUE(ui_->item("Controls/Clip plane offset").has_value());
      const ItemRect clipped = item("Settings/content");
      EXPECT_LE(clipped.max.y, room.max.y + 0.5f) << "with the clip plane on, the Ray caster tab needs scrolling at "
                                                  << at << ": its content ends at " << clipped.max.y;
      std::cout << at << " " << tab << " with the clip plane: " << room.max.y - clipped.max.y << " px to spare\n";
      if (d.size.x == 1280) headless_->savePng((test::outputDir("ui") / "classroom_settings_1280x800.png").string());
      headless_->click(*ui_, *frame_, item("Controls/Clip plane").centre());
    }
    // The transfer function's preset box holds its longest name ("Preset: sphe" was cut).
    float longest = 0.0f;
    for (const std::string& p : TransferFunction::presetNames())
      longest = std::max(longest, ImGui::CalcTextSize(("Preset: " + p).c_str()).x);
    const ItemRect preset = item("TF/preset");
    EXPECT_GE(preset.max.x - preset.min.x,
              longest + 2.0f * ImGui::GetStyle().FramePadding.x + ImGui::GetFrameHeight() - 0.5f)
        << "the preset box cuts a preset's name at " << at;
    EXPECT_LE(item("TF/Dataset's preset").max.x, item("Window/Transfer function").max.x) << at;
    TearDown();
  }
}

TEST_F(Classroom, TheSceneViewFollowsThePanelsWhereTheUserPutThem) {
  // freeRect (the 3D view's viewport and what the framing fits) comes from the panels' rects as
  // they are, not from the default layout: a panel dragged, resized or collapsed moves it.
  start({1280, 800});
  if (IsSkipped()) return;
  const glm::vec4 before = ui_->freeRect();
  const auto noneCovers = [&](const char* what) {
    const glm::vec4 free = ui_->freeRect();
    for (const char* name : {"Settings", "Tutorial", "Render preview", "Ray calculation", "Transfer function"}) {
      if (const std::optional<ItemRect> r = ui_->item(std::string("Window/") + name)) {
        EXPECT_FALSE(overlaps(*r, free)) << name << " covers the 3D view " << what;
      }
    }
  };
  // The transfer function dragged 120 pixels down by its title bar: the view grows down to it.
  const ItemRect tf = item("Window/Transfer function");
  headless_->drag(*ui_, *frame_, {tf.min.x + 80.0f, tf.min.y + 8.0f}, {tf.min.x + 80.0f, tf.min.y + 128.0f});
  idle(2);
  const ItemRect tfMoved = item("Window/Transfer function");
  ASSERT_NEAR(tfMoved.min.y, tf.min.y + 120.0f, 2.0f) << "the drag did not move the panel";
  EXPECT_NEAR(ui_->freeRect().w, tfMoved.min.y, 0.5f);
  EXPECT_GT(ui_->freeRect().w, before.w + 100.0f);
  noneCovers("after the transfer function was moved");
  // The right column resized 150 pixels narrower: the view widens by as much.
  headless_->layer().makeCurrent();
  for (const char* name : {"Render preview", "Ray calculation"}) {
    const ItemRect r = item(std::string("Window/") + name);
    ImGui::SetWindowPos(name, ImVec2(r.min.x + 150.0f, r.min.y));
    ImGui::SetWindowSize(name, ImVec2(r.max.x - r.min.x - 150.0f, r.max.y - r.min.y));
  }
  idle(2);
  EXPECT_NEAR(ui_->freeRect().z, before.z + 150.0f, 1.0f);
  noneCovers("after the right column was resized");
  // The settings collapsed to their title bar and the tutorial closed: the left column's room
  // below the title bar goes to the view.
  headless_->layer().makeCurrent();
  ImGui::SetWindowCollapsed("Settings", true);
  ui_->setPanelOpen(Panel::Tutorial, false);
  idle(2);
  const ItemRect settings = item("Window/Settings");
  EXPECT_LT(settings.max.y - settings.min.y, 40.0f) << "not collapsed";
  EXPECT_NEAR(ui_->freeRect().x, 0.0f, 0.5f);
  EXPECT_NEAR(ui_->freeRect().y, settings.max.y, 0.5f);
  noneCovers("after the settings were collapsed");
}

TEST(SceneFraming, TheLargestFreeRectAvoidsEveryPanelWhereverItIs) {
  const glm::vec4 area(0, 20, 1000, 700);
  // Nothing over it: all of it.
  EXPECT_EQ(largestFreeRect(area, {}), area);
  // Two columns and a strip: the middle.
  EXPECT_EQ(largestFreeRect(area, {{0, 20, 300, 700}, {700, 20, 1000, 700}, {300, 500, 700, 700}}),
            glm::vec4(300, 20, 700, 500));
  // A panel floating in the middle of the view: the larger side of it.
  EXPECT_EQ(largestFreeRect(area, {{400, 20, 500, 700}}), glm::vec4(500, 20, 1000, 700));
  // Panels reaching out of the area count for their part in it.
  EXPECT_EQ(largestFreeRect(area, {{-100, 0, 200, 900}, {900, 600, 1400, 900}}), glm::vec4(200, 20, 900, 700));
  // Covered whole: a 1×1 rect, never an empty or inverted one.
  const glm::vec4 none = largestFreeRect(area, {{0, 0, 1000, 800}});
  EXPECT_EQ(none.z - none.x, 1.0f);
  EXPECT_EQ(none.w - none.y, 1.0f);
}

TEST(SceneFraming, TheWholeTeachingSceneIsInViewAtAnyFreeArea) {
  const Scene scene = defaultScene(VVRT_SOURCE_DIR "/assets");
  const Volume volume = makeBuiltinVolume("sphere", glm::ivec3(64));
  const Camera c = frameTeachingScene(scene, volume);
  for (const glm::vec2 area : {glm::vec2(475, 490), glm::vec2(900, 400), glm::vec2(300, 700)}) {
    // As the window frames it: the field of view across the narrower side.
    const float narrow = std::min(area.x, area.y);
    const float tanHalf = std::tan(glm::radians(c.fovDegrees) * 0.5f);
    const glm::vec2 tanHalfXY = tanHalf * area / narrow;
    const glm::mat4 view = glm::lookAt(c.eye, c.target, c.up);
    for (const glm::vec3 p : teachingScenePoints(scene, volume.worldExtent())) {
      const glm::vec3 e = glm::vec3(view * glm::vec4(p, 1.0f));
      ASSERT_LT(e.z, 0.0f) << "behind the camera";
      const glm::vec2 ndc = glm::vec2(e.x, e.y) / (-e.z) / tanHalfXY;
      EXPECT_LE(std::abs(ndc.x), 0.97f) << "cut at the side in a " << area.x << "x" << area.y << " view";
      EXPECT_LE(std::abs(ndc.y), 0.97f) << "cut at the top or bottom in a " << area.x << "x" << area.y << " view";
    }
  }
}

TEST_F(Classroom, AShortTransferFunctionPanelEditsThePointThePlotSelects) {
  // In the default layout the transfer function's panel is a strip at the bottom (at 1280x800
  // and at 1920x1080): the table of points had only its header and a row in sight. There the
  // selected point's controls stand on one line, inside the panel; a taller panel shows the table.
  start({1280, 800});
  if (IsSkipped()) return;
  const ItemRect window = item("Window/Transfer function");
  const auto inside = [&](const ItemRect& r) {
    return r.min.x >= window.min.x && r.max.x <= window.max.x + 0.5f && r.min.y >= window.min.y &&
           r.max.y <= window.max.y + 0.5f;
  };
  ASSERT_TRUE(ui_->item("TF/select a point").has_value()) << "no hint to pick a point at 1280x800";
  EXPECT_TRUE(inside(item("TF/select a point")));
  EXPECT_TRUE(inside(item("TF/Save"))) << "the file's row left the panel";
  // Click the point with the highest alpha in the plot.
  const std::vector<ControlPoint> points = live_->session.scene().transferFunction.points();
  ASSERT_GT(points.size(), std::size_t(TransferFunctionEditor::kMinPoints));
  int index = 0;
  for (int i = 1; i < int(points.size()); ++i)
    if (points[std::size_t(i)].rgba.w > points[std::size_t(index)].rgba.w) index = i;
  const ItemRect plot = item("TF/plot");
  const glm::vec2 size = plot.max - plot.min;
  const ControlPoint& p = points[std::size_t(index)];
  const std::uint64_t revision = live_->session.tfRevision();
  headless_->click(*ui_, *frame_,
                   glm::clamp(plot.min + glm::vec2(p.density * size.x, (1.0f - p.rgba.w) * size.y), plot.min + 2.0f,
                              plot.max - 2.0f));
  idle(2);
  // The click selected the point without moving it (a press a few pixels off its centre had
  // dragged it there).
  EXPECT_EQ(live_->session.tfRevision(), revision) << "the click that selected a point changed the function";
  EXPECT_EQ(live_->session.scene().transferFunction.points()[std::size_t(index)].rgba.w, p.rgba.w);
  const std::string key = "TF/point " + std::to_string(index + 1) + "/";
  for (const char* part : {"density", "colour", "alpha", "remove"}) {
    ASSERT_TRUE(ui_->item(key + part).has_value()) << "the selected point has no " << part << " control";
    EXPECT_TRUE(inside(item(key + part))) << key << part << " is outside the panel at 1280x800";
  }
  EXPECT_FALSE(ui_->item("TF/point " + std::to_string(index == 0 ? 2 : 1) + "/alpha").has_value())
      << "an unselected point's row is drawn (the table, cut off) at 1280x800";
  headless_->savePng((test::outputDir("ui") / "classroom_tf_point_1280x800.png").string());
  // Its remove button works from there.
  headless_->click(*ui_, *frame_, item(key + "remove").centre());
  idle(2);
  EXPECT_EQ(live_->session.scene().transferFunction.points().size(), points.size() - 1);
  // The panel dragged taller by 250 pixels: the table of every point comes back, its rows in sight.
  headless_->layer().makeCurrent();
  ImGui::SetWindowPos("Transfer function", ImVec2(window.min.x, window.min.y - 250.0f));
  ImGui::SetWindowSize("Transfer function", ImVec2(window.max.x - window.min.x, window.max.y - window.min.y + 250.0f));
  idle(2);
  const ItemRect tall = item("Window/Transfer function");
  ASSERT_NEAR(tall.max.y - tall.min.y, window.max.y - window.min.y + 250.0f, 1.0f) << "the resize did not take";
  EXPECT_FALSE(ui_->item("TF/select a point").has_value()) << "a tall panel should show the table";
  const int left = int(live_->session.scene().transferFunction.points().size());
  for (int i = 1; i <= std::min(3, left); ++i) {
    const ItemRect row = item("TF/point " + std::to_string(i) + "/alpha");
    EXPECT_LE(row.max.y, tall.max.y) << "the table's row " << i << " is cut off in a tall panel";
  }
}

}  // namespace
}  // namespace vvrt::ui
