// ctest-labels: xr
// The VVRT OpenXR test runtime (tests/xr_runtime) driven directly through Debian's real loader:
// the loader is opened with dlopen and every function comes from xrGetInstanceProcAddr, exactly
// as an application sees them (no link-time dependency on libopenxr_loader). GL comes from a
// hidden GLFW window on a private Xvfb, whose GLX context is the session's graphics binding.
#include <gtest/gtest.h>

#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "vvrt/raycast/image.h"
#include "vvrt/tests/engine/xvfb_server.h"
#include "vvrt/tests/support/lsan_mesa.h"
#include "vvrt/tests/support/xr_struct.h"

// X11 after gtest and the standard headers: its macros (None, Bool, Status) break them.
#include <GL/glx.h>
#include <X11/Xlib.h>
#define XR_USE_PLATFORM_XLIB
#define XR_USE_GRAPHICS_API_OPENGL
#include <openxr/openxr.h>
#include <openxr/openxr_platform.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
// glfw3native.h would pull in Xrandr's headers (not installed); these are its declarations.
extern "C" {
Display* glfwGetX11Display(void);
GLXContext glfwGetGLXContext(GLFWwindow* window);
GLXWindow glfwGetGLXWindow(GLFWwindow* window);
}

#undef None
#undef Bool
#undef Status

#ifndef VVRT_XR_TEST_RUNTIME_JSON
#error "VVRT_XR_TEST_RUNTIME_JSON comes from tests/xr_runtime/CMakeLists.txt"
#endif

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using vvrt::test::xrStruct;

// ---- the loader ----------------------------------------------------------------------------

PFN_xrGetInstanceProcAddr loaderGipa() {
  static PFN_xrGetInstanceProcAddr gipa = [] {
    void* lib = dlopen("libopenxr_loader.so.1", RTLD_NOW | RTLD_LOCAL);
    return lib ? reinterpret_cast<PFN_xrGetInstanceProcAddr>(dlsym(lib, "xrGetInstanceProcAddr")) : nullptr;
  }();
  return gipa;
}

template <class F>
F proc(XrInstance instance, const char* name) {
  PFN_xrVoidFunction f = nullptr;
  if (!loaderGipa() || XR_FAILED(loaderGipa()(instance, name, &f))) return nullptr;
  return reinterpret_cast<F>(f);
}
#define XR_PROC(instance, name) proc<PFN_##name>(instance, #name)

// The functions a test calls, fetched once per instance.
struct Xr {
  XrInstance instance = XR_NULL_HANDLE;
#define VVRT_FN(name) PFN_##name name = nullptr;
#define VVRT_FNS(X)                                                                                                  \
  X(xrDestroyInstance)                                                                                               \
  X(xrGetSystem) X(xrGetSystemProperties) X(xrEnumerateViewConfigurationViews) X(xrEnumerateEnvironmentBlendModes)   \
      X(xrGetOpenGLGraphicsRequirementsKHR) X(xrCreateSession) X(xrDestroySession) X(xrBeginSession) X(xrEndSession) \
          X(xrRequestExitSession) X(xrPollEvent) X(xrWaitFrame) X(xrBeginFrame) X(xrEndFrame) X(xrLocateViews)       \
              X(xrCreateReferenceSpace) X(xrLocateSpace) X(xrDestroySpace) X(xrEnumerateReferenceSpaces)             \
                  X(xrEnumerateSwapchainFormats) X(xrCreateSwapchain) X(xrDestroySwapchain)                          \
                      X(xrEnumerateSwapchainImages) X(xrAcquireSwapchainImage) X(xrWaitSwapchainImage)               \
                          X(xrReleaseSwapchainImage) X(xrStringToPath) X(xrPathToString) X(xrCreateActionSet)        \
                              X(xrCreateAction) X(xrSuggestInteractionProfileBindings) X(xrAttachSessionActionSets)  \
                                  X(xrSyncActions) X(xrGetActionStateBoolean) X(xrGetActionStateFloat)               \
                                      X(xrGetActionStateVector2f) X(xrGetActionStatePose) X(xrCreateActionSpace)     \
                                          X(xrGetCurrentInteractionProfile) X(xrApplyHapticFeedback)                 \
                                              X(xrResultToString) X(xrStructureTypeToString)                         \
                                                  X(xrGetInstanceProperties)
  VVRT_FNS(VVRT_FN)
#undef VVRT_FN

  void load() {
#define VVRT_LOAD(name) name = XR_PROC(instance, name);
    VVRT_FNS(VVRT_LOAD)
#undef VVRT_LOAD
  }
  ~Xr() {
    if (instance && xrDestroyInstance) xrDestroyInstance(instance);
  }
};

// ---- scripts and GL ------------------------------------------------------------------------

fs::path testDir() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("vvrt-xr-runtime-" + std::to_string(getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

// Points VVRT_XR_SCRIPT at a file holding `text` (empty: no script).
void useScript(const std::string& text) {
  if (text.empty()) {
    unsetenv("VVRT_XR_SCRIPT");
    return;
  }
  static int counter = 0;
  fs::create_directories(testDir());  // a suite's tear-down removes it
  const fs::path path = testDir() / ("script" + std::to_string(counter++) + ".json");
  std::ofstream(path) << text;
  setenv("VVRT_XR_SCRIPT", path.c_str(), 1);
}

class XrRuntimeTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    setenv("XR_RUNTIME_JSON", VVRT_XR_TEST_RUNTIME_JSON, 1);
    unsetenv("XR_ENABLE_API_LAYERS");
    xvfb_ = new vvrt::test::XvfbServer;
    if (!xvfb_->start(setupError_)) return;
    setenv("DISPLAY", xvfb_->display().c_str(), 1);
    if (!glfwInit()) {
      setupError_ = "glfwInit failed";
      return;
    }
    glfwWindowHint(GLFW_VISIBLE, GLFW_FALSE);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    window_ = glfwCreateWindow(64, 64, "xr runtime test", nullptr, nullptr);
    if (!window_) setupError_ = "glfwCreateWindow failed";
  }
  static void TearDownTestSuite() {
    if (window_) glfwDestroyWindow(window_);
    glfwTerminate();
    delete xvfb_;
    std::error_code ignored;
    fs::remove_all(testDir(), ignored);
  }
  void SetUp() override {
    ASSERT_NE(loaderGipa(), nullptr) << "libopenxr_loader.so.1 not loadable: " << dlerror();
    ASSERT_TRUE(fs::exists(VVRT_XR_TEST_RUNTIME_JSON)) << VVRT_XR_TEST_RUNTIME_JSON;
    unsetenv("VVRT_XR_DUMP_DIR");
    useScript("");
  }

  XrResult createInstance(Xr& xr, std::vector<const char*> extensions = {XR_KHR_OPENGL_ENABLE_EXTENSION_NAME}) {
    auto info = xrStruct<XrInstanceCreateInfo>(XR_TYPE_INSTANCE_CREATE_INFO);
    std::strcpy(info.applicationInfo.applicationName, "vvrt-runtime-test");
    info.applicationInfo.apiVersion = XR_MAKE_VERSION(1, 0, 0);
    info.enabledExtensionCount = uint32_t(extensions.size());
    info.enabledExtensionNames = extensions.data();
    const XrResult r = XR_PROC(XR_NULL_HANDLE, xrCreateInstance)(&info, &xr.instance);
    if (XR_SUCCEEDED(r)) xr.load();
    return r;
  }

  XrSystemId getSystem(Xr& xr) {
    auto info = xrStruct<XrSystemGetInfo>(XR_TYPE_SYSTEM_GET_INFO);
    info.formFactor = XR_FORM_FACTOR_HEAD_MOUNTED_DISPLAY;
    XrSystemId system = XR_NULL_SYSTEM_ID;
    EXPECT_EQ(xr.xrGetSystem(xr.instance, &info, &system), XR_SUCCESS);
    return system;
  }

  // Instance, system and a GL session on the test window's context.
  XrSession createSession(Xr& xr, XrSystemId& system,
                          std::vector<const char*> extensions = {XR_KHR_OPENGL_ENABLE_EXTENSION_NAME}) {
    if (!setupError_.empty()) {
      ADD_FAILURE() << setupError_;
      return XR_NULL_HANDLE;
    }
    if (!xr.instance && XR_FAILED(createInstance(xr, extensions))) {
      ADD_FAILURE() << "xrCreateInstance failed";
      return XR_NULL_HANDLE;
    }
    system = getSystem(xr);
    auto requirements = xrStruct<XrGraphicsRequirementsOpenGLKHR>(XR_TYPE_GRAPHICS_REQUIREMENTS_OPENGL_KHR);
    EXPECT_EQ(xr.xrGetOpenGLGraphicsRequirementsKHR(xr.instance, system, &requirements), XR_SUCCESS);
    glfwMakeContextCurrent(window_);
    auto binding = xrStruct<XrGraphicsBindingOpenGLXlibKHR>(XR_TYPE_GRAPHICS_BINDING_OPENGL_XLIB_KHR);
    binding.xDisplay = glfwGetX11Display();
    binding.glxDrawable = glfwGetGLXWindow(window_);
    binding.glxContext = glfwGetGLXContext(window_);
    auto info = xrStruct<XrSessionCreateInfo>(XR_TYPE_SESSION_CREATE_INFO);
    info.next = &binding;
    info.systemId = system;
    XrSession session = XR_NULL_HANDLE;
    EXPECT_EQ(xr.xrCreateSession(xr.instance, &info, &session), XR_SUCCESS);
    return session;
  }

  // Drains the event queue: the session states seen, in order (other events counted by type).
  std::vector<XrSessionState> pollStates(Xr& xr, std::map<XrStructureType, int>* others = nullptr) {
    std::vector<XrSessionState> states;
    auto event = xrStruct<XrEventDataBuffer>(XR_TYPE_EVENT_DATA_BUFFER);
    while (xr.xrPollEvent(xr.instance, &event) == XR_SUCCESS) {
      if (event.type == XR_TYPE_EVENT_DATA_SESSION_STATE_CHANGED) {
        states.push_back(reinterpret_cast<XrEventDataSessionStateChanged&>(event).state);
      } else if (others) {
        ++(*others)[event.type];
      }
      event = xrStruct<XrEventDataBuffer>(XR_TYPE_EVENT_DATA_BUFFER);
    }
    return states;
  }

  void beginSession(Xr& xr, XrSession session) {
    auto begin = xrStruct<XrSessionBeginInfo>(XR_TYPE_SESSION_BEGIN_INFO);
    begin.primaryViewConfigurationType = XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO;
    ASSERT_EQ(xr.xrBeginSession(session, &begin), XR_SUCCESS);
  }

  // One frame without layers; returns xrWaitFrame's result and its frame state.
  XrResult emptyFrame(Xr& xr, XrSession session, XrFrameState* stateOut = nullptr) {
    auto state = xrStruct<XrFrameState>(XR_TYPE_FRAME_STATE);
    const XrResult r = xr.xrWaitFrame(session, nullptr, &state);
    if (XR_FAILED(r)) return r;
    EXPECT_TRUE(XR_SUCCEEDED(xr.xrBeginFrame(session, nullptr)));
    auto end = xrStruct<XrFrameEndInfo>(XR_TYPE_FRAME_END_INFO);
    end.displayTime = state.predictedDisplayTime;
    end.environmentBlendMode = XR_ENVIRONMENT_BLEND_MODE_OPAQUE;
    EXPECT_TRUE(XR_SUCCEEDED(xr.xrEndFrame(session, &end)));
    if (stateOut) *stateOut = state;
    return r;
  }

  XrPath path(Xr& xr, const char* text) {
    XrPath p = XR_NULL_PATH;
    EXPECT_EQ(xr.xrStringToPath(xr.instance, text, &p), XR_SUCCESS) << text;
    return p;
  }

  XrSpace referenceSpace(Xr& xr, XrSession session, XrReferenceSpaceType type) {
    auto info = xrStruct<XrReferenceSpaceCreateInfo>(XR_TYPE_REFERENCE_SPACE_CREATE_INFO);
    info.referenceSpaceType = type;
    info.poseInReferenceSpace.orientation.w = 1;
    XrSpace space = XR_NULL_HANDLE;
    EXPECT_EQ(xr.xrCreateReferenceSpace(session, &info, &space), XR_SUCCESS);
    return space;
  }

  static vvrt::test::XvfbServer* xvfb_;
  static GLFWwindow* window_;
  static std::string setupError_;
};
vvrt::test::XvfbServer* XrRuntimeTest::xvfb_ = nullptr;
GLFWwindow* XrRuntimeTest::window_ = nullptr;
std::string XrRuntimeTest::setupError_;

}  // namespace

