// The teaching UI's panels (issue 5), drawn with Dear ImGui into whatever ImGui context is
// current: the desktop window's (DesktopUiExtension), a headless one (tests, PNGs of a panel) or
// the headset's quad (WorldPanel). Every control edits the one settings model through
// engine::LiveScene (its TeachingSession, scene options and animation), during the ImGui frame
// and so before the frame's LiveScene::prepare: the live view and the tracer's records follow in
// the same frame. The numbers a panel shows come from ui/model (ray calculation, TF editor,
// tutorial) and from the session's records; nothing here recomputes the raycasting.
//
// Owns the panel state (selection, file paths, messages), the workers (volume loads, Render
// Image, the error measurement, the scenarios' Start and Check) and the Render Image texture. Does not own the ImGui context
// (ImGuiLayer) or the window.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <glm/glm.hpp>

#include "vvrt/engine/gl/texture2d.h"
#include "vvrt/ui/model/ray_calculation.h"
#include "vvrt/ui/model/tf_editor.h"
#include "vvrt/ui/model/tutorial.h"
#include "vvrt/ui/background_task.h"
#include "vvrt/ui/scene_picking.h"
#include "vvrt/raycast/image.h"
#include "vvrt/raycast/scene.h"
#include "vvrt/raycast/tracer.h"

namespace vvrt::engine {
class LiveScene;
class OrbitController;
}  // namespace vvrt::engine

namespace vvrt::ui {

enum class Panel { Controls, Camera, RenderImage, TransferFunction, Preview, RayCalculation, Tutorial, Performance, SceneFile };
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
};

struct UiOptions {
  std::string assetDir;          // bundled volumes are listed from assetDir/volumes
  bool unicode = true;           // the font has Greek letters and math symbols
  bool showTutorial = true;
};

struct ItemRect {
  glm::vec2 min{0}, max{0};
  glm::vec2 centre() const { return 0.5f * (min + max); }
};

class TeachingUi {
 public:
  // The part of the display the default layout leaves to the 3D view after draw(): min x, min y
  // (from the top), max x, max y in display pixels.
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
  std::vector<std::string> itemKeys() const;

  // Starts loading a volume (a builtin name or a file path) on the worker; its preset TF comes
  // with it. The previous volume stays until it is done; a failure leaves a message.
  void loadVolume(const VolumeSource& source);
  bool busy() const;                 // a load, a render, a measurement or a scenario check is running
  // Waits for the workers and applies what they produced (tests).
  void finishWork(UiFrame& frame);
  const std::string& lastMessage() const { return message_; }
  bool lastMessageIsError() const { return messageIsError_; }

  // The snapshot the tutorial checks (filled from the session and the panels).
  TutorialState tutorialState(const UiFrame& frame) const;

  TransferFunctionEditor& tfEditor() { return tf_; }
  Tutorial& tutorial() { return tutorial_; }
  int selectedRow() const { return selectedRow_; }
  // The ray calculation the panel showed last frame (null: no pixel selected).
  const RayCalculation* shownCalculation() const { return calculation_ ? &*calculation_ : nullptr; }
  const Image& renderedImage() const { return renderedImage_; }
  bool panelOpen(Panel p) const;
  void setPanelOpen(Panel p, bool open);
  std::uint64_t pixelSelections() const { return pixelSelections_; }

  // Scenarios: Start (which renders the scenario's reference images) and Check run the model's
  // CPU tracer on a worker; the panel shows "checking…" meanwhile and keeps the last result.
  bool scenarioWorking() const { return scenarioTask_.active(); }
  bool scenarioStarted() const { return scenario_ != nullptr; }
  const std::optional<ScenarioResult>& scenarioResult() const { return scenarioResult_; }
  // The thread the last finished scenario work ran on (tests: never the UI's own).
  std::thread::id scenarioWorkerThread() const { return scenarioWorkerThread_; }
  // Smaller images for the scenario checks (tests); the default is the model's.
  void setScenarioOptions(const ScenarioOptions& options) { scenarioOptions_ = options; }

  // Performance: the live view's samples per ray (estimated from a 32×32 CPU trace of the same
  // view), samples per second from it, and the last "Measure error".
  struct ErrorMeasurement {
    ImageError error;
    double testMs = 0, referenceMs = 0;
    float referenceStep = 0;
    glm::ivec2 size{0};
  };
  double samplesPerRayEstimate() const { return samplesPerRay_; }
  double samplesPerSecondEstimate(const UiFrame& frame) const;
  const std::optional<ErrorMeasurement>& lastErrorMeasurement() const { return lastError_; }

