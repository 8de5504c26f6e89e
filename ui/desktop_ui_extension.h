// The panels in the desktop window (engine/desktop/desktop_extension.h): an ImGui context on the
// window, the whole TeachingUi built in beginFrame (so its edits reach LiveScene::prepare in the
// same frame), drawn over the scene in drawOverlay. A click in the 3D view that is not a drag and
// not over a panel picks a virtual-screen pixel (through its quad or its ray); a press on a
// handle of the gizmo (ui/gizmo_tool.h) drags it, and the gizmo is drawn over the scene, under the
// panels.
#pragma once

#include <memory>
#include <string>

#include <glm/glm.hpp>

#include "vvrt/engine/desktop/desktop_extension.h"
#include "vvrt/ui/imgui_layer.h"
#include "vvrt/ui/teaching_ui.h"
#include "vvrt/ui/world_panel.h"

namespace vvrt::ui {

class DesktopUiExtension final : public engine::DesktopExtension {
 public:
  explicit DesktopUiExtension(UiOptions options = {});
  ~DesktopUiExtension() override;

  void attach(engine::DesktopContext& ctx) override;
  void beginFrame(engine::DesktopContext& ctx) override;
  bool capturesMouse() const override;
  bool capturesKeyboard() const override;
  void drawOverlay(engine::DesktopContext& ctx, const engine::RenderTarget& target) override;
  void detach(engine::DesktopContext& ctx) override;

  TeachingUi* ui() { return ui_.get(); }
  // Whether the panels are on a quad in the world (a headset's menu button shows them).
  bool worldPanelShown() const { return worldPanelShown_; }
  const std::string& error() const { return error_; }  // why the UI is off, when it is

 private:
  UiOptions options_;
  std::unique_ptr<ImGuiLayer> layer_;
  std::unique_ptr<TeachingUi> ui_;
  std::string error_;
  bool capturesMouse_ = false, capturesKeyboard_ = false;
  bool pressed_ = false;  // the left button went down in the window and is not yet up
  glm::vec2 pressAt_{0};
  bool pressOverUi_ = false;
  bool pressOnGizmo_ = false;  // the press went down on a gizmo handle: it drags until released

  // The panel layout kept in options_.layoutFile: read at attach, written at detach.
  void restoreLayout(engine::DesktopContext& ctx);
  void saveLayout(engine::DesktopContext& ctx);

  // In VR: the panels as a world-space quad, driven by the headset's pointers.
  void updateWorldPanel(engine::DesktopContext& ctx);
  std::unique_ptr<WorldPanel> worldPanel_;
  std::unique_ptr<TeachingUi> worldUi_;  // its own panel state; the same LiveScene
  bool worldPanelShown_ = false;
  bool worldPanelFailed_ = false;
  bool glyphSizeSaid_ = false;  // the panel's legibility, said once on stderr
};

}  // namespace vvrt::ui
