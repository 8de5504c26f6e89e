// The Ray caster tab (dataset, sampling, compositing, termination, lighting, opacity
// correction, the teaching scene's view options, the ray animation, the background) and the
// volume loader behind the dataset menu.
#include <algorithm>
#include <cmath>
#include <filesystem>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "vvrt/engine/session/live_scene.h"
#include "vvrt/raycast/error.h"
#include "vvrt/raycast/procedural.h"
#include "vvrt/ui/model/datasets.h"
#include "vvrt/ui/model/teaching_defaults.h"
#include "vvrt/ui/model/volume_facts.h"
#include "vvrt/ui/panels/panel_util.h"
#include "vvrt/ui/teaching_ui.h"

namespace vvrt::ui {

namespace fs = std::filesystem;

namespace {

bool isVolumeFile(const fs::path& p) {
  const std::string name = p.filename().string();
  auto ends = [&](const char* s) {
    const std::string e(s);
    return name.size() >= e.size() && name.compare(name.size() - e.size(), e.size(), e) == 0;
  };
  return ends(".raw") || ends(".nrrd") || ends(".nhdr") || ends(".nii") || ends(".nii.gz") || ends(".tif") ||
         ends(".tiff") || ends(".dcm");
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

void TeachingUi::loadVolume(const VolumeSource& source, const std::vector<MeshPlacement>& meshes) {
  if (dataset_.task.active()) {
    setMessage("A volume is already loading; cancel it first.", true);
    return;
  }
  dataset_.pendingSource = source;
  dataset_.task.start([source, meshes](const std::function<void(float)>& progress, const std::atomic<bool>& cancel) {
    VolumeLoadOptions options;
    options.hints = source.hints;
    options.progress = progress;
    options.cancel = &cancel;
    LoadedVolume loaded;
    loaded.volume = std::make_shared<Volume>(loadSceneVolume(source, options));
    if (cancel) throw VolumeError("loading " + source.source + " was cancelled");
    for (const MeshPlacement& m : meshes) loaded.meshFiles.push_back(loadMeshAsset(m.file));
    progress(1.0f);
    return loaded;
  });
  setMessage("Loading " + source.source + " ...", false);
}

void TeachingUi::datasetSection(UiFrame& frame) {
  engine::TeachingSession& s = frame.live.session;
  ImGui::TextUnformatted("Dataset");
  helpMarker("The voxel grid the rays sample. Each dataset brings its own transfer function.");
  ImGui::SameLine();
  if (ImGui::SmallButton(dataset_.showBrowser ? "Close file list" : "Open file..."))
    dataset_.showBrowser = !dataset_.showBrowser;
  note("Controls/Open file button");
  tip("Load a volume file of your own (.raw, .nrrd/.nhdr, .nii/.nii.gz): a path field and a file list.");
  const std::string current = s.scene().volume.source;
  const glm::ivec3 d = s.volume().dims();
  const DatasetLabel currentLabel = datasetLabel(current);
  const std::string dims = std::to_string(d.x) + "x" + std::to_string(d.y) + "x" + std::to_string(d.z);
  // The dimensions once: many file names carry them already.
  const std::string preview =
      currentLabel.name.find(dims) != std::string::npos ? currentLabel.name : currentLabel.name + "  (" + dims + ")";
  ImGui::SetNextItemWidth(-1);
  const bool loading = dataset_.task.active();
  ImGui::BeginDisabled(loading);
  // Each entry by its friendly name with its one line below; every entry in sight (the default
  // height scrolled "Open file..." out of view).
  const auto entry = [&](const std::string& source) {
    const DatasetLabel l = datasetLabel(source);
    if (ImGui::Selectable((l.name + "##" + source).c_str(), current == source)) {
      VolumeSource src;
      src.source = source;
      loadVolume(src);
    }
    note("Controls/dataset " + l.name);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", source.c_str());
    if (!l.description.empty()) {
      ImGui::Indent();
      ImGui::PushTextWrapPos(ImGui::GetCursorPosX() + ImGui::GetFontSize() * 26.0f);
      ImGui::TextDisabled("%s", l.description.c_str());
      ImGui::PopTextWrapPos();
      ImGui::Unindent();
    }
  };
  if (ImGui::BeginCombo("##dataset", preview.c_str(), ImGuiComboFlags_HeightLargest)) {
    if (!options_.assetDir.empty()) {
      ImGui::TextDisabled("Bundled volumes");
      for (const fs::path& p : listVolumes(fs::path(options_.assetDir) / "volumes")) entry(p.string());
    }
    ImGui::TextDisabled("Procedural");
    for (const BuiltinInfo& b : builtinVolumes()) entry("builtin:" + b.name);
    ImGui::Separator();
    if (ImGui::Selectable("Open file...")) dataset_.showBrowser = true;
    note("Controls/Open file");
    ImGui::EndCombo();
  }
  note("Controls/Dataset");
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled) && !ImGui::IsPopupOpen("##dataset")) {
    ImGui::SetTooltip("%s%s%s\n%s voxels\nChoose a bundled volume, a procedural one, or Open file...",
                      currentLabel.description.c_str(), currentLabel.description.empty() ? "" : "\n", current.c_str(),
                      dims.c_str());
  }
  ImGui::EndDisabled();
  frameSlider(frame);
  if (dataset_.showBrowser) {
    const float openW =
        ImGui::CalcTextSize("Open").x + 2.0f * ImGui::GetStyle().FramePadding.x + ImGui::GetStyle().ItemSpacing.x;
    ImGui::SetNextItemWidth(-openW);
    const bool entered = ImGui::InputTextWithHint("##path", "path to a volume file or a DICOM / TIFF folder",
                                                  &dataset_.path, ImGuiInputTextFlags_EnterReturnsTrue);
    note("Controls/Open path");
    tip("Type a path (Enter opens it) or pick a file below. A .raw file needs a NAME.raw.json sidecar or its "
        "layout in the name, e.g. engine_256x256x128_uint8.raw.");
    ImGui::SameLine();
    ImGui::BeginDisabled(loading || dataset_.path.empty());
    if ((ImGui::Button("Open") || (entered && !loading)) && !dataset_.path.empty()) {
      VolumeSource src;
      src.source = dataset_.path;
      if (!dataset_.series.empty()) src.hints.series = dataset_.series;
      loadVolume(src);
    }
    note("Controls/Open");
    tip("Load the file or folder in the path field (on a worker: the window stays live; a bad file keeps the "
        "volume). A folder of DICOM slices or numbered TIFFs loads as one volume.");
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
      for (const auto& e : fs::directory_iterator(dir, fs::directory_options::skip_permission_denied, ec))
        entries.push_back(e);
      std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) { return a.path() < b.path(); });
      for (const auto& e : entries) {
        const bool folder = e.is_directory(ec);
        if (!folder && !isVolumeFile(e.path())) continue;
        const std::string label = e.path().filename().string() + (folder ? "/" : "");
        // A folder opens in the list; a file goes into the path field, a double-click loads it.
        if (ImGui::Selectable(label.c_str(), !folder && dataset_.path == e.path().string(),
                              ImGuiSelectableFlags_AllowDoubleClick)) {
          dataset_.path = e.path().string() + (folder ? "/" : "");
          if (!folder && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left) && !loading) {
            VolumeSource src;
            src.source = dataset_.path;
            loadVolume(src);
          }
        }
        note("Controls/File/" + label);
        tip(folder ? "Open this folder (Open loads a folder of DICOM or TIFF slices as one volume)."
                   : "Click: put it in the path field. Double-click: load it.");
      }
    }
    ImGui::EndChild();
    // Below the list, so that the list does not move while the facts are read (a double-click
    // lands where its first click did).
    headerFacts();
  }
  if (loading) {
    ImGui::ProgressBar(dataset_.task.progress(), ImVec2(-70, 0));
    ImGui::SameLine();
    if (ImGui::Button("Cancel##load")) dataset_.task.cancel();
    note("Controls/Cancel load");
    tip("Stop loading; the current volume stays.");
  }
}

