// The headset mode in the desktop window's frame loop (xr_extension.h).
#include "vvrt/xr/xr_extension.h"

#include <algorithm>
#include <iostream>
#include <sstream>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <glm/gtc/matrix_transform.hpp>

#include "vvrt/engine/desktop/desktop_app.h"
#include "vvrt/engine/desktop/desktop_input.h"
#include "vvrt/engine/gl/blit.h"
#include "vvrt/engine/gl/glfw_context.h"
#include "vvrt/engine/gl/gpu_timer.h"
#include "vvrt/engine/session/live_scene.h"
#include "vvrt/raycast/mesh_asset.h"
#include "vvrt/xr/controller_models.h"
#include "vvrt/xr/xr_check.h"

namespace vvrt::xr {

bool parseMirrorMode(const std::string& text, MirrorMode& out) {
  if (text == "left") out = MirrorMode::LeftEye;
  else if (text == "both") out = MirrorMode::BothEyes;
  else if (text == "spectator") out = MirrorMode::Spectator;
  else return false;
  return true;
}

const char* toString(MirrorMode mode) {
  switch (mode) {
    case MirrorMode::LeftEye: return "left";
    case MirrorMode::BothEyes: return "both";
    case MirrorMode::Spectator: return "spectator";
  }
  return "?";
}

XrExtension::XrExtension(XrOptions options) : options_(std::move(options)), interaction_(options_.interaction) {
  retryDelay_ = options_.retrySeconds;
}

bool probeHeadset(std::string& what) {
  StartProblem problem = StartProblem::Failed;
  try {
    HeadsetOptions options;
    options.debugMessenger = false;
    const std::unique_ptr<Headset> headset = Headset::createInstance(options, problem);
    if (!headset->findSystem()) {
      what = "no headset (" + headset->info().runtime + ": xrGetSystem: XR_ERROR_FORM_FACTOR_UNAVAILABLE)";
      return false;
    }
    what = headset->info().runtime + ", " + headset->info().system;
    return true;
  } catch (const XrCallError& e) {
    what = std::string(problem == StartProblem::NoRuntime ? "no OpenXR runtime (" : "the headset failed (") +
           (problem == StartProblem::NoRuntime ? e.shortText() : e.what()) + ")";
    return false;
  }
}

XrExtension::~XrExtension() {
  if (!status_.attached) {
    // The window never opened (no display): the headset shares its GL context, so it cannot run.
    say("--xr: the headset mode did not start: it needs the desktop window (its GL context), and there is none");
  }
}

void XrExtension::say(const std::string& line) {
  if (options_.station.log) options_.station.log("headset: " + line);
  else std::cerr << "vvrt: " << line << "\n";
  status_.messages.push_back(line);
}

std::array<engine::WorldPointer, 2> XrExtension::worldPointers() const {
  std::array<engine::WorldPointer, 2> out{};
  for (std::size_t hand = 0; hand < 2; ++hand) {
    const XrPointer& p = interaction_.pointers()[hand];
    out[hand] = {p.active && status_.running, p.origin, p.direction, p.select, p.squeeze};
  }
  return out;
}

bool XrExtension::headPose(glm::vec3& position, glm::vec3& forward) const {
  if (!headKnown_ || !status_.running) return false;
  position = 0.5f * (eyePositions_[0] + eyePositions_[1]);
  forward = headForward_;
  return true;
}

float XrExtension::eyePixelsPerRadian() const {
  // The left eye as last rendered: its image width and its projection's horizontal scale
  // (2 / (tan right − tan left) for an asymmetric frustum).
  if (!headKnown_ || !status_.running) return 0.0f;
  const engine::View& eye = lastViews_[0];
  return float(eye.viewport.z) * eye.projection[0][0] * 0.5f;
}

void XrExtension::attach(engine::DesktopContext& ctx) {
  status_.attached = true;
  // The keys beginFrame reads, for the window's help.
  ctx.extensionKeys.push_back(
      {"M", "headset mode: switch what the window mirrors (left eye, both eyes, a spectator's view)"});
  ctx.extensionKeys.push_back({"X", "headset mode: try starting the headset again now"});
  ctx.extensionKeys.push_back({"C", "headset mode: recentre the volume in front of the head"});
  ctx.worldPointers = this;
  // The room's and the hands' glTF props, registered once with this window's scene (attach comes
  // again after a GL context reset: the scene re-uploads them itself). Without them the headset
  // still runs, the room bare and the hands their aim rays alone.
  if (meshesFor_ != &ctx.scene) {
    meshesFor_ = &ctx.scene;
    try {
      roomMeshes_ = addRoomMeshes(ctx.scene, options_.meshDir.empty() ? defaultMeshDir() : options_.meshDir);
    } catch (const MeshError& e) {
      roomMeshes_ = {};
      say(std::string("headset mode: the room's models are not drawn: ") + e.what());
    }
  }
  start(ctx, false);
}

void XrExtension::fallBack(StartProblem problem, const std::string& reason, bool asked) {
  status_.lastProblem = problem;
  if (options_.station.enabled && problem != StartProblem::None) {
    // The station looks again by itself, whatever the problem, forever: at the backoff's delay,
    // which doubles up to its cap (a headset left unplugged all day costs one look a half
    // minute); the screen keeps the exhibit meanwhile. Said once per problem.
    const char* what = problem == StartProblem::NoRuntime   ? "no OpenXR runtime"
                       : problem == StartProblem::NoHeadset ? "no headset"
                       : status_.lost                       ? "the headset session was lost"
                                                            : "the headset stopped";
    std::ostringstream line;
    line << what << " (" << reason << ") — the exhibit goes on on the screen; looking for the headset again "
         << "every " << options_.retrySeconds << " s, then less often, at least every "
         << options_.station.retryMaxSeconds << " s";
    autoRetry_ = true;
    status_.retryDelaySeconds = retryDelay_;
    nextRetry_ = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                        std::chrono::duration<double>(retryDelay_));
    retryDelay_ = std::min(std::max(retryDelay_ * 2.0, 0.01), options_.station.retryMaxSeconds);
    if (line.str() != lastSaid_) say(line.str());
    lastSaid_ = line.str();
    return;
  }
  std::ostringstream every;
  every << options_.retrySeconds;
  const std::string retry = options_.retrySeconds > 0 ? " (retrying every " + every.str() + " s)" : "";
  std::string line;
  switch (problem) {
    case StartProblem::NoRuntime:
      line = "no OpenXR runtime (" + reason + ") — running on the desktop; press X to try the headset again";
      autoRetry_ = false;
      break;
    case StartProblem::NoHeadset:
      line = "no headset (" + reason + ") — running on the desktop; press X to try again" + retry;
      autoRetry_ = options_.retrySeconds > 0;
      break;
    case StartProblem::Failed:
      line = "the headset mode failed (" + reason + ") — running on the desktop; press X to try again";
      autoRetry_ = false;
      break;
    case StartProblem::None: return;
  }
  if (problem == StartProblem::Failed && status_.lost) {
    line = "the headset session was lost (" + reason + ") — running on the desktop; press X to try again" + retry;
    autoRetry_ = options_.retrySeconds > 0;
  }
  nextRetry_ = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                      std::chrono::duration<double>(options_.retrySeconds));
  // Said once: a periodic retry that fails the same way stays quiet; a key press always answers.
  if (asked || line != lastSaid_) say(line);
  lastSaid_ = line;
}

