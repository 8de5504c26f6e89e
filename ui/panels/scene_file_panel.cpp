// The scene file tab: the whole state saved to or loaded from a scene file (the volume loads on
// the dataset's worker; the rest applies once it is there, TeachingUi::pollWorkers); the teaching
// scene exported as glTF (engine/scene/scene_export.h); the scene's meshes, opened, recoloured
// and removed (RENDERING.md §10).
#include <filesystem>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "vvrt/engine/input/orbit_controller.h"
#include "vvrt/engine/scene/scene_export.h"
#include "vvrt/engine/session/live_scene.h"
#include "vvrt/ui/panels/panel_util.h"
#include "vvrt/ui/teaching_ui.h"

namespace vvrt::ui {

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
      if (sceneFile_.meshes) {
        s.meshes.clear();
        for (const OpenedMesh& m : *sceneFile_.meshes) s.meshes.push_back(m.placement);
      }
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
      loadVolume(s.volume, s.meshes);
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

  ImGui::Separator();
  ImGui::TextUnformatted("Export glTF");
  helpMarker(
      "The teaching scene (box, virtual camera and frustum, screen pixels, rays, samples, meshes) as a "
      "glTF 2.0 file any glTF viewer or web page opens (docs/cli.md, vvrt export).");
  ImGui::SetNextItemWidth(-1);
  ImGui::InputTextWithHint("##gltf path", SceneFilePanelState::kDefaultGltfPath, &sceneFile_.gltfPath);
  note("Scene/glTF path");
  tip("The .glb file to write.");
  if (ImGui::Button("Export glTF")) exportGltf(frame);
  note("Scene/Export glTF");
  tip("Write the teaching scene as it is now, seen from the 3D view's camera, to the file.");
  ImGui::SameLine();
  ImGui::Checkbox("instanced", &sceneFile_.gltfInstancing);
  note("Scene/glTF instanced");
  tip("On: samples and rays as EXT_mesh_gpu_instancing (small; three.js, Babylon.js). Off: plain triangles every "
      "glTF viewer draws, many times larger.");

  ImGui::Separator();
  meshSection(frame);
  messageLine(message_, messageIsError_);
}

void TeachingUi::exportGltf(UiFrame& frame) {
  engine::LiveScene& live = frame.live;
  const std::string path = sceneFile_.gltfPath.empty() ? SceneFilePanelState::kDefaultGltfPath : sceneFile_.gltfPath;
  try {
    GltfExportOptions gltf;
    gltf.instancing = sceneFile_.gltfInstancing;
    const std::optional<Camera> observer = frame.orbit ? std::optional<Camera>(frame.orbit->camera()) : std::nullopt;
    const GltfExportCounts n = engine::exportTeachingSession(live.session, live.meshes(), live.sceneOptions, gltf, path,
                                                             observer ? &*observer : nullptr);
    setMessage("Exported " + path + " (" + std::to_string(n.instances) + " samples and ray pieces, " +
                   std::to_string(n.triangles) + " triangles, " + std::to_string((n.bufferBytes + 1023) / 1024) +
                   " KiB)",
               false);
  } catch (const std::exception& e) {
    setMessage(e.what(), true);
  }
}

std::vector<MeshAsset> placedMeshes(const std::vector<OpenedMesh>& meshes) {
  std::vector<MeshAsset> out;
  for (const OpenedMesh& m : meshes) out.push_back(placeMesh(m.file, m.placement.transform, m.placement.colour));
  return out;
}

void TeachingUi::openMesh(UiFrame& frame, const std::string& path) {
  if (!sceneFile_.meshes) return;
  try {
    OpenedMesh m;
    m.placement.file = path;
    m.file = loadMeshAsset(path);
    sceneFile_.meshes->push_back(std::move(m));
    frame.live.setMeshes(placedMeshes(*sceneFile_.meshes));
    sceneFile_.meshPath.clear();  // ready for the next; a failed path stays to be corrected
    setMessage("Opened " + path + " (" + std::to_string(sceneFile_.meshes->back().file.triangleCount()) + " triangles)",
               false);
  } catch (const std::exception& e) {
    setMessage(e.what(), true);  // the meshes stay as they were
  }
}

