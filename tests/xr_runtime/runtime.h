// The VVRT OpenXR test runtime: the objects behind the handles and the helpers that every part
// of the runtime shares (handle lookup, structure checks, the two-call idiom, paths, events,
// the frame clock). The entry points themselves live in runtime.cpp (instance, system, paths,
// strings, events), session.cpp (session life cycle, frame loop, spaces, views),
// swapchain_gl.cpp (GL swapchains and read-back) and input.cpp (actions and profiles).
//
// One process-wide mutex serialises every entry point: this is a test tool, not a compositor,
// and simple, obviously correct locking matters more than throughput.
#pragma once

#include <GL/glx.h>
#include <X11/Xlib.h>

#define XR_USE_PLATFORM_XLIB
#define XR_USE_GRAPHICS_API_OPENGL
#include <array>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include <openxr/openxr.h>
#include <openxr/openxr_platform.h>

#include "vvrt/tests/xr_runtime/script.h"
#include "vvrt/tests/xr_runtime/xr_math.h"

namespace vvrt::xrrt {

// ---- objects -------------------------------------------------------------------------------

struct Event {
  XrEventDataBuffer data;
  uint64_t session = 0;  // 0: an instance event
};

struct Binding {
  uint64_t action = 0;
  XrPath path = XR_NULL_PATH;
};

struct Instance {
  uint64_t id = 0;
  Script script;
  bool glEnabled = false;
  bool depthEnabled = false;
  std::string applicationName;

  // Paths: XrPath n names pathStrings[n - 1].
  std::vector<std::string> pathStrings;
  std::unordered_map<std::string, XrPath> pathIds;

  uint64_t systemAttempts = 0;   // xrGetSystem calls so far
  bool systemHandedOut = false;  // xrGetSystem has succeeded (the system id is valid)
  bool headsetLost = false;      // a loss_pending event with headset_lost fired
  bool graphicsRequirementsQueried = false;

  std::deque<Event> events;
  uint64_t eventsLost = 0;

  uint64_t frameCount = 0;  // xrWaitFrame calls on this instance: the script's frame index
  std::vector<bool> scriptEventFired;

  bool lossPending = false;  // XR_TYPE_EVENT_DATA_INSTANCE_LOSS_PENDING queued
  uint64_t lostAtFrame = 0;
  bool lost = false;  // every call but destroy and poll: XR_ERROR_INSTANCE_LOST
  // A scripted runtime_failure fired: the runtime is gone without warning (no event), and every
  // call on the instance and its children but the destroy functions returns
  // XR_ERROR_RUNTIME_FAILURE, xrPollEvent included.
  bool failed = false;

  uint64_t session = 0;                                      // the live session (one at a time)
  std::map<XrPath, std::vector<Binding>> suggestedBindings;  // by interaction profile
  bool anySessionAttached = false;

  std::vector<uint64_t> actionSets;

  XrPath internPath(const std::string& path);
  const std::string* pathString(XrPath path) const;
};

struct ActionState {
  bool active = false;
  bool boolean = false;
  float scalar = 0;
  XrVector2f vector{0, 0};
  bool changed = false;
  XrTime lastChange = 0;
};

struct LocatedViews {
  XrTime time = 0;
  std::string space;
  std::array<XrView, 2> views{};
  uint32_t count = 0;
};

struct HapticRecord {
  std::string action;
  std::string subaction;
  bool stop = false;
  int64_t duration = 0;
  float frequency = 0, amplitude = 0;
};

struct Session {
  uint64_t id = 0;
  uint64_t instance = 0;

  // The client's GL context (XrGraphicsBindingOpenGLXlibKHR).
  Display* display = nullptr;
  GLXDrawable drawable = 0;
  GLXContext context = nullptr;

  XrSessionState state = XR_SESSION_STATE_UNKNOWN;
  bool running = false;            // between xrBeginSession and xrEndSession
  bool exitRequested = false;      // by xrRequestExitSession or the script: IDLE then EXITING
  bool runtimeHoldsFocus = false;  // a scripted "visible": stay VISIBLE until "focused"
  // A scripted "stopping" (the headset taken off): walking down to STOPPING without an exit;
  // after xrEndSession IDLE, and READY again after readyAfterPolls xrPollEvent calls (-1: never).
  bool stopRequested = false;
  int64_t readyAfterPolls = -1;
  int64_t idlePollsLeft = -1;  // counting down while IDLE after a scripted stop
  XrViewConfigurationType viewConfiguration = XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO;

