// The teaching UI's panels, drawn with Dear ImGui into whatever ImGui context is
// current: the desktop window's (DesktopUiExtension), a headless one (tests, PNGs of a panel) or
// the headset's quad (WorldPanel). Every control edits the one settings model through
// engine::LiveScene (its TeachingSession, scene options and animation), during the ImGui frame
// and so before the frame's LiveScene::prepare: the live view and the tracer's records follow in
// the same frame. The numbers a panel shows come from ui/model (ray calculation, TF editor,
// tutorial) and from the session's records; nothing here recomputes the raycasting.
//
// Composes the panels' state (one type per panel, in ui/panels/*.h: selection, file paths, the
// workers for volume loads, Render Image, the error measurement and the scenarios) and keeps what
// the panels share (messages, which panels are open, the item locator). Does not own the ImGui
// context (ImGuiLayer) or the window.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <glm/glm.hpp>

#include "vvrt/engine/desktop/desktop_keys.h"
#include "vvrt/raycast/image.h"
#include "vvrt/raycast/scene.h"
#include "vvrt/ui/gizmo_tool.h"
#include "vvrt/ui/model/ray_calculation.h"
#include "vvrt/ui/model/tf_editor.h"
#include "vvrt/ui/model/tutorial.h"
#include "vvrt/ui/panels/camera_panel.h"
#include "vvrt/ui/panels/controls_panel.h"
#include "vvrt/ui/panels/image_panels.h"
#include "vvrt/ui/panels/ray_panels.h"
#include "vvrt/ui/panels/scene_file_panel.h"
#include "vvrt/ui/panels/tf_panel.h"
#include "vvrt/ui/panels/tutorial_panel.h"
#include "vvrt/ui/scene_picking.h"

namespace vvrt::engine {
class LiveScene;
class TeachingSession;
class OrbitController;
class QualityController;
}  // namespace vvrt::engine

namespace vvrt::ui {

enum class Panel {
  Controls,
  Camera,
  RenderImage,
  TransferFunction,
  Preview,
  RayCalculation,
  Tutorial,
  Performance,
  SceneFile,
  Help
};
const char* toString(Panel panel);
std::vector<Panel> allPanels();

// What the panels see of the app this frame.
struct UiFrame {
  engine::LiveScene& live;
  engine::OrbitController* orbit = nullptr;  // the observer camera (null: none, e.g. a test)
  glm::vec2 displaySize{1280, 800};          // the ImGui display, in pixels
  double dt = 1.0 / 60.0;                    // seconds since the last frame
  float* renderScale = nullptr;              // the live view's resolution scale (null: not adjustable)
  glm::ivec2 liveViewSize{0};                // the live view's framebuffer size
  bool* quit = nullptr;                      // File ▸ Quit sets it (null: no Quit item)
  // The frame budget's controller (null: none): its level and measured error in Performance.
  const engine::QualityController* quality = nullptr;
  // Why the live volume cannot be drawn (a raycasting shader that did not build, a volume the GPU
  // cannot hold), empty while it can: the panels say it once, as an error.
  std::string liveViewProblem = {};
  // Where the window's Home key flies (null: no window); a load that frames the new scene sets it.
  std::optional<Camera>* homeCamera = nullptr;
  // The keys other extensions read themselves (the headset's), listed in the help (null: none).
  const std::vector<engine::KeyHelp>* extensionKeys = nullptr;
};

struct UiOptions {
  std::string assetDir;  // bundled volumes are listed from assetDir/volumes
  bool unicode = true;   // the font has Greek letters and math symbols
  bool showTutorial = true;
  // The window's start (DesktopUiExtension::attach): the starting dataset gets its teaching step
  // (teaching_defaults.h) and "Fine picture" is on. Off when the user chose a step or a scene.
  bool teachingStart = false;
  // The window's start: the observer camera frames the whole teaching scene (scene_framing.h).
  // Off when the user placed the observer (--eye, --target).
  bool frameAtStart = false;
  // The panels' size (fonts, paddings, the layout's columns) as a multiple of the default; 0: the
  // monitor's content scale (glfwGetWindowContentScale: 2 on a 4K monitor at 200 %). `--ui-scale`.
  float uiScale = 0.0f;
  // Where the window keeps its panel layout between runs (DesktopUiExtension: restored at the
  // start when it was saved for the same window size, saved at the end); empty: not kept.
  std::string layoutFile;
};

struct ItemRect {
  glm::vec2 min{0}, max{0};
  glm::vec2 centre() const { return 0.5f * (min + max); }
};

class TeachingUi {
 public:
  // The part of the display the panels leave to the 3D view after draw(), where they are this
  // frame (the largest rectangle none of them covers: scene_framing.h's largestFreeRect): min x,
  // min y (from the top), max x, max y in display pixels.
  glm::vec4 freeRect() const { return freeRect_; }
  explicit TeachingUi(UiOptions options = {});
  ~TeachingUi();
  TeachingUi(const TeachingUi&) = delete;
  TeachingUi& operator=(const TeachingUi&) = delete;