// The header of what the path field names, read on a worker whenever the field (or the series
// picked) changes; its facts below the field, and a DICOM folder's series to pick from.
void TeachingUi::headerFacts() {
  if (auto outcome = dataset_.inspect.take()) {
    dataset_.facts.reset();
    dataset_.factsError.clear();
    if (outcome->value) dataset_.facts = std::move(*outcome->value);
    else if (!outcome->cancelled) dataset_.factsError = outcome->error;
  }
  std::error_code ec;
  const std::string path = dataset_.path;
  const bool readable =
      !path.empty() && (fs::is_directory(path, ec) || (fs::is_regular_file(path, ec) && isVolumeFile(fs::path(path))));
  if ((path != dataset_.inspectedPath || dataset_.series != dataset_.inspectedSeries) && !dataset_.inspect.active()) {
    if (path != dataset_.inspectedPath && !dataset_.inspectedPath.empty() &&
        fs::path(path).parent_path() != fs::path(dataset_.inspectedPath).parent_path() &&
        !fs::equivalent(path, dataset_.inspectedPath, ec)) {
      dataset_.series.clear();  // another folder: the series picked was this one's
    }
    dataset_.inspectedPath = path;
    dataset_.inspectedSeries = dataset_.series;
    dataset_.facts.reset();
    dataset_.factsError.clear();
    if (readable) {
      VolumeLoadOptions options;
      if (!dataset_.series.empty()) options.hints.series = dataset_.series;
      dataset_.inspect.start([path, options](const std::function<void(float)>&, const std::atomic<bool>& cancel) {
        VolumeLoadOptions o = options;
        o.cancel = &cancel;
        return inspectVolume(path, o);
      });
    }
  }
  if (dataset_.inspect.running()) {
    ImGui::TextDisabled("reading the header ...");
    return;
  }
  if (!dataset_.factsError.empty()) {
    // A folder of other things is no mistake to shout about; a broken header is worth its reason.
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextDisabled("%s", dataset_.factsError.c_str());
    ImGui::PopTextWrapPos();
    note("Controls/Header facts");
    return;
  }
  if (!dataset_.facts) return;
  const VolumeFileInfo& info = *dataset_.facts;
  ImGui::BeginGroup();
  for (const std::string& line : volumeFacts(info)) ImGui::TextUnformatted(line.c_str());
  ImGui::EndGroup();
  note("Controls/Header facts");
  if (info.format == "DICOM" && info.series.size() > 1) {
    for (std::size_t i = 0; i < info.series.size(); ++i) {
      const VolumeFileInfo::Series& series = info.series[i];
      const bool chosen = int(i) == info.chosenSeries;
      if (ImGui::Selectable((seriesLine(series) + "##series" + std::to_string(i)).c_str(), chosen))
        dataset_.series = series.uid;
      note("Controls/Series " + std::to_string(i));
      if (ImGui::IsItemHovered())
        ImGui::SetTooltip("Series Instance UID %s\nClick to pick it; Open loads it.", series.uid.c_str());
    }
  }
}

