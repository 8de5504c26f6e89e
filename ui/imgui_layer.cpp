#include "vvrt/ui/imgui_layer.h"

#include <glad/gl.h>

#include <algorithm>
#include <filesystem>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

namespace vvrt::ui {

namespace {

// Latin-1, combining diacritics (the macron of d̄), Greek, general punctuation, super/subscripts,
// arrows, math operators, shapes, check marks: what the formulas (α, Σ, ←, −, ·, ≥, ℓ, δ, Δ, d₀),
// the table's ▸ ■ and the tutorial's ticks need (tests/ui/test_ui_classroom.cpp checks them).
const ImWchar kGlyphRanges[] = {0x0020, 0x00FF, 0x0300, 0x036F, 0x0370, 0x03FF, 0x2000, 0x206F,
                                0x2070, 0x209F, 0x2100, 0x214F, 0x2190, 0x21FF, 0x2200, 0x22FF,
                                0x2300, 0x23FF, 0x25A0, 0x25FF, 0x2700, 0x27BF, 0};

bool loadFonts(ImGuiIO& io, float scale) {
  for (const char* path : {"/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf", "/usr/share/fonts/TTF/DejaVuSans.ttf"}) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) continue;
    ImFontConfig config;
    config.OversampleH = 2;
    if (io.Fonts->AddFontFromFileTTF(path, 15.0f * scale, &config, kGlyphRanges)) return true;
  }
  ImFontConfig config;
  config.SizePixels = 13.0f * scale;
  io.Fonts->AddFontDefault(&config);
  return false;
}

}  // namespace

void applyVvrtStyle() {
  ImGui::StyleColorsDark();
  ImGuiStyle& s = ImGui::GetStyle();
  s.WindowRounding = 4.0f;
  s.FrameRounding = 3.0f;
  s.GrabRounding = 3.0f;
  s.WindowPadding = ImVec2(8, 8);
  s.FramePadding = ImVec2(6, 3);
  s.ItemSpacing = ImVec2(8, 5);
  s.Colors[ImGuiCol_WindowBg].w = 0.94f;
}

static float monitorContentScale(GLFWwindow* window) {
  float x = 1.0f, y = 1.0f;
  if (window) glfwGetWindowContentScale(window, &x, &y);
  return std::max(x, y);
}

std::unique_ptr<ImGuiLayer> ImGuiLayer::createForWindow(GLFWwindow* window, std::string& error, float scale) {
  std::unique_ptr<ImGuiLayer> layer(new ImGuiLayer());
  if (!window) {
    error = "no window for the UI";
    return nullptr;
  }
  if (!layer->init(window, error, scale > 0.0f ? scale : monitorContentScale(window))) return nullptr;
  return layer;
}

std::unique_ptr<ImGuiLayer> ImGuiLayer::createHeadless(std::string& error, float scale) {
  std::unique_ptr<ImGuiLayer> layer(new ImGuiLayer());
  if (!layer->init(nullptr, error, scale > 0.0f ? scale : 1.0f)) return nullptr;
  return layer;
}

bool ImGuiLayer::init(GLFWwindow* window, std::string& error, float scale) {
  IMGUI_CHECKVERSION();
  ImGuiContext* previous = ImGui::GetCurrentContext();
  context_ = ImGui::CreateContext();
  ImGui::SetCurrentContext(context_);
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // layouts come from the code, not from a file left in the cwd
  io.LogFilename = nullptr;
  // A 4K monitor at 200 % says 2 here: the fonts are rasterised at that size (sharp, not
  // stretched) and every padding, spacing and rounding grows with them; the layout's widths follow
  // the font size (teaching_ui.cpp's defaultLayout).
  scale_ = std::clamp(scale, kMinContentScale, kMaxContentScale);
  unicodeFont_ = loadFonts(io, scale_);
  applyVvrtStyle();
  ImGui::GetStyle().ScaleAllSizes(scale_);
  window_ = window;
  if (window_) {
    platformReady_ = ImGui_ImplGlfw_InitForOpenGL(window_, true);
    if (!platformReady_) {
      error = "the ImGui GLFW backend did not start";
      return false;
    }
  } else {
    io.BackendPlatformName = "vvrt_headless";
    // Keys the scripted input can press (ImGui 1.86 maps named keys to KeysDown indices).
    io.KeyMap[ImGuiKey_Enter] = 1;
    io.KeyMap[ImGuiKey_Backspace] = 2;
    io.KeyMap[ImGuiKey_Tab] = 3;
  }
  rendererReady_ = ImGui_ImplOpenGL3_Init("#version 330 core");
  if (!rendererReady_) {
    error = "the ImGui OpenGL3 backend did not start";
    return false;
  }
  if (previous) ImGui::SetCurrentContext(previous);
  return true;
}

ImGuiLayer::~ImGuiLayer() {
  if (!context_) return;
  ImGuiContext* previous = ImGui::GetCurrentContext();
  ImGui::SetCurrentContext(context_);
  if (frameOpen_) ImGui::EndFrame();
  if (rendererReady_) ImGui_ImplOpenGL3_Shutdown();
  if (platformReady_) ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext(context_);
  ImGui::SetCurrentContext(previous == context_ ? nullptr : previous);
}

void ImGuiLayer::makeCurrent() const { ImGui::SetCurrentContext(context_); }

void ImGuiLayer::newFrame(double dt, const std::vector<int>& pressedKeys) {
  makeCurrent();
  ImGui_ImplOpenGL3_NewFrame();
  if (window_) {
    ImGui_ImplGlfw_NewFrame();
    ImGuiIO& io = ImGui::GetIO();
    constexpr int keyCount = int(sizeof(io.KeysDown) / sizeof(io.KeysDown[0]));
    // Last frame's taps go up unless the key is really held now.
    for (int key : tapped_) io.KeysDown[key] = glfwGetKey(window_, key) == GLFW_PRESS;
    tapped_.clear();
    for (int key : pressedKeys) {
      if (key < 0 || key >= keyCount || io.KeysDown[key]) continue;
      io.KeysDown[key] = true;
      tapped_.push_back(key);
    }
  } else {
    ImGui::GetIO().DeltaTime = float(dt > 0 ? dt : 1.0 / 60.0);
  }
  ImGui::NewFrame();
  frameOpen_ = true;
}

void ImGuiLayer::newFrame(glm::vec2 displaySize, double dt, const ScriptedInput& input) {
  makeCurrent();
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = ImVec2(displaySize.x, displaySize.y);
  io.DisplayFramebufferScale = ImVec2(1, 1);
  io.DeltaTime = float(dt > 0 ? dt : 1.0 / 60.0);
  io.MousePos = ImVec2(input.mouse.x, input.mouse.y);
  io.MouseDown[0] = input.left;
  io.MouseDown[1] = input.right;
  io.MouseDown[2] = input.middle;
  io.MouseWheel = input.wheel;
  io.KeyCtrl = input.ctrl;
  io.KeysDown[1] = input.enter;
  io.KeysDown[2] = input.backspace;
  if (!input.text.empty()) io.AddInputCharactersUTF8(input.text.c_str());
  previous_ = input;
  ImGui_ImplOpenGL3_NewFrame();
  ImGui::NewFrame();
  frameOpen_ = true;
}

void ImGuiLayer::endFrame() {
  makeCurrent();
  if (!frameOpen_) return;
  ImGui::Render();
  frameOpen_ = false;
}

void ImGuiLayer::render() {
  makeCurrent();
  if (ImDrawData* data = ImGui::GetDrawData()) ImGui_ImplOpenGL3_RenderDrawData(data);
}

}  // namespace vvrt::ui