  // The whole UI as separate windows laid out for frame.displaySize (between NewFrame and Render).
  void draw(UiFrame& frame);
  // Every panel as a tab of one window filling the display (the headset's quad).
  void drawTabbed(UiFrame& frame);
  // One panel alone, filling the display (headless PNGs of each panel).
  void drawSingle(Panel panel, UiFrame& frame);

  // A click in the 3D view along `ray` (from mouseRay): selects the pixel whose quad or ray it
  // meets. True when a pixel was selected.
  bool clickScene(UiFrame& frame, const PickRay& ray);
  // Selects a virtual-screen pixel (or none) as the preview's click does.
  void selectPixel(UiFrame& frame, std::optional<glm::ivec2> pixel);

  // Where a widget was drawn in the last frame, by key ("Controls/Compositing/Maximum",
  // "Preview/pixel 1,2", "TF/plot", ...; see the panels). Tests drive the UI through these.
  std::optional<ItemRect> item(const std::string& key) const;

  // Starts loading a volume (a builtin name or a file path) on the worker; its preset TF comes
  // with it. The previous volume stays until it is done; a failure leaves a message.
  // A scene file's load passes its meshes, read on the worker too (a bad one fails the load).
  void loadVolume(const VolumeSource& source, const std::vector<MeshPlacement>& meshes = {});
  bool busy() const;  // a load, a render, a measurement or a scenario check is running
  // Waits for the workers and applies what they produced (tests).
  void finishWork(UiFrame& frame);
  const std::string& lastMessage() const { return message_; }
  // The meshes the scene file tab lists (empty before it first ran).
  std::size_t openedMeshCount() const { return sceneFile_.meshes ? sceneFile_.meshes->size() : 0; }
  bool lastMessageIsError() const { return messageIsError_; }

  // The snapshot the tutorial checks (filled from the session and the panels).
  TutorialState tutorialState(const UiFrame& frame) const;

  Tutorial& tutorial() { return tutorialPanel_.tutorial; }
  int selectedRow() const { return ray_.selectedRow; }
  // The ray calculation the panel showed last frame (null: no pixel selected).
  const RayCalculation* shownCalculation() const { return ray_.calculation ? &*ray_.calculation : nullptr; }
  const Image& renderedImage() const { return renderImage_.image; }
  bool panelOpen(Panel p) const;
  void setPanelOpen(Panel p, bool open);
  // The layout to keep between runs (layout_state.cpp): the windows' places and sizes, which
  // panels are open, the gizmo's mode and target, and the display size and scale it is for (JSON).
  std::string layoutState(glm::vec2 display) const;
  // Puts a kept layout back (between frames) when it was made for this display size and scale;
  // false with `why` (a layout for another screen, a bad file) and nothing changed.
  bool restoreLayoutState(const std::string& text, glm::vec2 display, std::string& why);
  std::uint64_t pixelSelections() const { return ray_.pixelSelections; }
  // The help's key table as it showed last (label, what it does): the window's, the gizmo's and
  // the other extensions' keys.
  const std::vector<std::pair<std::string, std::string>>& helpKeys() const { return helpKeys_; }
  // The gizmo in the 3D view (the desktop window feeds it the mouse; the toolbar sets its mode).
  GizmoTool& gizmo() { return gizmo_; }
  const GizmoTool& gizmo() const { return gizmo_; }
  // The help's list of controls (key → tooltip), as the help panel shows it.
  const std::map<std::string, std::string>& controlHelp() const { return controlHelp_; }
  // The voxel grid along the selected ray: the cells drawn last frame (0: none).
  int voxelGridCells() const { return ray_.gridCells; }
  // Which of the selected pixel's k² rays the ray table shows.
  int shownSubRay() const { return ray_.calculationSubRay; }

  // Scenarios: Start (which renders the scenario's reference images) and Check run the model's
  // CPU tracer on a worker; the panel shows "checking…" meanwhile and keeps the last result.
  bool scenarioWorking() const { return tutorialPanel_.scenarioTask.active(); }
  bool scenarioStarted() const { return tutorialPanel_.scenario != nullptr; }
  const std::optional<ScenarioResult>& scenarioResult() const { return tutorialPanel_.scenarioResult; }
  // The thread the last finished scenario work ran on (tests: never the UI's own).
  std::thread::id scenarioWorkerThread() const { return tutorialPanel_.workerThread; }