// ---- instance and system -------------------------------------------------------------------

TEST_F(XrRuntimeTest, ExtensionsFollowTheScriptAndTheTwoCallIdiom) {
  auto enumerate = XR_PROC(XR_NULL_HANDLE, xrEnumerateInstanceExtensionProperties);
  ASSERT_NE(enumerate, nullptr);
  // The loader adds the extensions it implements itself (XR_EXT_debug_utils) to the runtime's.
  auto names = [&] {
    uint32_t count = 0;
    EXPECT_EQ(enumerate(nullptr, 0, &count, nullptr), XR_SUCCESS);
    std::vector<XrExtensionProperties> props(count, xrStruct<XrExtensionProperties>(XR_TYPE_EXTENSION_PROPERTIES));
    EXPECT_EQ(enumerate(nullptr, 1, &count, props.data()), XR_ERROR_SIZE_INSUFFICIENT);
    EXPECT_EQ(enumerate(nullptr, count, &count, props.data()), XR_SUCCESS);
    std::vector<std::string> out;
    for (const auto& p : props) out.push_back(p.extensionName);
    return out;
  };
  auto has = [](const std::vector<std::string>& list, const char* name) {
    return std::find(list.begin(), list.end(), name) != list.end();
  };
  std::vector<std::string> list = names();
  EXPECT_TRUE(has(list, XR_KHR_OPENGL_ENABLE_EXTENSION_NAME));
  EXPECT_TRUE(has(list, XR_KHR_COMPOSITION_LAYER_DEPTH_EXTENSION_NAME));

  useScript(R"({"depth_layer_extension": false})");
  list = names();
  EXPECT_TRUE(has(list, XR_KHR_OPENGL_ENABLE_EXTENSION_NAME));
  EXPECT_FALSE(has(list, XR_KHR_COMPOSITION_LAYER_DEPTH_EXTENSION_NAME));
  Xr xr;
  EXPECT_EQ(createInstance(xr, {XR_KHR_OPENGL_ENABLE_EXTENSION_NAME, XR_KHR_COMPOSITION_LAYER_DEPTH_EXTENSION_NAME}),
            XR_ERROR_EXTENSION_NOT_PRESENT);
}

TEST_F(XrRuntimeTest, EveryCoreFunctionIsInTheRuntimesOwnTable) {
  // Straight to the runtime (the loader's trampolines would hide a gap): negotiate as the loader does.
  std::ifstream manifestFile(VVRT_XR_TEST_RUNTIME_JSON);
  const json manifest = json::parse(manifestFile);
  EXPECT_EQ(manifest["file_format_version"], "1.0.0");
  const std::string library = manifest["runtime"]["library_path"];
  ASSERT_TRUE(fs::path(library).is_absolute()) << library;
  void* runtime = dlopen(library.c_str(), RTLD_NOW | RTLD_LOCAL);
  ASSERT_NE(runtime, nullptr) << dlerror();
  struct LoaderInfo {
    int structType;
    uint32_t structVersion;
    size_t structSize;
    uint32_t minInterfaceVersion, maxInterfaceVersion;
    XrVersion minApiVersion, maxApiVersion;
  } loaderInfo{1, 1, sizeof(LoaderInfo), 1, 1, XR_MAKE_VERSION(1, 0, 0), XR_MAKE_VERSION(1, 0x3ff, 0xfff)};
  struct RuntimeRequest {
    int structType;
    uint32_t structVersion;
    size_t structSize;
    uint32_t runtimeInterfaceVersion;
    XrVersion runtimeApiVersion;
    PFN_xrGetInstanceProcAddr getInstanceProcAddr;
  } request{3, 1, sizeof(RuntimeRequest), 0, 0, nullptr};
  using Negotiate = XrResult (*)(const LoaderInfo*, RuntimeRequest*);
  auto negotiate = reinterpret_cast<Negotiate>(dlsym(runtime, "xrNegotiateLoaderRuntimeInterface"));
  ASSERT_NE(negotiate, nullptr);
  ASSERT_EQ(negotiate(&loaderInfo, &request), XR_SUCCESS);
  ASSERT_NE(request.getInstanceProcAddr, nullptr);
  EXPECT_EQ(dlsym(runtime, "xrCreateInstance"), nullptr) << "only the negotiation function is exported";
  PFN_xrGetInstanceProcAddr gipa = request.getInstanceProcAddr;

  PFN_xrVoidFunction f = nullptr;
  ASSERT_EQ(gipa(XR_NULL_HANDLE, "xrCreateInstance", &f), XR_SUCCESS);
  EXPECT_EQ(gipa(XR_NULL_HANDLE, "xrGetSystem", &f), XR_ERROR_HANDLE_INVALID);
  auto info = xrStruct<XrInstanceCreateInfo>(XR_TYPE_INSTANCE_CREATE_INFO);
  std::strcpy(info.applicationInfo.applicationName, "direct");
  info.applicationInfo.apiVersion = XR_MAKE_VERSION(1, 0, 0);
  XrInstance instance = XR_NULL_HANDLE;
  ASSERT_EQ(gipa(XR_NULL_HANDLE, "xrCreateInstance", &f), XR_SUCCESS);
  ASSERT_EQ(reinterpret_cast<PFN_xrCreateInstance>(f)(&info, &instance), XR_SUCCESS);
  // Every command of the XR_VERSION_1_0 block of openxr.h.
  const char* core[] = {"xrAcquireSwapchainImage",
                        "xrApplyHapticFeedback",
                        "xrAttachSessionActionSets",
                        "xrBeginFrame",
                        "xrBeginSession",
                        "xrCreateAction",
                        "xrCreateActionSet",
                        "xrCreateActionSpace",
                        "xrCreateInstance",
                        "xrCreateReferenceSpace",
                        "xrCreateSession",
                        "xrCreateSwapchain",
                        "xrDestroyAction",
                        "xrDestroyActionSet",
                        "xrDestroyInstance",
                        "xrDestroySession",
                        "xrDestroySpace",
                        "xrDestroySwapchain",
                        "xrEndFrame",
                        "xrEndSession",
                        "xrEnumerateApiLayerProperties",
                        "xrEnumerateBoundSourcesForAction",
                        "xrEnumerateEnvironmentBlendModes",
                        "xrEnumerateInstanceExtensionProperties",
                        "xrEnumerateReferenceSpaces",
                        "xrEnumerateSwapchainFormats",
                        "xrEnumerateSwapchainImages",
                        "xrEnumerateViewConfigurationViews",
                        "xrEnumerateViewConfigurations",
                        "xrGetActionStateBoolean",
                        "xrGetActionStateFloat",
                        "xrGetActionStatePose",
                        "xrGetActionStateVector2f",
                        "xrGetCurrentInteractionProfile",
                        "xrGetInputSourceLocalizedName",
                        "xrGetInstanceProcAddr",
                        "xrGetInstanceProperties",
                        "xrGetReferenceSpaceBoundsRect",
                        "xrGetSystem",
                        "xrGetSystemProperties",
                        "xrGetViewConfigurationProperties",
                        "xrLocateSpace",
                        "xrLocateViews",
                        "xrPathToString",
                        "xrPollEvent",
                        "xrReleaseSwapchainImage",
                        "xrRequestExitSession",
                        "xrResultToString",
                        "xrStopHapticFeedback",
                        "xrStringToPath",
                        "xrStructureTypeToString",
                        "xrSuggestInteractionProfileBindings",
                        "xrSyncActions",
                        "xrWaitFrame",
                        "xrWaitSwapchainImage"};
  EXPECT_EQ(sizeof(core) / sizeof(core[0]), 55u);
  for (const char* name : core) {
    f = nullptr;
    EXPECT_EQ(gipa(instance, name, &f), XR_SUCCESS) << name;
    EXPECT_NE(f, nullptr) << name;
  }
  EXPECT_EQ(gipa(instance, "xrNoSuchFunction", &f), XR_ERROR_FUNCTION_UNSUPPORTED);
  // An extension function only when its extension is enabled.
  EXPECT_EQ(gipa(instance, "xrGetOpenGLGraphicsRequirementsKHR", &f), XR_ERROR_FUNCTION_UNSUPPORTED);
  ASSERT_EQ(gipa(instance, "xrDestroyInstance", &f), XR_SUCCESS);
  EXPECT_EQ(reinterpret_cast<PFN_xrDestroyInstance>(f)(instance), XR_SUCCESS);
  EXPECT_EQ(reinterpret_cast<PFN_xrDestroyInstance>(f)(instance), XR_ERROR_HANDLE_INVALID);
  // The runtime stays loaded (its global state would be shared with the loader's copy anyway).
}

