// The runtime's front door: loader negotiation, xrGetInstanceProcAddr and its dispatch table, and
// the instance-level functions (instance, system, view configurations, paths, strings, events).
#include "vvrt/tests/xr_runtime/runtime.h"

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <cstring>

#include <openxr/openxr_reflection.h>

namespace vvrt::xrrt {

Runtime& runtime() {
  static Runtime* instance = new Runtime;  // never destroyed: entry points may run during exit
  return *instance;
}

void logError(const char* function, const std::string& message) {
  std::fprintf(stderr, "VVRT test runtime: %s: %s\n", function, message.c_str());
}

// ---- paths ---------------------------------------------------------------------------------

XrPath Instance::internPath(const std::string& path) {
  auto it = pathIds.find(path);
  if (it != pathIds.end()) return it->second;
  pathStrings.push_back(path);
  const XrPath newPath = XrPath(pathStrings.size());
  pathIds.emplace(path, newPath);
  return newPath;
}

const std::string* Instance::pathString(XrPath path) const {
  if (path == XR_NULL_PATH || path > pathStrings.size()) return nullptr;
  return &pathStrings[size_t(path - 1)];
}

namespace {

// Spec 6.1 "Path Names": /-separated components of [a-z0-9-_.], none empty, none only dots.
bool wellFormedPath(const char* text) {
  const size_t length = std::strlen(text);
  if (length == 0 || length >= XR_MAX_PATH_LENGTH || text[0] != '/' || text[length - 1] == '/') return false;
  size_t componentStart = 1;
  for (size_t i = 1; i <= length; ++i) {
    const char c = text[i];
    if (c == '/' || c == '\0') {
      const size_t n = i - componentStart;
      if (n == 0) return false;
      bool onlyDots = true;
      for (size_t j = componentStart; j < i; ++j) onlyDots = onlyDots && text[j] == '.';
      if (onlyDots) return false;
      componentStart = i + 1;
    } else if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' || c == '_' || c == '.')) {
      return false;
    }
  }
  return true;
}

}  // namespace

// ---- shared helpers ------------------------------------------------------------------------

XrResult lookupInstance(XrInstance handle, Instance*& instance) {
  instance = find(runtime().instances, idOf(handle));
  if (!instance) return XR_ERROR_HANDLE_INVALID;
  if (instance->failed) return XR_ERROR_RUNTIME_FAILURE;
  if (instance->lost) return XR_ERROR_INSTANCE_LOST;
  return XR_SUCCESS;
}

Instance* instanceOf(const Session& session) { return find(runtime().instances, session.instance); }

XrResult lookupSession(XrSession handle, Session*& session, Instance*& instance) {
  session = find(runtime().sessions, idOf(handle));
  if (!session) return XR_ERROR_HANDLE_INVALID;
  instance = instanceOf(*session);
  if (!instance) return XR_ERROR_HANDLE_INVALID;
  if (instance->failed) return XR_ERROR_RUNTIME_FAILURE;
  if (instance->lost) return XR_ERROR_INSTANCE_LOST;
  if (session->lost) return XR_ERROR_SESSION_LOST;
  return XR_SUCCESS;
}

XrResult sessionSuccess(const Session& session) { return session.lossPending ? XR_SESSION_LOSS_PENDING : XR_SUCCESS; }

XrResult twoCallString(const std::string& text, uint32_t capacity, uint32_t* countOutput, char* buffer) {
  if (!countOutput) return XR_ERROR_VALIDATION_FAILURE;
  *countOutput = uint32_t(text.size() + 1);
  if (capacity == 0) return XR_SUCCESS;
  if (capacity < text.size() + 1) return XR_ERROR_SIZE_INSUFFICIENT;
  if (!buffer) return XR_ERROR_VALIDATION_FAILURE;
  std::memcpy(buffer, text.c_str(), text.size() + 1);
  return XR_SUCCESS;
}

bool copyName(char* out, size_t capacity, const std::string& text) {
  if (text.size() + 1 > capacity) return false;
  std::memcpy(out, text.c_str(), text.size() + 1);
  return true;
}

const char* sessionStateName(XrSessionState state) {
  switch (state) {
#define VVRT_STATE_CASE(name, value) \
  case name: return #name + 17;  // without "XR_SESSION_STATE_"
    XR_LIST_ENUM_XrSessionState(VVRT_STATE_CASE)
#undef VVRT_STATE_CASE
  }
  return "?";
}

