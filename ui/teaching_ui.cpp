// TeachingUi's frame: layout, the per-frame bookkeeping (the TF in both directions, the
// tutorial's check, the selection highlight) and the item locator. The panels themselves are in
// ui/panels/*.cpp, the workers' results are applied in teaching_ui_workers.cpp.
#include "vvrt/ui/teaching_ui.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>

#include <imgui.h>

#include "vvrt/engine/input/orbit_controller.h"
#include "vvrt/engine/scene/voxel_grid.h"
#include "vvrt/engine/session/live_scene.h"
#include "vvrt/raycast/error.h"
#include "vvrt/ui/model/teaching_defaults.h"
#include "vvrt/ui/panels/panel_util.h"
#include "vvrt/ui/scene_framing.h"

namespace vvrt::ui {

const char* toString(Panel panel) {
  switch (panel) {
    case Panel::Controls: return "Controls";
    case Panel::Camera: return "Virtual camera";
    case Panel::RenderImage: return "Render Image";
    case Panel::TransferFunction: return "Transfer function";
    case Panel::Preview: return "Render preview";
    case Panel::RayCalculation: return "Ray calculation";
    case Panel::Tutorial: return "Tutorial";
    case Panel::Performance: return "Performance";
    case Panel::SceneFile: return "Scene file";
    case Panel::Help: return "Help";
  }
  return "?";
}

std::vector<Panel> allPanels() {
  return {Panel::Controls,       Panel::Camera,   Panel::RenderImage, Panel::TransferFunction, Panel::Preview,
          Panel::RayCalculation, Panel::Tutorial, Panel::Performance, Panel::SceneFile,        Panel::Help};
}

TeachingUi::TeachingUi(UiOptions options) : options_(std::move(options)) {
  for (Panel p : allPanels()) open_[p] = true;
  open_[Panel::Tutorial] = options_.showTutorial;
  open_[Panel::Help] = false;  // F1 or Help ▸ Keys and controls
}

TeachingUi::~TeachingUi() = default;

bool TeachingUi::panelOpen(Panel p) const {
  auto it = open_.find(p);
  return it != open_.end() && it->second;
}

namespace {
// "Ray/row 12" and "Preview/pixel 1,2" are one control each for the help: the numbers go.
std::string controlName(const std::string& key) {
  const std::size_t space = key.rfind(' ');
  if (space == std::string::npos || space + 1 >= key.size()) return key;
  for (std::size_t i = space + 1; i < key.size(); ++i)
    if (!std::isdigit(static_cast<unsigned char>(key[i])) && key[i] != ',') return key;
  return key.substr(0, space);
}
bool sameRect(const ItemRect& a, const ItemRect& b) { return a.min == b.min && a.max == b.max; }
}  // namespace

void TeachingUi::note(const std::string& key) {
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  const ItemRect rect{{a.x, a.y}, {b.x, b.y}};
  items_[key] = rect;
  lastNoteKey_ = key;
  lastNoteRect_ = rect;
  if (!pendingTip_.empty() && sameRect(pendingTipRect_, rect)) controlHelp_[controlName(key)] = pendingTip_;
  pendingTip_.clear();
}

void TeachingUi::tip(const char* text) {
  ui::tip(text);
  // Tied to its item by the item's rectangle: some panels note() an item before its tip, some after.
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  const ItemRect rect{{a.x, a.y}, {b.x, b.y}};
  if (!lastNoteKey_.empty() && sameRect(lastNoteRect_, rect)) {
    controlHelp_[controlName(lastNoteKey_)] = text;
  } else {
    pendingTip_ = text;
    pendingTipRect_ = rect;
  }
}

void TeachingUi::noteWindow(const std::string& name) {
  const ImVec2 a = ImGui::GetWindowPos(), size = ImGui::GetWindowSize();
  items_["Window/" + name] = ItemRect{{a.x, a.y}, {a.x + size.x, a.y + size.y}};
}

std::optional<ItemRect> TeachingUi::item(const std::string& key) const {
  auto it = items_.find(key);
  if (it == items_.end()) return std::nullopt;
  return it->second;
}

void TeachingUi::setMessage(std::string text, bool error) {
  message_ = std::move(text);
  messageIsError_ = error;
  messageOwner_.reset();
}

void TeachingUi::applySettings(UiFrame& frame, const RenderSettings& settings) {
  try {
    frame.live.session.setRenderSettings(settings);
  } catch (const InputError& e) {
    setMessage(e.what(), true);
  }
}

void TeachingUi::refreshAnimationLengths(UiFrame& frame) {
  // LiveScene re-measures the rays only after a re-trace; a selection or "hide rays that miss"
  // changes which rays are drawn, so the animation's lengths are refreshed here.
  engine::TeachingSession& s = frame.live.session;
  const engine::TeachingSceneInput input{s.scene(), s.volume().worldExtent(), s.records(), s.up(), s.volume().dims()};
  frame.live.animation.setRayLengths(engine::teachingRayLengths(input, frame.live.sceneOptions));
}

void TeachingUi::selectPixel(UiFrame& frame, std::optional<glm::ivec2> pixel) {
  engine::TeachingSceneOptions& o = frame.live.sceneOptions;
  if (pixel) {
    const VirtualScreen& vs = frame.live.session.scene().virtualScreen;
    if (pixel->x < 0 || pixel->y < 0 || pixel->x >= vs.width || pixel->y >= vs.height) pixel.reset();
  }
  if (pixel) ++ray_.pixelSelections;
  if (o.selectedPixel != pixel) {
    ray_.selectedRow = -1;
    ray_.subRay = 0;
  }
  o.selectedPixel = pixel;
  if (pixel) open_[Panel::RayCalculation] = true;
}

bool TeachingUi::clickScene(UiFrame& frame, const PickRay& ray) {
  // A sample, a ray or a screen pixel selects its pixel; anything else (a mesh, the virtual
  // camera) takes the click without selecting.
  const engine::ScenePick pick = frame.live.pick(ray.origin, ray.direction);
  if (pick.kind != engine::PickKind::Sample && pick.kind != engine::PickKind::Ray &&
      pick.kind != engine::PickKind::ScreenPixel) {
    return false;
  }
  if (pick.pixel.x < 0) return false;
  selectPixel(frame, pick.pixel);
  return true;
}

bool TeachingUi::busy() const {
  // (Reading a header for the Open browser is not "busy": nothing loads.)
  return dataset_.task.active() || renderImage_.task.active() || performance_.errorTask.active() ||
         tutorialPanel_.scenarioTask.active();
}

void TeachingUi::finishWork(UiFrame& frame) {
  // Waiting only joins; pollWorkers applies (the outcomes are kept until taken).
  while (dataset_.task.running() || dataset_.inspect.running() || renderImage_.task.running() ||
         performance_.errorTask.running() || tutorialPanel_.scenarioTask.running()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  pollWorkers(frame);
}

TutorialState TeachingUi::tutorialState(const UiFrame& frame) const {
  TutorialState t;
  engine::LiveScene& live = frame.live;
  t.scene = live.session.scene();
  if (frame.orbit) t.scene.camera = frame.orbit->camera();
  t.livePreview = live.sceneOptions.showPreview;
  t.hideMissRays = live.sceneOptions.hideMissedRays;
  t.selectedPixel = live.sceneOptions.selectedPixel;
  if (t.selectedPixel && ray_.calculation && ray_.calculationPixel == *t.selectedPixel)
    t.selectedRayEnd = ray_.calculation->end;
  t.selectedSample = ray_.selectedRow;
  t.rayCalculationOpen = panelOpen(Panel::RayCalculation) && t.selectedPixel.has_value();
  t.histogramLogScale = tfPanel_.histogram.logScale;
  const engine::RayAnimationSettings& a = live.animation.settings();
  t.animation = {a.enabled, a.mode == engine::RayAnimationMode::Sequential, a.loop, a.speed};
  t.stats.frameMs = performance_.smoothedFrameMs;
  t.stats.samplesPerSecond = samplesPerSecondEstimate(frame);
  t.stats.cpuRenderMs = renderImage_.stats.renderMs;
  t.pixelSelections = ray_.pixelSelections;
  t.sampleSelections = ray_.sampleSelections;
  t.imagesRendered = renderImage_.imagesRendered;
  t.flightsToVirtualCamera = camera_.flights;
  return t;
}

double TeachingUi::samplesPerSecondEstimate(const UiFrame& frame) const {
  const float scale = frame.renderScale ? *frame.renderScale : 1.0f;
  const glm::ivec2 live = glm::ivec2(glm::vec2(frame.liveViewSize) * scale);
  const double samplesPerFrame = double(live.x) * double(live.y) * performance_.samplesPerRay;
  return performance_.smoothedFrameMs > 0 ? samplesPerFrame / (performance_.smoothedFrameMs / 1000.0) : 0.0;
}

const RayCalculation* TeachingUi::currentCalculation(UiFrame& frame) {
  engine::LiveScene& live = frame.live;
  const std::optional<glm::ivec2> p = live.sceneOptions.selectedPixel;
  if (!p) {
    ray_.calculation.reset();
    return nullptr;
  }
  engine::TeachingSession& s = live.session;
  const std::vector<RayRecord>& records = s.records();
  const VirtualScreen& vs = s.scene().virtualScreen;
  ray_.subRay = std::clamp(ray_.subRay, 0, superSampleCount(vs.supersample) - 1);
  live.sceneOptions.selectedSubRay = vs.supersample > 1 ? ray_.subRay : -1;
  const std::size_t index = superSampleIndex(vs.width, p->x, p->y, vs.supersample, ray_.subRay);
  if (p->x >= vs.width || p->y >= vs.height || index >= records.size()) {
    ray_.calculation.reset();
    return nullptr;
  }
  // Rebuilt when the records were re-traced or another pixel or sub-ray was picked.
  const std::uint64_t key = s.traceCount();
  if (!ray_.calculation || key != ray_.calculationKey || ray_.calculationPixel != *p ||
      ray_.calculationSubRay != ray_.subRay) {
    ray_.calculation = buildRayCalculation(records[index], s.scene().render, s.volume(), s.scene().model, *p);
    ray_.calculationKey = key;
    ray_.calculationPixel = *p;
    ray_.calculationSubRay = ray_.subRay;
    if (ray_.selectedRow >= int(ray_.calculation->rows.size())) ray_.selectedRow = -1;
  }
  return &*ray_.calculation;
}

void TeachingUi::updateHighlight(UiFrame& frame) {
  engine::GeometryList& extra = frame.live.extraGeometry;
  // Take back what this UI appended last frame (others — the headset's controllers — append
  // their own and may have cleared the list meanwhile).
  extra.spheres.resize(extra.spheres.size() - std::min(extra.spheres.size(), ray_.highlightSpheres));
  extra.boxEdges.resize(extra.boxEdges.size() - std::min(extra.boxEdges.size(), ray_.highlightEdges));
  ray_.highlightSpheres = ray_.highlightEdges = 0;
  const RayCalculation* calc = currentCalculation(frame);
  engine::TeachingSceneOptions& sceneOptions = frame.live.sceneOptions;
  sceneOptions.selectedSampleRadius = 0.0f;
  ray_.gridCells = 0;
  ray_.gridTruncated = false;
  if (!calc) return;
  if (ray_.showVoxelGrid) {
    // The cells the selected ray crosses and their voxel centres; its samples drawn small enough
    // (a third of a voxel) to be seen between the centres.
    engine::TeachingSession& s = frame.live.session;
    const VirtualScreen& vs = s.scene().virtualScreen;
    const RayRecord& ray =
        s.records()[superSampleIndex(vs.width, calc->pixel.x, calc->pixel.y, vs.supersample, ray_.calculationSubRay)];
    const std::size_t edgesBefore = extra.boxEdges.size(), spheresBefore = extra.spheres.size();
    bool truncated = false;
    ray_.gridCells = engine::addVoxelGrid(ray, s.volume().dims(), s.volume().worldExtent(), s.scene().model.matrix(),
                                          engine::VoxelGridOptions{}, extra, &truncated);
    ray_.gridTruncated = truncated;
    ray_.highlightEdges += extra.boxEdges.size() - edgesBefore;
    ray_.highlightSpheres += extra.spheres.size() - spheresBefore;
    const glm::vec3 voxel = s.volume().worldExtent() / glm::vec3(s.volume().dims());
    if (ray_.gridCells > 0)
      sceneOptions.selectedSampleRadius = 0.3f * std::min({voxel.x, voxel.y, voxel.z}) * s.scene().model.scale;
  }
  if (ray_.selectedRow < 0 || ray_.selectedRow >= int(calc->rows.size())) return;
  const RayCalculationRow& row = calc->rows[std::size_t(ray_.selectedRow)];
  engine::TeachingSession& s = frame.live.session;
  const float scale = s.scene().model.scale;
  const float radius = (sceneOptions.selectedSampleRadius > 0.0f ? sceneOptions.selectedSampleRadius
                                                                 : sceneOptions.sampleRadius * scale) *
                       2.2f;
  // The selected sample: a larger sphere around it in a colour no transfer function, background
  // or ray here uses (white was lost against the light grey background and pale tissue).
  extra.spheres.push_back({row.position, radius, kHighlightColour});
  ++ray_.highlightSpheres;
  // Its cell of the voxel grid: the 8 voxel centres it interpolates between, as small spheres
  // (brighter for a larger weight), and the cell's edges.
  const glm::ivec3 dims = s.volume().dims();
  const glm::vec3 extent = s.volume().worldExtent();
  const glm::mat4 model = s.scene().model.matrix();
  const auto voxelCentre = [&](glm::vec3 v) {
    const glm::vec3 box = ((v + 0.5f) / glm::vec3(dims) - 0.5f) * extent;
    return glm::vec3(model * glm::vec4(box, 1.0f));
  };
  try {
    const VirtualScreen& vs = s.scene().virtualScreen;
    const TrilinearBreakdown t =
        trilinearBreakdown(frame.live.session.records()[superSampleIndex(vs.width, calc->pixel.x, calc->pixel.y,
                                                                         vs.supersample, ray_.calculationSubRay)],
                           ray_.selectedRow, s.scene().render, s.volume(), s.scene().model);
    for (const TrilinearCorner& c : t.corners) {
      const float w = std::clamp(c.weight, 0.0f, 1.0f);
      extra.spheres.push_back({voxelCentre(glm::vec3(c.voxel)), radius * (0.25f + 0.35f * w),
                               glm::vec4(glm::vec3(0.35f + 0.65f * w, 0.55f + 0.45f * w, 1.0f), 1.0f)});
      ++ray_.highlightSpheres;
    }
    // A [−1,1]³ box onto the cell between the two voxel-centre corners (world, model applied).
    const glm::vec3 loBox = ((glm::vec3(t.base) + 0.5f) / glm::vec3(dims) - 0.5f) * extent;
    const glm::vec3 hiBox = ((glm::vec3(t.base) + 1.5f) / glm::vec3(dims) - 0.5f) * extent;
    const glm::mat4 cell =
        model * glm::mat4(glm::vec4(0.5f * (hiBox.x - loBox.x), 0, 0, 0),
                          glm::vec4(0, 0.5f * (hiBox.y - loBox.y), 0, 0),
                          glm::vec4(0, 0, 0.5f * (hiBox.z - loBox.z), 0), glm::vec4(0.5f * (loBox + hiBox), 1.0f));
    extra.boxEdges.push_back({cell, glm::vec4(0.5f, 0.85f, 1.0f, 1.0f)});
    ++ray_.highlightEdges;
  } catch (const std::exception&) {
    // A row the breakdown cannot explain shows the sample alone.
  }
}

void TeachingUi::beginPanels(UiFrame& frame) {
  items_.clear();
  engine::LiveScene& live = frame.live;
  performance_.smoothedFrameMs = performance_.smoothedFrameMs <= 0
                                     ? frame.dt * 1000.0
                                     : 0.9 * performance_.smoothedFrameMs + 0.1 * frame.dt * 1000.0;
  pollWorkers(frame);

  // The records, traced here when stale so that the trace can be timed for the Performance panel.
  const auto start = std::chrono::steady_clock::now();
  live.session.records();
  if (live.session.traceCount() != performance_.seenTraceCount) {
    performance_.traceMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    performance_.seenTraceCount = live.session.traceCount();
  }

  // The TF: a change made elsewhere (a scene load, another view) comes into the editor.
  if (live.session.tfRevision() != tfPanel_.seenSessionRevision) {
    tfPanel_.editor.setTransferFunction(live.session.scene().transferFunction);
    tfPanel_.seenSessionRevision = live.session.tfRevision();
    tfPanel_.pushedRevision = tfPanel_.editor.revision();
    if (tfPanel_.selectedPoint >= int(tfPanel_.editor.size())) tfPanel_.selectedPoint = -1;
  }
}

void TeachingUi::endPanels(UiFrame& frame) {
  engine::LiveScene& live = frame.live;
  // "Fine picture" follows the rays' step (a key may have changed it): never coarser than it.
  if (live.pictureStepVoxels > 0.0f) live.pictureStepVoxels = finePictureStep(live.session.scene().render.stepVoxels);
  // The editor's edits go to the session in the same frame.
  if (tfPanel_.editor.revision() != tfPanel_.pushedRevision) {
    live.session.setTransferFunction(tfPanel_.editor.transferFunction());
    tfPanel_.pushedRevision = tfPanel_.editor.revision();
    tfPanel_.seenSessionRevision = live.session.tfRevision();
  }
  if (live.sceneOptions.selectedPixel != lastSelected_ || live.sceneOptions.hideMissedRays != lastHide_) {
    refreshAnimationLengths(frame);
    lastSelected_ = live.sceneOptions.selectedPixel;
    lastHide_ = live.sceneOptions.hideMissedRays;
  }
  updateHighlight(frame);
  // The tutorial's current step is checked every frame on a fresh snapshot.
  tutorialPanel_.tutorial.update(tutorialState(frame));
}

void TeachingUi::menuBar(UiFrame& frame) {
  if (!ImGui::BeginMainMenuBar()) return;
  if (ImGui::BeginMenu("File")) {
    if (ImGui::MenuItem("Scene file...")) open_[Panel::SceneFile] = true;
    // The mesh list and its path field are on the scene file tab.
    if (ImGui::MenuItem("Open mesh...")) open_[Panel::SceneFile] = true;
    note("Menu/File/Open mesh");
    if (frame.quit && ImGui::MenuItem("Quit", "Esc")) *frame.quit = true;
    ImGui::EndMenu();
  }
  note("Menu/File");
  if (ImGui::BeginMenu("Scene")) {
    // Writes at once to the scene file tab's glTF path, which opens to show the message.
    if (ImGui::MenuItem("Export glTF")) {
      open_[Panel::SceneFile] = true;
      exportGltf(frame);
    }
    note("Menu/Scene/Export glTF");
    ImGui::EndMenu();
  }
  note("Menu/Scene");
  if (ImGui::BeginMenu("View")) {
    for (Panel p : allPanels()) {
      bool open = panelOpen(p);
      if (ImGui::MenuItem(toString(p), nullptr, &open)) open_[p] = open;
    }
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Help")) {
    bool open = panelOpen(Panel::Help);
    if (ImGui::MenuItem("Keys and controls", "F1", &open)) open_[Panel::Help] = open;
    note("Menu/Help/Keys and controls");
    ImGui::EndMenu();
  }
  note("Menu/Help");
  if (busy()) {
    ImGui::Separator();
    ImGui::TextUnformatted(dataset_.task.active()                 ? "loading..."
                           : tutorialPanel_.scenarioTask.active() ? "checking the scenario..."
                           : renderImage_.task.active()           ? "rendering..."
                                                                  : "measuring...");
  }
  ImGui::EndMainMenuBar();
}

void TeachingUi::drawPanelContent(Panel panel, UiFrame& frame) {
  switch (panel) {
    case Panel::Controls: controlsPanel(frame); break;
    case Panel::Camera: cameraPanel(frame); break;
    case Panel::RenderImage: renderImagePanel(frame); break;
    case Panel::TransferFunction: tfEditorPanel(frame); break;
    case Panel::Preview: previewPanel(frame); break;
    case Panel::RayCalculation: rayCalculationPanel(frame); break;
    case Panel::Tutorial: tutorialPanel(frame); break;
    case Panel::Performance: performancePanel(frame); break;
    case Panel::SceneFile: sceneFilePanel(frame); break;
    case Panel::Help: helpPanel(frame); break;
  }
}

namespace {

// The left column's tabs: the settings, each with the tooltip its name shows.
struct SettingsTab {
  Panel panel;
  const char* name;
  const char* help;
};
const SettingsTab kSettingsTabs[] = {
    {Panel::Controls, "Ray caster", "The dataset and how the rays sample and composite it."},
    {Panel::Camera, "Camera", "The virtual camera, its screen, and where the volume stands."},
    {Panel::RenderImage, "Image", "A full image with the CPU tracer, saved as PNG."},
    {Panel::Performance, "Performance", "Frame time, samples per second, and the error against a converged image."},
    {Panel::SceneFile, "Scene", "Save or load the whole state as a scene file."}};

// The default layout for a display of W×H below the menu bar: two columns and a strip at the
// bottom leave the middle to the 3D view (freeRect()): the settings on the left above the
// tutorial that asks for them; on the right what one ray does; the transfer function below the
// view, where its changes are seen.
struct Layout {
  float W = 0, H = 0, top = 0;
  float left = 0, right = 0;  // the columns' widths
  float tfHeight = 0, tutorialHeight = 0, previewHeight = 0;
};

// The panels' size against the default (1; a 4K monitor's content scale 2): applyVvrtStyle's
// 8-pixel window padding, which ImGuiLayer scales with the fonts.
float uiScale() { return std::max(0.25f, ImGui::GetStyle().WindowPadding.x / 8.0f); }

Layout defaultLayout(glm::vec2 display, bool tutorialOpen) {
  Layout l;
  l.W = display.x;
  l.H = display.y;
  l.top = ImGui::GetFrameHeight();
  // The left column is as wide as the settings' tab names need (else they are cut to
  // "Perfor..."), within 27–30 % of the display: a tab is its name and the frame's padding on
  // both sides and a pixel of rounding, the tabs ItemInnerSpacing apart (ImGui's TabBarLayout),
  // the window's padding around them (no scrollbar beside them: settingsWindow). At 1280x800 that
  // is 383 of the 384 pixels the column may have.
  const ImGuiStyle& style = ImGui::GetStyle();
  float tabsWidth = 2.0f * style.WindowPadding.x + 1.0f - style.ItemInnerSpacing.x;
  for (const SettingsTab& t : kSettingsTabs)
    tabsWidth +=
        std::ceil(ImGui::CalcTextSize(t.name).x) + 2.0f * style.FramePadding.x + 1.0f + style.ItemInnerSpacing.x;
  // The pixel sizes below are for the default scale; a monitor's content scale (imgui_layer.h)
  // makes the fonts larger, and the columns grow with them.
  const float k = uiScale();
  l.left = std::min(std::max({340.0f * k, tabsWidth, l.W * 0.27f}), std::max(340.0f * k, l.W * 0.30f));
  // The right column as wide as the ray table needs (every column in sight), within 36–40 %.
  const float table = rayTableWidth() + 2.0f * style.WindowPadding.x + style.ScrollbarSize + 4.0f;
  l.right = std::min(std::max(std::min(460.0f * k, l.W * 0.36f), table), l.W * 0.40f);
  l.tfHeight = std::min(290.0f * k, l.H * 0.30f);
  l.tutorialHeight = tutorialOpen ? std::min(250.0f * k, l.H * 0.30f) : 0.0f;
  l.previewHeight = std::min(280.0f * k, l.H * 0.28f);  // the ray table below it needs the room more
  return l;
}

}  // namespace

void TeachingUi::settingsWindow(UiFrame& frame, glm::vec2 pos, glm::vec2 size) {
  if (!panelOpen(Panel::Controls)) return;
  ImGui::SetNextWindowPos(ImVec2(pos.x, pos.y), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(size.x, size.y), ImGuiCond_FirstUseEver);
  bool open = true;
  // The window itself never scrolls: a tab's content scrolls in a child below the tab bar, so
  // the tabs stay in sight and keep the window's whole width (a scrollbar beside them cut
  // "Performance" to "Performa..." at 1280x800).
  if (ImGui::Begin("Settings", &open, ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse)) {
    if (ImGui::BeginTabBar("settings tabs")) {
      for (const SettingsTab& t : kSettingsTabs) {
        const bool shown = ImGui::BeginTabItem(t.name);
        note(std::string("Settings/tab ") + t.name);
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s: %s", t.name, t.help);
        if (shown) {
          ImGui::BeginChild("##settings tab content");
          // One group around the tab's content: its rect is what the content covers (a "(?)"
          // included), which the UI tests hold against the room the tab has (the child's rect).
          ImGui::BeginGroup();
          drawPanelContent(t.panel, frame);
          ImGui::EndGroup();
          note("Settings/content");
          noteWindow("Settings content");
          ImGui::EndChild();
          ImGui::EndTabItem();
        }
      }
      ImGui::EndTabBar();
    }
  }
  noteWindow("Settings");
  ImGui::End();
  open_[Panel::Controls] = open;
}

void TeachingUi::panelWindow(Panel p, UiFrame& frame, glm::vec2 pos, glm::vec2 size) {
  if (!panelOpen(p)) return;
  ImGui::SetNextWindowPos(ImVec2(pos.x, pos.y), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(size.x, size.y), ImGuiCond_FirstUseEver);
  bool open = true;
  if (ImGui::Begin(toString(p), &open)) drawPanelContent(p, frame);
  noteWindow(toString(p));
  ImGui::End();
  open_[p] = open;
}

void TeachingUi::draw(UiFrame& frame) {
  if (frame.liveViewProblem != shownLiveViewProblem_) {
    if (!frame.liveViewProblem.empty()) {
      setMessage("The live view is off: " + frame.liveViewProblem +
                     ". The rays, samples, preview and Render Image still work (the CPU tracer).",
                 true);
    }
    shownLiveViewProblem_ = frame.liveViewProblem;
  }
  beginPanels(frame);
  menuBar(frame);
  const Layout l = defaultLayout(frame.displaySize, panelOpen(Panel::Tutorial));
  settingsWindow(frame, {0, l.top}, {l.left, l.H - l.top - l.tutorialHeight});
  panelWindow(Panel::Tutorial, frame, {0, l.H - l.tutorialHeight}, {l.left, l.tutorialHeight});
  panelWindow(Panel::Preview, frame, {l.W - l.right, l.top}, {l.right, l.previewHeight});
  panelWindow(Panel::RayCalculation, frame, {l.W - l.right, l.top + l.previewHeight},
              {l.right, l.H - l.top - l.previewHeight});
  panelWindow(Panel::TransferFunction, frame, {l.left, l.H - l.tfHeight}, {l.W - l.left - l.right, l.tfHeight});
  // What the panels leave uncovered where they are this frame: moved, resized or collapsed by
  // the user, put back from a kept layout, or closed (their room given back).
  std::vector<glm::vec4> panels;
  for (const char* name : {"Settings", "Tutorial", "Render preview", "Ray calculation", "Transfer function"}) {
    if (const std::optional<ItemRect> r = item(std::string("Window/") + name))
      panels.emplace_back(r->min.x, r->min.y, r->max.x, r->max.y);
  }
  freeRect_ = largestFreeRect(glm::vec4(0.0f, l.top, l.W, l.H), panels);
  if (!frame.liveViewProblem.empty()) liveViewBanner(frame.liveViewProblem);
  // The help floats over the 3D view (it is asked for: F1, the window's key, or Help ▸ Keys and
  // controls); on opening, every panel is drawn once out of sight so it lists every control.
  if (frame.live.showHelp != helpWasOpen_) open_[Panel::Help] = frame.live.showHelp;
  if (panelOpen(Panel::Help) && !censusDone_) controlsCensus(frame);
  // Centred on the 3D view, wider than it when the view is narrow (it is read, then closed).
  const float helpW = std::min(640.0f * uiScale(), l.W - 32.0f),
              helpH = std::max(240.0f * uiScale(), freeRect_.w - freeRect_.y - 32.0f);
  const float helpX = std::clamp(0.5f * (freeRect_.x + freeRect_.z - helpW), 0.0f, std::max(0.0f, l.W - helpW));
  panelWindow(Panel::Help, frame, {helpX, freeRect_.y + 16.0f}, {helpW, helpH});
  frame.live.showHelp = helpWasOpen_ = panelOpen(Panel::Help);
  fpsReadout();
  gizmoToolbar(frame);
  endPanels(frame);
}

void TeachingUi::controlsCensus(UiFrame& frame) {
  // Nothing here is seen or clicked (no inputs, off the display): the panels only register their
  // controls' tooltips. The item rectangles tests and the tutorial read stay those of the real
  // windows.
  const std::map<std::string, ItemRect> items = items_;
  ImGui::SetNextWindowPos(ImVec2(-20000.0f, -20000.0f));
  ImGui::SetNextWindowSize(ImVec2(640.0f, 900.0f));
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoInputs | ImGuiWindowFlags_NoNav |
                                 ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoFocusOnAppearing |
                                 ImGuiWindowFlags_NoBringToFrontOnFocus;
  ImGui::Begin("##controls census", nullptr, flags);
  for (Panel p : allPanels()) {
    if (p == Panel::Help) continue;
    ImGui::PushID(int(p));
    drawPanelContent(p, frame);
    ImGui::PopID();
  }
  ImGui::End();
  items_ = items;
  censusDone_ = true;
}

void TeachingUi::fpsReadout() {
  // The frame rate where the class looks: over the 3D view's top right corner, under the panels.
  const double ms = performance_.smoothedFrameMs;
  if (!(ms > 0.0)) return;
  char text[64];
  // Below 10 fps (software GL) a tenth: "0 fps" read as a frozen window.
  const double fps = 1000.0 / ms;
  std::snprintf(text, sizeof text, fps < 9.95 ? "%.1f fps  %.0f ms" : "%.0f fps  %.1f ms", fps, ms);
  const ImVec2 size = ImGui::CalcTextSize(text);
  const float pad = 6.0f;
  const ImVec2 a(freeRect_.z - size.x - 3.0f * pad, freeRect_.y + pad);
  const ImVec2 b(a.x + size.x + 2.0f * pad, a.y + size.y + pad);
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  dl->AddRectFilled(a, b, IM_COL32(0, 0, 0, 150), 4.0f);
  dl->AddText(ImVec2(a.x + pad, a.y + 0.5f * pad), IM_COL32(235, 235, 235, 255), text);
  items_["View/fps"] = ItemRect{{a.x, a.y}, {b.x, b.y}};
}

// Over the top of the 3D view, where the volume is missing: that the live view is off and the
// first line of why (a compile log goes on for lines; the terminal has all of it).
void TeachingUi::liveViewBanner(const std::string& problem) {
  std::string reason = problem.substr(0, problem.find('\n'));
  while (!reason.empty() && (reason.back() == ':' || reason.back() == ' ')) reason.pop_back();
  if (reason.size() > 160) reason = reason.substr(0, 157) + "...";
  const float width = std::max(120.0f, freeRect_.z - freeRect_.x - 16.0f);
  ImGui::SetNextWindowPos(ImVec2(freeRect_.x + 8.0f, freeRect_.y + 8.0f));
  ImGui::SetNextWindowSize(ImVec2(width, 0.0f));
  ImGui::SetNextWindowBgAlpha(0.85f);
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove |
                                 ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoFocusOnAppearing |
                                 ImGuiWindowFlags_NoNav | ImGuiWindowFlags_NoInputs;
  ImGui::Begin("##live view off", nullptr, flags);
  ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.6f, 0.5f, 1.0f));
  ImGui::TextWrapped(
      "Live view off: %s. The rest of the scene and the CPU images still work; the terminal has the details.",
      reason.c_str());
  ImGui::PopStyleColor();
  ImGui::End();
}

void TeachingUi::drawTabbed(UiFrame& frame) {
  beginPanels(frame);
  ImGui::SetNextWindowPos(ImVec2(0, 0));
  ImGui::SetNextWindowSize(ImVec2(frame.displaySize.x, frame.displaySize.y));
  ImGui::Begin("VVRT", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  if (ImGui::BeginTabBar("all panels")) {
    for (Panel p : allPanels()) {
      if (ImGui::BeginTabItem(toString(p))) {
        drawPanelContent(p, frame);
        ImGui::EndTabItem();
      }
    }
    ImGui::EndTabBar();
  }
  ImGui::End();
  endPanels(frame);
}

void TeachingUi::drawSingle(Panel panel, UiFrame& frame) {
  beginPanels(frame);
  ImGui::SetNextWindowPos(ImVec2(0, 0));
  ImGui::SetNextWindowSize(ImVec2(frame.displaySize.x, frame.displaySize.y));
  // Its own window name: the layout's window of the same panel keeps its place and size.
  ImGui::Begin((std::string(toString(panel)) + "##single").c_str(), nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  drawPanelContent(panel, frame);
  ImGui::End();
  endPanels(frame);
}

}  // namespace vvrt::ui
