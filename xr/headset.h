// The OpenXR program (hello_xr's OpenXrProgram, without its graphics plugin): the instance with
// XR_KHR_opengl_enable (and XR_KHR_composition_layer_depth, XR_EXT_debug_utils when offered), the
// HMD system, a GL session on the desktop window's GLX context, a STAGE space (LOCAL when there
// is no stage), the PRIMARY_STEREO views, a colour (and depth) swapchain per eye, the frame loop
// and the session life cycle — in one place, pollEvents()'s switch:
//
//   IDLE → READY          xrBeginSession; frames run from here
//   SYNCHRONIZED, VISIBLE, FOCUSED
//                         recorded (input is read only while FOCUSED)
//   STOPPING              xrEndSession; no more frames
//   LOSS_PENDING          Event::Lost: the owner destroys this Headset (and falls back)
//   EXITING               Event::Exit: the runtime asks the app to end its XR experience
//   instance loss pending Event::Lost
//
// A frame: beginFrame() (xrWaitFrame + xrBeginFrame) ... endFrame(render) (xrLocateViews, each
// eye's images acquired, rendered by the callback, released, xrEndFrame). A begun frame is always
// ended: endFrame submits no layers when the runtime says not to render, when the views are not
// tracked, or when the callback throws (then it rethrows); abandonFrame() ends a begun frame
// that endFrame will not see (the loop stopped between the two). The destructor ends a running
// session (xrRequestExitSession, a bounded wait for STOPPING, xrEndSession) and destroys every
// handle, whatever state it is in.
//
// Every xr* call is checked (xr_check.h): failures throw XrCallError. It makes no GL call: the
// swapchain images are GL textures handed to the callback.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <openxr/openxr.h>

#include "vvrt/engine/gl/glfw_context.h"
#include "vvrt/engine/render/view.h"
#include "vvrt/xr/interaction.h"
#include "vvrt/xr/xr_input.h"

namespace vvrt::xr {

enum class ColourEncoding {
  Srgb,   // GL_SRGB8_ALPHA8 first: the compositor reads our bytes as sRGB, as a monitor does
  Unorm,  // GL_RGBA8 first: the compositor reads them as linear (brighter than the desktop)
};

struct HeadsetOptions {
  std::string applicationName = "VVRT";
  ColourEncoding colour = ColourEncoding::Srgb;
  bool depthLayers = true;     // submit depth when XR_KHR_composition_layer_depth is offered
  glm::ivec2 eyeSize{0};       // 0: the runtime's recommended size
  bool debugMessenger = true;  // XR_EXT_debug_utils messages (loader, layers) to stderr
};

// Why the headset did not start: no runtime (install or select one), no headset (plug it in:
// xrGetSystem may succeed later), or a failure of a call (XrCallError's text).
enum class StartProblem { None, NoRuntime, NoHeadset, Failed };

// What the session runs with, for messages and tests.
struct HeadsetInfo {
  std::string runtime;  // "VVRT test runtime 0.1.0"
  std::string system;   // the system's name
  glm::ivec2 eyeSize{0};
  std::int64_t colourFormat = 0, depthFormat = 0;  // GL internal formats (0: no depth swapchain)
  bool depthLayers = false;
  bool stage = false;  // STAGE space (false: LOCAL)
  XrEnvironmentBlendMode blendMode = XR_ENVIRONMENT_BLEND_MODE_OPAQUE;
  std::string describe() const;  // one line
};

// One eye of one frame, for the render callback: its view (pose and field of view in the
// world) and this frame's swapchain images (GL texture names; depth 0 without depth layers).
struct EyeImage {
  int eye = 0;
  engine::View view;
  XrPosef pose{};  // what was located and is submitted
  XrFovf fov{};
  std::uint32_t colourTexture = 0, depthTexture = 0;
  glm::ivec2 size{0};
};

class Headset {
 public:
  enum class Event { None, Exit, Lost };
  // After Event::Lost: what was lost, for the message ("XR_SESSION_STATE_LOSS_PENDING",
  // "XR_TYPE_EVENT_DATA_INSTANCE_LOSS_PENDING").
  const std::string& lossReason() const { return lossReason_; }
  // The runtime failed or the session or instance is gone (a call returned
  // XR_ERROR_RUNTIME_FAILURE, _SESSION_LOST or _INSTANCE_LOST): destruction then skips the exit
  // request and xrEndSession, which could only fail too, and only destroys the handles.
  void markLost() { lost_ = true; }