const char* referenceSpaceName(XrReferenceSpaceType type) {
  switch (type) {
    case XR_REFERENCE_SPACE_TYPE_VIEW: return "VIEW";
    case XR_REFERENCE_SPACE_TYPE_LOCAL: return "LOCAL";
    case XR_REFERENCE_SPACE_TYPE_STAGE: return "STAGE";
    default: return "?";
  }
}

// ---- events and time -----------------------------------------------------------------------

void queueEvent(Instance& instance, const void* event, size_t size, uint64_t session) {
  constexpr size_t kCapacity = 128;
  if (instance.events.size() >= kCapacity) {
    ++instance.eventsLost;  // reported by xrPollEvent as XR_TYPE_EVENT_DATA_EVENTS_LOST
    return;
  }
  Event e{};
  std::memcpy(&e.data, event, std::min(size, sizeof(e.data)));
  e.data.next = nullptr;
  e.session = session;
  instance.events.push_back(e);
}

void queueSessionState(Instance& instance, Session& session, XrSessionState state) {
  session.state = state;
  XrEventDataSessionStateChanged event{};
  event.type = XR_TYPE_EVENT_DATA_SESSION_STATE_CHANGED;
  event.session = toHandle<XrSession>(session.id);
  event.state = state;
  event.time = currentTime(instance);
  queueEvent(instance, &event, sizeof(event), session.id);
}

XrDuration framePeriod(const Script& script) { return XrDuration(script.framePeriodMs * 1e6 + 0.5); }
XrTime frameTime(const Script& script, uint64_t frame) { return kTimeBase + XrTime(frame) * framePeriod(script); }
double frameAt(const Script& script, XrTime time) {
  return std::max(0.0, double(time - kTimeBase) / double(framePeriod(script)));
}
XrTime currentTime(const Instance& instance) {
  return frameTime(instance.script, instance.frameCount == 0 ? 0 : instance.frameCount - 1);
}

XrResult checkSystem(const Instance& instance, XrSystemId systemId) {
  if (systemId != kSystemId || !instance.systemHandedOut || instance.headsetLost) return XR_ERROR_SYSTEM_INVALID;
  return XR_SUCCESS;
}

// ---- instance ------------------------------------------------------------------------------

namespace {

struct Extension {
  const char* name;
  uint32_t version;
};

std::vector<Extension> offeredExtensions(const Script& script) {
  std::vector<Extension> list{{XR_KHR_OPENGL_ENABLE_EXTENSION_NAME, XR_KHR_opengl_enable_SPEC_VERSION}};
  if (script.depthLayerExtension) {
    list.push_back({XR_KHR_COMPOSITION_LAYER_DEPTH_EXTENSION_NAME, XR_KHR_composition_layer_depth_SPEC_VERSION});
  }
  return list;
}

}  // namespace

XrResult EnumerateApiLayerProperties(uint32_t capacity, uint32_t* countOutput, XrApiLayerProperties* properties) {
  // The loader answers this itself; a runtime has no layers to offer.
  return guarded("xrEnumerateApiLayerProperties",
                 [&] { return twoCall(capacity, countOutput, properties, 0, [](size_t) { return XR_SUCCESS; }); });
}

XrResult EnumerateInstanceExtensionProperties(const char* layerName, uint32_t capacity, uint32_t* countOutput,
                                              XrExtensionProperties* properties) {
  return guarded("xrEnumerateInstanceExtensionProperties", [&] {
    if (layerName && *layerName) return XR_ERROR_API_LAYER_NOT_PRESENT;
    // A bad script is reported by xrCreateInstance; here it only decides the depth extension.
    Script script;
    std::string ignored;
    if (!loadScriptFromEnvironment(script, ignored)) script = defaultScript();
    const auto list = offeredExtensions(script);
    return twoCall(capacity, countOutput, properties, list.size(), [&](size_t i) {
      if (properties[i].type != XR_TYPE_EXTENSION_PROPERTIES) return XR_ERROR_VALIDATION_FAILURE;
      copyName(properties[i].extensionName, XR_MAX_EXTENSION_NAME_SIZE, list[i].name);
      properties[i].extensionVersion = list[i].version;
      return XR_SUCCESS;
    });
  });
}

