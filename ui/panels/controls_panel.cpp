// The Ray caster tab (dataset, sampling, compositing, termination, lighting, opacity
// correction, the teaching scene's view options, the ray animation, the background), the
// virtual camera tab, the scene file tab, and the volume loader behind the dataset menu.
#include <algorithm>
#include <filesystem>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "vvrt/engine/input/orbit_controller.h"
#include "vvrt/engine/session/live_scene.h"
#include "vvrt/ui/panels/panel_util.h"
#include "vvrt/ui/teaching_ui.h"
#include "vvrt/raycast/error.h"
#include "vvrt/raycast/procedural.h"

namespace vvrt::ui {

namespace fs = std::filesystem;

namespace {

bool isVolumeFile(const fs::path& p) {
  const std::string name = p.filename().string();
  auto ends = [&](const char* s) {
    const std::string e(s);
    return name.size() >= e.size() && name.compare(name.size() - e.size(), e.size(), e) == 0;
  };
  return ends(".raw") || ends(".nrrd") || ends(".nhdr") || ends(".nii") || ends(".nii.gz");
}

std::vector<fs::path> listVolumes(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.is_regular_file(ec) && isVolumeFile(e.path())) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

void TeachingUi::loadVolume(const VolumeSource& source) {
  if (dataset_.task.active()) {
    setMessage("A volume is already loading; cancel it first.", true);
    return;
  }
  dataset_.pendingSource = source;
  dataset_.task.start([source](const std::function<void(float)>& progress, const std::atomic<bool>& cancel) {
    VolumeLoadOptions options;
    options.hints = source.hints;
    options.progress = progress;
    options.cancel = &cancel;
    LoadedVolume loaded;
    loaded.volume = std::make_shared<Volume>(loadSceneVolume(source, options));
    if (cancel) throw VolumeError("loading " + source.source + " was cancelled");
    progress(1.0f);
    return loaded;
  });
  setMessage("Loading " + source.source + " ...", false);
}

void TeachingUi::pollWorkers(UiFrame& frame) {
  engine::LiveScene& live = frame.live;
  if (auto outcome = dataset_.task.take()) {
    if (outcome->cancelled) {
      setMessage("Loading " + dataset_.pendingSource.source + " was cancelled; the previous volume stays.", false);
      dataset_.pendingScene.reset();
    } else if (!outcome->value) {
      setMessage(outcome->error + " (the previous volume stays)", true);
      dataset_.pendingScene.reset();
    } else {
      const std::string name = dataset_.pendingSource.source;
      live.session.setVolume(outcome->value->volume, dataset_.pendingSource);
      if (dataset_.pendingScene) {
        // A scene file: all of its state, now that its volume is here.
        const Scene& s = *dataset_.pendingScene;
        live.session.setTransferFunction(s.transferFunction);
        applySettings(frame, s.render);
        try {
          live.session.setModel(s.model);
          live.session.setVirtualScreen(s.virtualScreen);
          live.session.setImageSize(s.imageSize);
          live.session.setObserverCamera(s.camera);
        } catch (const InputError& e) {
          setMessage(e.what(), true);
        }
        if (frame.orbit) frame.orbit->setCamera(s.camera);
        setMessage("Loaded the scene (" + name + ")", false);
        dataset_.pendingScene.reset();
      } else {
        // A dataset brings its own transfer function (VVRT: a preset per dataset).
        tfPanel_.editor.applyPresetForDataset(name);
        live.session.setTransferFunction(tfPanel_.editor.transferFunction());
        tfPanel_.pushedRevision = tfPanel_.editor.revision();
        tfPanel_.seenSessionRevision = live.session.tfRevision();
        setMessage("Loaded " + name, false);
      }
      selectPixel(frame, std::nullopt);
      --ray_.pixelSelections;  // not the learner's click
      ray_.calculation.reset();
    }
  }
  if (auto outcome = renderImage_.task.take()) {
    if (outcome->value) {
      renderImage_.image = std::move(outcome->value->image);
      renderImage_.stats = outcome->value->stats;
      renderImage_.textureDirty = true;
      ++renderImage_.imagesRendered;
      setMessage("Rendered " + std::to_string(renderImage_.image.width) + "x" + std::to_string(renderImage_.image.height), false);
    } else if (outcome->cancelled) {
      setMessage("Render cancelled", false);
    } else {
      setMessage("Render failed: " + outcome->error, true);
    }
  }
  if (auto outcome = tutorialPanel_.scenarioTask.take()) {
    // A scenario switched (or started again) meanwhile makes this outcome stale.
    if (tutorialPanel_.taskGeneration == tutorialPanel_.scenarioGeneration) {
      if (outcome->value) {
        tutorialPanel_.workerThread = outcome->value->thread;
        if (outcome->value->started) {
          tutorialPanel_.scenario = outcome->value->started;
          tutorialPanel_.scenarioResult.reset();
        }
        if (outcome->value->result) tutorialPanel_.scenarioResult = outcome->value->result;
      } else if (!outcome->cancelled) {
        setMessage((tutorialPanel_.taskIsCheck ? "The check failed: " : "The scenario could not start: ") + outcome->error, true);
      }
    }
  }
  if (auto outcome = performance_.errorTask.take()) {
    if (outcome->value) performance_.lastError = *outcome->value;
    else if (!outcome->cancelled) setMessage("Error measurement failed: " + outcome->error, true);
  }
}

void TeachingUi::datasetSection(UiFrame& frame) {
  engine::TeachingSession& s = frame.live.session;
  ImGui::TextUnformatted("Dataset");
  helpMarker("The voxel grid the rays sample. Each dataset brings its own transfer function.");
  ImGui::SameLine();
  if (ImGui::SmallButton(dataset_.showBrowser ? "Close file list" : "Open file...")) dataset_.showBrowser = !dataset_.showBrowser;
  note("Controls/Open file button");
  tip("Load a volume file of your own (.raw, .nrrd/.nhdr, .nii/.nii.gz): a path field and a file list.");
  const std::string current = s.scene().volume.source;
  const glm::ivec3 d = s.volume().dims();
  const std::string shown = current.rfind("builtin:", 0) == 0 ? current : fs::path(current).filename().string();
  const std::string dims = std::to_string(d.x) + "x" + std::to_string(d.y) + "x" + std::to_string(d.z);
  // The dimensions once: many file names carry them already.
  const std::string preview = shown.find(dims) != std::string::npos ? shown : shown + "  (" + dims + ")";
  ImGui::SetNextItemWidth(-1);
  const bool loading = dataset_.task.active();
  ImGui::BeginDisabled(loading);
  // Every entry in sight (the default height scrolled "Open file..." out of view).
  if (ImGui::BeginCombo("##dataset", preview.c_str(), ImGuiComboFlags_HeightLargest)) {
    if (!options_.assetDir.empty()) {
      ImGui::TextDisabled("Bundled volumes");
      for (const fs::path& p : listVolumes(fs::path(options_.assetDir) / "volumes")) {
        if (ImGui::Selectable(p.filename().string().c_str(), current == p.string())) {
          VolumeSource src;
          src.source = p.string();
          loadVolume(src);
        }
      }
    }
    ImGui::TextDisabled("Procedural");
    for (const BuiltinInfo& b : builtinVolumes()) {
      const std::string label = "builtin:" + b.name;
      if (ImGui::Selectable(label.c_str(), current == label)) {
        VolumeSource src;
        src.source = label;
        loadVolume(src);
      }
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", b.description.c_str());
    }
    ImGui::Separator();
    if (ImGui::Selectable("Open file...")) dataset_.showBrowser = true;
    note("Controls/Open file");
    ImGui::EndCombo();
  }
  note("Controls/Dataset");
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled) && !ImGui::IsPopupOpen("##dataset")) {
    ImGui::SetTooltip("%s\n%s voxels\nChoose a bundled volume, a procedural one, or Open file...", current.c_str(), dims.c_str());
  }
  ImGui::EndDisabled();
  if (dataset_.showBrowser) {
    const float openW = ImGui::CalcTextSize("Open").x + 2.0f * ImGui::GetStyle().FramePadding.x + ImGui::GetStyle().ItemSpacing.x;
    ImGui::SetNextItemWidth(-openW);
    const bool entered = ImGui::InputTextWithHint("##path", "path to .raw / .nrrd / .nii(.gz)", &dataset_.path,
                                                  ImGuiInputTextFlags_EnterReturnsTrue);
    note("Controls/Open path");
    tip("Type a path (Enter opens it) or pick a file below. A .raw file needs a NAME.raw.json sidecar or its "
        "layout in the name, e.g. engine_256x256x128_uint8.raw.");
    ImGui::SameLine();
    ImGui::BeginDisabled(loading || dataset_.path.empty());
    if ((ImGui::Button("Open") || (entered && !loading)) && !dataset_.path.empty()) {
      VolumeSource src;
      src.source = dataset_.path;
      loadVolume(src);
    }
    note("Controls/Open");
    tip("Load the file in the path field (on a worker: the window stays live; a bad file keeps the volume).");
    ImGui::EndDisabled();
    // A simple file list of the folder in the path field (Debian's ImGui has no native dialog).
    std::error_code ec;
    fs::path dir = dataset_.path.empty() ? fs::current_path(ec) : fs::path(dataset_.path);
    if (!fs::is_directory(dir, ec)) dir = dir.parent_path();
    if (dir.empty()) dir = fs::current_path(ec);
    ImGui::TextDisabled("in %s", dir.string().c_str());
    if (ImGui::BeginChild("files", ImVec2(0, 110), true)) {
      if (ImGui::Selectable("../")) dataset_.path = dir.parent_path().string() + "/";
      tip("The folder above.");
      std::vector<fs::directory_entry> entries;
      for (const auto& e : fs::directory_iterator(dir, fs::directory_options::skip_permission_denied, ec)) entries.push_back(e);
      std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) { return a.path() < b.path(); });
      for (const auto& e : entries) {
        const bool folder = e.is_directory(ec);
        if (!folder && !isVolumeFile(e.path())) continue;
        const std::string label = e.path().filename().string() + (folder ? "/" : "");
        // A folder opens in the list; a file goes into the path field, a double-click loads it.
        if (ImGui::Selectable(label.c_str(), !folder && dataset_.path == e.path().string(), ImGuiSelectableFlags_AllowDoubleClick)) {
          dataset_.path = e.path().string() + (folder ? "/" : "");
          if (!folder && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left) && !loading) {
            VolumeSource src;
            src.source = dataset_.path;
            loadVolume(src);
          }
        }
        note("Controls/File/" + label);
        tip(folder ? "Open this folder." : "Click: put it in the path field. Double-click: load it.");
      }
    }
    ImGui::EndChild();
  }
  if (loading) {
    ImGui::ProgressBar(dataset_.task.progress(), ImVec2(-70, 0));
    ImGui::SameLine();
    if (ImGui::Button("Cancel##load")) dataset_.task.cancel();
    note("Controls/Cancel load");
    tip("Stop loading; the current volume stays.");
  }
}

