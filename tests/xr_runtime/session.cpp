// Sessions: the life cycle and its state machine (spec 9.3, "Session Lifecycle"), the frame loop
// (spec 10.4: xrWaitFrame, xrBeginFrame, xrEndFrame), the scripted events that fire as frames are
// waited, reference spaces and location (spec 7), views (spec 8), and the per-frame dumps.
//
// State machine. xrCreateSession queues IDLE then READY. xrBeginSession (READY only) makes the
// session running; its first xrWaitFrame queues SYNCHRONIZED (shouldRender false for that frame),
// the second VISIBLE and FOCUSED. An exit (xrRequestExitSession or the script) walks down through
// VISIBLE and SYNCHRONIZED to STOPPING; xrEndSession (STOPPING only) queues IDLE then EXITING.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include <nlohmann/json.hpp>

#include "vvrt/tests/xr_runtime/frame_dump.h"
#include "vvrt/tests/xr_runtime/runtime.h"

namespace vvrt::xrrt {
namespace {

using nlohmann::json;

bool validOrientation(const XrQuaternionf& q) {
  const double n = std::sqrt(double(q.x) * q.x + double(q.y) * q.y + double(q.z) * q.z + double(q.w) * q.w);
  return std::isfinite(n) && std::abs(n - 1.0) < 1e-2;
}
bool validPose(const XrPosef& p) {
  return validOrientation(p.orientation) && std::isfinite(p.position.x) && std::isfinite(p.position.y) &&
         std::isfinite(p.position.z);
}

bool referenceSpaceOffered(const Instance& instance, XrReferenceSpaceType type) {
  return type == XR_REFERENCE_SPACE_TYPE_VIEW || type == XR_REFERENCE_SPACE_TYPE_LOCAL ||
         (type == XR_REFERENCE_SPACE_TYPE_STAGE && instance.script.stage);
}

// The exit walk (spec 9.3.3): FOCUSED -> VISIBLE -> SYNCHRONIZED -> STOPPING.
void beginExit(Instance& instance, Session& session) {
  if (session.exitRequested) return;
  session.exitRequested = true;
  if (session.state == XR_SESSION_STATE_FOCUSED) queueSessionState(instance, session, XR_SESSION_STATE_VISIBLE);
  if (session.state == XR_SESSION_STATE_VISIBLE || session.state == XR_SESSION_STATE_READY) {
    queueSessionState(instance, session, XR_SESSION_STATE_SYNCHRONIZED);
  }
  if (session.state == XR_SESSION_STATE_SYNCHRONIZED) queueSessionState(instance, session, XR_SESSION_STATE_STOPPING);
}

// A scripted stop (the headset taken off, spec 9.3: the runtime may stop a session that the user
// cannot see): FOCUSED -> VISIBLE -> SYNCHRONIZED -> STOPPING, without an exit request, so
// xrEndSession leads to IDLE, not EXITING.
void beginStop(Instance& instance, Session& session, int64_t readyAfterPolls) {
  if (session.exitRequested || session.stopRequested || !session.running) return;
  session.stopRequested = true;
  session.readyAfterPolls = readyAfterPolls;
  if (session.state == XR_SESSION_STATE_FOCUSED) queueSessionState(instance, session, XR_SESSION_STATE_VISIBLE);
  if (session.state == XR_SESSION_STATE_VISIBLE || session.state == XR_SESSION_STATE_READY) {
    queueSessionState(instance, session, XR_SESSION_STATE_SYNCHRONIZED);
  }
  if (session.state == XR_SESSION_STATE_SYNCHRONIZED) queueSessionState(instance, session, XR_SESSION_STATE_STOPPING);
}

// The script's events for frame `frame` and earlier, each once per instance.
void fireScriptEvents(Instance& instance, Session& session, uint64_t frame) {
  const Script& script = instance.script;
  for (size_t i = 0; i < script.events.size(); ++i) {
    const ScriptEvent& e = script.events[i];
    if (instance.scriptEventFired[i] || e.frame > frame) continue;
    instance.scriptEventFired[i] = true;
    switch (e.kind) {
      case ScriptEventKind::Visible: session.runtimeHoldsFocus = true; break;
      case ScriptEventKind::Focused: session.runtimeHoldsFocus = false; break;
      case ScriptEventKind::Stopping: beginStop(instance, session, e.readyAfterPolls); break;
      case ScriptEventKind::RequestExit: beginExit(instance, session); break;
      case ScriptEventKind::LossPending:
        if (!session.lossPending) {
          session.lossPending = true;
          session.lostAtFrame = frame + e.lostAfterFrames;
          queueSessionState(instance, session, XR_SESSION_STATE_LOSS_PENDING);
          if (e.headsetLost) instance.headsetLost = true;
        }
        break;
      case ScriptEventKind::InstanceLoss:
        if (!instance.lossPending) {
          instance.lossPending = true;
          instance.lostAtFrame = frame + 1;
          XrEventDataInstanceLossPending event{};
          event.type = XR_TYPE_EVENT_DATA_INSTANCE_LOSS_PENDING;
          event.lossTime = frameTime(script, frame + 1);
          queueEvent(instance, &event, sizeof(event), 0);
        }
        break;
      case ScriptEventKind::RuntimeFailure: instance.failed = true; break;
    }
  }
}

// The runtime side of the running session's progress, once per xrWaitFrame.
void advanceState(Instance& instance, Session& session) {
  if (session.exitRequested || session.stopRequested || session.lossPending) return;
  switch (session.state) {
    case XR_SESSION_STATE_READY: queueSessionState(instance, session, XR_SESSION_STATE_SYNCHRONIZED); break;
    case XR_SESSION_STATE_SYNCHRONIZED:
      queueSessionState(instance, session, XR_SESSION_STATE_VISIBLE);
      if (!session.runtimeHoldsFocus) queueSessionState(instance, session, XR_SESSION_STATE_FOCUSED);
      break;
    case XR_SESSION_STATE_VISIBLE:
      if (!session.runtimeHoldsFocus) queueSessionState(instance, session, XR_SESSION_STATE_FOCUSED);
      break;
    case XR_SESSION_STATE_FOCUSED:
      if (session.runtimeHoldsFocus) queueSessionState(instance, session, XR_SESSION_STATE_VISIBLE);
      break;
    default: break;
  }
}

json poseJson(const XrPosef& p) {
  return {{"position", {p.position.x, p.position.y, p.position.z}},
          {"orientation", {p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w}}};
}
json fovJson(const XrFovf& f) {
  return {{"left", f.angleLeft}, {"right", f.angleRight}, {"up", f.angleUp}, {"down", f.angleDown}};
}

// Eye poses in STAGE for a head pose: each eye ipd/2 along the head's local X (spec 8.1: views
// share the head's orientation here, so the poses differ by the baseline only).
Pose eyeInStage(const Script& script, const Pose& head, int eye) {
  Pose offset;
  offset.position = {(eye == 0 ? -0.5 : 0.5) * script.ipd, 0, 0};
  return compose(head, offset);
}

XrFovf toXrFov(const Fov& f) { return {float(f.left), float(f.right), float(f.up), float(f.down)}; }

std::string spaceName(const Space& space) {
  return space.isAction ? std::string("ACTION") : std::string(referenceSpaceName(space.referenceType));
}

XrResult lookupSpace(XrSpace handle, Space*& space, Session*& session, Instance*& instance) {
  space = find(runtime().spaces, idOf(handle));
  if (!space) return XR_ERROR_HANDLE_INVALID;
  return lookupSession(toHandle<XrSession>(space->session), session, instance);
}

// Checks one swapchain sub-image of a layer: the swapchain exists in this session, has a
// released image, and the rectangle and array index lie inside it (spec 10.5).
XrResult checkSubImage(const Session& session, const XrSwapchainSubImage& sub, Swapchain*& swapchain) {
  swapchain = find(runtime().swapchains, idOf(sub.swapchain));
  if (!swapchain || swapchain->session != session.id) return XR_ERROR_HANDLE_INVALID;
  if (swapchain->lastReleased < 0) return XR_ERROR_LAYER_INVALID;
  const XrRect2Di& r = sub.imageRect;
  if (r.offset.x < 0 || r.offset.y < 0 || r.extent.width <= 0 || r.extent.height <= 0 ||
      int64_t(r.offset.x) + r.extent.width > int64_t(swapchain->width) ||
      int64_t(r.offset.y) + r.extent.height > int64_t(swapchain->height)) {
    return XR_ERROR_SWAPCHAIN_RECT_INVALID;
  }
  if (sub.imageArrayIndex >= swapchain->arraySize) return XR_ERROR_VALIDATION_FAILURE;
  return XR_SUCCESS;
}

json rectJson(const XrRect2Di& r) { return {r.offset.x, r.offset.y, r.extent.width, r.extent.height}; }

}  // namespace

// ---- life cycle ----------------------------------------------------------------------------

void destroySession(Session& session, bool explicitDestroy) {
  Runtime& rt = runtime();
  for (uint64_t id : std::vector<uint64_t>(session.spaces)) destroySpace(id);
  for (uint64_t id : std::vector<uint64_t>(session.swapchains)) {
    if (Swapchain* swapchain = find(rt.swapchains, id)) destroySwapchain(*swapchain, explicitDestroy);
  }
  if (Instance* instance = instanceOf(session)) {
    // Spec: no events for a destroyed session.
    auto& events = instance->events;
    events.erase(std::remove_if(events.begin(), events.end(), [&](const Event& e) { return e.session == session.id; }),
                 events.end());
    if (instance->session == session.id) instance->session = 0;
  }
  // Attached action sets stay immutable (spec 11.3: once attached, always "already attached").
  rt.sessions.erase(session.id);
}

XrResult CreateSession(XrInstance handle, const XrSessionCreateInfo* createInfo, XrSession* sessionOut) {
  return guarded("xrCreateSession", [&] {
    Instance* instance = nullptr;
    if (XrResult r = lookupInstance(handle, instance); XR_FAILED(r)) return r;
    if (!hasType(createInfo, XR_TYPE_SESSION_CREATE_INFO) || !sessionOut) return XR_ERROR_VALIDATION_FAILURE;
    if (createInfo->createFlags != 0) return XR_ERROR_VALIDATION_FAILURE;
    if (XrResult r = checkSystem(*instance, createInfo->systemId); XR_FAILED(r)) return r;
    // No headless extension: a session needs the GL binding.
    if (!instance->glEnabled) return XR_ERROR_GRAPHICS_DEVICE_INVALID;
    if (!instance->graphicsRequirementsQueried) return XR_ERROR_GRAPHICS_REQUIREMENTS_CALL_MISSING;
    const auto* binding =
        findInChain<XrGraphicsBindingOpenGLXlibKHR>(createInfo->next, XR_TYPE_GRAPHICS_BINDING_OPENGL_XLIB_KHR);
    if (!binding || !binding->xDisplay || !binding->glxContext || !binding->glxDrawable) {
      logError("xrCreateSession", "needs an XrGraphicsBindingOpenGLXlibKHR with display, drawable and context");
      return XR_ERROR_GRAPHICS_DEVICE_INVALID;
    }
    if (instance->session) return XR_ERROR_LIMIT_REACHED;  // one session at a time
    auto session = std::make_unique<Session>();
    Runtime& rt = runtime();
    session->id = rt.nextId++;
    session->instance = instance->id;
    session->display = binding->xDisplay;
    session->drawable = binding->glxDrawable;
    session->context = binding->glxContext;
    Session& s = *session;
    rt.sessions.emplace(s.id, std::move(session));
    instance->session = s.id;
    queueSessionState(*instance, s, XR_SESSION_STATE_IDLE);
    queueSessionState(*instance, s, XR_SESSION_STATE_READY);
    *sessionOut = toHandle<XrSession>(s.id);
    return XR_SUCCESS;
  });
}

XrResult DestroySession(XrSession handle) {
  return guarded("xrDestroySession", [&] {
    Session* session = find(runtime().sessions, idOf(handle));
    if (!session) return XR_ERROR_HANDLE_INVALID;
    destroySession(*session, true);
    return XR_SUCCESS;
  });
}

XrResult BeginSession(XrSession handle, const XrSessionBeginInfo* beginInfo) {
  return guarded("xrBeginSession", [&] {
    Session* session = nullptr;
    Instance* instance = nullptr;
    if (XrResult r = lookupSession(handle, session, instance); XR_FAILED(r)) return r;
    if (!hasType(beginInfo, XR_TYPE_SESSION_BEGIN_INFO)) return XR_ERROR_VALIDATION_FAILURE;
    if (beginInfo->primaryViewConfigurationType != XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO) {
      return XR_ERROR_VIEW_CONFIGURATION_TYPE_UNSUPPORTED;
    }
    if (session->running) return XR_ERROR_SESSION_RUNNING;
    if (session->state != XR_SESSION_STATE_READY) return XR_ERROR_SESSION_NOT_READY;
    session->running = true;
    session->viewConfiguration = beginInfo->primaryViewConfigurationType;
    return sessionSuccess(*session);
  });
}

XrResult EndSession(XrSession handle) {
  return guarded("xrEndSession", [&] {
    Session* session = nullptr;
    Instance* instance = nullptr;
    if (XrResult r = lookupSession(handle, session, instance); XR_FAILED(r)) return r;
    if (!session->running) return XR_ERROR_SESSION_NOT_RUNNING;
    if (session->state != XR_SESSION_STATE_STOPPING) return XR_ERROR_SESSION_NOT_STOPPING;
    session->running = false;
    session->frameWaited = session->frameBegun = false;
    queueSessionState(*instance, *session, XR_SESSION_STATE_IDLE);
    if (session->exitRequested) {
      queueSessionState(*instance, *session, XR_SESSION_STATE_EXITING);
    } else if (session->stopRequested) {
      session->stopRequested = false;
      session->idlePollsLeft = session->readyAfterPolls;
    }
    return sessionSuccess(*session);
  });
}

XrResult RequestExitSession(XrSession handle) {
  return guarded("xrRequestExitSession", [&] {
    Session* session = nullptr;
    Instance* instance = nullptr;
    if (XrResult r = lookupSession(handle, session, instance); XR_FAILED(r)) return r;
    if (!session->running) return XR_ERROR_SESSION_NOT_RUNNING;
    beginExit(*instance, *session);
    return sessionSuccess(*session);
  });
}

void sessionPolled(Instance& instance) {
  Session* session = instance.session ? find(runtime().sessions, instance.session) : nullptr;
  if (!session || session->lossPending || session->state != XR_SESSION_STATE_IDLE || session->idlePollsLeft < 0) return;
  if (session->idlePollsLeft-- > 0) return;
  session->idlePollsLeft = -1;
  queueSessionState(instance, *session, XR_SESSION_STATE_READY);  // the headset is put on again
}

// ---- the frame loop ------------------------------------------------------------------------

XrResult WaitFrame(XrSession handle, const XrFrameWaitInfo* waitInfo, XrFrameState* frameState) {
  using Clock = std::chrono::steady_clock;
  static Clock::time_point throttleStart;
  Clock::time_point sleepUntil{};
  const XrResult result = guarded("xrWaitFrame", [&] {
    Session* session = nullptr;
    Instance* instance = nullptr;
    if (XrResult r = lookupSession(handle, session, instance); XR_FAILED(r)) return r;
    if (waitInfo && waitInfo->type != XR_TYPE_FRAME_WAIT_INFO) return XR_ERROR_VALIDATION_FAILURE;
    if (!hasType(frameState, XR_TYPE_FRAME_STATE)) return XR_ERROR_VALIDATION_FAILURE;
    if (!session->running) return XR_ERROR_SESSION_NOT_RUNNING;
    // Single-threaded applications cannot block on a second xrWaitFrame (spec 10.4.1 lets it block
    // until the previous frame begins); the newer frame simply replaces the un-begun one.
    const uint64_t frame = instance->frameCount++;
    fireScriptEvents(*instance, *session, frame);
    if (instance->failed) return XR_ERROR_RUNTIME_FAILURE;
    if (instance->lossPending && frame >= instance->lostAtFrame) {
      instance->lost = true;
      return XR_ERROR_INSTANCE_LOST;
    }
    if (session->lossPending && frame >= session->lostAtFrame) {
      session->lost = true;
      return XR_ERROR_SESSION_LOST;
    }
    advanceState(*instance, *session);
    session->frameWaited = true;
    session->waitedFrame = frame;
    session->shouldRender = session->state == XR_SESSION_STATE_VISIBLE || session->state == XR_SESSION_STATE_FOCUSED;
    frameState->predictedDisplayTime = frameTime(instance->script, frame);
    frameState->predictedDisplayPeriod = framePeriod(instance->script);
    frameState->shouldRender = session->shouldRender ? XR_TRUE : XR_FALSE;
    if (instance->script.throttle) {
      if (frame == 0) throttleStart = Clock::now();
      sleepUntil = throttleStart + std::chrono::nanoseconds(framePeriod(instance->script) * XrDuration(frame));
    }
    return sessionSuccess(*session);
  });
  // Paced outside the lock, so other threads' calls are not held up.
  if (XR_SUCCEEDED(result) && sleepUntil != Clock::time_point{}) std::this_thread::sleep_until(sleepUntil);
  return result;
}

XrResult BeginFrame(XrSession handle, const XrFrameBeginInfo* beginInfo) {
  return guarded("xrBeginFrame", [&] {
    Session* session = nullptr;
    Instance* instance = nullptr;
    if (XrResult r = lookupSession(handle, session, instance); XR_FAILED(r)) return r;
    if (beginInfo && beginInfo->type != XR_TYPE_FRAME_BEGIN_INFO) return XR_ERROR_VALIDATION_FAILURE;
    if (!session->running) return XR_ERROR_SESSION_NOT_RUNNING;
    if (!session->frameWaited) return XR_ERROR_CALL_ORDER_INVALID;  // spec 10.4.2
    const bool discarded = session->frameBegun;                     // a begun frame never ended is discarded
    session->frameWaited = false;
    session->frameBegun = true;
    session->begunFrame = session->waitedFrame;
    session->haptics.clear();
    return discarded ? XR_FRAME_DISCARDED : sessionSuccess(*session);
  });
}

XrResult EndFrame(XrSession handle, const XrFrameEndInfo* endInfo) {
  return guarded("xrEndFrame", [&] {
    Session* session = nullptr;
    Instance* instance = nullptr;
    if (XrResult r = lookupSession(handle, session, instance); XR_FAILED(r)) return r;
    if (!hasType(endInfo, XR_TYPE_FRAME_END_INFO)) return XR_ERROR_VALIDATION_FAILURE;
    if (!session->running) return XR_ERROR_SESSION_NOT_RUNNING;
    if (!session->frameBegun) return XR_ERROR_CALL_ORDER_INVALID;  // spec 10.4.3
    if (endInfo->displayTime <= 0) return XR_ERROR_TIME_INVALID;
    if (endInfo->environmentBlendMode != XR_ENVIRONMENT_BLEND_MODE_OPAQUE) {
      return XR_ERROR_ENVIRONMENT_BLEND_MODE_UNSUPPORTED;
    }
    if (endInfo->layerCount > XR_MIN_COMPOSITION_LAYERS_SUPPORTED) return XR_ERROR_LAYER_LIMIT_EXCEEDED;
    if (endInfo->layerCount > 0 && !endInfo->layers) return XR_ERROR_VALIDATION_FAILURE;

    // Validate every layer before anything is recorded: a rejected frame stays begun.
    struct DumpView {
      uint32_t layer, view;
      Swapchain* swapchain;
      XrSwapchainSubImage sub;
    };
    std::vector<DumpView> dumpViews;
    json layers = json::array();
    uint32_t projectionLayers = 0;
    for (uint32_t l = 0; l < endInfo->layerCount; ++l) {
      const XrCompositionLayerBaseHeader* base = endInfo->layers[l];
      if (!base) return XR_ERROR_LAYER_INVALID;
      Space* space = find(runtime().spaces, idOf(base->space));
      if (!space || space->session != session->id) return XR_ERROR_HANDLE_INVALID;
      json layer;
      layer["space"] = spaceName(*space);
      layer["flags"] = base->layerFlags;
      if (base->type == XR_TYPE_COMPOSITION_LAYER_PROJECTION) {
        const auto* projection = reinterpret_cast<const XrCompositionLayerProjection*>(base);
        if (projection->viewCount != 2 || !projection->views) return XR_ERROR_VALIDATION_FAILURE;
        layer["type"] = "projection";
        json views = json::array();
        for (uint32_t v = 0; v < projection->viewCount; ++v) {
          const XrCompositionLayerProjectionView& view = projection->views[v];
          if (view.type != XR_TYPE_COMPOSITION_LAYER_PROJECTION_VIEW) return XR_ERROR_VALIDATION_FAILURE;
          if (!validPose(view.pose)) return XR_ERROR_POSE_INVALID;
          Swapchain* swapchain = nullptr;
          if (XrResult r = checkSubImage(*session, view.subImage, swapchain); XR_FAILED(r)) return r;
          if (isDepthFormat(swapchain->format)) return XR_ERROR_LAYER_INVALID;
          json entry{{"pose", poseJson(view.pose)},
                     {"fov", fovJson(view.fov)},
                     {"image_rect", rectJson(view.subImage.imageRect)},
                     {"array_index", view.subImage.imageArrayIndex},
                     {"image_index", swapchain->lastReleased},
                     {"format", glFormatName(swapchain->format)}};
          entry["depth"] = false;
          // XR_KHR_composition_layer_depth: a depth sub-image chained to the view.
          if (instance->depthEnabled) {
            if (const auto* depth =
                    findInChain<XrCompositionLayerDepthInfoKHR>(view.next, XR_TYPE_COMPOSITION_LAYER_DEPTH_INFO_KHR)) {
              Swapchain* depthChain = nullptr;
              if (XrResult r = checkSubImage(*session, depth->subImage, depthChain); XR_FAILED(r)) return r;
              if (!isDepthFormat(depthChain->format)) return XR_ERROR_VALIDATION_FAILURE;
              if (!(depth->minDepth >= 0 && depth->minDepth <= depth->maxDepth && depth->maxDepth <= 1) ||
                  depth->nearZ == depth->farZ || !std::isfinite(depth->nearZ)) {
                return XR_ERROR_VALIDATION_FAILURE;
              }
              entry["depth"] = true;
              entry["depth_info"] = {{"image_rect", rectJson(depth->subImage.imageRect)},
                                     {"format", glFormatName(depthChain->format)},
                                     {"min_depth", depth->minDepth},
                                     {"max_depth", depth->maxDepth},
                                     {"near_z", depth->nearZ},
                                     {"far_z", depth->farZ}};
            }
          }
          dumpViews.push_back({projectionLayers, v, swapchain, view.subImage});
          views.push_back(std::move(entry));
        }
        layer["views"] = std::move(views);
        ++projectionLayers;
      } else if (base->type == XR_TYPE_COMPOSITION_LAYER_QUAD) {
        const auto* quad = reinterpret_cast<const XrCompositionLayerQuad*>(base);
        Swapchain* swapchain = nullptr;
        if (XrResult r = checkSubImage(*session, quad->subImage, swapchain); XR_FAILED(r)) return r;
        if (!validPose(quad->pose)) return XR_ERROR_POSE_INVALID;
        layer["type"] = "quad";
        layer["pose"] = poseJson(quad->pose);
        layer["size"] = {quad->size.width, quad->size.height};
        layer["image_rect"] = rectJson(quad->subImage.imageRect);
      } else {
        return XR_ERROR_LAYER_INVALID;  // no cube, cylinder or equirect extension is offered
      }
      layers.push_back(std::move(layer));
    }

    const uint64_t frame = session->begunFrame;
    session->frameBegun = false;
    const std::string dir = dumpDirectory();
    if (!dir.empty()) {
      const Script& script = instance->script;
      const XrTime predicted = frameTime(script, frame);
      json line;
      line["frame"] = frame;
      line["predicted_display_time"] = predicted;
      line["display_time"] = endInfo->displayTime;
      line["should_render"] = session->shouldRender;
      line["session_state"] = sessionStateName(session->state);
      // What the script says for this frame, in STAGE.
      const Pose head = script.headAt(frameAt(script, predicted));
      line["head_in_stage"] = poseJson(toXr(head));
      json eyes = json::array();
      for (int eye = 0; eye < 2; ++eye) {
        XrFovf fov = toXrFov(script.fov[eye]);
        eyes.push_back({{"pose", poseJson(toXr(eyeInStage(script, head, eye)))}, {"fov", fovJson(fov)}});
      }
      line["eyes_in_stage"] = std::move(eyes);
      // What xrLocateViews answered for this frame's time (or the latest answer).
      const LocatedViews* located = session->located.empty() ? nullptr : &session->located.back();
      for (const LocatedViews& l : session->located) {
        if (l.time == predicted) located = &l;
      }
      if (located) {
        json views = json::array();
        for (uint32_t v = 0; v < located->count; ++v) {
          views.push_back({{"pose", poseJson(located->views[v].pose)}, {"fov", fovJson(located->views[v].fov)}});
        }
        line["located_views"] = {{"display_time", located->time}, {"space", located->space}, {"views", views}};
      } else {
        line["located_views"] = nullptr;
      }
      // Images: frame_NNNN_eye_K.png for the first projection layer, ..._layer_L_eye_K.png after.
      if (session->shouldRender) {
        for (const DumpView& d : dumpViews) {
          char name[96];
          if (d.layer == 0) {
            std::snprintf(name, sizeof(name), "frame_%04llu_eye_%u.png", static_cast<unsigned long long>(frame),
                          d.view);
          } else {
            std::snprintf(name, sizeof(name), "frame_%04llu_layer_%u_eye_%u.png",
                          static_cast<unsigned long long>(frame), d.layer, d.view);
          }
          std::vector<uint8_t> rgba;
          std::string error;
          const uint32_t w = uint32_t(d.sub.imageRect.extent.width), h = uint32_t(d.sub.imageRect.extent.height);
          // This view's entry in the layer list (quads may come between projection layers).
          json* target = nullptr;
          for (size_t l = 0, p = 0; l < layers.size() && !target; ++l) {
            if (layers[l]["type"] == "projection" && p++ == d.layer) target = &layers[l]["views"][d.view];
          }
          if (readSwapchainImage(*session, *d.swapchain, d.sub.imageArrayIndex, d.sub.imageRect, rgba, error) &&
              writePngAtomically(dir + "/" + name, w, h, rgba, error)) {
            (*target)["image"] = name;
          } else {
            logError("xrEndFrame", "dump of " + std::string(name) + " failed: " + error);
            (*target)["image"] = nullptr;
            (*target)["image_error"] = error;
          }
        }
      }
      line["layers"] = std::move(layers);
      json haptics = json::array();
      for (const HapticRecord& h : session->haptics) {
        haptics.push_back({{"action", h.action},
                           {"subaction", h.subaction},
                           {"stop", h.stop},
                           {"duration", h.duration},
                           {"frequency", h.frequency},
                           {"amplitude", h.amplitude}});
      }
      line["haptics"] = std::move(haptics);
      std::string error;
      if (!appendLine(dir + "/frames.jsonl", line.dump(), error)) logError("xrEndFrame", error);
    }
    session->haptics.clear();
    return sessionSuccess(*session);
  });
}

// ---- spaces --------------------------------------------------------------------------------

void destroySpace(uint64_t id) {
  Runtime& rt = runtime();
  Space* space = find(rt.spaces, id);
  if (!space) return;
  if (Session* session = find(rt.sessions, space->session)) {
    auto& list = session->spaces;
    list.erase(std::remove(list.begin(), list.end(), id), list.end());
  }
  rt.spaces.erase(id);
}

XrResult spacePoseInStage(const Session& session, const Space& space, XrTime time, Pose& pose, bool& tracked) {
  const Instance* instance = instanceOf(session);
  if (!instance) return XR_ERROR_HANDLE_INVALID;
  const Script& script = instance->script;
  tracked = true;
  Pose origin;
  if (space.isAction) {
    tracked = actionPoseInStage(session, space.action, space.subaction, time, origin);
  } else {
    switch (space.referenceType) {
      case XR_REFERENCE_SPACE_TYPE_STAGE: break;
      case XR_REFERENCE_SPACE_TYPE_LOCAL: origin = script.localInStage; break;
      case XR_REFERENCE_SPACE_TYPE_VIEW: origin = script.headAt(frameAt(script, time)); break;
      default: return XR_ERROR_REFERENCE_SPACE_UNSUPPORTED;
    }
  }
  pose = compose(origin, space.pose);
  return XR_SUCCESS;
}

XrResult EnumerateReferenceSpaces(XrSession handle, uint32_t capacity, uint32_t* countOutput,
                                  XrReferenceSpaceType* spaces) {
  return guarded("xrEnumerateReferenceSpaces", [&] {
    Session* session = nullptr;
    Instance* instance = nullptr;
    if (XrResult r = lookupSession(handle, session, instance); XR_FAILED(r)) return r;
    std::vector<XrReferenceSpaceType> list{XR_REFERENCE_SPACE_TYPE_VIEW, XR_REFERENCE_SPACE_TYPE_LOCAL};
    if (instance->script.stage) list.push_back(XR_REFERENCE_SPACE_TYPE_STAGE);
    const XrResult r = twoCall(capacity, countOutput, spaces, list.size(), [&](size_t i) {
      spaces[i] = list[i];
      return XR_SUCCESS;
    });
    return XR_FAILED(r) ? r : sessionSuccess(*session);
  });
}

XrResult CreateReferenceSpace(XrSession handle, const XrReferenceSpaceCreateInfo* createInfo, XrSpace* spaceOut) {
  return guarded("xrCreateReferenceSpace", [&] {
    Session* session = nullptr;
    Instance* instance = nullptr;
    if (XrResult r = lookupSession(handle, session, instance); XR_FAILED(r)) return r;
    if (!hasType(createInfo, XR_TYPE_REFERENCE_SPACE_CREATE_INFO) || !spaceOut) return XR_ERROR_VALIDATION_FAILURE;
    const XrReferenceSpaceType type = createInfo->referenceSpaceType;
    if (type != XR_REFERENCE_SPACE_TYPE_VIEW && type != XR_REFERENCE_SPACE_TYPE_LOCAL &&
        type != XR_REFERENCE_SPACE_TYPE_STAGE) {
      return XR_ERROR_VALIDATION_FAILURE;  // not a core enum value
    }
    if (!referenceSpaceOffered(*instance, type)) return XR_ERROR_REFERENCE_SPACE_UNSUPPORTED;
    if (!validPose(createInfo->poseInReferenceSpace)) return XR_ERROR_POSE_INVALID;
    auto space = std::make_unique<Space>();
    Runtime& rt = runtime();
    space->id = rt.nextId++;
    space->session = session->id;
    space->referenceType = type;
    space->pose = fromXr(createInfo->poseInReferenceSpace);
    space->pose.orientation = normalized(space->pose.orientation);
    session->spaces.push_back(space->id);
    *spaceOut = toHandle<XrSpace>(space->id);
    rt.spaces.emplace(space->id, std::move(space));
    return sessionSuccess(*session);
  });
}

XrResult GetReferenceSpaceBoundsRect(XrSession handle, XrReferenceSpaceType type, XrExtent2Df* bounds) {
  return guarded("xrGetReferenceSpaceBoundsRect", [&] {
    Session* session = nullptr;
    Instance* instance = nullptr;
    if (XrResult r = lookupSession(handle, session, instance); XR_FAILED(r)) return r;
    if (!bounds) return XR_ERROR_VALIDATION_FAILURE;
    if (!referenceSpaceOffered(*instance, type)) return XR_ERROR_REFERENCE_SPACE_UNSUPPORTED;
    if (type == XR_REFERENCE_SPACE_TYPE_STAGE) {
      bounds->width = float(instance->script.stageWidth);
      bounds->height = float(instance->script.stageDepth);
      return sessionSuccess(*session);
    }
    bounds->width = bounds->height = 0;
    return XR_SPACE_BOUNDS_UNAVAILABLE;
  });
}

XrResult LocateSpace(XrSpace spaceHandle, XrSpace baseHandle, XrTime time, XrSpaceLocation* location) {
  return guarded("xrLocateSpace", [&] {
    Space* space = nullptr;
    Space* base = nullptr;
    Session* session = nullptr;
    Session* baseSession = nullptr;
    Instance* instance = nullptr;
    if (XrResult r = lookupSpace(spaceHandle, space, session, instance); XR_FAILED(r)) return r;
    if (XrResult r = lookupSpace(baseHandle, base, baseSession, instance); XR_FAILED(r)) return r;
    if (session != baseSession) return XR_ERROR_VALIDATION_FAILURE;
    if (!hasType(location, XR_TYPE_SPACE_LOCATION)) return XR_ERROR_VALIDATION_FAILURE;
    if (time <= 0) return XR_ERROR_TIME_INVALID;
    auto relative = [&](XrTime t, Pose& pose) {
      Pose a, b;
      bool trackedA = false, trackedB = false;
      if (XR_FAILED(spacePoseInStage(*session, *space, t, a, trackedA)) ||
          XR_FAILED(spacePoseInStage(*session, *base, t, b, trackedB))) {
        return false;
      }
      pose = compose(inverse(b), a);
      return trackedA && trackedB;
    };
    Pose pose;
    const bool tracked = relative(time, pose);
    auto* velocity = findInChainMutable<XrSpaceVelocity>(location->next, XR_TYPE_SPACE_VELOCITY);
    if (!tracked) {
      location->locationFlags = 0;
      location->pose = XrPosef{{0, 0, 0, 1}, {0, 0, 0}};
      if (velocity) velocity->velocityFlags = 0;
      return sessionSuccess(*session);
    }
    location->pose = toXr(pose);
    location->locationFlags = XR_SPACE_LOCATION_POSITION_VALID_BIT | XR_SPACE_LOCATION_ORIENTATION_VALID_BIT |
                              XR_SPACE_LOCATION_POSITION_TRACKED_BIT | XR_SPACE_LOCATION_ORIENTATION_TRACKED_BIT;
    if (velocity) {
      // Central difference over a millisecond of the scripted motion.
      constexpr XrDuration kHalfStep = 500'000;
      Pose before, after;
      relative(std::max<XrTime>(1, time - kHalfStep), before);
      relative(time + kHalfStep, after);
      const double dt = double(time + kHalfStep - std::max<XrTime>(1, time - kHalfStep)) * 1e-9;
      velocity->linearVelocity = toXr((after.position - before.position) * (1.0 / dt));
      velocity->angularVelocity = toXr(angularVelocity(before.orientation, after.orientation, dt));
      velocity->velocityFlags = XR_SPACE_VELOCITY_LINEAR_VALID_BIT | XR_SPACE_VELOCITY_ANGULAR_VALID_BIT;
    }
    return sessionSuccess(*session);
  });
}

XrResult DestroySpace(XrSpace handle) {
  return guarded("xrDestroySpace", [&] {
    if (!find(runtime().spaces, idOf(handle))) return XR_ERROR_HANDLE_INVALID;
    destroySpace(idOf(handle));
    return XR_SUCCESS;
  });
}

// ---- views ---------------------------------------------------------------------------------

XrResult LocateViews(XrSession handle, const XrViewLocateInfo* locateInfo, XrViewState* viewState, uint32_t capacity,
                     uint32_t* countOutput, XrView* views) {
  return guarded("xrLocateViews", [&] {
    Session* session = nullptr;
    Instance* instance = nullptr;
    if (XrResult r = lookupSession(handle, session, instance); XR_FAILED(r)) return r;
    if (!hasType(locateInfo, XR_TYPE_VIEW_LOCATE_INFO) || !hasType(viewState, XR_TYPE_VIEW_STATE)) {
      return XR_ERROR_VALIDATION_FAILURE;
    }
    if (locateInfo->viewConfigurationType != XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO) {
      return XR_ERROR_VIEW_CONFIGURATION_TYPE_UNSUPPORTED;
    }
    if (session->running && locateInfo->viewConfigurationType != session->viewConfiguration) {
      return XR_ERROR_VALIDATION_FAILURE;
    }
    if (locateInfo->displayTime <= 0) return XR_ERROR_TIME_INVALID;
    Space* space = find(runtime().spaces, idOf(locateInfo->space));
    if (!space || space->session != session->id) return XR_ERROR_HANDLE_INVALID;

    const Script& script = instance->script;
    Pose base;
    bool tracked = false;
    if (XrResult r = spacePoseInStage(*session, *space, locateInfo->displayTime, base, tracked); XR_FAILED(r)) return r;
    const Pose head = script.headAt(frameAt(script, locateInfo->displayTime));
    const Pose toSpace = inverse(base);
    LocatedViews record;
    record.time = locateInfo->displayTime;
    record.space = spaceName(*space);
    const XrResult r = twoCall(capacity, countOutput, views, 2, [&](size_t i) {
      if (views[i].type != XR_TYPE_VIEW) return XR_ERROR_VALIDATION_FAILURE;
      views[i].pose =
          tracked ? toXr(compose(toSpace, eyeInStage(script, head, int(i)))) : XrPosef{{0, 0, 0, 1}, {0, 0, 0}};
      views[i].fov = toXrFov(script.fov[i]);
      record.views[i] = views[i];
      record.views[i].next = nullptr;
      return XR_SUCCESS;
    });
    if (XR_FAILED(r)) return r;
    if (capacity == 0) return sessionSuccess(*session);
    record.count = 2;
    viewState->viewStateFlags = tracked ? (XR_VIEW_STATE_POSITION_VALID_BIT | XR_VIEW_STATE_ORIENTATION_VALID_BIT |
                                           XR_VIEW_STATE_POSITION_TRACKED_BIT | XR_VIEW_STATE_ORIENTATION_TRACKED_BIT)
                                        : 0;
    session->located.push_back(record);
    while (session->located.size() > 8) session->located.pop_front();
    return sessionSuccess(*session);
  });
}

}  // namespace vvrt::xrrt