XrResult CreateInstance(const XrInstanceCreateInfo* createInfo, XrInstance* instanceOut) {
  return guarded("xrCreateInstance", [&] {
    if (!hasType(createInfo, XR_TYPE_INSTANCE_CREATE_INFO) || !instanceOut) return XR_ERROR_VALIDATION_FAILURE;
    if (createInfo->createFlags != 0) return XR_ERROR_VALIDATION_FAILURE;
    const XrApplicationInfo& app = createInfo->applicationInfo;
    if (app.applicationName[0] == '\0' ||
        std::find(app.applicationName, app.applicationName + XR_MAX_APPLICATION_NAME_SIZE, '\0') ==
            app.applicationName + XR_MAX_APPLICATION_NAME_SIZE) {
      return XR_ERROR_NAME_INVALID;
    }
    if (XR_VERSION_MAJOR(app.apiVersion) != 1 || app.apiVersion > XR_CURRENT_API_VERSION) {
      return XR_ERROR_API_VERSION_UNSUPPORTED;
    }
    auto instance = std::make_unique<Instance>();
    std::string error;
    if (!loadScriptFromEnvironment(instance->script, error)) {
      std::fprintf(stderr, "%s\n", error.c_str());
      return XR_ERROR_RUNTIME_FAILURE;
    }
    const auto offered = offeredExtensions(instance->script);
    if (createInfo->enabledExtensionCount > 0 && !createInfo->enabledExtensionNames) return XR_ERROR_VALIDATION_FAILURE;
    for (uint32_t i = 0; i < createInfo->enabledExtensionCount; ++i) {
      const char* name = createInfo->enabledExtensionNames[i];
      if (!name) return XR_ERROR_VALIDATION_FAILURE;
      auto it = std::find_if(offered.begin(), offered.end(),
                             [&](const Extension& e) { return std::strcmp(e.name, name) == 0; });
      if (it == offered.end()) return XR_ERROR_EXTENSION_NOT_PRESENT;
      if (std::strcmp(name, XR_KHR_OPENGL_ENABLE_EXTENSION_NAME) == 0) instance->glEnabled = true;
      if (std::strcmp(name, XR_KHR_COMPOSITION_LAYER_DEPTH_EXTENSION_NAME) == 0) instance->depthEnabled = true;
    }
    instance->applicationName = app.applicationName;
    instance->scriptEventFired.assign(instance->script.events.size(), false);
    Runtime& rt = runtime();
    instance->id = rt.nextId++;
    *instanceOut = toHandle<XrInstance>(instance->id);
    rt.instances.emplace(instance->id, std::move(instance));
    return XR_SUCCESS;
  });
}

XrResult DestroyInstance(XrInstance handle) {
  return guarded("xrDestroyInstance", [&] {
    Runtime& rt = runtime();
    Instance* instance = find(rt.instances, idOf(handle));
    if (!instance) return XR_ERROR_HANDLE_INVALID;
    // Children go with their parent (spec 2.9, "handle hierarchy").
    if (Session* session = find(rt.sessions, instance->session)) destroySession(*session, false);
    for (uint64_t set : std::vector<uint64_t>(instance->actionSets)) destroyActionSet(set);
    rt.instances.erase(instance->id);
    return XR_SUCCESS;
  });
}

XrResult GetInstanceProperties(XrInstance handle, XrInstanceProperties* properties) {
  return guarded("xrGetInstanceProperties", [&] {
    Instance* instance = nullptr;
    if (XrResult r = lookupInstance(handle, instance); XR_FAILED(r)) return r;
    if (!hasType(properties, XR_TYPE_INSTANCE_PROPERTIES)) return XR_ERROR_VALIDATION_FAILURE;
    properties->runtimeVersion = XR_MAKE_VERSION(0, 1, 0);
    copyName(properties->runtimeName, XR_MAX_RUNTIME_NAME_SIZE, "VVRT test runtime");
    return XR_SUCCESS;
  });
}