void TeachingUi::controlsPanel(UiFrame& frame) {
  engine::LiveScene& live = frame.live;
  RenderSettings r = live.session.scene().render;
  datasetSection(frame);
  ImGui::Separator();
  const float labels = labelRoom("Density matching value");

  ImGui::SetNextItemWidth(-labels);
  ImGui::SliderFloat("Sample distance (voxels)", &r.stepVoxels, 0.1f, 10.0f, "%.2f", ImGuiSliderFlags_Logarithmic);
  note("Controls/Sample distance");
  helpMarker("The distance between two samples along a ray, in voxels (Δ = step·δ). Smaller: more samples, more accurate, slower.");

  ImGui::TextUnformatted("Compositing");
  helpMarker("How the samples along a ray become one pixel.");
  const Compositing methods[] = {Compositing::Accumulate, Compositing::Average, Compositing::Maximum, Compositing::First};
  const char* names[] = {"Accumulate", "Average", "Maximum", "First hit"};
  const char* explain[] = {
      "Front to back: each sample's colour weighted by its opacity and by the light still getting through (the "
      "emission-absorption model).",
      "The mean of the samples' densities along the ray (an X-ray-like picture).",
      "The largest density along the ray (maximum intensity projection).",
      "The first sample whose density reaches the density matching value: an iso-surface."};
  const float column = std::max(150.0f, 0.5f * ImGui::GetContentRegionAvail().x);
  for (int i = 0; i < 4; ++i) {
    if (i % 2) ImGui::SameLine(column);
    if (ImGui::RadioButton(names[i], r.compositing == methods[i])) r.compositing = methods[i];
    note(std::string("Controls/Compositing/") + names[i]);
    tip(explain[i]);
  }

  ImGui::BeginDisabled(r.compositing != Compositing::Accumulate);
  ImGui::Checkbox("Early ray termination", &r.earlyTermination);
  note("Controls/Early ray termination");
  helpMarker("Accumulate: stop a ray once its opacity O reaches the cutoff; what lies behind would hardly show.");
  ImGui::BeginDisabled(!r.earlyTermination);
  ImGui::SetNextItemWidth(-labels);
  ImGui::SliderFloat("Opacity cutoff", &r.opacityCutoff, 0.0f, 1.0f, "%.2f");
  note("Controls/Opacity cutoff");
  tip("With early ray termination: the opacity O at which a ray stops (0.99: when 1 % of the light is left).");
  ImGui::EndDisabled();
  ImGui::EndDisabled();

  ImGui::BeginDisabled(r.compositing != Compositing::First);
  ImGui::SetNextItemWidth(-labels);
  ImGui::SliderFloat("Density matching value", &r.isoValue, 0.0f, 1.0f, "%.3f");
  note("Controls/Density matching value");
  helpMarker("First hit: the ray stops where the density first reaches this value (an iso-surface).");
  ImGui::EndDisabled();

  ImGui::BeginDisabled(r.compositing == Compositing::Average || r.compositing == Compositing::Maximum);
  ImGui::Checkbox("Lighting", &r.lighting);
  note("Controls/Lighting");
  helpMarker("Blinn-Phong shading with the density gradient as the normal and a headlight.");
  ImGui::EndDisabled();
  ImGui::Checkbox("Opacity correction", &r.opacityCorrection);
  note("Controls/Opacity correction");
  helpMarker("On: α = 1 − (1 − o)^(ℓ/δ), so the picture does not change with the sample distance. "
             "Off (the per-sample teaching mode): α = o, so more samples make the volume more opaque.");
  ImGui::ColorEdit3("Background", &r.background.x, ImGuiColorEditFlags_NoInputs);
  note("Controls/Background");
  tip("The colour behind the volume: what a ray that gathers no opacity shows (B in P = C + (1 − O)·B).");
  applySettings(frame, r);

  ImGui::Separator();
  engine::TeachingSceneOptions& o = live.sceneOptions;
  ImGui::Checkbox("Show live preview", &o.showPreview);
  note("Controls/Show live preview");
  helpMarker("The live GPU raycast of the whole volume from your view. Off: the grey box alone, so the rays stand out.");
  ImGui::Checkbox("Hide rays that miss", &o.hideMissedRays);
  note("Controls/Hide rays that miss");
  tip("Draw only the rays that pass through the volume's box.");
  ImGui::SameLine(std::max(180.0f, 0.55f * ImGui::GetWindowContentRegionMax().x));
  ImGui::Checkbox("Show samples", &o.showSamples);
  note("Controls/Show samples");
  tip("Draw each sample along the rays as a small sphere in its colour and opacity from the transfer function.");

  engine::RayAnimationSettings a = live.animation.settings();
  ImGui::Checkbox("Animate rays", &a.enabled);
  note("Controls/Animate");
  tip("Grow the rays from the virtual camera into the volume, step by step.");
  ImGui::SameLine();
  ImGui::Checkbox("Loop", &a.loop);
  note("Controls/Loop");
  tip("Start the animation again when it has finished.");
  ImGui::SameLine();
  if (ImGui::Button("Restart")) live.animation.reset();
  note("Controls/Restart");
  tip("Start the ray animation from the beginning.");
  bool sequential = a.mode == engine::RayAnimationMode::Sequential;
  ImGui::Checkbox("One pixel after another", &sequential);
  note("Controls/Sequential");
  tip("Animate the rays one pixel after another instead of all at once.");
  a.mode = sequential ? engine::RayAnimationMode::Sequential : engine::RayAnimationMode::AllAtOnce;
  // VVRT's speed is in its 3-unit box's units per second; ours is a third of it.
  float speed = a.speed * 3.0f;
  ImGui::SetNextItemWidth(-labels);
  ImGui::SliderFloat("Speed", &speed, 0.0f, 10.0f, "%.1f");
  note("Controls/Speed");
  tip("How fast the rays grow during the animation.");
  a.speed = speed / 3.0f;
  live.animation.setSettings(a);

  ImGui::Separator();
  messageLine(message_, messageIsError_);
}

