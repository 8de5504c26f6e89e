// The OpenXR instance, system, session, swapchains, frame loop and life cycle (headset.h).
#include "vvrt/xr/headset.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <sstream>
#include <thread>

#include "vvrt/xr/xr_check.h"
#include "vvrt/xr/xr_math.h"
#include "vvrt/xr/xr_platform.h"  // first: the X11/GLX types of the Xlib + OpenGL binding

namespace vvrt::xr {

namespace {
// GL internal formats (glext.h values; xr/ names them, engine/gl uses them).
constexpr std::int64_t kSrgb8Alpha8 = 0x8C43, kRgba8 = 0x8058;
constexpr std::int64_t kDepth24 = 0x81A6, kDepth32F = 0x8CAC, kDepth16 = 0x81A5, kDepth24Stencil8 = 0x88F0;

std::string formatName(std::int64_t f) {
  switch (f) {
    case kSrgb8Alpha8: return "GL_SRGB8_ALPHA8";
    case kRgba8: return "GL_RGBA8";
    case kDepth24: return "GL_DEPTH_COMPONENT24";
    case kDepth32F: return "GL_DEPTH_COMPONENT32F";
    case kDepth16: return "GL_DEPTH_COMPONENT16";
    case kDepth24Stencil8: return "GL_DEPTH24_STENCIL8";
    case 0: return "none";
    default: {
      std::ostringstream os;
      os << "GL format 0x" << std::hex << f;
      return os.str();
    }
  }
}

std::string versionText(XrVersion v) {
  return std::to_string(XR_VERSION_MAJOR(v)) + "." + std::to_string(XR_VERSION_MINOR(v)) + "." +
         std::to_string(XR_VERSION_PATCH(v));
}

bool loaderCannotFindRuntime(XrResult r) {
  // What the loader answers when XR_RUNTIME_JSON / active_runtime.json is missing or broken, or
  // the runtime library does not load.
  return r == XR_ERROR_RUNTIME_UNAVAILABLE || r == XR_ERROR_RUNTIME_FAILURE || r == XR_ERROR_INSTANCE_LOST ||
         r == XR_ERROR_FILE_ACCESS_ERROR || r == XR_ERROR_FILE_CONTENTS_INVALID ||
         r == XR_ERROR_INITIALIZATION_FAILED || r == XR_ERROR_API_VERSION_UNSUPPORTED;
}

template <class F>
F instanceFunction(XrInstance instance, const char* name) {
  PFN_xrVoidFunction f = nullptr;
  VVRT_XR(xrGetInstanceProcAddr(instance, name, &f));
  return reinterpret_cast<F>(f);
}
}  // namespace

std::string HeadsetInfo::describe() const {
  std::ostringstream os;
  os << runtime << ", " << system << ", 2 eyes of " << eyeSize.x << "x" << eyeSize.y << " " << formatName(colourFormat)
     << ", depth layers " << (depthLayers ? "on (" + formatName(depthFormat) + ")" : std::string("off")) << ", "
     << (stage ? "STAGE" : "LOCAL") << " space";
  return os.str();
}

// XR_EXT_debug_utils: the loader's and the layers' messages (the core validation layer's
// errors among them) to stderr, errors counted for tests.
struct Headset::DebugCounter {
  std::atomic<std::uint64_t> errors{0};
  static XrBool32 XRAPI_CALL callback(XrDebugUtilsMessageSeverityFlagsEXT severity, XrDebugUtilsMessageTypeFlagsEXT,
                                      const XrDebugUtilsMessengerCallbackDataEXT* data, void* user) {
    auto* self = static_cast<DebugCounter*>(user);
    const bool error = (severity & XR_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) != 0;
    if (error) ++self->errors;
    std::cerr << "vvrt: OpenXR " << (error ? "error" : "warning") << ": "
              << (data && data->functionName ? data->functionName : "") << ": "
              << (data && data->message ? data->message : "") << "\n";
    return XR_FALSE;
  }
};

std::uint64_t Headset::debugErrors() const { return debug_ ? debug_->errors.load() : 0; }

std::unique_ptr<Headset> Headset::createInstance(const HeadsetOptions& options, StartProblem& problem) {
  problem = StartProblem::Failed;
  // The loader prints its own errors to stderr (four lines for a missing runtime); our one line
  // says what matters. XR_LOADER_DEBUG set by the user (error, warn, info, verbose) wins.
  setenv("XR_LOADER_DEBUG", "none", 0);
  std::unique_ptr<Headset> h(new Headset());
  h->options_ = options;
  // 1. What the runtime offers (the loader finds the runtime here: its failure is "no runtime").
  std::uint32_t count = 0;
  try {
    VVRT_XR(xrEnumerateInstanceExtensionProperties(nullptr, 0, &count, nullptr));
  } catch (const XrCallError& e) {
    if (loaderCannotFindRuntime(e.result())) problem = StartProblem::NoRuntime;
    throw;
  }
  std::vector<XrExtensionProperties> offered(count, {XR_TYPE_EXTENSION_PROPERTIES});
  VVRT_XR(xrEnumerateInstanceExtensionProperties(nullptr, count, &count, offered.data()));
  auto has = [&](const char* name) {
    return std::any_of(offered.begin(), offered.end(),
                       [&](const XrExtensionProperties& e) { return std::strcmp(e.extensionName, name) == 0; });
  };
  if (!has(XR_KHR_OPENGL_ENABLE_EXTENSION_NAME)) {
    problem = StartProblem::NoRuntime;
    throw XrCallError(XR_ERROR_EXTENSION_NOT_PRESENT,
                      "xrEnumerateInstanceExtensionProperties (no XR_KHR_opengl_enable)", "xr/headset.cpp");
  }
  std::vector<const char*> enabled{XR_KHR_OPENGL_ENABLE_EXTENSION_NAME};
  h->depthExtension_ = has(XR_KHR_COMPOSITION_LAYER_DEPTH_EXTENSION_NAME);
  if (h->depthExtension_) enabled.push_back(XR_KHR_COMPOSITION_LAYER_DEPTH_EXTENSION_NAME);
  h->debugUtilsExtension_ = options.debugMessenger && has(XR_EXT_DEBUG_UTILS_EXTENSION_NAME);
  if (h->debugUtilsExtension_) enabled.push_back(XR_EXT_DEBUG_UTILS_EXTENSION_NAME);

  // 2. The instance.
  XrInstanceCreateInfo info{XR_TYPE_INSTANCE_CREATE_INFO};
  std::strncpy(info.applicationInfo.applicationName, options.applicationName.c_str(), XR_MAX_APPLICATION_NAME_SIZE - 1);
  info.applicationInfo.applicationVersion = 1;
  std::strcpy(info.applicationInfo.engineName, "vvrt engine");
  info.applicationInfo.apiVersion = XR_MAKE_VERSION(1, 0, 0);  // what Debian's 1.0.20 loader and headers speak
  info.enabledExtensionCount = std::uint32_t(enabled.size());
  info.enabledExtensionNames = enabled.data();
  try {
    VVRT_XR(xrCreateInstance(&info, &h->instance_));
  } catch (const XrCallError& e) {
    if (loaderCannotFindRuntime(e.result())) problem = StartProblem::NoRuntime;
    throw;
  }
  problem = StartProblem::Failed;
  XrInstanceProperties properties{XR_TYPE_INSTANCE_PROPERTIES};
  VVRT_XR(xrGetInstanceProperties(h->instance_, &properties));
  h->info_.runtime = std::string(properties.runtimeName) + " " + versionText(properties.runtimeVersion);

  // 3. Messages from the loader and the layers.
  if (h->debugUtilsExtension_) {
    h->debug_ = std::make_unique<DebugCounter>();
    XrDebugUtilsMessengerCreateInfoEXT m{XR_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    m.messageSeverities =
        XR_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | XR_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    m.messageTypes = XR_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | XR_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                     XR_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT | XR_DEBUG_UTILS_MESSAGE_TYPE_CONFORMANCE_BIT_EXT;
    m.userCallback = &DebugCounter::callback;
    m.userData = h->debug_.get();
    auto create = instanceFunction<PFN_xrCreateDebugUtilsMessengerEXT>(h->instance_, "xrCreateDebugUtilsMessengerEXT");
    VVRT_XR(create(h->instance_, &m, &h->messenger_));
  }
  problem = StartProblem::None;
  return h;
}

bool Headset::findSystem() {
  XrSystemGetInfo get{XR_TYPE_SYSTEM_GET_INFO};
  get.formFactor = XR_FORM_FACTOR_HEAD_MOUNTED_DISPLAY;
  const XrResult r = xrGetSystem(instance_, &get, &system_);
  if (r == XR_ERROR_FORM_FACTOR_UNAVAILABLE) return false;  // not connected (yet): §5.1 allows asking again
  VVRT_XR(r);
  XrSystemProperties properties{XR_TYPE_SYSTEM_PROPERTIES};
  VVRT_XR(xrGetSystemProperties(instance_, system_, &properties));
  info_.system = properties.systemName;
  // The stereo view configuration, and how the display blends (opaque for a VR headset).
  std::uint32_t count = 0;
  VVRT_XR(xrEnumerateViewConfigurations(instance_, system_, 0, &count, nullptr));
  std::vector<XrViewConfigurationType> types(count);
  VVRT_XR(xrEnumerateViewConfigurations(instance_, system_, count, &count, types.data()));
  if (std::find(types.begin(), types.end(), XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO) == types.end()) {
    throw XrCallError(XR_ERROR_VIEW_CONFIGURATION_TYPE_UNSUPPORTED, "xrEnumerateViewConfigurations (no PRIMARY_STEREO)",
                      "xr/headset.cpp");
  }
  VVRT_XR(xrEnumerateEnvironmentBlendModes(instance_, system_, XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO, 0, &count,
                                           nullptr));
  std::vector<XrEnvironmentBlendMode> modes(count);
  VVRT_XR(xrEnumerateEnvironmentBlendModes(instance_, system_, XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO, count, &count,
                                           modes.data()));
  if (modes.empty())
    throw XrCallError(XR_ERROR_RUNTIME_FAILURE, "xrEnumerateEnvironmentBlendModes (none)", "xr/headset.cpp");
  info_.blendMode = modes[0];  // the runtime's preferred mode comes first (§10.5.1)
  return true;
}

void Headset::createSession(const gl::GlxHandles& glx, int glVersion) {
  // 1. The GL requirements must be queried before xrCreateSession (XR_KHR_opengl_enable).
  auto requirementsOf =
      instanceFunction<PFN_xrGetOpenGLGraphicsRequirementsKHR>(instance_, "xrGetOpenGLGraphicsRequirementsKHR");
  XrGraphicsRequirementsOpenGLKHR requirements{XR_TYPE_GRAPHICS_REQUIREMENTS_OPENGL_KHR};
  VVRT_XR(requirementsOf(instance_, system_, &requirements));
  const XrVersion have = XR_MAKE_VERSION(glVersion / 100, (glVersion / 10) % 10, 0);
  if (have < requirements.minApiVersionSupported) {
    throw XrCallError(XR_ERROR_GRAPHICS_DEVICE_INVALID,
                      "xrGetOpenGLGraphicsRequirementsKHR (the runtime needs OpenGL " +
                          versionText(requirements.minApiVersionSupported) + ", the window has " + versionText(have) +
                          ")",
                      "xr/headset.cpp");
  }
  // 2. The session on the window's GLX context.
  XrGraphicsBindingOpenGLXlibKHR binding{XR_TYPE_GRAPHICS_BINDING_OPENGL_XLIB_KHR};
  binding.xDisplay = static_cast<Display*>(glx.display);
  binding.visualid = glx.visualId;
  binding.glxFBConfig = static_cast<GLXFBConfig>(glx.fbConfig);
  binding.glxDrawable = static_cast<GLXDrawable>(glx.drawable);
  binding.glxContext = static_cast<GLXContext>(glx.context);
  XrSessionCreateInfo info{XR_TYPE_SESSION_CREATE_INFO};
  info.next = &binding;
  info.systemId = system_;
  VVRT_XR(xrCreateSession(instance_, &info, &session_));
  state_ = XR_SESSION_STATE_IDLE;
  // 3. The space frames are located in: the stage (floor level, room scale), else local.
  std::uint32_t count = 0;
  VVRT_XR(xrEnumerateReferenceSpaces(session_, 0, &count, nullptr));
  std::vector<XrReferenceSpaceType> spaces(count);
  VVRT_XR(xrEnumerateReferenceSpaces(session_, count, &count, spaces.data()));
  info_.stage = std::find(spaces.begin(), spaces.end(), XR_REFERENCE_SPACE_TYPE_STAGE) != spaces.end();
  XrReferenceSpaceCreateInfo spaceInfo{XR_TYPE_REFERENCE_SPACE_CREATE_INFO};
  spaceInfo.referenceSpaceType = info_.stage ? XR_REFERENCE_SPACE_TYPE_STAGE : XR_REFERENCE_SPACE_TYPE_LOCAL;
  spaceInfo.poseInReferenceSpace.orientation.w = 1.0f;
  VVRT_XR(xrCreateReferenceSpace(session_, &spaceInfo, &space_));
  // 4. Swapchains, then the controllers.
  createSwapchains();
  input_ = std::make_unique<ControllerInput>(instance_);
  input_->attach(session_);
}

void Headset::createSwapchains() {
  std::uint32_t count = 0;
  VVRT_XR(xrEnumerateViewConfigurationViews(instance_, system_, XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO, 0, &count,
                                            nullptr));
  std::vector<XrViewConfigurationView> views(count, {XR_TYPE_VIEW_CONFIGURATION_VIEW});
  VVRT_XR(xrEnumerateViewConfigurationViews(instance_, system_, XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO, count,
                                            &count, views.data()));
  if (views.size() != 2) {
    throw XrCallError(XR_ERROR_VIEW_CONFIGURATION_TYPE_UNSUPPORTED,
                      "xrEnumerateViewConfigurationViews (" + std::to_string(views.size()) + " views, not 2)",
                      "xr/headset.cpp");
  }
  glm::ivec2 size(int(views[0].recommendedImageRectWidth), int(views[0].recommendedImageRectHeight));
  if (options_.eyeSize.x > 0 && options_.eyeSize.y > 0) size = options_.eyeSize;
  size = glm::clamp(size, glm::ivec2(1), glm::ivec2(int(views[0].maxImageRectWidth), int(views[0].maxImageRectHeight)));
  info_.eyeSize = size;

  // Formats. Colour: the engine writes display-ready 8-bit values (what its PNGs hold and a
  // monitor shows). In an sRGB swapchain with GL_FRAMEBUFFER_SRGB off those bytes are stored as
  // they are and the compositor decodes them as sRGB — as the monitor does — so the headset
  // shows what the desktop shows; in GL_RGBA8 the same bytes would be read as linear and look
  // washed out. Either way the submitted bytes equal the engine's render.
  VVRT_XR(xrEnumerateSwapchainFormats(session_, 0, &count, nullptr));
  std::vector<std::int64_t> formats(count);
  VVRT_XR(xrEnumerateSwapchainFormats(session_, count, &count, formats.data()));
  auto offered = [&](std::int64_t f) { return std::find(formats.begin(), formats.end(), f) != formats.end(); };
  const std::int64_t colourOrder[2][2] = {{kSrgb8Alpha8, kRgba8}, {kRgba8, kSrgb8Alpha8}};
  info_.colourFormat = 0;
  for (std::int64_t f : colourOrder[options_.colour == ColourEncoding::Srgb ? 0 : 1]) {
    if (info_.colourFormat == 0 && offered(f)) info_.colourFormat = f;
  }
  if (info_.colourFormat == 0) {
    throw XrCallError(XR_ERROR_SWAPCHAIN_FORMAT_UNSUPPORTED,
                      "xrEnumerateSwapchainFormats (neither GL_SRGB8_ALPHA8 nor GL_RGBA8)", "xr/headset.cpp");
  }
  info_.depthFormat = 0;
  if (depthExtension_ && options_.depthLayers) {
    for (std::int64_t f : {kDepth24, kDepth32F, kDepth24Stencil8, kDepth16}) {
      if (info_.depthFormat == 0 && offered(f)) info_.depthFormat = f;
    }
  }
  info_.depthLayers = info_.depthFormat != 0;

  auto create = [&](std::int64_t format, XrSwapchainUsageFlags usage, Swapchain& out) {
    XrSwapchainCreateInfo sc{XR_TYPE_SWAPCHAIN_CREATE_INFO};
    sc.usageFlags = usage;
    sc.format = format;
    sc.sampleCount = 1;
    sc.width = std::uint32_t(size.x);
    sc.height = std::uint32_t(size.y);
    sc.faceCount = 1;
    sc.arraySize = 1;
    sc.mipCount = 1;
    VVRT_XR(xrCreateSwapchain(session_, &sc, &out.handle));
    std::uint32_t n = 0;
    VVRT_XR(xrEnumerateSwapchainImages(out.handle, 0, &n, nullptr));
    std::vector<XrSwapchainImageOpenGLKHR> images(n, {XR_TYPE_SWAPCHAIN_IMAGE_OPENGL_KHR});
    VVRT_XR(
        xrEnumerateSwapchainImages(out.handle, n, &n, reinterpret_cast<XrSwapchainImageBaseHeader*>(images.data())));
    out.textures.clear();
    for (const auto& image : images) out.textures.push_back(image.image);
  };
  for (std::size_t eye = 0; eye < 2; ++eye) {
    create(info_.colourFormat, XR_SWAPCHAIN_USAGE_COLOR_ATTACHMENT_BIT | XR_SWAPCHAIN_USAGE_SAMPLED_BIT, colour_[eye]);
    if (info_.depthLayers) create(info_.depthFormat, XR_SWAPCHAIN_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, depth_[eye]);
  }
}

Headset::Event Headset::pollEvents() {
  Event result = Event::None;
  while (true) {
    XrEventDataBuffer event{XR_TYPE_EVENT_DATA_BUFFER};
    const XrResult r = VVRT_XR(xrPollEvent(instance_, &event));
    if (r == XR_EVENT_UNAVAILABLE) break;
    switch (event.type) {
      case XR_TYPE_EVENT_DATA_SESSION_STATE_CHANGED: {
        const auto& changed = reinterpret_cast<const XrEventDataSessionStateChanged&>(event);
        state_ = changed.state;
        // The life cycle (spec §9.3), all of it.
        switch (state_) {
          case XR_SESSION_STATE_READY: {
            XrSessionBeginInfo begin{XR_TYPE_SESSION_BEGIN_INFO};
            begin.primaryViewConfigurationType = XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO;
            VVRT_XR(xrBeginSession(session_, &begin));
            running_ = true;
            break;
          }
          case XR_SESSION_STATE_STOPPING:
            VVRT_XR(xrEndSession(session_));
            running_ = false;
            break;
          case XR_SESSION_STATE_LOSS_PENDING:
            // The session is going (§9.3.2): destroy it, no xrEndSession or exit request.
            lost_ = true;
            lossReason_ = "XR_SESSION_STATE_LOSS_PENDING";
            result = Event::Lost;
            break;
          case XR_SESSION_STATE_EXITING:
            if (result == Event::None) result = Event::Exit;
            break;
          default:  // IDLE, SYNCHRONIZED, VISIBLE, FOCUSED: recorded above
            break;
        }
        break;
      }
      case XR_TYPE_EVENT_DATA_INSTANCE_LOSS_PENDING:
        lost_ = true;
        lossReason_ = "XR_TYPE_EVENT_DATA_INSTANCE_LOSS_PENDING: the runtime is going away";
        result = Event::Lost;
        break;
      case XR_TYPE_EVENT_DATA_INTERACTION_PROFILE_CHANGED:
        if (input_) std::cerr << "vvrt: OpenXR controllers: " << input_->currentProfiles() << "\n";
        break;
      case XR_TYPE_EVENT_DATA_EVENTS_LOST:
        std::cerr << "vvrt: OpenXR: the runtime dropped "
                  << reinterpret_cast<const XrEventDataEventsLost&>(event).lostEventCount << " events\n";
        break;
      default:  // reference space changes and others: nothing to do
        break;
    }
  }
  return result;
}

bool Headset::beginFrame() {
  if (!running_ || frameBegun_) return frameBegun_;
  XrFrameWaitInfo wait{XR_TYPE_FRAME_WAIT_INFO};
  frameState_ = {XR_TYPE_FRAME_STATE};
  VVRT_XR(xrWaitFrame(session_, &wait, &frameState_));
  XrFrameBeginInfo begin{XR_TYPE_FRAME_BEGIN_INFO};
  VVRT_XR(xrBeginFrame(session_, &begin));  // XR_FRAME_DISCARDED (a success) needs nothing
  frameBegun_ = true;
  return true;
}

Controllers Headset::readControllers() {
  if (!frameBegun_ || !input_) return {};
  return input_->read(space_, frameState_.predictedDisplayTime, worldFromSpace_, focused());
}

XrResult Headset::endFrameWith(const std::vector<const XrCompositionLayerBaseHeader*>& layers) {
  XrFrameEndInfo end{XR_TYPE_FRAME_END_INFO};
  end.displayTime = frameState_.predictedDisplayTime;
  end.environmentBlendMode = info_.blendMode;
  end.layerCount = std::uint32_t(layers.size());
  end.layers = layers.empty() ? nullptr : layers.data();
  frameBegun_ = false;  // whatever xrEndFrame answers, this frame is over
  return VVRT_XR(xrEndFrame(session_, &end));
}

void Headset::abandonFrame() {
  if (frameBegun_) endFrameWith({});
}

bool Headset::endFrame(const RenderEye& render) {
  if (!frameBegun_) return false;
  std::array<XrCompositionLayerProjectionView, 2> projectionViews{};
  std::array<XrCompositionLayerDepthInfoKHR, 2> depthInfos{};
  XrCompositionLayerProjection layer{XR_TYPE_COMPOSITION_LAYER_PROJECTION};
  // Images acquired and waited this frame, released whatever happens.
  std::vector<XrSwapchain> held;
  auto releaseHeld = [&] {
    for (XrSwapchain sc : held) {
      XrSwapchainImageReleaseInfo release{XR_TYPE_SWAPCHAIN_IMAGE_RELEASE_INFO};
      xrReleaseSwapchainImage(sc, &release);  // best effort on the error path
    }
    held.clear();
  };
  bool submit = false;
  try {
    if (shouldRender()) {
      // 1. Where the eyes are at the predicted display time.
      XrViewLocateInfo locate{XR_TYPE_VIEW_LOCATE_INFO};
      locate.viewConfigurationType = XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO;
      locate.displayTime = frameState_.predictedDisplayTime;
      locate.space = space_;
      XrViewState viewState{XR_TYPE_VIEW_STATE};
      std::array<XrView, 2> views{XrView{XR_TYPE_VIEW}, XrView{XR_TYPE_VIEW}};
      std::uint32_t count = 0;
      VVRT_XR(xrLocateViews(session_, &locate, &viewState, 2, &count, views.data()));
      constexpr XrViewStateFlags kValid = XR_VIEW_STATE_POSITION_VALID_BIT | XR_VIEW_STATE_ORIENTATION_VALID_BIT;
      submit = count == 2 && (viewState.viewStateFlags & kValid) == kValid;  // untracked: no layer (§10.5)
      for (std::size_t eye = 0; submit && eye < 2; ++eye) {
        // 2. This eye's images: acquire, wait, render, release.
        auto acquire = [&](Swapchain& sc) -> std::uint32_t {
          XrSwapchainImageAcquireInfo acquireInfo{XR_TYPE_SWAPCHAIN_IMAGE_ACQUIRE_INFO};
          std::uint32_t index = 0;
          VVRT_XR(xrAcquireSwapchainImage(sc.handle, &acquireInfo, &index));
          XrSwapchainImageWaitInfo waitInfo{XR_TYPE_SWAPCHAIN_IMAGE_WAIT_INFO};
          waitInfo.timeout = 1'000'000'000;  // 1 s: a compositor that holds an image longer is broken
          if (VVRT_XR(xrWaitSwapchainImage(sc.handle, &waitInfo)) == XR_TIMEOUT_EXPIRED) {
            throw XrCallError(XR_TIMEOUT_EXPIRED, "xrWaitSwapchainImage",
                              "xr/headset.cpp (eye " + std::to_string(eye) + ")");
          }
          held.push_back(sc.handle);
          if (index >= sc.textures.size()) {
            throw XrCallError(XR_ERROR_RUNTIME_FAILURE, "xrAcquireSwapchainImage (index out of range)",
                              "xr/headset.cpp");
          }
          return sc.textures[index];
        };
        EyeImage image;
        image.eye = int(eye);
        image.pose = views[eye].pose;
        image.fov = views[eye].fov;
        image.size = info_.eyeSize;
        image.view = eyeView(views[eye].pose, views[eye].fov, info_.eyeSize, worldFromSpace_);
        image.colourTexture = acquire(colour_[eye]);
        if (info_.depthLayers) image.depthTexture = acquire(depth_[eye]);
        render(image);
        lastEyes_[eye] = image.view;
        releaseHeld();
        // 3. The layer's view: the pose and field of view it was rendered with.
        XrCompositionLayerProjectionView& pv = projectionViews[eye];
        pv = {XR_TYPE_COMPOSITION_LAYER_PROJECTION_VIEW};
        pv.pose = views[eye].pose;
        pv.fov = views[eye].fov;
        pv.subImage.swapchain = colour_[eye].handle;
        pv.subImage.imageRect = {{0, 0}, {info_.eyeSize.x, info_.eyeSize.y}};
        pv.subImage.imageArrayIndex = 0;
        if (info_.depthLayers) {
          XrCompositionLayerDepthInfoKHR& d = depthInfos[eye];
          d = {XR_TYPE_COMPOSITION_LAYER_DEPTH_INFO_KHR};
          d.subImage.swapchain = depth_[eye].handle;
          d.subImage.imageRect = pv.subImage.imageRect;
          d.minDepth = 0.0f;  // glDepthRange's default [0, 1]
          d.maxDepth = 1.0f;
          d.nearZ = kEyeNear;
          d.farZ = kEyeFar;
          pv.next = &d;
        }
      }
      haveEyes_ = haveEyes_ || submit;
    }
  } catch (...) {
    releaseHeld();
    try {
      endFrameWith({});
    } catch (const XrCallError& e) {
      std::cerr << "vvrt: OpenXR: " << e.what() << " (ending a frame after a failure)\n";
    }
    throw;
  }
  std::vector<const XrCompositionLayerBaseHeader*> layers;
  if (submit) {
    layer.space = space_;
    layer.viewCount = 2;
    layer.views = projectionViews.data();
    layers.push_back(reinterpret_cast<const XrCompositionLayerBaseHeader*>(&layer));
  }
  endFrameWith(layers);
  if (submit) ++framesSubmitted_;
  return submit;
}

void Headset::destroy() {
  auto attempt = [](const char* what, auto&& f) {
    try {
      f();
    } catch (const XrCallError& e) {
      std::cerr << "vvrt: OpenXR: " << e.what() << " (while " << what << ")\n";
    }
  };
  // 1. A begun frame is ended.
  attempt("ending the last frame", [&] { abandonFrame(); });
  // 2. A running session is asked to stop and ended when the runtime says STOPPING; empty frames
  //    keep it going meanwhile. Bounded: after a second it is destroyed as it is (allowed, §9.2).
  if (running_ && !lost_ && session_ != XR_NULL_HANDLE) {
    attempt("ending the session", [&] {
      VVRT_XR(xrRequestExitSession(session_));
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(1);
      while (running_ && std::chrono::steady_clock::now() < deadline) {
        XrEventDataBuffer event{XR_TYPE_EVENT_DATA_BUFFER};
        const XrResult r = VVRT_XR(xrPollEvent(instance_, &event));
        if (r == XR_SUCCESS && event.type == XR_TYPE_EVENT_DATA_SESSION_STATE_CHANGED) {
          state_ = reinterpret_cast<const XrEventDataSessionStateChanged&>(event).state;
          if (state_ == XR_SESSION_STATE_STOPPING) {
            VVRT_XR(xrEndSession(session_));
            running_ = false;
          } else if (state_ == XR_SESSION_STATE_LOSS_PENDING || state_ == XR_SESSION_STATE_EXITING) {
            break;
          }
          continue;
        }
        if (r == XR_EVENT_UNAVAILABLE) {
          beginFrame();
          abandonFrame();
        }
      }
    });
  }
  // 3. Every handle, children first.
  input_.reset();
  for (std::size_t eye = 0; eye < 2; ++eye) {
    for (Swapchain* sc : {&colour_[eye], &depth_[eye]}) {
      if (sc->handle != XR_NULL_HANDLE) xrDestroySwapchain(sc->handle);
      sc->handle = XR_NULL_HANDLE;
    }
  }
  if (space_ != XR_NULL_HANDLE) xrDestroySpace(space_);
  if (session_ != XR_NULL_HANDLE) xrDestroySession(session_);
  space_ = XR_NULL_HANDLE;
  session_ = XR_NULL_HANDLE;
  running_ = false;
  if (messenger_ != XR_NULL_HANDLE) {
    attempt("destroying the debug messenger", [&] {
      instanceFunction<PFN_xrDestroyDebugUtilsMessengerEXT>(instance_, "xrDestroyDebugUtilsMessengerEXT")(messenger_);
    });
    messenger_ = XR_NULL_HANDLE;
  }
  if (instance_ != XR_NULL_HANDLE) xrDestroyInstance(instance_);
  instance_ = XR_NULL_HANDLE;
}

Headset::~Headset() { destroy(); }

}  // namespace vvrt::xr