XrResult PollEvent(XrInstance handle, XrEventDataBuffer* eventData) {
  return guarded("xrPollEvent", [&] {
    Instance* instance = find(runtime().instances, idOf(handle));
    if (!instance) return XR_ERROR_HANDLE_INVALID;
    if (instance->failed) return XR_ERROR_RUNTIME_FAILURE;
    // A lost instance still delivers what was queued before it was lost.
    if (instance->lost && instance->events.empty()) return XR_ERROR_INSTANCE_LOST;
    if (!hasType(eventData, XR_TYPE_EVENT_DATA_BUFFER)) return XR_ERROR_VALIDATION_FAILURE;
    sessionPolled(*instance);
    if (instance->eventsLost > 0) {
      XrEventDataEventsLost lost{};
      lost.type = XR_TYPE_EVENT_DATA_EVENTS_LOST;
      lost.lostEventCount = uint32_t(instance->eventsLost);
      instance->eventsLost = 0;
      std::memcpy(eventData, &lost, sizeof(lost));
      return XR_SUCCESS;
    }
    if (instance->events.empty()) return XR_EVENT_UNAVAILABLE;
    std::memcpy(eventData, &instance->events.front().data, sizeof(XrEventDataBuffer));
    instance->events.pop_front();
    return XR_SUCCESS;
  });
}