// A 4-D volume (fMRI, a time series): a slider through its volumes. Each release loads the volume
// picked (the same file, the same transfer function).
void TeachingUi::frameSlider(UiFrame& frame) {
  engine::TeachingSession& s = frame.live.session;
  const int count = s.volume().frameCount;
  if (count <= 1) return;
  const bool loading = dataset_.task.active();
  if (!dataset_.frameDragging && !loading) dataset_.frameSlider = s.volume().frame;
  ImGui::BeginDisabled(loading);
  ImGui::SetNextItemWidth(-ImGui::CalcTextSize("Frame").x - ImGui::GetStyle().ItemSpacing.x);
  ImGui::SliderInt("Frame", &dataset_.frameSlider, 0, count - 1, "%d");
  const bool released = ImGui::IsItemDeactivatedAfterEdit();
  dataset_.frameDragging = ImGui::IsItemActive();
  note("Controls/Frame");
  const std::string help = "The file holds " + std::to_string(count) +
                           " volumes (4-D: a time series); drag to pick one, it loads when you let go (--frame N, "
                           "volume.frame).";
  tip(help.c_str());
  ImGui::EndDisabled();
  if (released && dataset_.frameSlider != s.volume().frame) {
    VolumeSource src = s.scene().volume;
    src.hints.frame = dataset_.frameSlider;
    dataset_.keepTransferFunction = true;
    loadVolume(src);
  }
}