  // Performance: the live view's samples per ray (estimated from a 32×32 CPU trace of the same
  // view), samples per second from it, and the last "Measure error".
  double samplesPerRayEstimate() const { return performance_.samplesPerRay; }
  double samplesPerSecondEstimate(const UiFrame& frame) const;
  const std::optional<ErrorMeasurement>& lastErrorMeasurement() const { return performance_.lastError; }

 private:
  // Per frame, before any panel: workers' results, the TF in both directions, the tutorial.
  void beginPanels(UiFrame& frame);
  void endPanels(UiFrame& frame);
  void drawPanelContent(Panel panel, UiFrame& frame);
  void menuBar(UiFrame& frame);
  void liveViewBanner(const std::string& problem);
  // The default layout's windows: the settings tabs, and one panel (both FirstUseEver: the
  // user's moves and resizes stay).
  void settingsWindow(UiFrame& frame, glm::vec2 pos, glm::vec2 size);
  void panelWindow(Panel panel, UiFrame& frame, glm::vec2 pos, glm::vec2 size);

  void controlsPanel(UiFrame& frame);
  void cameraPanel(UiFrame& frame);
  void renderImagePanel(UiFrame& frame);
  void tfEditorPanel(UiFrame& frame);
  void tfFileRow();
  void selectedPointLine();
  void pointDensity(int i);
  void pointColour(int i);
  void pointAlpha(int i);
  bool pointRemove(int i);
  void previewPanel(UiFrame& frame);
  void rayCalculationPanel(UiFrame& frame);
  void superSampleChooser(engine::TeachingSession& s, glm::ivec2 pixel);
  void tutorialPanel(UiFrame& frame);
  void performancePanel(UiFrame& frame);
  void sceneFilePanel(UiFrame& frame);
  void exportGltf(UiFrame& frame);   // the scene file tab's Export glTF (and Scene ▸ Export glTF)
  void meshSection(UiFrame& frame);  // the scene file tab's meshes (File ▸ Open mesh…)
  void openMesh(UiFrame& frame, const std::string& path);
  void datasetSection(UiFrame& frame);
  void headerFacts();                // the Open browser's facts about its path (controls_panel.cpp)
  void frameSlider(UiFrame& frame);  // a 4-D volume's Frame slider
  void clipPlaneControls(RenderSettings& settings, float labelWidth);

  void helpPanel(UiFrame& frame);
  // The gizmo's mode and target over the 3D view's bottom left corner.
  void gizmoToolbar(UiFrame& frame);
  // Draws every panel once out of sight, so the help lists the controls of tabs not yet opened.
  void controlsCensus(UiFrame& frame);
  // The frame rate over the 3D view's top right corner.
  void fpsReadout();

  void note(const std::string& key);  // the last item's rect under `key`
  // A tooltip for the last item (panel_util.h's tip), also kept for the help under the item's
  // note() key: the help's list of controls is the panels' own tooltips.
  void tip(const char* text);
  void noteWindow(const std::string& name);  // the current window's rect under "Window/<name>"
  void setMessage(std::string text, bool error);
  void applySettings(UiFrame& frame, const RenderSettings& settings);
  void refreshAnimationLengths(UiFrame& frame);
  void pollWorkers(UiFrame& frame);
  void updateHighlight(UiFrame& frame);
  const RayCalculation* currentCalculation(UiFrame& frame);

  UiOptions options_;
  std::map<std::string, ItemRect> items_;
  // Every control drawn so far: its note() key (numbers at the end dropped: "Ray/row") → its tip.
  std::map<std::string, std::string> controlHelp_;
  std::vector<std::pair<std::string, std::string>> helpKeys_;
  GizmoTool gizmo_;
  std::string lastNoteKey_;
  ItemRect lastNoteRect_, pendingTipRect_;
  std::string pendingTip_;  // a tip given before its item's note()
  bool helpWasOpen_ = false;
  bool censusDone_ = false;
  std::string message_;
  std::string shownLiveViewProblem_;  // the live-view problem message_ last said (UiFrame)
  bool messageIsError_ = false;
  std::optional<Panel> messageOwner_;  // the panel that alone shows message_ (none: every settings tab)
  std::map<Panel, bool> open_;

  // Each panel's own state (ui/panels/*.h). The order matters on destruction: a worker is joined
  // before the state it reports into goes.
  TfPanelState tfPanel_;
  DatasetPanelState dataset_;
  SceneFilePanelState sceneFile_;
  CameraPanelState camera_;
  RenderImagePanelState renderImage_;
  PerformancePanelState performance_;
  RayPanelState ray_;
  TutorialPanelState tutorialPanel_;

  // What the ray animation's lengths were last refreshed for (endPanels).
  std::optional<glm::ivec2> lastSelected_;
  bool lastHide_ = false;
  glm::vec4 freeRect_{0.0f};
};

}  // namespace vvrt::ui
