// The headset mode as a desktop extension (engine/desktop/desktop_extension.h): it joins the
// window's frame loop, runs the OpenXR session on the window's GL context (headset.h), renders
// both eyes through the window's FrameRenderer and LiveScene, turns the controllers into edits
// of the scene (interaction.h), and shows a mirror in the window. When there is no runtime, no
// headset, or the session is lost, it says so once on stderr and the window runs as the plain
// desktop app; it tries again when asked (key X) and, for a missing or lost headset, every
// retrySeconds by itself.
//
// Per window frame: beginFrame — keys (M: mirror mode, X: retry, C: recentre), the life cycle's events,
// xrWaitFrame + xrBeginFrame, the controllers → the scene, their models into
// LiveScene::extraGeometry; renderOffscreen — both eyes rendered and submitted (xrEndFrame);
// drawScene — the mirror (left eye, both eyes) instead of the observer's view; drawOverlay — in
// spectator mode the headset drawn at its pose over the observer's view; detach — the session
// ended and every handle destroyed.
#pragma once

#include <array>
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vvrt/engine/desktop/desktop_extension.h"
#include "vvrt/engine/gl/external_target.h"
#include "vvrt/engine/gl/framebuffer.h"
#include "vvrt/xr/headset.h"
#include "vvrt/xr/interaction.h"
#include "vvrt/xr/room_meshes.h"
#include "vvrt/xr/room_placement.h"

namespace vvrt::xr {

enum class MirrorMode { LeftEye, BothEyes, Spectator };
bool parseMirrorMode(const std::string& text, MirrorMode& out);  // "left", "both", "spectator"
const char* toString(MirrorMode mode);

// The exhibit's headset station (docs/exhibit.md, app/commands/exhibit_station.h): a headset that
// visitors put on and take off all day and that may be unplugged and plugged back at any time.
// Unlike the desktop's --xr: no keys (the visitor's keyboard is the exhibit's); every problem —
// no runtime, no headset, a lost session or instance, the runtime's EXITING — is retried by
// itself, forever, with a backoff from XrOptions::retrySeconds doubling up to retryMaxSeconds
// (back to the start once a session runs); the room is fitted when the headset is put on (FOCUSED)
// and again whenever the exhibit has set another scene (a dataset, the reset after a visitor), so
// the screen's attract mode keeps the exhibit's own sizes while nobody wears it; the mirror is
// drawn only when the exhibit asks for it (drawMirror).
struct StationOptions {
  bool enabled = false;
  double retryMaxSeconds = 30.0;
  std::function<void(const std::string&)> log;  // every line said (else stderr)
};

struct XrOptions {
  MirrorMode mirror = MirrorMode::LeftEye;
  // Seconds between automatic retries while the headset is absent or after a lost session
  // (0: only when X is pressed). A missing runtime or a failed call is retried on X only.
  double retrySeconds = 2.0;
  // When the runtime ends the session for good (EXITING: the user quit from the headset's
  // menu), the app quits, as the runtime asks; false: it stays on the desktop.
  bool quitOnExit = true;
  HeadsetOptions headset;
  RoomLayout room;  // where the scene stands in the room (room_placement.h)
  // Where floor.glb, plinth.glb and controller.glb are read from (room_meshes.h; empty: the
  // source tree's, defaultMeshDir()).
  std::string meshDir;
  InteractionSettings interaction;
  StationOptions station;
};

// What happened, for tests and the UI's status line.
struct XrStatus {
  bool attached = false;
  bool running = false;               // the session is running now
  bool everRan = false;               // a frame was submitted at some point
  std::uint64_t framesSubmitted = 0;  // over all sessions
  std::uint64_t sessionsStarted = 0;
  std::uint64_t debugErrors = 0;  // XR_EXT_debug_utils errors (validation layer, loader)
  std::optional<StartProblem> lastProblem;
  bool lost = false;                  // a session was lost (LOSS_PENDING, XR_ERROR_SESSION_LOST)
  bool exitRequested = false;         // the runtime said EXITING
  std::vector<std::string> messages;  // every line said on stderr, in order
  HeadsetInfo info;
  glm::mat4 worldFromSpace{1.0f};
  // The scene as the last frame left it (the window's LiveScene is gone after runDesktop).
  ModelTransform model;
  VirtualScreen virtualScreen;
  std::optional<glm::ivec2> selectedPixel;
  float stepVoxels = 0.0f;
  bool panelVisible = false;
  std::vector<ClipPlane> clipPlanes;  // the cuts (RENDERING.md §9), as the hands left them
  std::optional<ClipBox> clipBox;
  std::array<HandTool, 2> tools{HandTool::Grab, HandTool::Grab};
  std::uint64_t refits = 0;        // a dataset loaded while the headset ran: fitted and placed again
  float floorHeight = 0.0f;        // the floor drawn, in the tracked space
  std::uint64_t recentres = 0;     // key C or a controller's recentre button
  std::uint64_t hapticPulses = 0;  // sent with xrApplyHapticFeedback
  // The station (StationOptions): the headset worn now (its session FOCUSED), how often it was put
  // on and the room fitted for its wearer, starts tried after a problem, and the delay until the
  // next one.
  bool worn = false;
  std::uint64_t putOn = 0, stationFits = 0, retries = 0;
  double retryDelaySeconds = 0.0;
};

// Whether an OpenXR runtime and a headset are there now (`vvrt exhibit --check` of a station
// whose config requires one): an instance and its system, no session, no GL. `what` says which
// runtime and system, or why not.
bool probeHeadset(std::string& what);

class XrExtension final : public engine::DesktopExtension, public engine::WorldPointerSource {
 public:
  explicit XrExtension(XrOptions options = {});
  ~XrExtension() override;