// The first clip plane (RENDERING.md §9) as a direction (azimuth about +y from +z, elevation
// towards +y) and a signed distance from the origin: the half-space n·x ≤ offset is kept. The
// plane is rewritten only when a slider moves, so one loaded from a scene keeps its exact values;
// planes after the first (from a scene or --clip-plane) are kept as they are.
void TeachingUi::clipPlaneControls(RenderSettings& r, float labels) {
  bool clip = !r.clipPlanes.empty();
  if (ImGui::Checkbox("Clip plane", &clip)) {
    if (clip) r.clipPlanes.insert(r.clipPlanes.begin(), ClipPlane{glm::vec3(0.0f, 0.0f, 1.0f), 0.0f});
    else r.clipPlanes.erase(r.clipPlanes.begin());
  }
  note("Controls/Clip plane");
  helpMarker(
      "Cut the volume open: every ray is marched only where n·x ≤ offset (the side the plane's normal points away "
      "from). The samples start at the cut, so a cut through dense tissue shows its face; the same cut in the "
      "live view, the virtual screen and the ray calculation.");
  if (!clip) return;
  ClipPlane& plane = r.clipPlanes.front();
  const float length = glm::length(plane.normal);
  const glm::vec3 n = plane.normal / length;
  float azimuth = glm::degrees(std::atan2(n.x, n.z));
  float elevation = glm::degrees(std::asin(std::clamp(n.y, -1.0f, 1.0f)));
  float offset = plane.offset / length;
  bool moved = false;
  ImGui::SetNextItemWidth(-labels);
  moved |= ImGui::SliderFloat("Plane azimuth", &azimuth, -180.0f, 180.0f, "%.0f°");
  note("Controls/Clip plane azimuth");
  tip("The plane normal's direction around the vertical axis (0°: +z, 90°: +x).");
  ImGui::SetNextItemWidth(-labels);
  moved |= ImGui::SliderFloat("Plane elevation", &elevation, -90.0f, 90.0f, "%.0f°");
  note("Controls/Clip plane elevation");
  tip("The plane normal's angle above the horizontal (90°: +y, straight up).");
  ImGui::SetNextItemWidth(-labels);
  moved |= ImGui::SliderFloat("Plane offset", &offset, -1.0f, 1.0f, "%.3f");
  note("Controls/Clip plane offset");
  tip("The plane's signed distance from the origin (the volume's centre) along its normal; world units.");
  if (moved) {
    const float a = glm::radians(azimuth), e = glm::radians(elevation);
    plane = ClipPlane{glm::vec3(std::cos(e) * std::sin(a), std::sin(e), std::cos(e) * std::cos(a)), offset};
  }
}