 private:
  // Per frame, before any panel: workers' results, the TF in both directions, the tutorial.
  void beginPanels(UiFrame& frame);
  void endPanels(UiFrame& frame);
  void drawPanelContent(Panel panel, UiFrame& frame);
  void menuBar(UiFrame& frame);

  void controlsPanel(UiFrame& frame);
  void cameraPanel(UiFrame& frame);
  void renderImagePanel(UiFrame& frame);
  void tfEditorPanel(UiFrame& frame);
  void previewPanel(UiFrame& frame);
  void rayCalculationPanel(UiFrame& frame);
  void tutorialPanel(UiFrame& frame);
  void performancePanel(UiFrame& frame);
  void sceneFilePanel(UiFrame& frame);
  void datasetSection(UiFrame& frame);

  void note(const std::string& key);  // the last item's rect under `key`
  void setMessage(std::string text, bool error);
  void applySettings(UiFrame& frame, const RenderSettings& settings);
  void refreshAnimationLengths(UiFrame& frame);
  void pollWorkers(UiFrame& frame);
  void updateHighlight(UiFrame& frame);
  const RayCalculation* currentCalculation(UiFrame& frame);

  UiOptions options_;
  std::map<std::string, ItemRect> items_;
  std::string message_;
  bool messageIsError_ = false;
  std::optional<Panel> messageOwner_;  // the panel that alone shows message_ (none: every settings tab)
  std::map<Panel, bool> open_;

  // Transfer function editor.
  TransferFunctionEditor tf_;
  std::uint64_t tfPushed_ = 0, tfSeenSession_ = 0;
  HistogramOptions histogram_;
  int tfSelected_ = -1;
  std::string tfPath_ = "transfer_function.json";
  std::string tfPreset_;
  bool tfDragging_ = false;

  // Loading (datasets and scene files).
  struct Loaded {
    std::shared_ptr<Volume> volume;
  };
  BackgroundTask<Loaded> loadTask_;
  VolumeSource pendingSource_;
  std::optional<Scene> pendingScene_;  // a scene file waiting for its volume
  std::string datasetPath_;
  std::string browseDir_;
  bool showBrowser_ = false;
  std::string scenePath_ = "vvrt_scene.json";

  // Render Image.
  struct Rendered {
    Image image;
    RenderStats stats;
  };
  BackgroundTask<Rendered> renderTask_;
  glm::ivec2 renderSize_{400, 400};
  bool renderFromVirtualCamera_ = true;
  Image renderedImage_;
  RenderStats renderedStats_;
  gl::Texture2D renderTexture_;
  bool renderTextureDirty_ = false;
  float zoom_ = 1.0f;
  std::string imagePath_ = "vvrt_render.png";

  // Performance.
  BackgroundTask<ErrorMeasurement> errorTask_;
  std::optional<ErrorMeasurement> lastError_;
  double smoothedFrameMs_ = 0;
  double traceMs_ = 0;
  std::uint64_t seenTraceCount_ = 0;
  double samplesPerRay_ = 0;          // estimated for the live view from a small CPU trace
  std::uint64_t estimateKey_ = 0;
  double estimateAge_ = 1e9;

  // Ray calculation.
  int selectedRow_ = -1;
  std::optional<RayCalculation> calculation_;
  std::uint64_t calculationKey_ = ~0ull;
  glm::ivec2 calculationPixel_{-1};
  std::size_t highlightSpheres_ = 0, highlightEdges_ = 0;  // what this UI appended to extraGeometry

  // Tutorial and scenarios.
  Tutorial tutorial_;
  int scenarioIndex_ = 0;
  std::shared_ptr<const ScenarioRun> scenario_;  // shared with a check running on the worker
  std::optional<ScenarioResult> scenarioResult_;
  struct ScenarioWork {
    std::shared_ptr<const ScenarioRun> started;  // Start: the new run (its references rendered)
    std::optional<ScenarioResult> result;        // Check: the verdict
    std::thread::id thread;
  };
  BackgroundTask<ScenarioWork> scenarioTask_;
  std::uint64_t scenarioGeneration_ = 0, scenarioTaskGeneration_ = 0;  // a switch drops a stale outcome
  bool scenarioTaskIsCheck_ = false;
  std::thread::id scenarioWorkerThread_;
  ScenarioOptions scenarioOptions_;
  bool showHint_ = false;
  std::uint64_t pixelSelections_ = 0, sampleSelections_ = 0, imagesRendered_ = 0, flights_ = 0;
  std::optional<glm::ivec2> lastSelected_;
  bool lastHide_ = false;
  glm::vec4 freeRect_{0.0f};
};

}  // namespace vvrt::ui