  void attach(engine::DesktopContext& ctx) override;
  void beginFrame(engine::DesktopContext& ctx) override;
  void renderOffscreen(engine::DesktopContext& ctx) override;
  bool drawScene(engine::DesktopContext& ctx, const engine::RenderTarget& target) override;
  void drawOverlay(engine::DesktopContext& ctx, const engine::RenderTarget& target) override;
  void detach(engine::DesktopContext& ctx) override;

  // For the UI (ui/): whether the menu button showed the panel, each hand's aim ray and buttons
  // (for its world-space panel), and a way to claim a hand's select while it points at a panel.
  bool panelVisible() const override { return interaction_.panelVisible(); }
  void setPanelVisible(bool visible) override { interaction_.setPanelVisible(visible); }
  const std::array<XrPointer, 2>& pointers() const { return interaction_.pointers(); }
  void setPointerBlocked(int hand, bool blocked) override { interaction_.setPointerBlocked(hand, blocked); }
  // engine::WorldPointerSource: the same, for the UI's world-space panel (while running).
  std::array<engine::WorldPointer, 2> worldPointers() const override;
  bool headPose(glm::vec3& position, glm::vec3& forward) const override;
  float eyePixelsPerRadian() const override;
  std::optional<int> selectedSample() const { return interaction_.selectedSample(); }
  // Where the tracked space lies in the world (to place a panel in front of the user).
  const glm::mat4& worldFromSpace() const { return status_.worldFromSpace; }

  MirrorMode mirror() const { return options_.mirror; }
  // The station (StationOptions): whether the headset is worn now; the mirror into the window's
  // `target` (false when there is none to draw); and the room put back for the next visitor
  // (after the exhibit's reset: the hands' tools and grabs let go, the volume fitted again and
  // placed at the default spot when the headset is next worn).
  bool worn() const { return status_.worn; }
  bool drawMirror(engine::DesktopContext& ctx, const engine::RenderTarget& target);
  void resetForNextVisitor() { resetPending_ = true; }
  const XrStatus& status() const { return status_; }

