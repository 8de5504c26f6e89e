// One Dear ImGui context and its two backends: the OpenGL3 renderer (Debian's source compiled
// into vvrt_ui with IMGUI_IMPL_OPENGL_LOADER_CUSTOM, so it calls GL through the project's glad
// and works under OSMesa) and, for a window, the GLFW platform backend. Without a window it is
// headless: the caller gives the display size and the input each frame (ScriptedInput), which
// is how tests drive the panels and how the headset's quad feeds its pointer. Owns the context
// and the fonts; draws nothing by itself (the panels are TeachingUi's).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>

struct ImGuiContext;
struct GLFWwindow;

namespace vvrt::ui {

// The input of one headless frame, as a window would deliver it.
struct ScriptedInput {
  glm::vec2 mouse{-1e6f, -1e6f};  // pixels from the top-left corner; far away: no mouse
  bool left = false, right = false, middle = false;
  float wheel = 0.0f;
  std::string text;  // characters typed this frame (UTF-8)
  bool enter = false, backspace = false, ctrl = false;
};

class ImGuiLayer {
 public:
  // The content scales the panels follow (fonts and sizes), outside which a value is clamped.
  static constexpr float kMinContentScale = 0.5f, kMaxContentScale = 4.0f;
  // A context for a GLFW window (its GL context current): installs GLFW's callbacks (chained
  // to any the window had). `scale`: the panels' size (fonts, paddings) as a multiple of the
  // default; 0 takes the monitor's content scale (glfwGetWindowContentScale: 2 on a 4K monitor
  // at 200 %). Null with `error` when the GL backend cannot start.
  static std::unique_ptr<ImGuiLayer> createForWindow(GLFWwindow* window, std::string& error, float scale = 0.0f);
  // A context with no window (a GL context must be current); `scale` as above, 0: 1.
  static std::unique_ptr<ImGuiLayer> createHeadless(std::string& error, float scale = 0.0f);
  ~ImGuiLayer();
  ImGuiLayer(const ImGuiLayer&) = delete;
  ImGuiLayer& operator=(const ImGuiLayer&) = delete;

  // Makes this layer's ImGui context the current one (each layer has its own).
  void makeCurrent() const;
  // Starts a frame: from the window (size, input, time), or from the given size and input.
  // `pressedKeys`: the GLFW keys pressed since the last frame (the window's event queue); one
  // already released again is shown down for this frame, so ImGui sees a tap shorter than a frame.
  void newFrame(double dt, const std::vector<int>& pressedKeys = {});
  void newFrame(glm::vec2 displaySize, double dt, const ScriptedInput& input);
  // Ends the frame (ImGui::Render): the draw data is ready; widgets can no longer be added.
  void endFrame();
  // Draws the last ended frame into the bound framebuffer (viewport = the display size).
  void render();

  // The scale the fonts and sizes were made for.
  float contentScale() const { return scale_; }
  // Whether a font with Greek letters and math symbols was loaded (else formulas use ASCII).
  bool unicodeFont() const { return unicodeFont_; }
  ImGuiContext* context() const { return context_; }
  bool headless() const { return window_ == nullptr; }

 private:
  ImGuiLayer() = default;
  bool init(GLFWwindow* window, std::string& error, float scale);

  ImGuiContext* context_ = nullptr;
  GLFWwindow* window_ = nullptr;
  bool rendererReady_ = false, platformReady_ = false, unicodeFont_ = false;
  bool frameOpen_ = false;
  float scale_ = 1.0f;
  ScriptedInput previous_;
  std::vector<int> tapped_;  // keys shown down for the last frame only
};

// A style for the panels: dark, readable on the grey scene background, slightly larger spacing.
void applyVvrtStyle();

}  // namespace vvrt::ui
