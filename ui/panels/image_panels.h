// The state of the panels in image_panels.cpp: Render Image (its worker, size, result, texture,
// zoom, PNG path) and Performance (the frame time, the samples-per-ray estimate, the error
// measurement's worker and last result).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include <glm/glm.hpp>

#include "vvrt/engine/gl/texture2d.h"
#include "vvrt/raycast/image.h"
#include "vvrt/raycast/tracer.h"
#include "vvrt/ui/background_task.h"

namespace vvrt::ui {

struct RenderedImage {
  Image image;
  RenderStats stats;
};

struct RenderImagePanelState {
  BackgroundTask<RenderedImage> task;
  glm::ivec2 size{400, 400};
  bool fromVirtualCamera = true;
  Image image;  // the last finished render
  RenderStats stats;
  gl::Texture2D texture;      // the image as the panel draws it
  bool textureDirty = false;  // a new image waits for upload (on the UI thread, with GL current)
  float zoom = 1.0f;
  std::string path = "vvrt_render.png";
  std::uint64_t imagesRendered = 0;
};

// "Measure error": the image at the current settings against a converged reference.
struct ErrorMeasurement {
  ImageError error;
  double testMs = 0, referenceMs = 0;
  float referenceStep = 0;
  glm::ivec2 size{0};
};

struct PerformancePanelState {
  BackgroundTask<ErrorMeasurement> errorTask;
  std::optional<ErrorMeasurement> lastError;
  double smoothedFrameMs = 0;
  double traceMs = 0;  // the last re-trace of the virtual screen's records
  std::uint64_t seenTraceCount = 0;
  // Samples per ray of the live view, estimated from a small CPU trace; redone when the key (the
  // settings, TF, volume and eye) changed and the estimate is old enough.
  double samplesPerRay = 0;
  std::uint64_t estimateKey = 0;
  double estimateAge = 1e9;
};

}  // namespace vvrt::ui