 private:
  void start(engine::DesktopContext& ctx, bool asked);
  void startSession(engine::DesktopContext& ctx);
  void fallBack(StartProblem problem, const std::string& reason, bool asked);
  void stopHeadset();
  void say(const std::string& line);
  void renderEye(engine::DesktopContext& ctx, const EyeImage& eye);
  void keepScene(engine::DesktopContext& ctx);
  void orbitWorld(engine::DesktopContext& ctx);                   // --orbit: the tracked space turns a step
  void recentre(engine::DesktopContext& ctx, bool asked = true);  // the volume in front of the head again
  void showRoom(engine::DesktopContext& ctx, bool on);
  void refitIfNewVolume(engine::DesktopContext& ctx);  // a dataset loaded in VR: 0.4 m on the plinth again
  void stationFrame(engine::DesktopContext& ctx);      // the station: worn or not, the wearer's fit
  void fitForWearer(engine::DesktopContext& ctx);
  bool sceneIsFitted(const engine::DesktopContext& ctx) const;
  void rememberFit(const engine::DesktopContext& ctx);

  XrOptions options_;
  XrStatus status_;
  std::unique_ptr<Headset> headset_;  // instance (and, once the system is found, the session)
  bool sessionCreated_ = false;
  Interaction interaction_;
  Controllers controllers_{};
  bool contributedGeometry_ = false;
  // The room's props and the scene they were registered with.
  RoomMeshes roomMeshes_;
  const engine::LiveScene* meshesFor_ = nullptr;
  std::string lastSaid_;  // the last fallback line (said once until it changes)
  std::chrono::steady_clock::time_point nextRetry_{};
  bool autoRetry_ = false;
  XrTime lastDisplayTime_ = 0;
  // FBOs around the swapchain images (by colour texture), and the eyes' copies for the mirror.
  std::map<std::uint32_t, gl::ExternalTarget> targets_;
  std::array<gl::Framebuffer, 2> mirrorEyes_;
  bool mirrorValid_ = false;
  // The room: fitted once (a later session keeps the user's size), the level world direction
  // the user faces the volume along, and the teaching grid's setting while the floor stands in.
  bool fitted_ = false;
  // LOCAL: its origin is where the runtime put it (often the head at start, not always), so the
  // volume is placed in front of the head once the first eyes are located.
  bool placeOnHead_ = false;
  float floorY_ = 0.0f;  // the floor's height in the tracked space (LOCAL: below the head as placed)
  glm::vec3 facingWorld_{0.0f, 0.0f, -1.0f};
  // Where the volume's centre was last put in the tracked space (the default user's spot, or the
  // last recentre's): a new dataset stands there.
  RoomAnchor anchor_;
  // The volume the room was fitted to (its source, extent and up), to see a new one arrive.
  struct FittedVolume {
    std::string source;
    glm::vec3 extent{0.0f}, up{0.0f};
    bool operator==(const FittedVolume&) const = default;
  };
  FittedVolume fittedVolume_;
  std::optional<bool> gridWas_;
  // The head as the last rendered eyes saw it (world): the eyes' midpoint and view direction.
  std::array<glm::vec3, 2> eyePositions_{};
  glm::vec3 headForward_{0.0f, 0.0f, -1.0f};
  bool headKnown_ = false;
  // The eyes of the last rendered frame, and whether they differ from the frame before.
  std::array<engine::View, 2> lastViews_{};
  bool headMoved_ = false;
  // The station: the retry's delay now (the backoff), a reset asked for, and the scene as the
  // wearer's fit (and the hands since) left it, to see the exhibit set another.
  double retryDelay_ = 0.0;
  bool resetPending_ = false;
  struct FittedScene {
    ModelTransform model;
    VirtualScreen screen;
    std::string source;
  };
  std::optional<FittedScene> fittedScene_;
};

}  // namespace vvrt::xr