// Spec: unknown values are written as XR_UNKNOWN_SUCCESS_n / XR_UNKNOWN_FAILURE_n /
// XR_UNKNOWN_STRUCTURE_TYPE_n.
XrResult ResultToString(XrInstance handle, XrResult value, char buffer[XR_MAX_RESULT_STRING_SIZE]) {
  return guarded("xrResultToString", [&] {
    Instance* instance = nullptr;
    if (XrResult r = lookupInstance(handle, instance); XR_FAILED(r)) return r;
    if (!buffer) return XR_ERROR_VALIDATION_FAILURE;
    switch (value) {
#define VVRT_RESULT_CASE(name, v)                       \
  case name:                                            \
    copyName(buffer, XR_MAX_RESULT_STRING_SIZE, #name); \
    return XR_SUCCESS;
      XR_LIST_ENUM_XrResult(VVRT_RESULT_CASE)
#undef VVRT_RESULT_CASE
          default : break;
    }
    std::snprintf(buffer, XR_MAX_RESULT_STRING_SIZE, "%s%d",
                  XR_SUCCEEDED(value) ? "XR_UNKNOWN_SUCCESS_" : "XR_UNKNOWN_FAILURE_", int(value));
    return XR_SUCCESS;
  });
}

XrResult StructureTypeToString(XrInstance handle, XrStructureType value, char buffer[XR_MAX_STRUCTURE_NAME_SIZE]) {
  return guarded("xrStructureTypeToString", [&] {
    Instance* instance = nullptr;
    if (XrResult r = lookupInstance(handle, instance); XR_FAILED(r)) return r;
    if (!buffer) return XR_ERROR_VALIDATION_FAILURE;
    switch (value) {
#define VVRT_TYPE_CASE(name, v)                          \
  case name:                                             \
    copyName(buffer, XR_MAX_STRUCTURE_NAME_SIZE, #name); \
    return XR_SUCCESS;
      XR_LIST_ENUM_XrStructureType(VVRT_TYPE_CASE)
#undef VVRT_TYPE_CASE
          default : break;
    }
    std::snprintf(buffer, XR_MAX_STRUCTURE_NAME_SIZE, "XR_UNKNOWN_STRUCTURE_TYPE_%d", int(value));
    return XR_SUCCESS;
  });
}

// ---- system --------------------------------------------------------------------------------

XrResult GetSystem(XrInstance handle, const XrSystemGetInfo* getInfo, XrSystemId* systemId) {
  return guarded("xrGetSystem", [&] {
    Instance* instance = nullptr;
    if (XrResult r = lookupInstance(handle, instance); XR_FAILED(r)) return r;
    if (!hasType(getInfo, XR_TYPE_SYSTEM_GET_INFO) || !systemId) return XR_ERROR_VALIDATION_FAILURE;
    if (getInfo->formFactor == XR_FORM_FACTOR_HANDHELD_DISPLAY) return XR_ERROR_FORM_FACTOR_UNSUPPORTED;
    if (getInfo->formFactor != XR_FORM_FACTOR_HEAD_MOUNTED_DISPLAY) return XR_ERROR_VALIDATION_FAILURE;
    const uint64_t attempt = instance->systemAttempts++;
    if (instance->headsetLost || attempt < instance->script.unavailableAttempts) {
      *systemId = XR_NULL_SYSTEM_ID;
      return XR_ERROR_FORM_FACTOR_UNAVAILABLE;
    }
    instance->systemHandedOut = true;
    *systemId = kSystemId;
    return XR_SUCCESS;
  });
}

XrResult GetSystemProperties(XrInstance handle, XrSystemId systemId, XrSystemProperties* properties) {
  return guarded("xrGetSystemProperties", [&] {
    Instance* instance = nullptr;
    if (XrResult r = lookupInstance(handle, instance); XR_FAILED(r)) return r;
    if (XrResult r = checkSystem(*instance, systemId); XR_FAILED(r)) return r;
    if (!hasType(properties, XR_TYPE_SYSTEM_PROPERTIES)) return XR_ERROR_VALIDATION_FAILURE;
    properties->systemId = systemId;
    properties->vendorId = 0x5656;  // "VV"
    copyName(properties->systemName, XR_MAX_SYSTEM_NAME_SIZE, "VVRT scripted headset");
    properties->graphicsProperties.maxSwapchainImageWidth = instance->script.maxViewWidth;
    properties->graphicsProperties.maxSwapchainImageHeight = instance->script.maxViewHeight;
    properties->graphicsProperties.maxLayerCount = XR_MIN_COMPOSITION_LAYERS_SUPPORTED;
    properties->trackingProperties.orientationTracking = XR_TRUE;
    properties->trackingProperties.positionTracking = XR_TRUE;
    return XR_SUCCESS;
  });
}

XrResult GetOpenGLGraphicsRequirementsKHR(XrInstance handle, XrSystemId systemId,
                                          XrGraphicsRequirementsOpenGLKHR* requirements) {
  return guarded("xrGetOpenGLGraphicsRequirementsKHR", [&] {
    Instance* instance = nullptr;
    if (XrResult r = lookupInstance(handle, instance); XR_FAILED(r)) return r;
    if (!instance->glEnabled) return XR_ERROR_FUNCTION_UNSUPPORTED;
    if (XrResult r = checkSystem(*instance, systemId); XR_FAILED(r)) return r;
    if (!hasType(requirements, XR_TYPE_GRAPHICS_REQUIREMENTS_OPENGL_KHR)) return XR_ERROR_VALIDATION_FAILURE;
    // 3.3: framebuffer objects, texture arrays and sized formats, all the runtime uses.
    requirements->minApiVersionSupported = XR_MAKE_VERSION(3, 3, 0);
    requirements->maxApiVersionSupported = XR_MAKE_VERSION(4, 6, 0);
    instance->graphicsRequirementsQueried = true;
    return XR_SUCCESS;
  });
}

// ---- view configurations -------------------------------------------------------------------

namespace {
XrResult checkViewConfiguration(XrViewConfigurationType type) {
  if (type == XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO) return XR_SUCCESS;
  return XR_ERROR_VIEW_CONFIGURATION_TYPE_UNSUPPORTED;
}
}  // namespace

XrResult EnumerateViewConfigurations(XrInstance handle, XrSystemId systemId, uint32_t capacity, uint32_t* countOutput,
                                     XrViewConfigurationType* types) {
  return guarded("xrEnumerateViewConfigurations", [&] {
    Instance* instance = nullptr;
    if (XrResult r = lookupInstance(handle, instance); XR_FAILED(r)) return r;
    if (XrResult r = checkSystem(*instance, systemId); XR_FAILED(r)) return r;
    return twoCall(capacity, countOutput, types, 1, [&](size_t i) {
      types[i] = XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO;
      return XR_SUCCESS;
    });
  });
}

XrResult GetViewConfigurationProperties(XrInstance handle, XrSystemId systemId, XrViewConfigurationType type,
                                        XrViewConfigurationProperties* properties) {
  return guarded("xrGetViewConfigurationProperties", [&] {
    Instance* instance = nullptr;
    if (XrResult r = lookupInstance(handle, instance); XR_FAILED(r)) return r;
    if (XrResult r = checkSystem(*instance, systemId); XR_FAILED(r)) return r;
    if (!hasType(properties, XR_TYPE_VIEW_CONFIGURATION_PROPERTIES)) return XR_ERROR_VALIDATION_FAILURE;
    if (XrResult r = checkViewConfiguration(type); XR_FAILED(r)) return r;
    properties->viewConfigurationType = type;
    properties->fovMutable = XR_TRUE;
    return XR_SUCCESS;
  });
}

XrResult EnumerateViewConfigurationViews(XrInstance handle, XrSystemId systemId, XrViewConfigurationType type,
                                         uint32_t capacity, uint32_t* countOutput, XrViewConfigurationView* views) {
  return guarded("xrEnumerateViewConfigurationViews", [&] {
    Instance* instance = nullptr;
    if (XrResult r = lookupInstance(handle, instance); XR_FAILED(r)) return r;
    if (XrResult r = checkSystem(*instance, systemId); XR_FAILED(r)) return r;
    if (XrResult r = checkViewConfiguration(type); XR_FAILED(r)) return r;
    const Script& s = instance->script;
    return twoCall(capacity, countOutput, views, 2, [&](size_t i) {
      if (views[i].type != XR_TYPE_VIEW_CONFIGURATION_VIEW) return XR_ERROR_VALIDATION_FAILURE;
      views[i].recommendedImageRectWidth = s.viewWidth;
      views[i].recommendedImageRectHeight = s.viewHeight;
      views[i].maxImageRectWidth = s.maxViewWidth;
      views[i].maxImageRectHeight = s.maxViewHeight;
      views[i].recommendedSwapchainSampleCount = 1;
      views[i].maxSwapchainSampleCount = 1;
      return XR_SUCCESS;
    });
  });
}

XrResult EnumerateEnvironmentBlendModes(XrInstance handle, XrSystemId systemId, XrViewConfigurationType type,
                                        uint32_t capacity, uint32_t* countOutput, XrEnvironmentBlendMode* modes) {
  return guarded("xrEnumerateEnvironmentBlendModes", [&] {
    Instance* instance = nullptr;
    if (XrResult r = lookupInstance(handle, instance); XR_FAILED(r)) return r;
    if (XrResult r = checkSystem(*instance, systemId); XR_FAILED(r)) return r;
    if (XrResult r = checkViewConfiguration(type); XR_FAILED(r)) return r;
    return twoCall(capacity, countOutput, modes, 1, [&](size_t i) {
      modes[i] = XR_ENVIRONMENT_BLEND_MODE_OPAQUE;
      return XR_SUCCESS;
    });
  });
}

// ---- paths ---------------------------------------------------------------------------------

XrResult StringToPath(XrInstance handle, const char* pathString, XrPath* path) {
  return guarded("xrStringToPath", [&] {
    Instance* instance = nullptr;
    if (XrResult r = lookupInstance(handle, instance); XR_FAILED(r)) return r;
    if (!pathString || !path) return XR_ERROR_VALIDATION_FAILURE;
    if (!wellFormedPath(pathString)) return XR_ERROR_PATH_FORMAT_INVALID;
    if (instance->pathStrings.size() >= 1'000'000) return XR_ERROR_PATH_COUNT_EXCEEDED;
    *path = instance->internPath(pathString);
    return XR_SUCCESS;
  });
}

XrResult PathToString(XrInstance handle, XrPath path, uint32_t capacity, uint32_t* countOutput, char* buffer) {
  return guarded("xrPathToString", [&] {
    Instance* instance = nullptr;
    if (XrResult r = lookupInstance(handle, instance); XR_FAILED(r)) return r;
    const std::string* text = instance->pathString(path);
    if (!text) return XR_ERROR_PATH_INVALID;
    return twoCallString(*text, capacity, countOutput, buffer);
  });
}

// ---- xrGetInstanceProcAddr -----------------------------------------------------------------

namespace {

struct Entry {
  const char* name;
  PFN_xrVoidFunction function;
  const char* extension;  // nullptr: core
};

// static_cast to the spec's PFN type first: a signature that differs from the header fails to
// compile instead of crashing a client.
#define VVRT_CORE(name) \
  { "xr" #name, reinterpret_cast<PFN_xrVoidFunction>(static_cast<PFN_xr##name>(&name)), nullptr }
#define VVRT_EXT(name, ext) \
  { "xr" #name, reinterpret_cast<PFN_xrVoidFunction>(static_cast<PFN_xr##name>(&name)), ext }

// Every command of OpenXR 1.0 (openxr.h, XR_VERSION_1_0: 55 of them, xrGetInstanceProcAddr
// included), then the extension commands.
const Entry kEntries[] = {
    VVRT_CORE(GetInstanceProcAddr),
    VVRT_CORE(EnumerateApiLayerProperties),
    VVRT_CORE(EnumerateInstanceExtensionProperties),
    VVRT_CORE(CreateInstance),
    VVRT_CORE(DestroyInstance),
    VVRT_CORE(GetInstanceProperties),
    VVRT_CORE(PollEvent),
    VVRT_CORE(ResultToString),
    VVRT_CORE(StructureTypeToString),
    VVRT_CORE(GetSystem),
    VVRT_CORE(GetSystemProperties),
    VVRT_CORE(EnumerateEnvironmentBlendModes),
    VVRT_CORE(CreateSession),
    VVRT_CORE(DestroySession),
    VVRT_CORE(EnumerateReferenceSpaces),
    VVRT_CORE(CreateReferenceSpace),
    VVRT_CORE(GetReferenceSpaceBoundsRect),
    VVRT_CORE(CreateActionSpace),
    VVRT_CORE(LocateSpace),
    VVRT_CORE(DestroySpace),
    VVRT_CORE(EnumerateViewConfigurations),
    VVRT_CORE(GetViewConfigurationProperties),
    VVRT_CORE(EnumerateViewConfigurationViews),
    VVRT_CORE(EnumerateSwapchainFormats),
    VVRT_CORE(CreateSwapchain),
    VVRT_CORE(DestroySwapchain),
    VVRT_CORE(EnumerateSwapchainImages),
    VVRT_CORE(AcquireSwapchainImage),
    VVRT_CORE(WaitSwapchainImage),
    VVRT_CORE(ReleaseSwapchainImage),
    VVRT_CORE(BeginSession),
    VVRT_CORE(EndSession),
    VVRT_CORE(RequestExitSession),
    VVRT_CORE(WaitFrame),
    VVRT_CORE(BeginFrame),
    VVRT_CORE(EndFrame),
    VVRT_CORE(LocateViews),
    VVRT_CORE(StringToPath),
    VVRT_CORE(PathToString),
    VVRT_CORE(CreateActionSet),
    VVRT_CORE(DestroyActionSet),
    VVRT_CORE(CreateAction),
    VVRT_CORE(DestroyAction),
    VVRT_CORE(SuggestInteractionProfileBindings),
    VVRT_CORE(AttachSessionActionSets),
    VVRT_CORE(GetCurrentInteractionProfile),
    VVRT_CORE(GetActionStateBoolean),
    VVRT_CORE(GetActionStateFloat),
    VVRT_CORE(GetActionStateVector2f),
    VVRT_CORE(GetActionStatePose),
    VVRT_CORE(SyncActions),
    VVRT_CORE(EnumerateBoundSourcesForAction),
    VVRT_CORE(GetInputSourceLocalizedName),
    VVRT_CORE(ApplyHapticFeedback),
    VVRT_CORE(StopHapticFeedback),
    VVRT_EXT(GetOpenGLGraphicsRequirementsKHR, XR_KHR_OPENGL_ENABLE_EXTENSION_NAME),
};
static_assert(sizeof(kEntries) / sizeof(kEntries[0]) == 55 + 1, "every OpenXR 1.0 command has an entry");

#undef VVRT_CORE
#undef VVRT_EXT

}  // namespace

XrResult GetInstanceProcAddr(XrInstance handle, const char* name, PFN_xrVoidFunction* function) {
  return guarded("xrGetInstanceProcAddr", [&] {
    if (!name || !function) return XR_ERROR_VALIDATION_FAILURE;
    *function = nullptr;
    const Entry* entry = nullptr;
    for (const Entry& e : kEntries) {
      if (std::strcmp(e.name, name) == 0) entry = &e;
    }
    if (handle == XR_NULL_HANDLE) {
      // Spec: without an instance only these three may be asked for.
      const bool allowed = std::strcmp(name, "xrEnumerateInstanceExtensionProperties") == 0 ||
                           std::strcmp(name, "xrEnumerateApiLayerProperties") == 0 ||
                           std::strcmp(name, "xrCreateInstance") == 0;
      if (!allowed) return entry ? XR_ERROR_HANDLE_INVALID : XR_ERROR_FUNCTION_UNSUPPORTED;
      *function = entry->function;
      return XR_SUCCESS;
    }
    Instance* instance = find(runtime().instances, idOf(handle));
    if (!instance) return XR_ERROR_HANDLE_INVALID;
    if (!entry) return XR_ERROR_FUNCTION_UNSUPPORTED;
    if (entry->extension) {
      const bool enabled =
          (std::strcmp(entry->extension, XR_KHR_OPENGL_ENABLE_EXTENSION_NAME) == 0 && instance->glEnabled);
      if (!enabled) return XR_ERROR_FUNCTION_UNSUPPORTED;
    }
    *function = entry->function;
    return XR_SUCCESS;
  });
}

}  // namespace vvrt::xrrt

// ---- loader negotiation --------------------------------------------------------------------
// The loader–runtime interface (OpenXR loader design document, "Runtime Interface Negotiation").
// Debian's libopenxr-dev 1.0.20 does not install loader_interfaces.h, so its structures are
// declared here exactly as that header does.

extern "C" {

typedef enum XrLoaderInterfaceStructs {
  XR_LOADER_INTERFACE_STRUCT_UNINTIALIZED = 0,
  XR_LOADER_INTERFACE_STRUCT_LOADER_INFO,
  XR_LOADER_INTERFACE_STRUCT_API_LAYER_REQUEST,
  XR_LOADER_INTERFACE_STRUCT_RUNTIME_REQUEST,
  XR_LOADER_INTERFACE_STRUCT_API_LAYER_CREATE_INFO,
  XR_LOADER_INTERFACE_STRUCT_API_LAYER_NEXT_INFO,
} XrLoaderInterfaceStructs;

#define XR_LOADER_INFO_STRUCT_VERSION 1
typedef struct XrNegotiateLoaderInfo {
  XrLoaderInterfaceStructs structType;
  uint32_t structVersion;
  size_t structSize;
  uint32_t minInterfaceVersion;
  uint32_t maxInterfaceVersion;
  XrVersion minApiVersion;
  XrVersion maxApiVersion;
} XrNegotiateLoaderInfo;

#define XR_CURRENT_LOADER_RUNTIME_VERSION 1
#define XR_RUNTIME_INFO_STRUCT_VERSION 1
typedef struct XrNegotiateRuntimeRequest {
  XrLoaderInterfaceStructs structType;
  uint32_t structVersion;
  size_t structSize;
  uint32_t runtimeInterfaceVersion;
  XrVersion runtimeApiVersion;
  PFN_xrGetInstanceProcAddr getInstanceProcAddr;
} XrNegotiateRuntimeRequest;

__attribute__((visibility("default"))) XrResult XRAPI_CALL
xrNegotiateLoaderRuntimeInterface(const XrNegotiateLoaderInfo* loaderInfo, XrNegotiateRuntimeRequest* runtimeRequest) {
  if (!loaderInfo || !runtimeRequest || loaderInfo->structType != XR_LOADER_INTERFACE_STRUCT_LOADER_INFO ||
      loaderInfo->structVersion != XR_LOADER_INFO_STRUCT_VERSION ||
      loaderInfo->structSize != sizeof(XrNegotiateLoaderInfo) ||
      runtimeRequest->structType != XR_LOADER_INTERFACE_STRUCT_RUNTIME_REQUEST ||
      runtimeRequest->structVersion != XR_RUNTIME_INFO_STRUCT_VERSION ||
      runtimeRequest->structSize != sizeof(XrNegotiateRuntimeRequest)) {
    return XR_ERROR_INITIALIZATION_FAILED;
  }
  if (loaderInfo->minInterfaceVersion > XR_CURRENT_LOADER_RUNTIME_VERSION ||
      loaderInfo->maxInterfaceVersion < XR_CURRENT_LOADER_RUNTIME_VERSION ||
      XR_VERSION_MAJOR(loaderInfo->minApiVersion) > 1 || XR_VERSION_MAJOR(loaderInfo->maxApiVersion) < 1) {
    return XR_ERROR_INITIALIZATION_FAILED;
  }
  runtimeRequest->runtimeInterfaceVersion = XR_CURRENT_LOADER_RUNTIME_VERSION;
  runtimeRequest->runtimeApiVersion = XR_CURRENT_API_VERSION;
  runtimeRequest->getInstanceProcAddr = &vvrt::xrrt::GetInstanceProcAddr;
  return XR_SUCCESS;
}

}  // extern "C"
