// The virtual camera tab: the camera whose rays the scene shows (position, direction, field of
// view), its screen (pixels, distance, opacity), the flight to it, and the volume's placement.
#include <algorithm>
#include <cmath>

#include <imgui.h>

#include "vvrt/engine/input/orbit_controller.h"
#include "vvrt/engine/session/live_scene.h"
#include "vvrt/raycast/error.h"
#include "vvrt/ui/panels/panel_util.h"
#include "vvrt/ui/teaching_ui.h"

namespace vvrt::ui {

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
  tip("Where the virtual camera stands (x, y, z in world units; drag or double-click to type). It keeps its "
      "direction.");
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
  const char* const rayGrids[] = {"", "1 ray", "2×2 rays", "3×3 rays"};
  ImGui::SliderInt("Super-sampling", &vs.supersample, 1, kMaxSupersample, rayGrids[std::clamp(vs.supersample, 1, 3)],
                   ImGuiSliderFlags_AlwaysClamp);
  note("Camera/Super-sampling");
  tip("k×k rays per pixel (1–3), spread evenly over the pixel; the pixel's colour is the mean of their colours. "
      "Smooths the edges the single centre ray gets wrong (aliasing), at k² the work.");
  vs.supersample = std::clamp(vs.supersample, 1, kMaxSupersample);
  // At most kMaxVirtualScreenRays rays in all: a larger screen takes fewer rays per pixel.
  while (vs.supersample > 1 && vs.width * vs.height * vs.supersample * vs.supersample > kMaxVirtualScreenRays)
    --vs.supersample;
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
  if (vs.supersample != old.supersample) ray_.subRay = 0;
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

}  // namespace vvrt::ui