TEST_F(XrRuntimeTest, SystemPropertiesAndViews) {
  useScript(R"({"view": {"size": [320, 200], "fov_deg": {"left": -50, "right": 40, "up": 45, "down": -47}}})");
  Xr xr;
  ASSERT_EQ(createInstance(xr), XR_SUCCESS);
  auto instanceProps = xrStruct<XrInstanceProperties>(XR_TYPE_INSTANCE_PROPERTIES);
  ASSERT_EQ(xr.xrGetInstanceProperties(xr.instance, &instanceProps), XR_SUCCESS);
  EXPECT_STREQ(instanceProps.runtimeName, "VVRT test runtime");
  auto handheld = xrStruct<XrSystemGetInfo>(XR_TYPE_SYSTEM_GET_INFO);
  handheld.formFactor = XR_FORM_FACTOR_HANDHELD_DISPLAY;
  XrSystemId system = XR_NULL_SYSTEM_ID;
  EXPECT_EQ(xr.xrGetSystem(xr.instance, &handheld, &system), XR_ERROR_FORM_FACTOR_UNSUPPORTED);
  system = getSystem(xr);
  auto props = xrStruct<XrSystemProperties>(XR_TYPE_SYSTEM_PROPERTIES);
  ASSERT_EQ(xr.xrGetSystemProperties(xr.instance, system, &props), XR_SUCCESS);
  EXPECT_TRUE(props.trackingProperties.positionTracking);
  EXPECT_GE(props.graphicsProperties.maxLayerCount, 16u);
  EXPECT_EQ(xr.xrGetSystemProperties(xr.instance, system + 7, &props), XR_ERROR_SYSTEM_INVALID);

  uint32_t count = 0;
  ASSERT_EQ(xr.xrEnumerateViewConfigurationViews(xr.instance, system, XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO, 0,
                                                 &count, nullptr),
            XR_SUCCESS);
  ASSERT_EQ(count, 2u);
  std::vector<XrViewConfigurationView> views(2, xrStruct<XrViewConfigurationView>(XR_TYPE_VIEW_CONFIGURATION_VIEW));
  EXPECT_EQ(xr.xrEnumerateViewConfigurationViews(xr.instance, system, XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO, 1,
                                                 &count, views.data()),
            XR_ERROR_SIZE_INSUFFICIENT);
  ASSERT_EQ(xr.xrEnumerateViewConfigurationViews(xr.instance, system, XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO, 2,
                                                 &count, views.data()),
            XR_SUCCESS);
  EXPECT_EQ(views[0].recommendedImageRectWidth, 320u);
  EXPECT_EQ(views[1].recommendedImageRectHeight, 200u);
  EXPECT_EQ(xr.xrEnumerateViewConfigurationViews(xr.instance, system, XR_VIEW_CONFIGURATION_TYPE_PRIMARY_MONO, 0,
                                                 &count, nullptr),
            XR_ERROR_VIEW_CONFIGURATION_TYPE_UNSUPPORTED);

  char text[XR_MAX_RESULT_STRING_SIZE];
  ASSERT_EQ(xr.xrResultToString(xr.instance, XR_ERROR_SESSION_LOST, text), XR_SUCCESS);
  EXPECT_STREQ(text, "XR_ERROR_SESSION_LOST");
  ASSERT_EQ(xr.xrResultToString(xr.instance, XrResult(-987654), text), XR_SUCCESS);
  EXPECT_STREQ(text, "XR_UNKNOWN_FAILURE_-987654");
  char type[XR_MAX_STRUCTURE_NAME_SIZE];
  ASSERT_EQ(xr.xrStructureTypeToString(xr.instance, XR_TYPE_FRAME_STATE, type), XR_SUCCESS);
  EXPECT_STREQ(type, "XR_TYPE_FRAME_STATE");

  // Paths: format rules and the two-call idiom on strings.
  XrPath p = XR_NULL_PATH;
  EXPECT_EQ(xr.xrStringToPath(xr.instance, "/user/Hand", &p), XR_ERROR_PATH_FORMAT_INVALID);
  EXPECT_EQ(xr.xrStringToPath(xr.instance, "/user//hand", &p), XR_ERROR_PATH_FORMAT_INVALID);
  p = path(xr, "/user/hand/left");
  EXPECT_EQ(path(xr, "/user/hand/left"), p);
  char buffer[64];
  EXPECT_EQ(xr.xrPathToString(xr.instance, p, 0, &count, nullptr), XR_SUCCESS);
  EXPECT_EQ(count, std::strlen("/user/hand/left") + 1);
  EXPECT_EQ(xr.xrPathToString(xr.instance, p, 4, &count, buffer), XR_ERROR_SIZE_INSUFFICIENT);
  ASSERT_EQ(xr.xrPathToString(xr.instance, p, sizeof(buffer), &count, buffer), XR_SUCCESS);
  EXPECT_STREQ(buffer, "/user/hand/left");
  EXPECT_EQ(xr.xrPathToString(xr.instance, p + 1000, sizeof(buffer), &count, buffer), XR_ERROR_PATH_INVALID);
}

TEST_F(XrRuntimeTest, AbsentHeadsetAndItsReturn) {
  auto info = xrStruct<XrSystemGetInfo>(XR_TYPE_SYSTEM_GET_INFO);
  info.formFactor = XR_FORM_FACTOR_HEAD_MOUNTED_DISPLAY;
  XrSystemId system = XR_NULL_SYSTEM_ID;
  {
    useScript(R"({"headset": false})");
    Xr xr;
    ASSERT_EQ(createInstance(xr), XR_SUCCESS);
    for (int i = 0; i < 3; ++i)
      EXPECT_EQ(xr.xrGetSystem(xr.instance, &info, &system), XR_ERROR_FORM_FACTOR_UNAVAILABLE);
  }
  useScript(R"({"headset": false, "headset_available_after_attempts": 2})");
  Xr xr;
  ASSERT_EQ(createInstance(xr), XR_SUCCESS);
  EXPECT_EQ(xr.xrGetSystem(xr.instance, &info, &system), XR_ERROR_FORM_FACTOR_UNAVAILABLE);
  EXPECT_EQ(xr.xrGetSystem(xr.instance, &info, &system), XR_ERROR_FORM_FACTOR_UNAVAILABLE);
  EXPECT_EQ(xr.xrGetSystem(xr.instance, &info, &system), XR_SUCCESS);
}