void XrExtension::start(engine::DesktopContext& ctx, bool asked) {
  StartProblem problem = StartProblem::Failed;
  try {
    if (!headset_) {
      sessionCreated_ = false;
      headset_ = Headset::createInstance(options_.headset, problem);
    }
    problem = StartProblem::Failed;
    if (!headset_->findSystem()) {
      // Keep the instance: the runtime is there, the headset may be plugged in later.
      fallBack(StartProblem::NoHeadset, "xrGetSystem: XR_ERROR_FORM_FACTOR_UNAVAILABLE", asked);
      return;
    }
    startSession(ctx);
  } catch (const XrCallError& e) {
    stopHeadset();
    fallBack(problem, problem == StartProblem::Failed ? e.what() : e.shortText(), asked);
  }
}

void XrExtension::startSession(engine::DesktopContext& ctx) {
  gl::GlxHandles glx;
  std::string error;
  if (!ctx.window.glxHandles(glx, error)) {
    throw XrCallError(XR_ERROR_GRAPHICS_DEVICE_INVALID, "xrCreateSession (no GLX handles: " + error + ")",
                      "xr/xr_extension.cpp");
  }
  const gl::GlInfo& gi = ctx.window.info();
  headset_->createSession(glx, gi.major * 100 + gi.minor * 10);
  sessionCreated_ = true;
  // Where the tracked space lies: the scene upright and room-sized in front of the default user,
  // who faces it from the desktop observer's side, the virtual camera stood beside it
  // (room_placement.h).
  engine::TeachingSession& session = ctx.scene.session;
  const glm::vec3 up = session.up();
  Scene placed = session.scene();
  // Fitted once per run, and again for a volume other than the one fitted (loaded meanwhile).
  const FittedVolume volume{session.scene().volume.source, session.volume().worldExtent(), up};
  // (The station fits when the headset is put on, stationFrame: until then the exhibit's sizes.)
  const bool fit = !options_.station.enabled && (!fitted_ || !(volume == fittedVolume_));
  status_.worldFromSpace =
      placeInRoom(placed, session.volume().worldExtent(), up, options_.room, headset_->info().stage, fit);
  if (fit) {
    session.setModel(placed.model);
    session.setVirtualScreen(placed.virtualScreen);
    session.setRenderSettings(placed.render);
    fitted_ = true;
    fittedVolume_ = volume;
  }
  anchor_ = defaultAnchor(options_.room, headset_->info().stage);
  facingWorld_ = roomFacing(placed, up);
  headset_->setWorldFromSpace(status_.worldFromSpace);
  placeOnHead_ = !headset_->info().stage;
  floorY_ = floorHeight(options_.room, headset_->info().stage);
  headKnown_ = false;  // this session's eyes, not the last one's
  status_.info = headset_->info();
  status_.lost = false;
  ++status_.sessionsStarted;
  lastSaid_.clear();
  retryDelay_ = options_.retrySeconds;  // the backoff starts over
  fittedScene_.reset();                 // a new session: fitted again when worn
  if (options_.station.enabled) say("found: " + headset_->info().describe());
  else
    say("headset mode: " + headset_->info().describe() + "; the window mirrors " + toString(options_.mirror) +
        " (M switches)");
}

