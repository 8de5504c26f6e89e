// Render Image (the CPU tracer at a chosen size on the worker, with progress and cancel, shown
// zoomable, saved as PNG) and Performance (frame time, samples per second, and on request the
// error of the image at the current settings against a converged reference).
#include <algorithm>
#include <chrono>
#include <cmath>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "vvrt/engine/session/live_scene.h"
#include "vvrt/engine/session/quality_controller.h"
#include "vvrt/raycast/macro_cells.h"
#include "vvrt/ui/panels/panel_util.h"
#include "vvrt/ui/teaching_ui.h"

namespace vvrt::ui {

namespace {

// The converged reference: a tenth of a voxel between samples, opacity correction on (it is
// what makes the step size not matter as step → 0, RENDERING.md §8), no early termination.
RenderSettings convergedSettings(RenderSettings s) {
  s.stepVoxels = std::min(0.1f, s.stepVoxels);
  s.opacityCorrection = true;
  s.earlyTermination = false;
  s.jitter = false;
  return s;
}

}  // namespace

void TeachingUi::renderImagePanel(UiFrame& frame) {
  engine::TeachingSession& s = frame.live.session;
  ImGui::TextWrapped("A full image with the CPU reference tracer, %s per pixel, as the small screen does it.",
                     s.scene().virtualScreen.supersample == 1   ? "one ray"
                     : s.scene().virtualScreen.supersample == 2 ? "2×2 rays"
                                                                : "3×3 rays");
  ImGui::SetNextItemWidth(160);
  ImGui::InputInt2("Size W×H", &renderImage_.size.x);
  note("Image/Size");
  tip("The image's width and height in pixels (1–4096): one ray each.");
  renderImage_.size = glm::clamp(renderImage_.size, glm::ivec2(1), glm::ivec2(4096));
  ImGui::Checkbox("From the virtual camera", &renderImage_.fromVirtualCamera);
  note("Image/From the virtual camera");
  helpMarker("On: what the virtual camera sees, at the size above. Off: from your (observer) view instead.");
  const bool running = renderImage_.task.active();
  ImGui::BeginDisabled(running);
  if (ImGui::Button("Render Image")) {
    const std::shared_ptr<const Volume> volume = s.volumePtr();
    Scene scene = s.scene();
    // "Fine picture" (Ray caster tab) holds for the image as for the live view.
    if (frame.live.pictureStepVoxels > 0.0f) scene.render.stepVoxels = frame.live.pictureStepVoxels;
    const Camera camera = renderImage_.fromVirtualCamera || !frame.orbit ? scene.virtualScreen.camera : scene.camera;
    const glm::ivec2 size = renderImage_.size;
    renderImage_.task.start(
        [volume, scene, camera, size](const std::function<void(float)>& progress, const std::atomic<bool>& cancel) {
          const Tracer tracer(*volume, scene.transferFunction, scene.render, scene.model);
          ImageRenderOptions o;
          o.cancel = &cancel;
          o.progress = progress;
          o.supersample = scene.virtualScreen.supersample;  // as the small screen does it
          RenderedImage r;
          r.image = tracer.render(camera, size.x, size.y, o, &r.stats);
          return r;
        });
  }
  note("Image/Render");
  tip("Trace every pixel with the CPU reference tracer on a worker (the window stays live).");
  ImGui::EndDisabled();
  if (running) {
    ImGui::SameLine();
    ImGui::ProgressBar(renderImage_.task.progress(), ImVec2(-70, 0));
    ImGui::SameLine();
    if (ImGui::Button("Cancel##render")) renderImage_.task.cancel();
    tip("Stop rendering; the last image stays.");
    note("Image/Cancel");
  }
  if (renderImage_.textureDirty && renderImage_.image.width > 0) {
    renderImage_.texture.uploadRgb8({renderImage_.image.width, renderImage_.image.height}, toRgb8(renderImage_.image),
                                    gl::TextureFilter::Nearest);
    renderImage_.textureDirty = false;
  }
  if (renderImage_.image.width > 0) {
    const RenderStats& st = renderImage_.stats;
    ImGui::Text("%d×%d in %.0f ms, %.1f M samples/s on %d threads", renderImage_.image.width, renderImage_.image.height,
                st.renderMs, st.renderMs > 0 ? double(st.samples) / st.renderMs / 1000.0 : 0.0, st.threads);
    ImGui::SetNextItemWidth(160);
    ImGui::SliderFloat("Zoom", &renderImage_.zoom, 0.25f, 8.0f, "%.2f×", ImGuiSliderFlags_Logarithmic);
    note("Image/Zoom");
    tip("Screen pixels per image pixel (also Ctrl + mouse wheel over the image). Pixels stay sharp squares.");
    ImGui::SameLine();
    const bool fit = ImGui::SmallButton("Fit");
    note("Image/Fit");
    tip("Zoom so that the image fills the panel's width.");
    if (fit) {
      const float availW = ImGui::GetContentRegionAvail().x;
      renderImage_.zoom = std::clamp(availW / float(renderImage_.image.width), 0.25f, 8.0f);
    }
    ImGui::SetNextItemWidth(std::max(80.0f, ImGui::GetContentRegionAvail().x - 90));
    ImGui::InputText("##image path", &renderImage_.path);
    note("Image/path");
    tip("Where Save PNG writes the image.");
    ImGui::SameLine();
    if (ImGui::Button("Save PNG")) {
      try {
        writePng(renderImage_.path, renderImage_.image);
        setMessage("Saved " + renderImage_.path, false);
      } catch (const std::exception& e) {
        setMessage(e.what(), true);
      }
    }
    note("Image/Save");
    tip("Write the image to the file on the left as PNG.");
    messageLine(message_, messageIsError_);
    if (ImGui::BeginChild("image", ImVec2(0, 0), true, ImGuiWindowFlags_HorizontalScrollbar)) {
      // Ctrl + wheel zooms over the image.
      if (ImGui::IsWindowHovered() && ImGui::GetIO().KeyCtrl && ImGui::GetIO().MouseWheel != 0) {
        renderImage_.zoom = std::clamp(renderImage_.zoom * std::pow(1.2f, ImGui::GetIO().MouseWheel), 0.25f, 8.0f);
      }
      if (!renderImage_.texture.empty()) {
        ImGui::Image(reinterpret_cast<ImTextureID>(static_cast<std::uintptr_t>(renderImage_.texture.id())),
                     ImVec2(float(renderImage_.image.width) * renderImage_.zoom,
                            float(renderImage_.image.height) * renderImage_.zoom));
        note("Image/image");
      }
    }
    ImGui::EndChild();
  } else {
    messageLine(message_, messageIsError_);
  }
}

void TeachingUi::performancePanel(UiFrame& frame) {
  engine::TeachingSession& s = frame.live.session;
  ImGui::Text("Frame: %.1f ms (%.0f fps)", performance_.smoothedFrameMs,
              performance_.smoothedFrameMs > 0 ? 1000.0 / performance_.smoothedFrameMs : 0.0);
  note("Performance/frame");
  if (frame.quality) {
    // The frame budget: what the live view is drawn at now, and what that cost when last measured.
    ImGui::TextWrapped("Quality: %s", frame.quality->describe().c_str());
    tip("While the view or the settings move, the live volume is drawn at a lower resolution and a longer step to "
        "hold the frame budget (--frame-budget; in the headset its display period); when everything is still it "
        "is drawn at full quality again. The error is measured when the view comes to rest: the last reduced "
        "frame against the full one of the same view.");
  }
  // Samples per ray of the live view: estimated from a small CPU render of the observer's view
  // with the same settings (the GLSL raycaster places its samples as the tracer does, §4),
  // refreshed at most twice a second when the settings or the view changed.
  performance_.estimateAge += frame.dt;
  const Camera observer = s.scene().camera;
  std::uint64_t key = s.settingsRevision() * 1000003ull + s.tfRevision() * 7919ull + s.volumeRevision();
  key ^= std::uint64_t(std::hash<float>{}(observer.eye.x + 3.0f * observer.eye.y + 7.0f * observer.eye.z));
  if (key != performance_.estimateKey && performance_.estimateAge > 0.5) {
    // As set: the live raycaster skips empty space with the same macro cells when skipping is on
    // (its batches of one sample look a cell up a little more often, so the counts differ by a
    // few samples per ray at most).
    const RenderSettings& r = s.scene().render;
    Tracer tracer(s.volume(), s.scene().transferFunction, r, s.scene().model);
    // The session's macro cells and gradient table: a fresh tracer built its own, on this thread,
    // twice a second while the view moved (the MRI's lit table alone is 35 MB).
    s.shareCellsAndGradients(tracer);
    ImageRenderOptions o;
    o.threads = 1;
    RenderStats st;
    tracer.render(observer, 32, 32, o, &st);
    performance_.samplesPerRay = st.rays ? double(st.samples) / double(st.rays) : 0.0;
    performance_.estimateKey = key;
    performance_.estimateAge = 0;
  }
  const float scale = frame.renderScale ? *frame.renderScale : 1.0f;
  const glm::ivec2 live = glm::ivec2(glm::vec2(frame.liveViewSize) * scale);
  const double pixels = double(live.x) * double(live.y);
  const double samplesPerFrame = pixels * performance_.samplesPerRay;
  ImGui::Text("Live view: %d×%d rays, ≈ %.0f samples per ray", live.x, live.y, performance_.samplesPerRay);
  ImGui::Text("≈ %.1f M samples per frame, %.1f M samples/s", samplesPerFrame / 1e6,
              samplesPerSecondEstimate(frame) / 1e6);
  note("Performance/samples");
  tip("Samples per ray are estimated from a 32×32 CPU trace of your view with the same settings (the live GLSL "
      "raycaster places its samples the same way); samples/s = rays × samples per ray ÷ frame time.");
  if (frame.renderScale) {
    ImGui::SetNextItemWidth(150);
    ImGui::SliderFloat("Live view resolution", frame.renderScale, 0.25f, 1.0f, "%.2f");
    note("Performance/resolution");
    helpMarker("Fewer rays for the live view: faster, blurrier. Keys 9 and 0.");
  }
  std::size_t samples = 0;
  for (const RayRecord& r : s.records()) samples += r.samples.size();
  ImGui::Text("Virtual screen: %zu rays, %zu samples, traced in %.2f ms", s.records().size(), samples,
              performance_.traceMs);
  if (renderImage_.image.width > 0) {
    ImGui::Text("Last Render Image: %.0f ms, %.1f M samples/s (CPU)", renderImage_.stats.renderMs,
                renderImage_.stats.renderMs > 0
                    ? double(renderImage_.stats.samples) / renderImage_.stats.renderMs / 1000.0
                    : 0.0);
  }

  ImGui::Separator();
  ImGui::TextWrapped(
      "Error against a converged reference: the image at the current settings next to one with a "
      "tenth of a voxel between samples and opacity correction on, both from your view with the CPU "
      "tracer (the live GLSL image agrees with it to 2/255).");
  const bool running = performance_.errorTask.active();
  ImGui::BeginDisabled(running);
  if (ImGui::Button("Measure error")) {
    const std::shared_ptr<const Volume> volume = s.volumePtr();
    const Scene scene = s.scene();
    performance_.errorTask.start(
        [volume, scene](const std::function<void(float)>& progress, const std::atomic<bool>& cancel) {
          ErrorMeasurement m;
          m.size = glm::ivec2(128, 128);
          const RenderSettings converged = convergedSettings(scene.render);
          m.referenceStep = converged.stepVoxels;
          ImageRenderOptions o;
          o.cancel = &cancel;
          RenderStats ts, rs;
          const Tracer test(*volume, scene.transferFunction, scene.render, scene.model);
          const Image a = test.render(scene.camera, m.size.x, m.size.y, o, &ts);
          progress(0.2f);
          o.progress = [&progress](float f) { progress(0.2f + 0.8f * f); };
          const Tracer reference(*volume, scene.transferFunction, converged, scene.model);
          const Image b = reference.render(scene.camera, m.size.x, m.size.y, o, &rs);
          if (cancel) throw std::runtime_error("cancelled");
          m.error = compareImages(a, b);
          m.testMs = ts.renderMs;
          m.referenceMs = rs.renderMs;
          return m;
        });
  }
  note("Performance/Measure error");
  tip("Render your view at 128×128 twice with the CPU tracer (now, and converged) on a worker and compare them.");
  ImGui::EndDisabled();
  if (running) {
    ImGui::SameLine();
    ImGui::ProgressBar(performance_.errorTask.progress(), ImVec2(-70, 0));
    ImGui::SameLine();
    if (ImGui::Button("Cancel##error")) performance_.errorTask.cancel();
    tip("Stop the measurement.");
  }
  if (performance_.lastError) {
    const ImageError& e = performance_.lastError->error;
    ImGui::Text("RMSE %.4f (%.1f/255), max %.3f, PSNR %.1f dB", e.rmse, e.rmse * 255.0, e.maxAbs, e.psnr);
    ImGui::Text("%.1f %% of pixels off by more than 1/255",
                e.pixels ? 100.0 * double(e.pixelsOver1) / double(e.pixels) : 0.0);
    ImGui::Text("%d×%d: %.0f ms now, %.0f ms at step %.2f", performance_.lastError->size.x,
                performance_.lastError->size.y, performance_.lastError->testMs, performance_.lastError->referenceMs,
                double(performance_.lastError->referenceStep));
    note("Performance/error");
  }
}

}  // namespace vvrt::ui