  // Step 1: the instance (and the debug messenger). Throws XrCallError; `problem` says whether
  // that is "no runtime" (the loader found none, or it has no XR_KHR_opengl_enable).
  static std::unique_ptr<Headset> createInstance(const HeadsetOptions& options, StartProblem& problem);
  ~Headset();
  Headset(const Headset&) = delete;
  Headset& operator=(const Headset&) = delete;

  // Step 2: the HMD system. False while the runtime says the form factor is unavailable (no
  // headset connected yet: ask again later); throws for anything else.
  bool findSystem();
  // Step 3: the session on the window's GL context, its space, swapchains and input.
  // `glVersion` is the context's (major·100 + minor·10) for the graphics requirements check.
  void createSession(const gl::GlxHandles& glx, int glVersion);

  // Drains the event queue and runs the life cycle (the switch above).
  Event pollEvents();
  bool running() const { return running_; }  // between xrBeginSession and xrEndSession
  bool focused() const { return state_ == XR_SESSION_STATE_FOCUSED; }
  XrSessionState state() const { return state_; }

  // xrWaitFrame + xrBeginFrame when running; false (nothing begun) otherwise.
  bool beginFrame();
  bool frameBegun() const { return frameBegun_; }
  XrTime predictedDisplayTime() const { return frameState_.predictedDisplayTime; }
  XrDuration predictedDisplayPeriod() const { return frameState_.predictedDisplayPeriod; }
  bool shouldRender() const { return frameState_.shouldRender == XR_TRUE; }

  // This frame's controllers in the world (xr_input.h), at the predicted display time.
  Controllers readControllers();

  using RenderEye = std::function<void(const EyeImage&)>;
  // Renders both eyes through `render` and submits them (or no layers: see the header comment).
  // Returns whether a projection layer was submitted.
  bool endFrame(const RenderEye& render);
  void abandonFrame();

  // Where the tracked space lies in the scene's world (xr_math.h); set by the owner.
  void setWorldFromSpace(const glm::mat4& m) { worldFromSpace_ = m; }
  const glm::mat4& worldFromSpace() const { return worldFromSpace_; }

  const HeadsetInfo& info() const { return info_; }
  ControllerInput* input() { return input_.get(); }
  std::uint64_t framesSubmitted() const { return framesSubmitted_; }
  // Errors the loader or a layer reported through XR_EXT_debug_utils (with the messenger).
  std::uint64_t debugErrors() const;
  // The last eyes located (for the spectator's headset marker); valid after a rendered frame.
  const std::array<engine::View, 2>& lastEyes() const { return lastEyes_; }
  bool haveEyes() const { return haveEyes_; }

 private:
  Headset() = default;
  void destroy();
  XrResult endFrameWith(const std::vector<const XrCompositionLayerBaseHeader*>& layers);
  void createSwapchains();

  HeadsetOptions options_;
  HeadsetInfo info_;
  XrInstance instance_ = XR_NULL_HANDLE;
  XrDebugUtilsMessengerEXT messenger_ = XR_NULL_HANDLE;
  XrSystemId system_ = XR_NULL_SYSTEM_ID;
  XrSession session_ = XR_NULL_HANDLE;
  XrSpace space_ = XR_NULL_HANDLE;
  XrSessionState state_ = XR_SESSION_STATE_UNKNOWN;
  bool running_ = false;
  bool frameBegun_ = false;
  bool lost_ = false;  // LOSS_PENDING or instance loss: destroyed without ending
  std::string lossReason_;
  bool depthExtension_ = false, debugUtilsExtension_ = false;
  XrFrameState frameState_{XR_TYPE_FRAME_STATE, nullptr, 0, 0, XR_FALSE};
  struct Swapchain {
    XrSwapchain handle = XR_NULL_HANDLE;
    std::vector<std::uint32_t> textures;
  };
  std::array<Swapchain, 2> colour_{}, depth_{};
  std::unique_ptr<ControllerInput> input_;
  glm::mat4 worldFromSpace_{1.0f};
  std::uint64_t framesSubmitted_ = 0;
  std::array<engine::View, 2> lastEyes_{};
  bool haveEyes_ = false;
  struct DebugCounter;
  std::unique_ptr<DebugCounter> debug_;
};

}  // namespace vvrt::xr