void XrExtension::stopHeadset() {
  if (headset_) status_.debugErrors += headset_->debugErrors();
  targets_.clear();  // the FBOs go before the runtime frees the textures they hold
  headset_.reset();
  sessionCreated_ = false;
  mirrorValid_ = false;
  status_.running = false;
  status_.worn = false;
  interaction_.release();
  controllers_ = {};
}

void XrExtension::beginFrame(engine::DesktopContext& ctx) {
  // 1. Keys: M cycles the mirror, X tries the headset again now, C recentres. From the frame's
  // key events (desktop_input.h), as the window's own keys: a tap shorter than a frame counts.
  // Not while a UI text field has the keyboard, nor at a station (its keyboard is the exhibit's).
  const std::vector<engine::InputEvent>* keys =
      ctx.keyboardCaptured || options_.station.enabled ? nullptr : ctx.inputEvents;
  const int mirrorPresses = engine::keyPresses(keys, GLFW_KEY_M);
  options_.mirror = MirrorMode((int(options_.mirror) + mirrorPresses) % 3);
  const bool retryNow = engine::keyPresses(keys, GLFW_KEY_X) > 0;
  const bool recentreKey = engine::keyPresses(keys, GLFW_KEY_C) > 0;

  // 2. Not running: retry when asked or when due.
  const bool due = autoRetry_ && std::chrono::steady_clock::now() >= nextRetry_;
  if (!sessionCreated_ && (retryNow || due)) {
    if (due) ++status_.retries;
    start(ctx, retryNow);
  }
  if (resetPending_) {
    // The next visitor: nothing held, every hand back to grabbing, and the room fitted afresh when
    // the headset is next worn (the exhibit has reset the scene).
    resetPending_ = false;
    interaction_ = Interaction(options_.interaction);
    fittedScene_.reset();
  }

  // 3. The life cycle, then this frame's begin and the controllers.
  controllers_ = {};
  if (sessionCreated_ && headset_) {
    try {
      const Headset::Event event = headset_->pollEvents();
      if (event == Headset::Event::Lost) {
        status_.lost = true;
        const std::string reason = headset_->lossReason();
        stopHeadset();
        fallBack(StartProblem::Failed, reason, false);
      } else if (event == Headset::Event::Exit && options_.station.enabled) {
        // At a station the next visitor needs the headset again: a fresh instance, by the retry.
        status_.exitRequested = true;
        stopHeadset();
        fallBack(StartProblem::Failed, "the runtime ended the session (EXITING)", false);
      } else if (event == Headset::Event::Exit) {
        status_.exitRequested = true;
        stopHeadset();
        say(options_.quitOnExit ? "the OpenXR runtime ended the session (EXITING) — quitting"
                                : "the OpenXR runtime ended the session (EXITING) — running on the desktop; press X to "
                                  "start the headset again");
        autoRetry_ = false;
        if (options_.quitOnExit) ctx.quit = true;
      } else if (headset_->beginFrame()) {
        status_.running = true;
        // Before the hands are read in the world it may move.
        if (options_.station.enabled) stationFrame(ctx);
        else refitIfNewVolume(ctx);
        controllers_ = headset_->readControllers();
        const XrTime now = headset_->predictedDisplayTime();
        const double dt =
            lastDisplayTime_ > 0 && now > lastDisplayTime_ ? double(now - lastDisplayTime_) * 1e-9 : ctx.dt;
        lastDisplayTime_ = now;
        interaction_.update(controllers_, dt, ctx.scene);
        // What the hands should feel, and a recentre asked for by a button or the key.
        if (ControllerInput* input = headset_->input()) {
          for (const HapticPulse& p : interaction_.pulses()) {
            input->vibrate(p.hand, p.amplitude, p.seconds);
            ++status_.hapticPulses;
          }
        }
        if (interaction_.recentreRequested() || recentreKey) recentre(ctx);
        if (placeOnHead_ && headKnown_) {
          recentre(ctx, false);
          placeOnHead_ = false;
        }
        ctx.displayPeriodMs = double(headset_->predictedDisplayPeriod()) * 1e-6;
        if (ctx.options.orbitDegreesPerFrame != 0.0f) orbitWorld(ctx);
        if (status_.worn) rememberFit(ctx);  // the hands' edits are the wearer's, not the exhibit's
      } else {
        status_.running = headset_->running();
        status_.worn = false;
      }
    } catch (const XrCallError& e) {
      status_.lost = isLoss(e.result());
      if (status_.lost) headset_->markLost();
      stopHeadset();
      fallBack(StartProblem::Failed, status_.lost ? e.shortText() : e.what(), false);
    }
  }
  if (!status_.running) ctx.displayPeriodMs = 0.0;
  // The head moved between the last two rendered frames (this frame's eyes are located only when
  // it is drawn): the frame budget draws this one reduced.
  if (status_.running && headMoved_) ctx.moved = true;
  // 4. The controllers' models with the scene (rebuilt each frame; before the UI's extension
  //    adds its own, so it may append to extraGeometry after us).
  //    At a station only while the headset is worn: the scene is also the screen's exhibit, whose
  //    attract mode and touch interface have no floor, plinth or controllers in them.
  const bool room = status_.running && (!options_.station.enabled || status_.worn);
  if (contributedGeometry_ || room) {
    ctx.scene.extraGeometry.clear();
    ctx.scene.extraMeshes.clear();
  }
  contributedGeometry_ = false;
  if (room) {
    appendControllers(controllers_, interaction_, roomMeshes_, ctx.scene.extraMeshes, ctx.scene.extraGeometry);
    const engine::TeachingSession& s = ctx.scene.session;
    status_.floorHeight = floorY_;
    appendRoom(status_.worldFromSpace, floorY_, s.scene().model, s.volume().worldExtent(), options_.room, roomMeshes_,
               ctx.scene.extraMeshes);
    appendClipTools({controllers_[0].tracked, controllers_[1].tracked}, {controllers_[0].aim, controllers_[1].aim},
                    interaction_.tools(), s.scene().render.clipBox, ctx.scene.extraGeometry);
    contributedGeometry_ = true;
  }
  showRoom(ctx, room);
  keepScene(ctx);
}