void TeachingUi::cameraPanel(UiFrame& frame) {
  engine::LiveScene& live = frame.live;
  VirtualScreen vs = live.session.scene().virtualScreen;
  Camera& c = vs.camera;
  ImGui::TextUnformatted("Virtual camera");
  helpMarker("The camera whose rays you see: one ray per pixel of its small screen.");
  const float labels = labelRoom("Screen distance", false);
  glm::vec3 offset = c.target - c.eye;
  const float distance = std::max(1e-3f, glm::length(offset));
  glm::vec3 F = offset / distance;
  float yaw = glm::degrees(std::atan2(F.x, -F.z));
  float pitch = glm::degrees(std::asin(std::clamp(F.y, -1.0f, 1.0f)));
  ImGui::SetNextItemWidth(-labels);
  if (ImGui::DragFloat3("Position", &c.eye.x, 0.01f, -10.0f, 10.0f, "%.2f")) c.target = c.eye + F * distance;
  note("Camera/Position");
  tip("Where the virtual camera stands (x, y, z in world units; drag or double-click to type). It keeps its direction.");
  ImGui::SetNextItemWidth(-labels);
  float angles[2] = {yaw, pitch};
  if (ImGui::DragFloat2("Yaw, pitch", angles, 0.5f, -180.0f, 180.0f, "%.1f°")) {
    angles[1] = std::clamp(angles[1], -89.0f, 89.0f);
    const float ry = glm::radians(angles[0]), rp = glm::radians(angles[1]);
    F = glm::vec3(std::sin(ry) * std::cos(rp), std::sin(rp), -std::cos(ry) * std::cos(rp));
    c.target = c.eye + F * distance;
  }
  note("Camera/Rotation");
  tip("Where the virtual camera looks: yaw turns it left/right about the vertical axis, pitch up/down (degrees).");
  if (ImGui::Button("Look at the volume")) c.target = glm::vec3(live.session.scene().model.translation);
  note("Camera/Look at the volume");
  tip("Turn the virtual camera towards the volume's centre.");
  ImGui::SetNextItemWidth(-labels);
  ImGui::SliderFloat("Field of view", &c.fovDegrees, 20.0f, 120.0f, "%.0f°");
  note("Camera/Field of view");
  tip("The vertical opening angle of the virtual camera: wider sees more, each pixel's ray fans out more.");
  int pixels[2] = {vs.width, vs.height};
  ImGui::SetNextItemWidth(-labels);
  ImGui::SliderInt2("Pixels W×H", pixels, 1, 64);
  note("Camera/Screen pixels");
  tip("The virtual screen's width and height in pixels (1–64): one ray per pixel.");
  vs.width = std::clamp(pixels[0], 1, 64);
  vs.height = std::clamp(pixels[1], 1, 64);
  ImGui::SetNextItemWidth(-labels);
  ImGui::SliderFloat("Screen distance", &vs.screenDistance, 0.1f, 2.0f, "%.2f");
  note("Camera/Screen distance");
  tip("How far in front of the camera the virtual screen is drawn (it only moves the drawn screen, not the rays).");
  ImGui::SetNextItemWidth(-labels);
  ImGui::SliderFloat("Screen opacity", &live.sceneOptions.screenOpacity, 0.0f, 1.0f, "%.2f");
  note("Camera/Screen opacity");
  tip("How opaque the virtual screen's pixels are drawn in the 3D view.");
  const VirtualScreen& old = live.session.scene().virtualScreen;
  if (vs.width != old.width || vs.height != old.height) selectPixel(frame, std::nullopt);
  try {
    live.session.setVirtualScreen(vs);
  } catch (const InputError& e) {
    setMessage(e.what(), true);
  }
  ImGui::BeginDisabled(frame.orbit == nullptr);
  if (ImGui::Button("Fly to the virtual camera") && frame.orbit) {
    frame.orbit->flyTo(live.session.scene().virtualScreen.camera, 1.2f);
    ++camera_.flights;
  }
  note("Camera/Fly");
  tip("Move your view to the virtual camera's, to see what it sees (key F).");
  ImGui::EndDisabled();

  ImGui::Separator();
  ImGui::TextUnformatted("Volume placement");
  helpMarker("The model transform of the volume: where the box stands in the world.");
  ModelTransform m = live.session.scene().model;
  ImGui::SetNextItemWidth(-labels);
  ImGui::DragFloat3("Translation", &m.translation.x, 0.01f, -5.0f, 5.0f, "%.2f");
  note("Camera/Translation");
  tip("Where the volume's centre is in the world (x, y, z).");
  ImGui::SetNextItemWidth(-labels);
  ImGui::DragFloat3("Rotation", &m.rotationDegrees.x, 0.5f, -360.0f, 360.0f, "%.0f°");
  note("Camera/Volume rotation");
  tip("The volume's rotation about x, y and z (degrees).");
  ImGui::SetNextItemWidth(-labels);
  ImGui::SliderFloat("Scale", &m.scale, 0.25f, 4.0f, "%.2f", ImGuiSliderFlags_Logarithmic);
  note("Camera/Scale");
  tip("The volume's size in the world (1: its own size).");
  try {
    live.session.setModel(m);
  } catch (const InputError& e) {
    setMessage(e.what(), true);
  }
  messageLine(message_, messageIsError_);
}