void TeachingUi::meshSection(UiFrame& frame) {
  engine::LiveScene& live = frame.live;
  if (!sceneFile_.meshes) {
    // The scene's own meshes, read once more in their file space so they can be recoloured and
    // removed here; a file that fails now (changed since the start) is left out with a message.
    sceneFile_.meshes.emplace();
    for (const MeshPlacement& p : live.session.scene().meshes) {
      try {
        sceneFile_.meshes->push_back({p, loadMeshAsset(p.file)});
      } catch (const std::exception& e) {
        setMessage(e.what(), true);
      }
    }
  }
  ImGui::TextUnformatted("Meshes");
  helpMarker(
      "Opaque glTF meshes in the volume's world (RENDERING.md §10): the rays stop at them and the live "
      "view draws them in depth with the volume.");
  const float openW =
      ImGui::CalcTextSize("Open mesh").x + 2.0f * ImGui::GetStyle().FramePadding.x + ImGui::GetStyle().ItemSpacing.x;
  ImGui::SetNextItemWidth(-openW);
  const bool entered = ImGui::InputTextWithHint("##mesh path", "path to a .glb or .gltf file", &sceneFile_.meshPath,
                                                ImGuiInputTextFlags_EnterReturnsTrue);
  note("Scene/Mesh path");
  tip("Type the path of a glTF 2.0 file (Enter opens it).");
  ImGui::SameLine();
  ImGui::BeginDisabled(sceneFile_.meshPath.empty());
  if ((ImGui::Button("Open mesh") || entered) && !sceneFile_.meshPath.empty()) {
    const std::string path = sceneFile_.meshPath;  // openMesh clears the field
    openMesh(frame, path);
  }
  note("Scene/Open mesh");
  tip("Read the file and place it as the file places it; a bad file leaves a message and the meshes as they were.");
  ImGui::EndDisabled();
  bool changed = false;
  std::optional<std::size_t> remove;
  for (std::size_t i = 0; i < sceneFile_.meshes->size(); ++i) {
    OpenedMesh& m = (*sceneFile_.meshes)[i];
    ImGui::PushID(int(i));
    const std::string name = std::filesystem::path(m.placement.file).filename().string();
    bool override = m.placement.colour.has_value();
    if (ImGui::Checkbox("##override", &override)) {
      m.placement.colour = override ? std::optional<glm::vec3>(glm::vec3(0.8f)) : std::nullopt;
      changed = true;
    }
    note("Scene/mesh " + std::to_string(i) + " override");
    tip("Draw the mesh in one colour instead of its materials.");
    ImGui::SameLine();
    glm::vec3 colour = m.placement.colour.value_or(glm::vec3(0.8f));
    ImGui::BeginDisabled(!override);
    if (ImGui::ColorEdit3("##colour", &colour.x, ImGuiColorEditFlags_NoInputs)) {
      m.placement.colour = colour;
      changed = true;
    }
    ImGui::EndDisabled();
    note("Scene/mesh " + std::to_string(i) + " colour");
    ImGui::SameLine();
    ImGui::Text("%s  (%zu triangles)", name.c_str(), m.file.triangleCount());
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", m.placement.file.c_str());
    ImGui::SameLine();
    if (ImGui::SmallButton("Remove")) remove = i;
    note("Scene/mesh " + std::to_string(i) + " remove");
    tip("Take the mesh out of the scene.");
    ImGui::PopID();
  }
  if (remove) {
    sceneFile_.meshes->erase(sceneFile_.meshes->begin() + std::ptrdiff_t(*remove));
    changed = true;
  }
  if (sceneFile_.meshes->empty()) ImGui::TextDisabled("no meshes");
  if (changed) live.setMeshes(placedMeshes(*sceneFile_.meshes));
}

}  // namespace vvrt::ui