void XrExtension::orbitWorld(engine::DesktopContext& ctx) {
  // The tracked space turns about the volume's centre and the world's up: the head (standing
  // still in the room) sees the volume turn, as the desktop observer orbits it.
  const Scene& s = ctx.scene.session.scene();
  const glm::vec3 centre(s.model.matrix() * glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
  const glm::vec3 up = ctx.scene.session.up();
  const glm::mat4 turn = glm::translate(glm::mat4(1.0f), centre) *
                         glm::rotate(glm::mat4(1.0f), glm::radians(ctx.options.orbitDegreesPerFrame), up) *
                         glm::translate(glm::mat4(1.0f), -centre);
  status_.worldFromSpace = turn * status_.worldFromSpace;
  headset_->setWorldFromSpace(status_.worldFromSpace);
  ctx.moved = true;
}

void XrExtension::recentre(engine::DesktopContext& ctx, bool asked) {
  // In front of where the head is now (the last rendered eyes), at the plinth's height, facing
  // the volume from the side it was first seen from; its size and turn as the user left them.
  if (!headKnown_ || !headset_) return;
  const glm::mat4 spaceFromWorld = glm::inverse(status_.worldFromSpace);
  const glm::vec3 head(spaceFromWorld * glm::vec4(0.5f * (eyePositions_[0] + eyePositions_[1]), 1.0f));
  const glm::vec3 forward = glm::mat3(spaceFromWorld) * headForward_;
  const RoomAnchor anchor = anchorAhead(options_.room, status_.info.stage, head, forward);
  anchor_ = anchor;
  if (!status_.info.stage) floorY_ = head.y - options_.room.seatedHeadHeight;  // seated: below the head
  const Scene& s = ctx.scene.session.scene();
  const glm::vec3 centre(s.model.matrix() * glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
  status_.worldFromSpace = xr::worldFromSpace(centre, ctx.scene.session.up(), facingWorld_, anchor);
  headset_->setWorldFromSpace(status_.worldFromSpace);
  if (asked) ++status_.recentres;
  ctx.moved = true;
}

void XrExtension::refitIfNewVolume(engine::DesktopContext& ctx) {
  // A dataset (or a scene file with its own model) loaded while the headset runs: like the first
  // one, it stands 0.4 m tall, upright under its own up, where the volume was put last (on the
  // plinth, in front of the user), so it is neither lost across the room nor taller than a person.
  engine::TeachingSession& session = ctx.scene.session;
  const glm::vec3 up = session.up();
  const FittedVolume volume{session.scene().volume.source, session.volume().worldExtent(), up};
  if (volume == fittedVolume_) return;  // the same data (another frame of a 4-D file): the user's size stays
  fittedVolume_ = volume;
  Scene placed = session.scene();
  fitToHeight(placed, volume.extent, up, options_.room.volumeHeight);
  standVirtualCamera(placed, up);  // beside it at about its height under the new up (room_placement.h)
  session.setModel(placed.model);
  session.setVirtualScreen(placed.virtualScreen);
  session.setRenderSettings(placed.render);
  // Seen from the same side where that is still level under the new up, else from the observer's.
  const glm::vec3 level = facingWorld_ - glm::dot(facingWorld_, up) * up;
  facingWorld_ = glm::length(level) > 0.1f ? glm::normalize(level) : roomFacing(placed, up);
  const glm::vec3 centre(placed.model.matrix() * glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
  status_.worldFromSpace = xr::worldFromSpace(centre, up, facingWorld_, anchor_);
  headset_->setWorldFromSpace(status_.worldFromSpace);
  interaction_.release();  // a grab anchored in the old placement would jump
  ++status_.refits;
  ctx.moved = true;
}

void XrExtension::stationFrame(engine::DesktopContext& ctx) {
  // Worn is FOCUSED: the runtime gives the app input focus while the headset is on a head (a
  // presence sensor; a system menu takes focus too, and that pauses the wearer as well).
  const bool worn = headset_->focused();
  if (worn && !status_.worn) ++status_.putOn;
  status_.worn = worn;
  if (worn && !sceneIsFitted(ctx)) fitForWearer(ctx);
}

void XrExtension::fitForWearer(engine::DesktopContext& ctx) {
  // As at the desktop's first start: the exhibit's scene (a dataset, or the reset after the last
  // visitor) stood 0.4 m tall on its plinth in front of the default user, the virtual camera
  // beside it (room_placement.h); the hands let go of what they held in the old placement.
  engine::TeachingSession& session = ctx.scene.session;
  const glm::vec3 up = session.up();
  Scene placed = session.scene();
  const bool stage = headset_->info().stage;
  status_.worldFromSpace = placeInRoom(placed, session.volume().worldExtent(), up, options_.room, stage, true);
  session.setModel(placed.model);
  session.setVirtualScreen(placed.virtualScreen);
  session.setRenderSettings(placed.render);
  fitted_ = true;
  fittedVolume_ = {session.scene().volume.source, session.volume().worldExtent(), up};
  anchor_ = defaultAnchor(options_.room, stage);
  facingWorld_ = roomFacing(placed, up);
  headset_->setWorldFromSpace(status_.worldFromSpace);
  placeOnHead_ = !stage;
  floorY_ = floorHeight(options_.room, stage);
  interaction_.release();
  ++status_.stationFits;
  ctx.moved = true;
  rememberFit(ctx);
}

bool XrExtension::sceneIsFitted(const engine::DesktopContext& ctx) const {
  if (!fittedScene_) return false;
  const Scene& s = ctx.scene.session.scene();
  const FittedScene& f = *fittedScene_;
  const Camera& a = s.virtualScreen.camera;
  const Camera& b = f.screen.camera;
  return s.model.translation == f.model.translation && s.model.rotationDegrees == f.model.rotationDegrees &&
         s.model.scale == f.model.scale && a.eye == b.eye && a.target == b.target && a.up == b.up &&
         s.virtualScreen.screenDistance == f.screen.screenDistance && s.volume.source == f.source;
}

void XrExtension::rememberFit(const engine::DesktopContext& ctx) {
  const Scene& s = ctx.scene.session.scene();
  fittedScene_ = FittedScene{s.model, s.virtualScreen, s.volume.source};
}

void XrExtension::showRoom(engine::DesktopContext& ctx, bool on) {
  // While the room's floor is drawn, the teaching scene's own grid (under the box, 4 world units
  // wide) would float at the plinth's top: it is hidden, and given back as it was.
  bool& grid = ctx.scene.sceneOptions.showGrid;
  if (on && !gridWas_) {
    gridWas_ = grid;
    grid = false;
  } else if (!on && gridWas_) {
    grid = *gridWas_;
    gridWas_.reset();
  }
}

void XrExtension::keepScene(engine::DesktopContext& ctx) {
  const Scene& s = ctx.scene.session.scene();
  status_.model = s.model;
  status_.virtualScreen = s.virtualScreen;
  status_.selectedPixel = ctx.scene.sceneOptions.selectedPixel;
  status_.stepVoxels = s.render.stepVoxels;
  status_.panelVisible = interaction_.panelVisible();
  status_.clipPlanes = s.render.clipPlanes;
  status_.clipBox = s.render.clipBox;
  status_.tools = interaction_.tools();
}

void XrExtension::renderEye(engine::DesktopContext& ctx, const EyeImage& eye) {
  // 1. The swapchain image as a render target (one FBO per image, made once).
  auto it = targets_.find(eye.colourTexture);
  if (it != targets_.end() && (it->second.depthTexture() != eye.depthTexture && eye.depthTexture != 0)) {
    targets_.erase(it);  // the runtime paired this colour image with another depth image
    it = targets_.end();
  }
  if (it == targets_.end())
    it = targets_.emplace(eye.colourTexture, gl::ExternalTarget(eye.colourTexture, eye.depthTexture, eye.size)).first;
  const gl::ExternalTarget& target = it->second;
  if (!target.ready())
    throw XrCallError(XR_ERROR_RUNTIME_FAILURE, "xrAcquireSwapchainImage (" + target.error() + ")",
                      "xr/xr_extension.cpp");
  // The head for world-space panels: where the eyes are and where they look.
  const glm::mat4 worldFromEye = glm::inverse(eye.view.view);
  eyePositions_[std::size_t(eye.eye) & 1u] = glm::vec3(worldFromEye[3]);
  headForward_ = -glm::normalize(glm::vec3(worldFromEye[2]));
  headKnown_ = true;
  {
    engine::View& last = lastViews_[std::size_t(eye.eye) & 1u];
    if (last.view != eye.view.view || last.projection != eye.view.projection) headMoved_ = true;
    last = eye.view;
  }
  // 2. The eye, through the same renderer and scene as the window, at the frame budget's level.
  ctx.scene.draw(ctx.renderer, {eye.view}, {target.id(), eye.size}, ctx.frameInput(true));
  // 3. A copy for the window's mirror (the image is the runtime's once released): only of the
  //    eyes the mirror shows (a full-size copy costs on a software GL).
  const bool mirrored =
      options_.mirror == MirrorMode::BothEyes || (options_.mirror == MirrorMode::LeftEye && eye.eye == 0);
  if (!mirrored) return;
  gl::Framebuffer& copy = mirrorEyes_[std::size_t(eye.eye)];
  if (copy.size() != eye.size || !copy.ready()) copy.resize(eye.size);
  gl::blitColour(target.id(), {0, 0, eye.size.x, eye.size.y}, copy.id(), {0, 0, eye.size.x, eye.size.y});
}

void XrExtension::renderOffscreen(engine::DesktopContext& ctx) {
  if (!headset_ || !headset_->frameBegun()) return;
  try {
    headMoved_ = false;
    const bool submitted = headset_->endFrame([&](const EyeImage& eye) { renderEye(ctx, eye); });
    mirrorValid_ = mirrorValid_ || submitted;
    status_.framesSubmitted += submitted ? 1 : 0;
    status_.everRan = status_.everRan || submitted;
  } catch (const XrCallError& e) {
    status_.lost = isLoss(e.result());
    if (status_.lost) headset_->markLost();
    stopHeadset();
    fallBack(StartProblem::Failed, status_.lost ? e.shortText() : e.what(), false);
  } catch (const std::exception& e) {
    // Rendering failed (the frame was ended with no layers): the window carries on alone.
    stopHeadset();
    fallBack(StartProblem::Failed, std::string("rendering an eye: ") + e.what(), false);
  }
}

bool XrExtension::drawScene(engine::DesktopContext& ctx, const engine::RenderTarget& target) {
  if (options_.station.enabled) return false;  // the exhibit asks for the mirror when it shows it
  return drawMirror(ctx, target);
}

bool XrExtension::drawMirror(engine::DesktopContext& ctx, const engine::RenderTarget& target) {
  if (!status_.running || !mirrorValid_ || options_.mirror == MirrorMode::Spectator) return false;
  // Letterboxed eye images on black: the left eye, or both side by side.
  // In the part of the window the panels leave uncovered (all of it without panels).
  const glm::ivec2 size = ctx.framebufferSize;
  glm::ivec4 area = ctx.sceneViewport;
  if (area.z <= 0 || area.w <= 0) area = glm::ivec4(0, 0, size.x, size.y);
  gl::GpuPassScope gpu(&ctx.renderer.gpuTimer(), int(engine::FramePass::Mirror));
  gl::clearRect(target.framebuffer, {0, 0, size.x, size.y}, glm::vec4(0, 0, 0, 1));
  const int panes = options_.mirror == MirrorMode::BothEyes ? 2 : 1;
  for (int eye = 0; eye < panes; ++eye) {
    const gl::Framebuffer& image = mirrorEyes_[std::size_t(eye)];
    const gl::PixelRect pane{area.x + eye * area.z / panes, area.y, area.z / panes, area.w};
    gl::blitColour(image.id(), {0, 0, image.size().x, image.size().y}, target.framebuffer,
                   gl::fitRect(image.size(), pane));
  }
  return true;
}

void XrExtension::drawOverlay(engine::DesktopContext& ctx, const engine::RenderTarget& target) {
  if (!status_.running || options_.mirror != MirrorMode::Spectator || !headset_ || !headset_->haveEyes()) return;
  // The headset at its pose over the observer's view, depth-tested against the scene drawn.
  engine::GeometryList headset;
  appendHeadset(headset_->lastEyes(), headset);
  (void)target;  // the window's default framebuffer, as bound by the loop
  gl::Framebuffer::bindDefault();
  for (const engine::View& view : ctx.views) ctx.renderer.geometry().draw(headset, view);
}

void XrExtension::detach(engine::DesktopContext& ctx) {
  keepScene(ctx);
  stopHeadset();
  showRoom(ctx, false);
  if (contributedGeometry_) {
    ctx.scene.extraGeometry.clear();
    ctx.scene.extraMeshes.clear();
  }
  for (gl::Framebuffer& f : mirrorEyes_) f = gl::Framebuffer();
}

}  // namespace vvrt::xr
