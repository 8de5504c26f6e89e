// The UI without a window: an OSMesa context, an ImGui layer fed by ScriptedInput, a render
// target, and optionally the renderer to draw the live scene behind the panels. Tests drive the
// panels through it (mouse moves and clicks through ImGui's IO) and write PNGs of each panel.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "vvrt/engine/gl/framebuffer.h"
#include "vvrt/engine/gl/gl_context.h"
#include "vvrt/engine/render/frame_renderer.h"
#include "vvrt/ui/imgui_layer.h"
#include "vvrt/ui/teaching_ui.h"

namespace vvrt::ui {

class HeadlessUi {
 public:
  // Null with `error` when there is no GL context or the target or the UI cannot be made.
  // `uiScale`: the content scale the panels are made for (a 4K monitor's 2, forced).
  static std::unique_ptr<HeadlessUi> create(glm::ivec2 size, std::string& error, float uiScale = 1.0f);
  ~HeadlessUi();

  // One frame: the UI (all panels, or `single` alone) built from `input`, then the scene from
  // `observer` when drawScene (else a plain dark background), then the panels over it.
  void frame(TeachingUi& ui, UiFrame& frame, const ScriptedInput& input, std::optional<Panel> single = std::nullopt,
             bool drawScene = false, const Camera* observer = nullptr);
  // Mouse helpers: each runs frames (hover, press, release) at `at`.
  void click(TeachingUi& ui, UiFrame& f, glm::vec2 at, std::optional<Panel> single = std::nullopt, bool right = false);
  void doubleClick(TeachingUi& ui, UiFrame& f, glm::vec2 at, std::optional<Panel> single = std::nullopt);
  void drag(TeachingUi& ui, UiFrame& f, glm::vec2 from, glm::vec2 to, int steps = 6,
            std::optional<Panel> single = std::nullopt);

  std::vector<std::uint8_t> readRgb8() const;  // row 0 at the top
  void savePng(const std::string& path) const;
  glm::ivec2 size() const { return size_; }
  ImGuiLayer& layer() { return *layer_; }
  engine::FrameRenderer& renderer() { return *renderer_; }
  const gl::GlInfo& glInfo() const { return context_->info(); }

 private:
  HeadlessUi() = default;
  glm::ivec2 size_{0};
  std::unique_ptr<gl::GlContext> context_;
  std::unique_ptr<engine::FrameRenderer> renderer_;
  std::unique_ptr<gl::Framebuffer> target_;
  std::unique_ptr<ImGuiLayer> layer_;
};

}  // namespace vvrt::ui