void TeachingUi::controlsPanel(UiFrame& frame) {
  engine::LiveScene& live = frame.live;
  RenderSettings r = live.session.scene().render;
  datasetSection(frame);
  ImGui::Separator();
  const float labels = labelRoom("Sample distance (voxels)");

  ImGui::SetNextItemWidth(-labels);
  ImGui::SliderFloat("Sample distance (voxels)", &r.stepVoxels, 0.1f, 64.0f, "%.2f", ImGuiSliderFlags_Logarithmic);
  note("Controls/Sample distance");
  helpMarker(
      "The distance between two samples along a ray, in voxels (Δ = step·δ). Smaller: more samples, more accurate, "
      "slower. A dataset opens with a step for teaching: its diagonal / 24, a handful of samples per ray.");
  // Two controls a row where they fit side by side (the second at `column`), so that the tab's
  // controls are all in sight at 1280x800 without scrolling (tests/ui/test_ui_classroom.cpp).
  const float column = std::max(10.0f * ImGui::GetFontSize(), 0.5f * ImGui::GetContentRegionAvail().x);
  bool fine = live.pictureStepVoxels > 0.0f;
  if (ImGui::Checkbox("Fine picture", &fine)) live.pictureStepVoxels = fine ? finePictureStep(r.stepVoxels) : 0.0f;
  note("Controls/Fine picture");
  helpMarker(
      "On: the live view and Render Image sample every 0.5 voxel (or the step above if it is finer), for a clean "
      "picture. The virtual screen's rays, the render preview and the ray table keep the step above. Off: "
      "everything uses the step above, so you see what it does to the picture.");
  // Beside it: both are about the live picture.
  engine::TeachingSceneOptions& o = live.sceneOptions;
  ImGui::SameLine(column);
  ImGui::Checkbox("Show live preview", &o.showPreview);
  note("Controls/Show live preview");
  helpMarker(
      "The live GPU raycast of the whole volume from your view. Off: the grey box alone, so the rays stand out.");

  ImGui::TextUnformatted("Compositing");
  helpMarker("How the samples along a ray become one pixel.");
  const Compositing methods[] = {Compositing::Accumulate, Compositing::Average, Compositing::Maximum,
                                 Compositing::First};
  const char* names[] = {"Accumulate", "Average", "Maximum", "First hit"};
  const char* explain[] = {
      "Front to back: each sample's colour weighted by its opacity and by the light still getting through (the "
      "emission-absorption model).",
      "The mean of the samples' densities along the ray (an X-ray-like picture).",
      "The largest density along the ray (maximum intensity projection).",
      "The first sample whose density reaches the density matching value: an iso-surface."};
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
  // The cutoff beside its switch, named inside the slider: a row saved, so that the clip plane's
  // sliders too fit at 1280x800.
  ImGui::SameLine();
  ImGui::BeginDisabled(!r.earlyTermination);
  ImGui::SetNextItemWidth(-1.0f);
  ImGui::SliderFloat("##Opacity cutoff", &r.opacityCutoff, 0.0f, 1.0f, "cutoff %.2f");
  note("Controls/Opacity cutoff");
  tip("With early ray termination: the opacity O at which a ray stops (0.99: when 1 % of the light is left).");
  ImGui::EndDisabled();
  ImGui::Checkbox("Skip empty space", &r.skipEmptySpace);
  note("Controls/Skip empty space");
  helpMarker(
      "Accumulate: jump over macro cells (4x4x4 voxels) where the transfer function shows nothing. The "
      "picture is the same bit for bit, with fewer samples; the selected ray shows the jumps.");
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
  ImGui::SameLine(column);
  ImGui::Checkbox("Opacity correction", &r.opacityCorrection);
  note("Controls/Opacity correction");
  helpMarker(
      "On: α = 1 − (1 − o)^(ℓ/δ), so the picture does not change with the sample distance. "
      "Off (the per-sample teaching mode): α = o, so more samples make the volume more opaque.");
  ImGui::ColorEdit3("Background", &r.background.x, ImGuiColorEditFlags_NoInputs);
  note("Controls/Background");
  tip("The colour behind the volume: what a ray that gathers no opacity shows (B in P = C + (1 − O)·B).");
  ImGui::SameLine(column);
  clipPlaneControls(r, labels);
  applySettings(frame, r);

  ImGui::Separator();
  ImGui::Checkbox("Hide rays that miss", &o.hideMissedRays);
  note("Controls/Hide rays that miss");
  tip("Draw only the rays that pass through the volume's box.");
  ImGui::SameLine(column);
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
  ImGui::SameLine();
  ImGui::SetNextItemWidth(-labelRoom("Speed", false));
  ImGui::SliderFloat("Speed", &speed, 0.0f, 10.0f, "%.1f");
  note("Controls/Speed");
  tip("How fast the rays grow during the animation.");
  a.speed = speed / 3.0f;
  live.animation.setSettings(a);

  ImGui::Separator();
  messageLine(message_, messageIsError_);
}

}  // namespace vvrt::ui