TEST_F(XrRuntimeTest, BadScriptFailsInstanceCreationWithAMessage) {
  struct Case {
    const char* text;
    const char* mentions;
  } cases[] = {
      {R"({"heaset": true})", "heaset: unknown field"},
      {R"({"keyframes": [{"frame": 0, "head": {"position": [0, 1]}}]})", "keyframes[0].head.position"},
      {"{\"view\": {\n  \"size\": [256, 256],,\n}}", "line 2"},
      {R"({"interaction_profile": "/interaction_profiles/acme/wand"})", "interaction_profile"},
  };
  for (const Case& c : cases) {
    useScript(c.text);
    const std::string file = std::getenv("VVRT_XR_SCRIPT");
    Xr xr;
    testing::internal::CaptureStderr();
    const XrResult r = createInstance(xr);
    const std::string err = testing::internal::GetCapturedStderr();
    EXPECT_EQ(r, XR_ERROR_RUNTIME_FAILURE) << c.text;
    EXPECT_NE(err.find(file), std::string::npos) << err;
    EXPECT_NE(err.find(c.mentions), std::string::npos) << err;
  }
  setenv("VVRT_XR_SCRIPT", (testDir() / "does-not-exist.json").c_str(), 1);
  Xr xr;
  testing::internal::CaptureStderr();
  EXPECT_EQ(createInstance(xr), XR_ERROR_RUNTIME_FAILURE);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("does-not-exist.json"), std::string::npos);
}

// ---- session life cycle and the frame loop -------------------------------------------------

TEST_F(XrRuntimeTest, StateMachineAndCallOrder) {
  Xr xr;
  XrSystemId system = 0;
  XrSession session = createSession(xr, system);
  ASSERT_NE(session, XR_NULL_HANDLE);
  EXPECT_EQ(pollStates(xr), (std::vector<XrSessionState>{XR_SESSION_STATE_IDLE, XR_SESSION_STATE_READY}));
  auto state = xrStruct<XrFrameState>(XR_TYPE_FRAME_STATE);
  EXPECT_EQ(xr.xrWaitFrame(session, nullptr, &state), XR_ERROR_SESSION_NOT_RUNNING);
  EXPECT_EQ(xr.xrEndSession(session), XR_ERROR_SESSION_NOT_RUNNING);
  beginSession(xr, session);
  auto begin = xrStruct<XrSessionBeginInfo>(XR_TYPE_SESSION_BEGIN_INFO);
  begin.primaryViewConfigurationType = XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO;
  EXPECT_EQ(xr.xrBeginSession(session, &begin), XR_ERROR_SESSION_RUNNING);

  // Call order: begin needs a wait, end needs a begin; a second begin discards the first frame.
  EXPECT_EQ(xr.xrBeginFrame(session, nullptr), XR_ERROR_CALL_ORDER_INVALID);
  auto end = xrStruct<XrFrameEndInfo>(XR_TYPE_FRAME_END_INFO);
  end.displayTime = 1;
  end.environmentBlendMode = XR_ENVIRONMENT_BLEND_MODE_OPAQUE;
  EXPECT_EQ(xr.xrEndFrame(session, &end), XR_ERROR_CALL_ORDER_INVALID);
  ASSERT_EQ(xr.xrWaitFrame(session, nullptr, &state), XR_SUCCESS);
  EXPECT_FALSE(state.shouldRender);  // SYNCHRONIZED only
  EXPECT_EQ(xr.xrBeginFrame(session, nullptr), XR_SUCCESS);
  ASSERT_EQ(xr.xrWaitFrame(session, nullptr, &state), XR_SUCCESS);
  EXPECT_TRUE(state.shouldRender);
  EXPECT_EQ(xr.xrBeginFrame(session, nullptr), XR_FRAME_DISCARDED);
  end.displayTime = state.predictedDisplayTime;
  EXPECT_EQ(xr.xrEndFrame(session, &end), XR_SUCCESS);
  EXPECT_EQ(xr.xrEndFrame(session, &end), XR_ERROR_CALL_ORDER_INVALID);
  auto wrongType = xrStruct<XrFrameState>(XR_TYPE_VIEW_STATE);
  EXPECT_EQ(xr.xrWaitFrame(session, nullptr, &wrongType), XR_ERROR_VALIDATION_FAILURE);
  EXPECT_EQ(pollStates(xr), (std::vector<XrSessionState>{XR_SESSION_STATE_SYNCHRONIZED, XR_SESSION_STATE_VISIBLE,
                                                         XR_SESSION_STATE_FOCUSED}));
  // The frame clock: one period per xrWaitFrame, deterministic.
  auto next = xrStruct<XrFrameState>(XR_TYPE_FRAME_STATE);
  ASSERT_EQ(emptyFrame(xr, session, &next), XR_SUCCESS);
  EXPECT_EQ(next.predictedDisplayTime - state.predictedDisplayTime, next.predictedDisplayPeriod);

  EXPECT_EQ(xr.xrEndSession(session), XR_ERROR_SESSION_NOT_STOPPING);
  ASSERT_EQ(xr.xrRequestExitSession(session), XR_SUCCESS);
  EXPECT_EQ(pollStates(xr), (std::vector<XrSessionState>{XR_SESSION_STATE_VISIBLE, XR_SESSION_STATE_SYNCHRONIZED,
                                                         XR_SESSION_STATE_STOPPING}));
  ASSERT_EQ(xr.xrEndSession(session), XR_SUCCESS);
  EXPECT_EQ(pollStates(xr), (std::vector<XrSessionState>{XR_SESSION_STATE_IDLE, XR_SESSION_STATE_EXITING}));
  EXPECT_EQ(xr.xrDestroySession(session), XR_SUCCESS);
  EXPECT_EQ(xr.xrDestroySession(session), XR_ERROR_HANDLE_INVALID);
}

TEST_F(XrRuntimeTest, ScriptedFocusLossAndExit) {
  useScript(
      R"({"events": [{"frame": 3, "state": "visible"}, {"frame": 5, "state": "focused"}, {"frame": 7, "request_exit": true}]})");
  Xr xr;
  XrSystemId system = 0;
  XrSession session = createSession(xr, system);
  ASSERT_NE(session, XR_NULL_HANDLE);
  beginSession(xr, session);
  pollStates(xr);
  std::vector<XrSessionState> seen;
  for (int frame = 0; frame < 8; ++frame) {
    ASSERT_EQ(emptyFrame(xr, session), XR_SUCCESS) << frame;
    for (XrSessionState s : pollStates(xr)) seen.push_back(s);
  }
  EXPECT_EQ(seen, (std::vector<XrSessionState>{XR_SESSION_STATE_SYNCHRONIZED, XR_SESSION_STATE_VISIBLE,
                                               XR_SESSION_STATE_FOCUSED, XR_SESSION_STATE_VISIBLE,
                                               XR_SESSION_STATE_FOCUSED, XR_SESSION_STATE_VISIBLE,
                                               XR_SESSION_STATE_SYNCHRONIZED, XR_SESSION_STATE_STOPPING}));
}

TEST_F(XrRuntimeTest, LossPendingThenLostThenRecreate) {
  useScript(R"({"events": [{"frame": 2, "state": "loss_pending"}]})");
  Xr xr;
  XrSystemId system = 0;
  XrSession session = createSession(xr, system);
  ASSERT_NE(session, XR_NULL_HANDLE);
  beginSession(xr, session);
  ASSERT_EQ(emptyFrame(xr, session), XR_SUCCESS);
  ASSERT_EQ(emptyFrame(xr, session), XR_SUCCESS);
  pollStates(xr);
  auto state = xrStruct<XrFrameState>(XR_TYPE_FRAME_STATE);
  EXPECT_EQ(xr.xrWaitFrame(session, nullptr, &state), XR_SESSION_LOSS_PENDING);
  EXPECT_EQ(xr.xrBeginFrame(session, nullptr), XR_SESSION_LOSS_PENDING);
  EXPECT_EQ(pollStates(xr), std::vector<XrSessionState>{XR_SESSION_STATE_LOSS_PENDING});
  EXPECT_EQ(xr.xrWaitFrame(session, nullptr, &state), XR_ERROR_SESSION_LOST);
  EXPECT_EQ(xr.xrBeginFrame(session, nullptr), XR_ERROR_SESSION_LOST);
  EXPECT_EQ(xr.xrDestroySession(session), XR_SUCCESS);
  // The headset is still there: a new session on the same instance runs.
  XrSession again = createSession(xr, system);
  ASSERT_NE(again, XR_NULL_HANDLE);
  beginSession(xr, again);
  EXPECT_EQ(emptyFrame(xr, again), XR_SUCCESS);
  EXPECT_EQ(xr.xrDestroySession(again), XR_SUCCESS);
}