  bool frameWaited = false;  // an xrWaitFrame not yet followed by xrBeginFrame
  bool frameBegun = false;   // an xrBeginFrame not yet followed by xrEndFrame
  uint64_t waitedFrame = 0, begunFrame = 0;
  bool shouldRender = false;

  bool lossPending = false;
  uint64_t lostAtFrame = 0;
  bool lost = false;

  // Input.
  bool attached = false;
  std::vector<uint64_t> attachedSets;
  std::vector<Binding> bindings;  // for the current profile, copied at the first sync
  bool profileDetermined = false;
  XrPath currentProfile = XR_NULL_PATH;  // for /user/hand/left and /user/hand/right
  std::vector<uint64_t> activeSets;      // of the last xrSyncActions
  std::vector<XrPath> activeSetSubactions;
  bool focusedAtSync = false;
  std::map<std::pair<uint64_t, XrPath>, ActionState> actionStates;
  std::vector<HapticRecord> haptics;  // since the last xrEndFrame

  std::vector<uint64_t> spaces;
  std::vector<uint64_t> swapchains;
  std::deque<LocatedViews> located;  // the last few xrLocateViews answers, for frames.jsonl
};

struct Space {
  uint64_t id = 0;
  uint64_t session = 0;
  bool isAction = false;
  XrReferenceSpaceType referenceType = XR_REFERENCE_SPACE_TYPE_STAGE;
  uint64_t action = 0;
  XrPath subaction = XR_NULL_PATH;
  Pose pose;  // poseInReferenceSpace / poseInActionSpace
};

struct Swapchain {
  uint64_t id = 0;
  uint64_t session = 0;
  XrSwapchainCreateFlags createFlags = 0;
  XrSwapchainUsageFlags usageFlags = 0;
  int64_t format = 0;
  uint32_t width = 0, height = 0, arraySize = 1, faceCount = 1, mipCount = 1;
  uint32_t target = 0;  // GL_TEXTURE_2D, GL_TEXTURE_2D_ARRAY or GL_TEXTURE_CUBE_MAP
  std::vector<uint32_t> textures;
  std::deque<uint32_t> acquired;  // acquired, not yet waited (oldest first)
  std::deque<uint32_t> waited;    // waited, not yet released (oldest first)
  uint32_t nextImage = 0;
  uint64_t acquireCount = 0;
  int64_t lastReleased = -1;
};

struct ActionSet {
  uint64_t id = 0;
  uint64_t instance = 0;
  std::string name, localizedName;
  uint32_t priority = 0;
  bool attached = false;
  std::vector<uint64_t> actions;
};

struct Action {
  uint64_t id = 0;
  uint64_t actionSet = 0;
  uint64_t instance = 0;
  std::string name, localizedName;
  XrActionType type = XR_ACTION_TYPE_BOOLEAN_INPUT;
  std::vector<XrPath> subactionPaths;
};

// ---- the registry --------------------------------------------------------------------------

struct Runtime {
  std::recursive_mutex mutex;
  uint64_t nextId = 0x1000;  // never reused: a stale handle stays invalid
  std::unordered_map<uint64_t, std::unique_ptr<Instance>> instances;
  std::unordered_map<uint64_t, std::unique_ptr<Session>> sessions;
  std::unordered_map<uint64_t, std::unique_ptr<Space>> spaces;
  std::unordered_map<uint64_t, std::unique_ptr<Swapchain>> swapchains;
  std::unordered_map<uint64_t, std::unique_ptr<ActionSet>> actionSets;
  std::unordered_map<uint64_t, std::unique_ptr<Action>> actions;
};
Runtime& runtime();

template <class Handle>
uint64_t idOf(Handle handle) {
  return uint64_t(reinterpret_cast<uintptr_t>(handle));
}
template <class Handle>
Handle toHandle(uint64_t id) {
  return reinterpret_cast<Handle>(uintptr_t(id));
}

template <class T>
T* find(std::unordered_map<uint64_t, std::unique_ptr<T>>& map, uint64_t id) {
  auto it = map.find(id);
  return it == map.end() ? nullptr : it->second.get();
}

// Look-ups that also apply loss: XR_ERROR_HANDLE_INVALID, XR_ERROR_INSTANCE_LOST,
// XR_ERROR_SESSION_LOST. The *ForDestroy forms only check that the handle exists.
XrResult lookupInstance(XrInstance handle, Instance*& instance);
XrResult lookupSession(XrSession handle, Session*& session, Instance*& instance);
Instance* instanceOf(const Session& session);

// XR_SUCCESS, or XR_SESSION_LOSS_PENDING while the session is being lost.
XrResult sessionSuccess(const Session& session);

// Runs an entry point under the runtime's lock; an exception becomes an XrResult (and a line on
// stderr) instead of unwinding into the application.
template <class F>
XrResult guarded(const char* function, F&& body);

void logError(const char* function, const std::string& message);

// ---- structure helpers ---------------------------------------------------------------------

inline bool hasType(const void* structure, XrStructureType type) {
  return structure && static_cast<const XrBaseInStructure*>(structure)->type == type;
}
template <class T>
const T* findInChain(const void* next, XrStructureType type) {
  for (auto* s = static_cast<const XrBaseInStructure*>(next); s; s = s->next) {
    if (s->type == type) return reinterpret_cast<const T*>(s);
  }
  return nullptr;
}
template <class T>
T* findInChainMutable(void* next, XrStructureType type) {
  for (auto* s = static_cast<XrBaseOutStructure*>(next); s; s = s->next) {
    if (s->type == type) return reinterpret_cast<T*>(s);
  }
  return nullptr;
}

// The two-call idiom (spec 2.11): count only when capacity is 0, XR_ERROR_SIZE_INSUFFICIENT when
// it is too small, otherwise fill(i) for every element.
template <class Fill>
XrResult twoCall(uint32_t capacity, uint32_t* countOutput, const void* array, size_t count, Fill&& fill) {
  if (!countOutput) return XR_ERROR_VALIDATION_FAILURE;
  *countOutput = uint32_t(count);
  if (capacity == 0) return XR_SUCCESS;
  if (capacity < count) return XR_ERROR_SIZE_INSUFFICIENT;
  if (!array) return XR_ERROR_VALIDATION_FAILURE;
  for (size_t i = 0; i < count; ++i) {
    const XrResult r = fill(i);
    if (XR_FAILED(r)) return r;
  }
  return XR_SUCCESS;
}
XrResult twoCallString(const std::string& text, uint32_t capacity, uint32_t* countOutput, char* buffer);

bool copyName(char* out, size_t capacity, const std::string& text);  // false: does not fit

// Names for logs and frames.jsonl.
const char* sessionStateName(XrSessionState state);
const char* referenceSpaceName(XrReferenceSpaceType type);

// ---- events and time -----------------------------------------------------------------------

void queueEvent(Instance& instance, const void* event, size_t size, uint64_t session);
void queueSessionState(Instance& instance, Session& session, XrSessionState state);
// Each xrPollEvent: a session IDLE after a scripted stop counts towards READY (session.cpp).
void sessionPolled(Instance& instance);

// The frame clock: frame n is predicted to be displayed at kTimeBase + n * period. Synthetic and
// deterministic, so that a test can predict every pose the runtime reports.
constexpr XrTime kTimeBase = 1'000'000'000;
XrDuration framePeriod(const Script& script);
XrTime frameTime(const Script& script, uint64_t frame);
double frameAt(const Script& script, XrTime time);  // fractional, clamped to >= 0
XrTime currentTime(const Instance& instance);       // the last waited frame's predicted time

// The system id handed out by xrGetSystem.
constexpr XrSystemId kSystemId = 1;
XrResult checkSystem(const Instance& instance, XrSystemId systemId);

// ---- shared between the parts ----------------------------------------------------------------

// session.cpp
void destroySession(Session& session, bool explicitDestroy);
void destroySpace(uint64_t id);
XrResult spacePoseInStage(const Session& session, const Space& space, XrTime time, Pose& pose, bool& tracked);

// swapchain_gl.cpp
void destroySwapchain(Swapchain& swapchain, bool explicitDestroy);
// Reads the rectangle of one array layer of a released image as RGBA8, top row first.
bool readSwapchainImage(Session& session, const Swapchain& swapchain, uint32_t arrayIndex, XrRect2Di rect,
                        std::vector<uint8_t>& rgba, std::string& error);
bool isDepthFormat(int64_t format);
const char* glFormatName(int64_t format);

// input.cpp
void destroyActionSet(uint64_t id);
// The scripted pose behind an action space: false when the action is not bound to a tracked pose.
bool actionPoseInStage(const Session& session, uint64_t action, XrPath subaction, XrTime time, Pose& pose);
bool isValidTopLevelUserPath(const std::string& path);

// ---- guarded -------------------------------------------------------------------------------

template <class F>
XrResult guarded(const char* function, F&& body) {
  try {
    std::lock_guard<std::recursive_mutex> lock(runtime().mutex);
    return body();
  } catch (const std::bad_alloc&) {
    logError(function, "out of memory");
    return XR_ERROR_OUT_OF_MEMORY;
  } catch (const std::exception& e) {
    logError(function, e.what());
    return XR_ERROR_RUNTIME_FAILURE;
  } catch (...) {
    logError(function, "unknown exception");
    return XR_ERROR_RUNTIME_FAILURE;
  }
}

// ---- entry points ----------------------------------------------------------------------------
// Named as in the spec without the "xr" prefix, so that no symbol of this library can collide with
// the loader's exported xr* functions. Their addresses reach the application only through
// xrGetInstanceProcAddr.

#define VVRT_XR_API(ret, name, params) XRAPI_ATTR ret XRAPI_CALL name params;
// runtime.cpp
VVRT_XR_API(XrResult, GetInstanceProcAddr, (XrInstance, const char*, PFN_xrVoidFunction*))
VVRT_XR_API(XrResult, EnumerateApiLayerProperties, (uint32_t, uint32_t*, XrApiLayerProperties*))
VVRT_XR_API(XrResult, EnumerateInstanceExtensionProperties, (const char*, uint32_t, uint32_t*, XrExtensionProperties*))
VVRT_XR_API(XrResult, CreateInstance, (const XrInstanceCreateInfo*, XrInstance*))
VVRT_XR_API(XrResult, DestroyInstance, (XrInstance))
VVRT_XR_API(XrResult, GetInstanceProperties, (XrInstance, XrInstanceProperties*))
VVRT_XR_API(XrResult, PollEvent, (XrInstance, XrEventDataBuffer*))
VVRT_XR_API(XrResult, ResultToString, (XrInstance, XrResult, char[XR_MAX_RESULT_STRING_SIZE]))
VVRT_XR_API(XrResult, StructureTypeToString, (XrInstance, XrStructureType, char[XR_MAX_STRUCTURE_NAME_SIZE]))
VVRT_XR_API(XrResult, GetSystem, (XrInstance, const XrSystemGetInfo*, XrSystemId*))
VVRT_XR_API(XrResult, GetSystemProperties, (XrInstance, XrSystemId, XrSystemProperties*))
VVRT_XR_API(XrResult, EnumerateEnvironmentBlendModes,
            (XrInstance, XrSystemId, XrViewConfigurationType, uint32_t, uint32_t*, XrEnvironmentBlendMode*))
VVRT_XR_API(XrResult, EnumerateViewConfigurations,
            (XrInstance, XrSystemId, uint32_t, uint32_t*, XrViewConfigurationType*))
VVRT_XR_API(XrResult, GetViewConfigurationProperties,
            (XrInstance, XrSystemId, XrViewConfigurationType, XrViewConfigurationProperties*))
VVRT_XR_API(XrResult, EnumerateViewConfigurationViews,
            (XrInstance, XrSystemId, XrViewConfigurationType, uint32_t, uint32_t*, XrViewConfigurationView*))
VVRT_XR_API(XrResult, StringToPath, (XrInstance, const char*, XrPath*))
VVRT_XR_API(XrResult, PathToString, (XrInstance, XrPath, uint32_t, uint32_t*, char*))
VVRT_XR_API(XrResult, GetOpenGLGraphicsRequirementsKHR, (XrInstance, XrSystemId, XrGraphicsRequirementsOpenGLKHR*))
// session.cpp
VVRT_XR_API(XrResult, CreateSession, (XrInstance, const XrSessionCreateInfo*, XrSession*))
VVRT_XR_API(XrResult, DestroySession, (XrSession))
VVRT_XR_API(XrResult, BeginSession, (XrSession, const XrSessionBeginInfo*))
VVRT_XR_API(XrResult, EndSession, (XrSession))
VVRT_XR_API(XrResult, RequestExitSession, (XrSession))
VVRT_XR_API(XrResult, WaitFrame, (XrSession, const XrFrameWaitInfo*, XrFrameState*))
VVRT_XR_API(XrResult, BeginFrame, (XrSession, const XrFrameBeginInfo*))
VVRT_XR_API(XrResult, EndFrame, (XrSession, const XrFrameEndInfo*))
VVRT_XR_API(XrResult, LocateViews, (XrSession, const XrViewLocateInfo*, XrViewState*, uint32_t, uint32_t*, XrView*))
VVRT_XR_API(XrResult, EnumerateReferenceSpaces, (XrSession, uint32_t, uint32_t*, XrReferenceSpaceType*))
VVRT_XR_API(XrResult, CreateReferenceSpace, (XrSession, const XrReferenceSpaceCreateInfo*, XrSpace*))
VVRT_XR_API(XrResult, GetReferenceSpaceBoundsRect, (XrSession, XrReferenceSpaceType, XrExtent2Df*))
VVRT_XR_API(XrResult, CreateActionSpace, (XrSession, const XrActionSpaceCreateInfo*, XrSpace*))
VVRT_XR_API(XrResult, LocateSpace, (XrSpace, XrSpace, XrTime, XrSpaceLocation*))
VVRT_XR_API(XrResult, DestroySpace, (XrSpace))
// swapchain_gl.cpp
VVRT_XR_API(XrResult, EnumerateSwapchainFormats, (XrSession, uint32_t, uint32_t*, int64_t*))
VVRT_XR_API(XrResult, CreateSwapchain, (XrSession, const XrSwapchainCreateInfo*, XrSwapchain*))
VVRT_XR_API(XrResult, DestroySwapchain, (XrSwapchain))
VVRT_XR_API(XrResult, EnumerateSwapchainImages, (XrSwapchain, uint32_t, uint32_t*, XrSwapchainImageBaseHeader*))
VVRT_XR_API(XrResult, AcquireSwapchainImage, (XrSwapchain, const XrSwapchainImageAcquireInfo*, uint32_t*))
VVRT_XR_API(XrResult, WaitSwapchainImage, (XrSwapchain, const XrSwapchainImageWaitInfo*))
VVRT_XR_API(XrResult, ReleaseSwapchainImage, (XrSwapchain, const XrSwapchainImageReleaseInfo*))
// input.cpp
VVRT_XR_API(XrResult, CreateActionSet, (XrInstance, const XrActionSetCreateInfo*, XrActionSet*))
VVRT_XR_API(XrResult, DestroyActionSet, (XrActionSet))
VVRT_XR_API(XrResult, CreateAction, (XrActionSet, const XrActionCreateInfo*, XrAction*))
VVRT_XR_API(XrResult, DestroyAction, (XrAction))
VVRT_XR_API(XrResult, SuggestInteractionProfileBindings, (XrInstance, const XrInteractionProfileSuggestedBinding*))
VVRT_XR_API(XrResult, AttachSessionActionSets, (XrSession, const XrSessionActionSetsAttachInfo*))
VVRT_XR_API(XrResult, GetCurrentInteractionProfile, (XrSession, XrPath, XrInteractionProfileState*))
VVRT_XR_API(XrResult, GetActionStateBoolean, (XrSession, const XrActionStateGetInfo*, XrActionStateBoolean*))
VVRT_XR_API(XrResult, GetActionStateFloat, (XrSession, const XrActionStateGetInfo*, XrActionStateFloat*))
VVRT_XR_API(XrResult, GetActionStateVector2f, (XrSession, const XrActionStateGetInfo*, XrActionStateVector2f*))
VVRT_XR_API(XrResult, GetActionStatePose, (XrSession, const XrActionStateGetInfo*, XrActionStatePose*))
VVRT_XR_API(XrResult, SyncActions, (XrSession, const XrActionsSyncInfo*))
VVRT_XR_API(XrResult, EnumerateBoundSourcesForAction,
            (XrSession, const XrBoundSourcesForActionEnumerateInfo*, uint32_t, uint32_t*, XrPath*))
VVRT_XR_API(XrResult, GetInputSourceLocalizedName,
            (XrSession, const XrInputSourceLocalizedNameGetInfo*, uint32_t, uint32_t*, char*))
VVRT_XR_API(XrResult, ApplyHapticFeedback, (XrSession, const XrHapticActionInfo*, const XrHapticBaseHeader*))
VVRT_XR_API(XrResult, StopHapticFeedback, (XrSession, const XrHapticActionInfo*))
#undef VVRT_XR_API

}  // namespace vvrt::xrrt
