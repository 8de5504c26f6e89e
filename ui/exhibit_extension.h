// The exhibit in the desktop window (`vvrt exhibit`, docs/exhibit.md): full screen on the chosen
// monitor without decorations or cursor, attract mode's tour when nobody is there, the visitor's
// big-button interface from the first touch, the fade back and the reset after the idle timeout,
// and the operator's PIN pad and menu. The modes and timers are ExhibitSession's, the tour
// ExhibitTour's (ui/model); this draws them with Dear ImGui and applies them to the one
// LiveScene. The window's own keys (Esc, the shortcuts) never reach the scene here.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "vvrt/engine/desktop/desktop_extension.h"
#include "vvrt/engine/gl/texture2d.h"
#include "vvrt/raycast/scene.h"
#include "vvrt/ui/imgui_layer.h"
#include "vvrt/ui/model/exhibit_config.h"
#include "vvrt/ui/model/exhibit_session.h"
#include "vvrt/ui/model/exhibit_story.h"
#include "vvrt/ui/model/exhibit_strings.h"
#include "vvrt/ui/model/exhibit_tour.h"

struct ImFont;

namespace vvrt::ui {

// A dataset that loaded: its config entry, scene, volume and the observer's framing of it.
struct ExhibitShownDataset {
  const ExhibitDataset* config = nullptr;
  Scene scene;
  std::shared_ptr<const Volume> volume;
  Camera camera;  // where the tour's path starts and a visitor's view is reset to
};

// The headset station's state, each frame (app/commands/exhibit_station.h joins the headset).
struct ExhibitHeadsetState {
  bool running = false;  // a session runs: a headset is there
  bool worn = false;     // and is worn (its session FOCUSED)
};

struct ExhibitOptions {
  const ExhibitConfig* config = nullptr;
  std::vector<ExhibitShownDataset> datasets;  // at least one
  ExhibitStrings strings;
  const ExhibitClock* clock = nullptr;  // the session's time (SteadyExhibitClock, or a test's)
  // A clock the extension moves by stepSeconds at the start of every frame (`--frames` runs:
  // the same pictures on any machine); null: the clock runs by itself.
  ManualExhibitClock* steppedClock = nullptr;
  double stepSeconds = 1.0 / 30.0;
  // Start in visitor mode, as if someone had just touched the screen (checks, screenshots).
  bool startAsVisitor = false;
  // Full screen on the config's monitor (when the config says so), no decorations, no cursor;
  // off: an ordinary window (development, tests).
  bool kiosk = true;
  std::function<void(const std::string&)> log;       // one line for the log (mode changes, operator)
  std::function<void(const ExhibitEvent&)> onEvent;  // each of the session's events, as they happen
  std::function<void(double ms)> onFrame;            // each frame's wall time (the daily counters)
  // The headset station (config "headset" not off): its state, read every frame (putting it on and
  // taking it off switch the modes through ExhibitSession::headsetWorn), and the wearer's view
  // drawn into the window's target while a visitor wears it (false: none to draw). Unset: none.
  std::function<ExhibitHeadsetState()> headset;
  std::function<bool(engine::DesktopContext&, const engine::RenderTarget&)> drawHeadsetMirror;
};

// What a run did, for `vvrt exhibit --stats` and the operator's stats.
struct ExhibitCounters {
  int sessions = 0;
  double visitorSeconds = 0;
  int idleTimeouts = 0, limitEnds = 0;
  int pinRejected = 0;
  int datasetSwitches = 0;
  int headsetPutOn = 0;  // the station's headset put on (a session's start or its continuation)
  bool quitRequested = false, reloadRequested = false;
};

// What one of the visitor's buttons does: a dataset's picture, a method's picture, a cut-away
// (0 whole, 1 front, 2 top, 3 side), the rays, the story's button, Back, Next, the language.
struct VisitorAction {
  enum class Kind { Dataset, Method, Cut, Rays, Story, StoryBack, StoryNext, Language };
  Kind kind;
  std::size_t index = 0;  // Dataset, Method, Cut
};

class ExhibitExtension final : public engine::DesktopExtension {
 public:
  explicit ExhibitExtension(ExhibitOptions options);
  ~ExhibitExtension() override;

  void attach(engine::DesktopContext& ctx) override;
  void beginFrame(engine::DesktopContext& ctx) override;
  void endFrame(engine::DesktopContext& ctx) override;
  bool capturesMouse() const override { return capturesMouse_; }
  bool capturesKeyboard() const override { return true; }  // no window shortcut, no Esc
  bool drawScene(engine::DesktopContext& ctx, const engine::RenderTarget& target) override;
  void drawOverlay(engine::DesktopContext& ctx, const engine::RenderTarget& target) override;
  void detach(engine::DesktopContext& ctx) override;