TEST_F(XrRuntimeTest, LossWithTheHeadsetGoneAndInstanceLoss) {
  {
    useScript(R"({"events": [{"frame": 1, "state": "loss_pending", "headset_lost": true}]})");
    Xr xr;
    XrSystemId system = 0;
    XrSession session = createSession(xr, system);
    ASSERT_NE(session, XR_NULL_HANDLE);
    beginSession(xr, session);
    ASSERT_EQ(emptyFrame(xr, session), XR_SUCCESS);
    auto state = xrStruct<XrFrameState>(XR_TYPE_FRAME_STATE);
    EXPECT_EQ(xr.xrWaitFrame(session, nullptr, &state), XR_SESSION_LOSS_PENDING);
    EXPECT_EQ(xr.xrDestroySession(session), XR_SUCCESS);
    auto info = xrStruct<XrSystemGetInfo>(XR_TYPE_SYSTEM_GET_INFO);
    info.formFactor = XR_FORM_FACTOR_HEAD_MOUNTED_DISPLAY;
    EXPECT_EQ(xr.xrGetSystem(xr.instance, &info, &system), XR_ERROR_FORM_FACTOR_UNAVAILABLE);
  }
  useScript(R"({"events": [{"frame": 1, "instance_loss": true}]})");
  Xr xr;
  XrSystemId system = 0;
  XrSession session = createSession(xr, system);
  ASSERT_NE(session, XR_NULL_HANDLE);
  beginSession(xr, session);
  ASSERT_EQ(emptyFrame(xr, session), XR_SUCCESS);
  ASSERT_EQ(emptyFrame(xr, session), XR_SUCCESS);
  std::map<XrStructureType, int> others;
  pollStates(xr, &others);
  EXPECT_EQ(others[XR_TYPE_EVENT_DATA_INSTANCE_LOSS_PENDING], 1);
  auto state = xrStruct<XrFrameState>(XR_TYPE_FRAME_STATE);
  EXPECT_EQ(xr.xrWaitFrame(session, nullptr, &state), XR_ERROR_INSTANCE_LOST);
  auto props = xrStruct<XrSystemProperties>(XR_TYPE_SYSTEM_PROPERTIES);
  EXPECT_EQ(xr.xrGetSystemProperties(xr.instance, system, &props), XR_ERROR_INSTANCE_LOST);
}

// ---- views ---------------------------------------------------------------------------------

TEST_F(XrRuntimeTest, LocateViewsFollowsTheScriptedHead) {
  // 90 degrees about +Y over frames 0..10, moving 1 m along +X; LOCAL is raised 1 m.
  useScript(R"({"view": {"ipd": 0.06, "fov_deg": {"left": -45, "right": 40, "up": 42, "down": -44}},
    "local_in_stage": {"position": [0, 1, 0]},
    "keyframes": [{"frame": 0, "head": {"position": [0, 1.6, 0], "orientation": [0, 0, 0, 1]}},
                  {"frame": 10, "head": {"position": [1, 1.6, 0], "orientation": [0, 0.7071068, 0, 0.7071068]}}]})");
  Xr xr;
  XrSystemId system = 0;
  XrSession session = createSession(xr, system);
  ASSERT_NE(session, XR_NULL_HANDLE);
  beginSession(xr, session);
  XrSpace stage = referenceSpace(xr, session, XR_REFERENCE_SPACE_TYPE_STAGE);
  XrSpace local = referenceSpace(xr, session, XR_REFERENCE_SPACE_TYPE_LOCAL);
  XrSpace view = referenceSpace(xr, session, XR_REFERENCE_SPACE_TYPE_VIEW);
  auto state = xrStruct<XrFrameState>(XR_TYPE_FRAME_STATE);
  for (int frame = 0; frame <= 5; ++frame) ASSERT_EQ(emptyFrame(xr, session, &state), XR_SUCCESS);

  auto info = xrStruct<XrViewLocateInfo>(XR_TYPE_VIEW_LOCATE_INFO);
  info.viewConfigurationType = XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO;
  info.displayTime = state.predictedDisplayTime;  // frame 5: halfway
  info.space = stage;
  auto viewState = xrStruct<XrViewState>(XR_TYPE_VIEW_STATE);
  std::vector<XrView> views(2, xrStruct<XrView>(XR_TYPE_VIEW));
  uint32_t count = 0;
  EXPECT_EQ(xr.xrLocateViews(session, &info, &viewState, 0, &count, nullptr), XR_SUCCESS);
  EXPECT_EQ(count, 2u);
  EXPECT_EQ(xr.xrLocateViews(session, &info, &viewState, 1, &count, views.data()), XR_ERROR_SIZE_INSUFFICIENT);
  ASSERT_EQ(xr.xrLocateViews(session, &info, &viewState, 2, &count, views.data()), XR_SUCCESS);
  EXPECT_TRUE(viewState.viewStateFlags & XR_VIEW_STATE_POSITION_TRACKED_BIT);
  // Head at (0.5, 1.6, 0) turned 45 degrees: its local +X is (cos45, 0, -sin45).
  const double c = std::sqrt(0.5);
  for (int eye = 0; eye < 2; ++eye) {
    const double side = eye == 0 ? -0.03 : 0.03;
    EXPECT_NEAR(views[eye].pose.position.x, 0.5 + side * c, 1e-5);
    EXPECT_NEAR(views[eye].pose.position.y, 1.6, 1e-5);
    EXPECT_NEAR(views[eye].pose.position.z, -side * c, 1e-5);
    EXPECT_NEAR(views[eye].pose.orientation.y, std::sin(M_PI / 8), 1e-5);
    EXPECT_NEAR(views[eye].pose.orientation.w, std::cos(M_PI / 8), 1e-5);
  }
  EXPECT_NEAR(views[0].fov.angleLeft, -45 * M_PI / 180, 1e-6);
  EXPECT_NEAR(views[0].fov.angleRight, 40 * M_PI / 180, 1e-6);
  EXPECT_NEAR(views[1].fov.angleLeft, -40 * M_PI / 180, 1e-6);  // mirrored for the right eye
  EXPECT_NEAR(views[1].fov.angleRight, 45 * M_PI / 180, 1e-6);
  EXPECT_NEAR(views[0].fov.angleUp, 42 * M_PI / 180, 1e-6);

  info.space = local;
  ASSERT_EQ(xr.xrLocateViews(session, &info, &viewState, 2, &count, views.data()), XR_SUCCESS);
  EXPECT_NEAR(views[0].pose.position.y, 0.6, 1e-5);
  info.space = view;
  ASSERT_EQ(xr.xrLocateViews(session, &info, &viewState, 2, &count, views.data()), XR_SUCCESS);
  EXPECT_NEAR(views[1].pose.position.x, 0.03, 1e-6);
  EXPECT_NEAR(views[1].pose.orientation.w, 1.0, 1e-6);

  auto location = xrStruct<XrSpaceLocation>(XR_TYPE_SPACE_LOCATION);
  ASSERT_EQ(xr.xrLocateSpace(view, local, state.predictedDisplayTime, &location), XR_SUCCESS);
  EXPECT_NEAR(location.pose.position.x, 0.5, 1e-5);
  EXPECT_NEAR(location.pose.position.y, 0.6, 1e-5);
  EXPECT_EQ(xr.xrLocateSpace(view, local, 0, &location), XR_ERROR_TIME_INVALID);
  EXPECT_EQ(xr.xrDestroySpace(view), XR_SUCCESS);
  EXPECT_EQ(xr.xrLocateSpace(view, local, state.predictedDisplayTime, &location), XR_ERROR_HANDLE_INVALID);
}

TEST_F(XrRuntimeTest, NoStageWhenTheScriptSaysSo) {
  useScript(R"({"stage": false})");
  Xr xr;
  XrSystemId system = 0;
  XrSession session = createSession(xr, system);
  ASSERT_NE(session, XR_NULL_HANDLE);
  uint32_t count = 0;
  ASSERT_EQ(xr.xrEnumerateReferenceSpaces(session, 0, &count, nullptr), XR_SUCCESS);
  EXPECT_EQ(count, 2u);
  auto info = xrStruct<XrReferenceSpaceCreateInfo>(XR_TYPE_REFERENCE_SPACE_CREATE_INFO);
  info.referenceSpaceType = XR_REFERENCE_SPACE_TYPE_STAGE;
  info.poseInReferenceSpace.orientation.w = 1;
  XrSpace space = XR_NULL_HANDLE;
  EXPECT_EQ(xr.xrCreateReferenceSpace(session, &info, &space), XR_ERROR_REFERENCE_SPACE_UNSUPPORTED);
  info.referenceSpaceType = XR_REFERENCE_SPACE_TYPE_LOCAL;
  info.poseInReferenceSpace.orientation.w = 2;
  EXPECT_EQ(xr.xrCreateReferenceSpace(session, &info, &space), XR_ERROR_POSE_INVALID);
}

// ---- input ---------------------------------------------------------------------------------

namespace {
// The same action set with bindings for two profiles.
struct Actions {
  XrActionSet set = XR_NULL_HANDLE;
  XrAction select = XR_NULL_HANDLE, squeeze = XR_NULL_HANDLE, stick = XR_NULL_HANDLE, grip = XR_NULL_HANDLE,
           haptic = XR_NULL_HANDLE;
  XrPath hands[2] = {XR_NULL_PATH, XR_NULL_PATH};
};
}  // namespace