void TeachingUi::sceneFilePanel(UiFrame& frame) {
  engine::LiveScene& live = frame.live;
  ImGui::TextWrapped("The whole state (volume, transfer function, settings, cameras, virtual screen) as a scene file.");
  ImGui::SetNextItemWidth(-1);
  ImGui::InputText("##scene path", &sceneFile_.path);
  note("Scene/Path");
  tip("The scene file to save to or load from (JSON, docs/scene-format.md).");
  if (ImGui::Button("Save scene")) {
    try {
      Scene s = live.session.scene();
      if (frame.orbit) s.camera = frame.orbit->camera();
      saveScene(sceneFile_.path, s);
      setMessage("Saved " + sceneFile_.path, false);
    } catch (const std::exception& e) {
      setMessage(e.what(), true);
    }
  }
  note("Scene/Save");
  tip("Write the whole state to the file.");
  ImGui::SameLine();
  ImGui::BeginDisabled(dataset_.task.active());
  if (ImGui::Button("Load scene")) {
    try {
      Scene s = loadScene(sceneFile_.path);
      dataset_.pendingScene = s;
      loadVolume(s.volume);
    } catch (const std::exception& e) {
      setMessage(e.what(), true);
    }
  }
  note("Scene/Load");
  tip("Read the file and load its volume on the worker; its settings apply once the volume is there.");
  ImGui::EndDisabled();
  if (dataset_.task.active()) {
    ImGui::ProgressBar(dataset_.task.progress(), ImVec2(-70, 0));
    ImGui::SameLine();
    if (ImGui::Button("Cancel##scene")) dataset_.task.cancel();
    tip("Stop loading; the current scene stays.");
  }
  messageLine(message_, messageIsError_);
}

}  // namespace vvrt::ui