  ExhibitSession& session() { return *session_; }
  ExhibitMode mode() const { return session_->mode(); }
  const ExhibitHeadsetState& headset() const { return headset_; }
  const ExhibitCounters& counters() const { return counters_; }
  std::size_t currentDataset() const { return current_; }
  // The story as shown (its steps whose datasets loaded), where it is, and whether it is open.
  std::size_t storySteps() const { return story_.size(); }
  std::size_t storyStep() const { return storyStep_; }
  bool storyOpen() const { return storyOpen_; }
  // A press on a visitor's button without the pointer (a test's synthetic visitor, with its
  // touches in the frame's input events): done at the next frame, in visitor mode only, as the
  // button would.
  void press(const VisitorAction& a) { queued_.push_back(a); }

 private:
  void handleInput(engine::DesktopContext& ctx);
  void handleEvents(engine::DesktopContext& ctx);
  void resetAll(engine::DesktopContext& ctx);
  void showDataset(engine::DesktopContext& ctx, std::size_t index);
  void applyLook(engine::DesktopContext& ctx, std::optional<Compositing> compositing, const std::string& tf,
                 const std::string& cut, bool rays);
  void runTour(engine::DesktopContext& ctx);
  void buildStory();
  void showStoryStep(engine::DesktopContext& ctx, std::size_t index);
  void applyStoryLookNow(engine::DesktopContext& ctx, const StoryLook& look, const std::string& cut);
  void makeThumbnails();
  void act(engine::DesktopContext& ctx, const VisitorAction& a);
  static const std::vector<std::string>& visitorCuts();

  void drawAttract(glm::vec2 display);
  void drawVisitor(engine::DesktopContext& ctx, glm::vec2 display);
  void drawStory(engine::DesktopContext& ctx, glm::vec2 display);
  void drawCountdown(glm::vec2 display);
  void drawOperator(glm::vec2 display);
  void drawFade(glm::vec2 display);
  void say(const std::string& line);
  // The headset station (exhibit_station.cpp).
  void followHeadset();
  bool mirrorShown() const;
  void drawStation(glm::vec2 display);
  void drawStationInvite(glm::vec2 display);

  ExhibitOptions options_;
  std::unique_ptr<ExhibitSession> session_;
  std::unique_ptr<ExhibitTour> tour_;
  std::unique_ptr<ImGuiLayer> layer_;
  ImFont* big_ = nullptr;
  ImFont* medium_ = nullptr;
  bool capturesMouse_ = true;

  std::size_t current_ = 0;      // the dataset shown
  std::size_t tourStep_ = ~0ul;  // the tour step last applied (attract)
  std::size_t tourDataset_ = ~0ul;
  bool rays_ = false;              // the virtual camera and its rays are drawn
  bool storyMovedScreen_ = false;  // a story step set the virtual camera (applyLook puts it back)
  std::string cut_;                // the visitor's cut-away
  // The story's steps whose datasets are shown, each with the dataset it shows (kStoryStart:
  // the one shown when the visitor opened the story).
  struct ShownStoryStep {
    const StoryStep* step;
    const StoryBasis* basis;
    std::size_t dataset;
  };
  static constexpr std::size_t kStoryStart = ~std::size_t(0);
  std::vector<ShownStoryStep> story_;
  std::size_t storyStep_ = 0;
  std::size_t storyStartDataset_ = 0;
  bool storyOpen_ = false;
  std::vector<std::uint8_t> storyPicture_;  // the story's button (CPU tracer, at start)
  gl::Texture2D storyTexture_;
  bool pinRejectedShown_ = false;  // "wrong PIN" on the pad until the next digit
  bool cornerDown_ = false;        // a press in the operator's corner, not lifted yet
  std::vector<VisitorAction> queued_;

  // Picture buttons: each dataset, and each compositing method of each dataset.
  struct Thumbnails {
    std::vector<std::uint8_t> dataset;
    std::vector<std::vector<std::uint8_t>> methods;
    gl::Texture2D datasetTexture;
    std::vector<gl::Texture2D> methodTextures;
  };
  std::vector<Thumbnails> thumbnails_;
  static constexpr int kThumbnail = 160;
  ExhibitCounters counters_;
  ExhibitHeadsetState headset_;  // as read this frame
};

}  // namespace vvrt::ui