class XrRuntimeInputTest : public XrRuntimeTest {
 protected:
  Actions makeActions(Xr& xr) {
    Actions a;
    a.hands[0] = path(xr, "/user/hand/left");
    a.hands[1] = path(xr, "/user/hand/right");
    auto setInfo = xrStruct<XrActionSetCreateInfo>(XR_TYPE_ACTION_SET_CREATE_INFO);
    std::strcpy(setInfo.actionSetName, "main");
    std::strcpy(setInfo.localizedActionSetName, "Main");
    EXPECT_EQ(xr.xrCreateActionSet(xr.instance, &setInfo, &a.set), XR_SUCCESS);
    auto action = [&](const char* name, XrActionType type) {
      auto info = xrStruct<XrActionCreateInfo>(XR_TYPE_ACTION_CREATE_INFO);
      std::strcpy(info.actionName, name);
      std::strcpy(info.localizedActionName, name);
      info.actionType = type;
      info.countSubactionPaths = 2;
      info.subactionPaths = a.hands;
      XrAction out = XR_NULL_HANDLE;
      EXPECT_EQ(xr.xrCreateAction(a.set, &info, &out), XR_SUCCESS) << name;
      return out;
    };
    a.select = action("select", XR_ACTION_TYPE_BOOLEAN_INPUT);
    a.squeeze = action("squeeze", XR_ACTION_TYPE_FLOAT_INPUT);
    a.stick = action("stick", XR_ACTION_TYPE_VECTOR2F_INPUT);
    a.grip = action("grip", XR_ACTION_TYPE_POSE_INPUT);
    a.haptic = action("haptic", XR_ACTION_TYPE_VIBRATION_OUTPUT);
    auto suggest = [&](const char* profile, std::vector<std::pair<XrAction, const char*>> list) {
      std::vector<XrActionSuggestedBinding> bindings;
      for (auto& [act, p] : list) bindings.push_back({act, path(xr, p)});
      auto s = xrStruct<XrInteractionProfileSuggestedBinding>(XR_TYPE_INTERACTION_PROFILE_SUGGESTED_BINDING);
      s.interactionProfile = path(xr, profile);
      s.countSuggestedBindings = uint32_t(bindings.size());
      s.suggestedBindings = bindings.data();
      return xr.xrSuggestInteractionProfileBindings(xr.instance, &s);
    };
    EXPECT_EQ(suggest("/interaction_profiles/khr/simple_controller", {{a.select, "/user/hand/left/input/select/click"},
                                                                      {a.select, "/user/hand/right/input/select/click"},
                                                                      {a.grip, "/user/hand/left/input/grip/pose"},
                                                                      {a.grip, "/user/hand/right/input/grip/pose"},
                                                                      {a.haptic, "/user/hand/right/output/haptic"}}),
              XR_SUCCESS);
    // Identifier paths (trigger, thumbstick) resolve by action type.
    EXPECT_EQ(
        suggest("/interaction_profiles/oculus/touch_controller", {{a.select, "/user/hand/left/input/trigger"},
                                                                  {a.select, "/user/hand/right/input/trigger"},
                                                                  {a.squeeze, "/user/hand/left/input/squeeze/value"},
                                                                  {a.squeeze, "/user/hand/right/input/squeeze/value"},
                                                                  {a.stick, "/user/hand/left/input/thumbstick"},
                                                                  {a.stick, "/user/hand/right/input/thumbstick"},
                                                                  {a.grip, "/user/hand/left/input/grip/pose"},
                                                                  {a.grip, "/user/hand/right/input/grip/pose"}}),
        XR_SUCCESS);
    // Paths a profile does not have are refused.
    EXPECT_EQ(
        suggest("/interaction_profiles/khr/simple_controller", {{a.select, "/user/hand/left/input/trigger/value"}}),
        XR_ERROR_PATH_UNSUPPORTED);
    EXPECT_EQ(suggest("/interaction_profiles/oculus/touch_controller", {{a.select, "/user/hand/right/input/x/click"}}),
              XR_ERROR_PATH_UNSUPPORTED);
    EXPECT_EQ(suggest("/interaction_profiles/acme/wand", {{a.select, "/user/hand/left/input/select/click"}}),
              XR_ERROR_PATH_UNSUPPORTED);
    return a;
  }

  XrResult sync(Xr& xr, XrSession session, const Actions& a) {
    XrActiveActionSet active{a.set, XR_NULL_PATH};
    auto info = xrStruct<XrActionsSyncInfo>(XR_TYPE_ACTIONS_SYNC_INFO);
    info.countActiveActionSets = 1;
    info.activeActionSets = &active;
    return xr.xrSyncActions(session, &info);
  }

  // Runs a focused session to `frames` frames and syncs.
  XrSession focusedSession(Xr& xr, const Actions*& actionsOut, Actions& storage, int frames) {
    XrSystemId system = 0;
    if (!xr.instance && XR_FAILED(createInstance(xr))) {
      ADD_FAILURE() << "xrCreateInstance failed";
      return XR_NULL_HANDLE;
    }
    storage = makeActions(xr);
    XrSession session = createSession(xr, system);
    auto attach = xrStruct<XrSessionActionSetsAttachInfo>(XR_TYPE_SESSION_ACTION_SETS_ATTACH_INFO);
    attach.countActionSets = 1;
    attach.actionSets = &storage.set;
    EXPECT_EQ(xr.xrAttachSessionActionSets(session, &attach), XR_SUCCESS);
    EXPECT_EQ(xr.xrAttachSessionActionSets(session, &attach), XR_ERROR_ACTIONSETS_ALREADY_ATTACHED);
    beginSession(xr, session);
    for (int f = 0; f < frames; ++f) emptyFrame(xr, session);
    actionsOut = &storage;
    return session;
  }
};

TEST_F(XrRuntimeInputTest, TouchControllerThroughItsSuggestedBindings) {
  useScript(R"({"interaction_profile": "/interaction_profiles/oculus/touch_controller",
    "keyframes": [{"frame": 0, "left": {"grip": {"position": [-0.3, 1.2, -0.4]}, "squeeze": 0.75, "thumbstick": [0.5, -0.25]},
                               "right": {"trigger": 0.8}},
                  {"frame": 6, "right": {"trigger": 0.1}}]})");
  Xr xr;
  const Actions* a = nullptr;
  Actions storage;
  XrSession session = focusedSession(xr, a, storage, 3);
  ASSERT_NE(session, XR_NULL_HANDLE);
  auto profile = xrStruct<XrInteractionProfileState>(XR_TYPE_INTERACTION_PROFILE_STATE);
  ASSERT_EQ(xr.xrGetCurrentInteractionProfile(session, a->hands[0], &profile), XR_SUCCESS);
  EXPECT_EQ(profile.interactionProfile, XR_NULL_PATH);  // not before the first sync
  ASSERT_EQ(sync(xr, session, *a), XR_SUCCESS);
  std::map<XrStructureType, int> others;
  pollStates(xr, &others);
  EXPECT_EQ(others[XR_TYPE_EVENT_DATA_INTERACTION_PROFILE_CHANGED], 1);
  ASSERT_EQ(xr.xrGetCurrentInteractionProfile(session, a->hands[1], &profile), XR_SUCCESS);
  EXPECT_EQ(profile.interactionProfile, path(xr, "/interaction_profiles/oculus/touch_controller"));

  auto get = xrStruct<XrActionStateGetInfo>(XR_TYPE_ACTION_STATE_GET_INFO);
  get.action = a->squeeze;
  get.subactionPath = a->hands[0];
  auto squeeze = xrStruct<XrActionStateFloat>(XR_TYPE_ACTION_STATE_FLOAT);
  ASSERT_EQ(xr.xrGetActionStateFloat(session, &get, &squeeze), XR_SUCCESS);
  EXPECT_TRUE(squeeze.isActive);
  EXPECT_FLOAT_EQ(squeeze.currentState, 0.75f);
  get.action = a->stick;
  auto stick = xrStruct<XrActionStateVector2f>(XR_TYPE_ACTION_STATE_VECTOR2F);
  ASSERT_EQ(xr.xrGetActionStateVector2f(session, &get, &stick), XR_SUCCESS);
  EXPECT_FLOAT_EQ(stick.currentState.x, 0.5f);
  EXPECT_FLOAT_EQ(stick.currentState.y, -0.25f);
  get.action = a->select;
  get.subactionPath = a->hands[1];
  auto select = xrStruct<XrActionStateBoolean>(XR_TYPE_ACTION_STATE_BOOLEAN);
  ASSERT_EQ(xr.xrGetActionStateBoolean(session, &get, &select), XR_SUCCESS);
  EXPECT_TRUE(select.currentState);  // trigger 0.8 through "/input/trigger" as a boolean
  EXPECT_EQ(xr.xrGetActionStateFloat(session, &get, &squeeze), XR_ERROR_ACTION_TYPE_MISMATCH);
  get.subactionPath = path(xr, "/user/head");
  EXPECT_EQ(xr.xrGetActionStateBoolean(session, &get, &select), XR_ERROR_PATH_UNSUPPORTED);

  // The grip pose of the left hand, in STAGE.
  auto spaceInfo = xrStruct<XrActionSpaceCreateInfo>(XR_TYPE_ACTION_SPACE_CREATE_INFO);
  spaceInfo.action = a->grip;
  spaceInfo.subactionPath = a->hands[0];
  spaceInfo.poseInActionSpace.orientation.w = 1;
  XrSpace grip = XR_NULL_HANDLE;
  ASSERT_EQ(xr.xrCreateActionSpace(session, &spaceInfo, &grip), XR_SUCCESS);
  XrSpace stage = referenceSpace(xr, session, XR_REFERENCE_SPACE_TYPE_STAGE);
  auto state = xrStruct<XrFrameState>(XR_TYPE_FRAME_STATE);
  ASSERT_EQ(emptyFrame(xr, session, &state), XR_SUCCESS);
  auto location = xrStruct<XrSpaceLocation>(XR_TYPE_SPACE_LOCATION);
  ASSERT_EQ(xr.xrLocateSpace(grip, stage, state.predictedDisplayTime, &location), XR_SUCCESS);
  EXPECT_TRUE(location.locationFlags & XR_SPACE_LOCATION_POSITION_VALID_BIT);
  EXPECT_NEAR(location.pose.position.x, -0.3, 1e-6);
  EXPECT_NEAR(location.pose.position.z, -0.4, 1e-6);

  // Frame 6 releases the trigger: changedSinceLastSync on the sync after it.
  for (int f = 0; f < 3; ++f) emptyFrame(xr, session);
  ASSERT_EQ(sync(xr, session, *a), XR_SUCCESS);
  get.subactionPath = a->hands[1];
  ASSERT_EQ(xr.xrGetActionStateBoolean(session, &get, &select), XR_SUCCESS);
  EXPECT_FALSE(select.currentState);
  EXPECT_TRUE(select.changedSinceLastSync);
}

TEST_F(XrRuntimeInputTest, SimpleControllerThroughItsSuggestedBindings) {
  useScript(R"({"interaction_profile": "/interaction_profiles/khr/simple_controller",
    "keyframes": [{"frame": 0, "left": {"select": true, "squeeze": 1.0}}]})");
  Xr xr;
  const Actions* a = nullptr;
  Actions storage;
  XrSession session = focusedSession(xr, a, storage, 3);
  ASSERT_NE(session, XR_NULL_HANDLE);
  ASSERT_EQ(sync(xr, session, *a), XR_SUCCESS);
  auto profile = xrStruct<XrInteractionProfileState>(XR_TYPE_INTERACTION_PROFILE_STATE);
  ASSERT_EQ(xr.xrGetCurrentInteractionProfile(session, a->hands[0], &profile), XR_SUCCESS);
  EXPECT_EQ(profile.interactionProfile, path(xr, "/interaction_profiles/khr/simple_controller"));
  auto get = xrStruct<XrActionStateGetInfo>(XR_TYPE_ACTION_STATE_GET_INFO);
  get.action = a->select;
  auto select = xrStruct<XrActionStateBoolean>(XR_TYPE_ACTION_STATE_BOOLEAN);
  ASSERT_EQ(xr.xrGetActionStateBoolean(session, &get, &select), XR_SUCCESS);  // any hand
  EXPECT_TRUE(select.isActive);
  EXPECT_TRUE(select.currentState);
  get.subactionPath = a->hands[1];
  ASSERT_EQ(xr.xrGetActionStateBoolean(session, &get, &select), XR_SUCCESS);
  EXPECT_FALSE(select.currentState);
  // Squeeze has no binding on the simple controller: inactive.
  get.action = a->squeeze;
  get.subactionPath = XR_NULL_PATH;
  auto squeeze = xrStruct<XrActionStateFloat>(XR_TYPE_ACTION_STATE_FLOAT);
  ASSERT_EQ(xr.xrGetActionStateFloat(session, &get, &squeeze), XR_SUCCESS);
  EXPECT_FALSE(squeeze.isActive);
  auto hapticInfo = xrStruct<XrHapticActionInfo>(XR_TYPE_HAPTIC_ACTION_INFO);
  hapticInfo.action = a->haptic;
  auto vibration = xrStruct<XrHapticVibration>(XR_TYPE_HAPTIC_VIBRATION);
  vibration.duration = XR_MIN_HAPTIC_DURATION;
  vibration.amplitude = 0.5f;
  EXPECT_EQ(xr.xrApplyHapticFeedback(session, &hapticInfo, reinterpret_cast<XrHapticBaseHeader*>(&vibration)),
            XR_SUCCESS);
  // No new suggestions once attached.
  XrActionSuggestedBinding binding{a->select, path(xr, "/user/hand/left/input/select/click")};
  auto s = xrStruct<XrInteractionProfileSuggestedBinding>(XR_TYPE_INTERACTION_PROFILE_SUGGESTED_BINDING);
  s.interactionProfile = path(xr, "/interaction_profiles/khr/simple_controller");
  s.countSuggestedBindings = 1;
  s.suggestedBindings = &binding;
  EXPECT_EQ(xr.xrSuggestInteractionProfileBindings(xr.instance, &s), XR_ERROR_ACTIONSETS_ALREADY_ATTACHED);
}

// ---- swapchains and dumps ------------------------------------------------------------------

TEST_F(XrRuntimeTest, SwapchainsAndDumpsOfSubmittedEyes) {
  const fs::path dump = testDir() / "dump";
  fs::create_directories(dump);
  setenv("VVRT_XR_DUMP_DIR", dump.c_str(), 1);
  Xr xr;
  XrSystemId system = 0;
  XrSession session =
      createSession(xr, system, {XR_KHR_OPENGL_ENABLE_EXTENSION_NAME, XR_KHR_COMPOSITION_LAYER_DEPTH_EXTENSION_NAME});
  ASSERT_NE(session, XR_NULL_HANDLE);
  uint32_t count = 0;
  ASSERT_EQ(xr.xrEnumerateSwapchainFormats(session, 0, &count, nullptr), XR_SUCCESS);
  std::vector<int64_t> formats(count);
  EXPECT_EQ(xr.xrEnumerateSwapchainFormats(session, 1, &count, formats.data()), XR_ERROR_SIZE_INSUFFICIENT);
  ASSERT_EQ(xr.xrEnumerateSwapchainFormats(session, count, &count, formats.data()), XR_SUCCESS);
  EXPECT_EQ(formats[0], 0x8C43);  // GL_SRGB8_ALPHA8 preferred

  auto createChain = [&](int64_t format, XrSwapchainUsageFlags usage, XrSwapchain& out) {
    auto info = xrStruct<XrSwapchainCreateInfo>(XR_TYPE_SWAPCHAIN_CREATE_INFO);
    info.usageFlags = usage;
    info.format = format;
    info.sampleCount = 1;
    info.width = 64;
    info.height = 32;
    info.faceCount = 1;
    info.arraySize = 2;  // one array layer per eye
    info.mipCount = 1;
    return xr.xrCreateSwapchain(session, &info, &out);
  };
  XrSwapchain color = XR_NULL_HANDLE, depth = XR_NULL_HANDLE, bad = XR_NULL_HANDLE;
  EXPECT_EQ(createChain(0x1234, XR_SWAPCHAIN_USAGE_COLOR_ATTACHMENT_BIT, bad), XR_ERROR_SWAPCHAIN_FORMAT_UNSUPPORTED);
  ASSERT_EQ(createChain(0x8058 /* GL_RGBA8 */, XR_SWAPCHAIN_USAGE_COLOR_ATTACHMENT_BIT, color), XR_SUCCESS);
  ASSERT_EQ(createChain(0x81A6 /* GL_DEPTH_COMPONENT24 */, XR_SWAPCHAIN_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, depth),
            XR_SUCCESS);
  std::vector<XrSwapchainImageOpenGLKHR> images(
      3, xrStruct<XrSwapchainImageOpenGLKHR>(XR_TYPE_SWAPCHAIN_IMAGE_OPENGL_KHR));
  ASSERT_EQ(
      xr.xrEnumerateSwapchainImages(color, 3, &count, reinterpret_cast<XrSwapchainImageBaseHeader*>(images.data())),
      XR_SUCCESS);
  ASSERT_EQ(count, 3u);

  // Call order of images: wait needs an acquire, release needs a wait.
  auto waitInfo = xrStruct<XrSwapchainImageWaitInfo>(XR_TYPE_SWAPCHAIN_IMAGE_WAIT_INFO);
  waitInfo.timeout = XR_INFINITE_DURATION;
  EXPECT_EQ(xr.xrWaitSwapchainImage(color, &waitInfo), XR_ERROR_CALL_ORDER_INVALID);
  EXPECT_EQ(xr.xrReleaseSwapchainImage(color, nullptr), XR_ERROR_CALL_ORDER_INVALID);

  // Paint layer 0 red above green (top half red) and layer 1 blue, through the test's own GL.
  using GenFramebuffers = void (*)(GLsizei, GLuint*);
  using BindFramebuffer = void (*)(GLenum, GLuint);
  using FramebufferTextureLayer = void (*)(GLenum, GLenum, GLuint, GLint, GLint);
  using ClearColor = void (*)(GLfloat, GLfloat, GLfloat, GLfloat);
  using Clear = void (*)(GLbitfield);
  using Scissor = void (*)(GLint, GLint, GLsizei, GLsizei);
  using Enable = void (*)(GLenum);
  auto genFramebuffers = reinterpret_cast<GenFramebuffers>(glfwGetProcAddress("glGenFramebuffers"));
  auto bindFramebuffer = reinterpret_cast<BindFramebuffer>(glfwGetProcAddress("glBindFramebuffer"));
  auto framebufferTextureLayer =
      reinterpret_cast<FramebufferTextureLayer>(glfwGetProcAddress("glFramebufferTextureLayer"));
  auto clearColor = reinterpret_cast<ClearColor>(glfwGetProcAddress("glClearColor"));
  auto clear = reinterpret_cast<Clear>(glfwGetProcAddress("glClear"));
  auto scissor = reinterpret_cast<Scissor>(glfwGetProcAddress("glScissor"));
  auto enable = reinterpret_cast<Enable>(glfwGetProcAddress("glEnable"));
  auto disable = reinterpret_cast<Enable>(glfwGetProcAddress("glDisable"));

  beginSession(xr, session);
  XrSpace local = referenceSpace(xr, session, XR_REFERENCE_SPACE_TYPE_LOCAL);
  ASSERT_EQ(emptyFrame(xr, session), XR_SUCCESS);  // frame 0: synchronizing
  auto state = xrStruct<XrFrameState>(XR_TYPE_FRAME_STATE);
  ASSERT_EQ(xr.xrWaitFrame(session, nullptr, &state), XR_SUCCESS);
  ASSERT_TRUE(state.shouldRender);
  ASSERT_EQ(xr.xrBeginFrame(session, nullptr), XR_SUCCESS);
  auto locate = xrStruct<XrViewLocateInfo>(XR_TYPE_VIEW_LOCATE_INFO);
  locate.viewConfigurationType = XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO;
  locate.displayTime = state.predictedDisplayTime;
  locate.space = local;
  auto viewState = xrStruct<XrViewState>(XR_TYPE_VIEW_STATE);
  std::vector<XrView> views(2, xrStruct<XrView>(XR_TYPE_VIEW));
  ASSERT_EQ(xr.xrLocateViews(session, &locate, &viewState, 2, &count, views.data()), XR_SUCCESS);

  for (XrSwapchain chain : {color, depth}) {
    uint32_t index = 0;
    ASSERT_EQ(xr.xrAcquireSwapchainImage(chain, nullptr, &index), XR_SUCCESS);
    ASSERT_EQ(xr.xrWaitSwapchainImage(chain, &waitInfo), XR_SUCCESS);
    if (chain == color) {
      GLuint fbo = 0;
      genFramebuffers(1, &fbo);
      bindFramebuffer(GL_FRAMEBUFFER, fbo);
      for (GLint layer = 0; layer < 2; ++layer) {
        framebufferTextureLayer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, images[index].image, 0, layer);
        clearColor(layer == 0 ? 0.f : 0.f, layer == 0 ? 1.f : 0.f, layer == 0 ? 0.f : 1.f, 1.f);
        clear(GL_COLOR_BUFFER_BIT);
        if (layer == 0) {
          enable(GL_SCISSOR_TEST);
          scissor(0, 16, 64, 16);  // GL rows 16..31: the top half
          clearColor(1.f, 0.f, 0.f, 1.f);
          clear(GL_COLOR_BUFFER_BIT);
          disable(GL_SCISSOR_TEST);
        }
      }
      bindFramebuffer(GL_FRAMEBUFFER, 0);
    }
    ASSERT_EQ(xr.xrReleaseSwapchainImage(chain, nullptr), XR_SUCCESS);
  }
  XrCompositionLayerDepthInfoKHR depthInfo[2];
  XrCompositionLayerProjectionView projectionViews[2];
  for (uint32_t eye = 0; eye < 2; ++eye) {
    depthInfo[eye] = xrStruct<XrCompositionLayerDepthInfoKHR>(XR_TYPE_COMPOSITION_LAYER_DEPTH_INFO_KHR);
    depthInfo[eye].subImage = {depth, {{0, 0}, {64, 32}}, eye};
    depthInfo[eye].minDepth = 0;
    depthInfo[eye].maxDepth = 1;
    depthInfo[eye].nearZ = 0.05f;
    depthInfo[eye].farZ = 100;
    projectionViews[eye] = xrStruct<XrCompositionLayerProjectionView>(XR_TYPE_COMPOSITION_LAYER_PROJECTION_VIEW);
    projectionViews[eye].next = &depthInfo[eye];
    projectionViews[eye].pose = views[eye].pose;
    projectionViews[eye].fov = views[eye].fov;
    projectionViews[eye].subImage = {color, {{0, 0}, {64, 32}}, eye};
  }
  auto layer = xrStruct<XrCompositionLayerProjection>(XR_TYPE_COMPOSITION_LAYER_PROJECTION);
  layer.space = local;
  layer.viewCount = 2;
  layer.views = projectionViews;
  const XrCompositionLayerBaseHeader* layers[] = {reinterpret_cast<XrCompositionLayerBaseHeader*>(&layer)};
  auto end = xrStruct<XrFrameEndInfo>(XR_TYPE_FRAME_END_INFO);
  end.displayTime = state.predictedDisplayTime;
  end.environmentBlendMode = XR_ENVIRONMENT_BLEND_MODE_OPAQUE;
  end.layerCount = 1;
  end.layers = layers;
  projectionViews[1].subImage.imageRect.extent.width = 65;
  EXPECT_EQ(xr.xrEndFrame(session, &end), XR_ERROR_SWAPCHAIN_RECT_INVALID);
  projectionViews[1].subImage.imageRect.extent.width = 64;
  end.environmentBlendMode = XR_ENVIRONMENT_BLEND_MODE_ADDITIVE;
  EXPECT_EQ(xr.xrEndFrame(session, &end), XR_ERROR_ENVIRONMENT_BLEND_MODE_UNSUPPORTED);
  end.environmentBlendMode = XR_ENVIRONMENT_BLEND_MODE_OPAQUE;
  ASSERT_EQ(xr.xrEndFrame(session, &end), XR_SUCCESS);

  // The dump: frame 1's two eyes and its line in frames.jsonl.
  int w = 0, h = 0;
  const auto left = vvrt::readPngRgb8((dump / "frame_0001_eye_0.png").string(), w, h);
  ASSERT_EQ(w, 64);
  ASSERT_EQ(h, 32);
  EXPECT_EQ(std::vector<uint8_t>(left.begin(), left.begin() + 3), (std::vector<uint8_t>{255, 0, 0}));  // top row first
  EXPECT_EQ(std::vector<uint8_t>(left.end() - 3, left.end()), (std::vector<uint8_t>{0, 255, 0}));
  const auto right = vvrt::readPngRgb8((dump / "frame_0001_eye_1.png").string(), w, h);
  EXPECT_EQ(std::vector<uint8_t>(right.begin(), right.begin() + 3), (std::vector<uint8_t>{0, 0, 255}));
  std::ifstream lines(dump / "frames.jsonl");
  std::vector<json> frames;
  for (std::string line; std::getline(lines, line);) frames.push_back(json::parse(line));
  ASSERT_EQ(frames.size(), 2u);
  const json& f = frames[1];
  EXPECT_EQ(f["frame"], 1);
  EXPECT_EQ(f["predicted_display_time"], state.predictedDisplayTime);
  EXPECT_EQ(f["layers"][0]["space"], "LOCAL");
  EXPECT_EQ(f["layers"][0]["views"][1]["image_rect"], json({0, 0, 64, 32}));
  EXPECT_EQ(f["layers"][0]["views"][1]["array_index"], 1);
  EXPECT_TRUE(f["layers"][0]["views"][0]["depth"].get<bool>());
  EXPECT_EQ(f["located_views"]["space"], "LOCAL");
  EXPECT_NEAR(f["located_views"]["views"][0]["pose"]["position"][0].get<double>(), -0.032, 1e-6);
  EXPECT_EQ(f["layers"][0]["views"][0]["pose"], f["located_views"]["views"][0]["pose"]);

  EXPECT_EQ(xr.xrDestroySwapchain(color), XR_SUCCESS);
  EXPECT_EQ(xr.xrDestroySwapchain(color), XR_ERROR_HANDLE_INVALID);
  unsetenv("VVRT_XR_DUMP_DIR");
}

// ---- the validation layer, as a control for the hello_xr test -------------------------------

TEST_F(XrRuntimeTest, ValidationLayerReportsMisuseToItsFile) {
  const fs::path log = testDir() / "validation.txt";
  setenv("XR_CORE_VALIDATION_EXPORT_TYPE", "text", 1);
  setenv("XR_CORE_VALIDATION_FILE_NAME", log.c_str(), 1);
  auto info = xrStruct<XrInstanceCreateInfo>(XR_TYPE_INSTANCE_CREATE_INFO);
  std::strcpy(info.applicationInfo.applicationName, "validation-control");
  info.applicationInfo.apiVersion = XR_MAKE_VERSION(1, 0, 0);
  const char* layersList[] = {"XR_APILAYER_LUNARG_core_validation"};
  info.enabledApiLayerCount = 1;
  info.enabledApiLayerNames = layersList;
  Xr xr;
  const XrResult created = XR_PROC(XR_NULL_HANDLE, xrCreateInstance)(&info, &xr.instance);
  unsetenv("XR_CORE_VALIDATION_FILE_NAME");
  unsetenv("XR_CORE_VALIDATION_EXPORT_TYPE");
  if (created == XR_ERROR_API_LAYER_NOT_PRESENT) GTEST_SKIP() << "core validation layer not installed";
  ASSERT_EQ(created, XR_SUCCESS);
  xr.load();
  auto good = xrStruct<XrSystemGetInfo>(XR_TYPE_SYSTEM_GET_INFO);
  good.formFactor = XR_FORM_FACTOR_HEAD_MOUNTED_DISPLAY;
  XrSystemId system = 0;
  EXPECT_EQ(xr.xrGetSystem(xr.instance, &good, &system), XR_SUCCESS);
  auto wrong = xrStruct<XrSystemGetInfo>(XR_TYPE_SESSION_BEGIN_INFO);  // misuse: the layer must complain
  wrong.formFactor = XR_FORM_FACTOR_HEAD_MOUNTED_DISPLAY;
  EXPECT_EQ(xr.xrGetSystem(xr.instance, &wrong, &system), XR_ERROR_VALIDATION_FAILURE);
  xr.xrDestroyInstance(xr.instance);
  xr.instance = XR_NULL_HANDLE;
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  // The strings test_hello_xr.cpp looks for: "[VALID_ERROR | VUID-... | xrFunction]: message".
  EXPECT_NE(text.str().find("VALID_ERROR"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("VUID-XrSystemGetInfo-type-type"), std::string::npos) << text.str();
}
