#include "vvrt/ui/exhibit_extension.h"

#include <glad/gl.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <iostream>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include "vvrt/engine/desktop/desktop_input.h"
#include "vvrt/engine/gl/glfw_context.h"
#include "vvrt/engine/input/orbit_controller.h"
#include "vvrt/engine/session/live_scene.h"
#include "vvrt/raycast/error.h"
#include "vvrt/raycast/image.h"
#include "vvrt/raycast/tracer.h"
#include "vvrt/ui/exhibit_band.h"

namespace vvrt::ui {

namespace {

// The methods a visitor chooses from, in the order of their buttons.
const std::vector<std::pair<Compositing, const char*>>& methods() {
  static const std::vector<std::pair<Compositing, const char*>> list = {
      {Compositing::Accumulate, "method.accumulate"},
      {Compositing::Maximum, "method.maximum"},
      {Compositing::First, "method.first"},
      {Compositing::Average, "method.average"},
  };
  return list;
}

const char* kFontPath = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

ImTextureID textureId(const gl::Texture2D& t) { return reinterpret_cast<ImTextureID>(std::uintptr_t(t.id())); }

// A thick frame around the last item: the chosen dataset or method.
void markChosen() {
  ImGui::GetWindowDrawList()->AddRect(ImGui::GetItemRectMin(), ImGui::GetItemRectMax(), IM_COL32(242, 190, 76, 255),
                                      6.0f, 0, 5.0f);
}

}  // namespace

void bandText(ImFont* font, const std::string& text, glm::vec2 centre, float alpha) {
  if (text.empty() || !font) return;
  ImDrawList* dl = ImGui::GetForegroundDrawList();
  ImGui::PushFont(font);
  const float wrap = ImGui::GetIO().DisplaySize.x * 0.8f;
  const ImVec2 size = font->CalcTextSizeA(font->FontSize, FLT_MAX, wrap, text.c_str());
  const ImVec2 at(centre.x - size.x * 0.5f, centre.y - size.y * 0.5f);
  dl->AddRectFilled(ImVec2(at.x - 24, at.y - 12), ImVec2(at.x + size.x + 24, at.y + size.y + 12),
                    IM_COL32(0, 0, 0, int(150 * alpha)), 12.0f);
  dl->AddText(font, font->FontSize, at, IM_COL32(255, 255, 255, int(255 * alpha)), text.c_str(), nullptr, wrap);
  ImGui::PopFont();
}

ExhibitExtension::ExhibitExtension(ExhibitOptions options) : options_(std::move(options)) {
  if (!options_.config || options_.datasets.empty() || !options_.clock)
    throw InputError("the exhibit needs a config, a clock and at least one dataset");
  session_ = std::make_unique<ExhibitSession>(options_.config->timeouts, options_.config->pin, *options_.clock);
  std::vector<const ExhibitDataset*> shown;
  for (const ExhibitShownDataset& d : options_.datasets) shown.push_back(d.config);
  tour_ = std::make_unique<ExhibitTour>(std::move(shown));
  options_.strings.setLanguage(options_.config->language);
  buildStory();
  makeThumbnails();
}

void ExhibitExtension::buildStory() {
  // Steps on a dataset that did not load are left out (logged); the rest keep their order.
  std::size_t previous = kStoryStart;
  const std::vector<StoryStep>& steps = options_.config->story;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const StoryBasis* basis = findStoryBasis(steps[i].basis);
    std::size_t dataset = previous;
    if (!steps[i].dataset.empty()) {
      dataset = options_.datasets.size();
      for (std::size_t d = 0; d < options_.datasets.size(); ++d)
        if (options_.datasets[d].config->id == steps[i].dataset) dataset = d;
    }
    if (!basis || dataset == options_.datasets.size()) {
      say("story: step " + std::to_string(i + 1) + " is left out (its dataset '" + steps[i].dataset +
          "' is not shown)");
      continue;
    }
    previous = dataset;
    story_.push_back({&steps[i], basis, dataset});
  }
}

ExhibitExtension::~ExhibitExtension() = default;

void ExhibitExtension::say(const std::string& line) {
  if (options_.log) options_.log(line);
}

void ExhibitExtension::makeThumbnails() {
  // The CPU tracer, once at start: each dataset as its scene shows it, and under each method.
  for (const ExhibitShownDataset& d : options_.datasets) {
    Thumbnails t;
    const auto render = [&](const RenderSettings& settings) {
      const Tracer tracer(*d.volume, d.scene.transferFunction, settings, d.scene.model);
      return toRgb8(tracer.render(d.camera, kThumbnail, kThumbnail));
    };
    bool fromFile = false;
    if (!d.config->picture.empty()) {
      try {
        int w = 0, h = 0;
        std::vector<std::uint8_t> rgb = readPngRgb8(d.config->picture, w, h);
        if (w == kThumbnail && h == kThumbnail) {
          t.dataset = std::move(rgb);
          fromFile = true;
        } else {
          say("dataset '" + d.config->id + "': picture " + d.config->picture + " is " + std::to_string(w) + "x" +
              std::to_string(h) + ", not " + std::to_string(kThumbnail) + "x" + std::to_string(kThumbnail) +
              "; a rendered one is shown");
        }
      } catch (const InputError& e) {
        say("dataset '" + d.config->id + "': " + e.what() + "; a rendered picture is shown");
      }
    }
    if (!fromFile) t.dataset = render(d.scene.render);
    for (const auto& [method, key] : methods()) {
      RenderSettings r = d.scene.render;
      r.compositing = method;
      t.methods.push_back(render(r));
    }
    t.methodTextures.resize(t.methods.size());
    thumbnails_.push_back(std::move(t));
  }
  if (!story_.empty()) {
    // The story's button: its first step's dataset cut open, with that step's look.
    const ShownStoryStep& first = story_.front();
    const ExhibitShownDataset& d = options_.datasets[first.dataset == kStoryStart ? 0 : first.dataset];
    Scene scene = d.scene;
    StoryView view;
    applyStoryLook(first.basis->look, scene, view);
    const Tracer tracer(*d.volume, scene.transferFunction, withCut(scene.render, "front", d.camera), scene.model);
    storyPicture_ = toRgb8(tracer.render(d.camera, kThumbnail, kThumbnail));
  }
}

void ExhibitExtension::attach(engine::DesktopContext& ctx) {
  GLFWwindow* w = ctx.window.window();
  if (options_.kiosk && options_.config->fullscreen) {
    int count = 0;
    GLFWmonitor** monitors = glfwGetMonitors(&count);
    const int index = options_.config->monitor;
    if (monitors && count > 0) {
      if (index >= count)
        say("monitor " + std::to_string(index) + " is not there (" + std::to_string(count) +
            " found); using the primary one");
      GLFWmonitor* m = index < count ? monitors[index] : monitors[0];
      const GLFWvidmode* mode = glfwGetVideoMode(m);
      if (mode) glfwSetWindowMonitor(w, m, 0, 0, mode->width, mode->height, mode->refreshRate);
    }
  }
  if (options_.kiosk) {
    glfwSetWindowAttrib(w, GLFW_DECORATED, GLFW_FALSE);
    glfwSetInputMode(w, GLFW_CURSOR, GLFW_CURSOR_HIDDEN);
  }
  // No window manager's close (Alt+F4, a close button): only the operator's menu quits.
  glfwSetWindowCloseCallback(w, [](GLFWwindow* window) { glfwSetWindowShouldClose(window, GLFW_FALSE); });
  std::string error;
  layer_ = ImGuiLayer::createForWindow(w, error);
  if (!layer_) {
    say("the exhibit's interface is off: " + error);
  } else {
    // Large type for a screen read from a step away (the atlas is built on the first frame).
    layer_->makeCurrent();
    ImGuiIO& io = ImGui::GetIO();
    const float scale = std::max(0.5f, float(ctx.window.framebufferSize().y) / 1080.0f);
    big_ = io.Fonts->AddFontFromFileTTF(kFontPath, 44.0f * scale);
    medium_ = io.Fonts->AddFontFromFileTTF(kFontPath, 30.0f * scale);
    if (!big_ || !medium_) big_ = medium_ = io.Fonts->Fonts[0];
    io.IniFilename = nullptr;  // no imgui.ini: every start looks the same
  }
  if (!storyPicture_.empty())
    storyTexture_.uploadRgb8({kThumbnail, kThumbnail}, storyPicture_, gl::TextureFilter::Linear);
  for (Thumbnails& t : thumbnails_) {
    t.datasetTexture.uploadRgb8({kThumbnail, kThumbnail}, t.dataset, gl::TextureFilter::Linear);
    for (std::size_t m = 0; m < t.methods.size(); ++m)
      t.methodTextures[m].uploadRgb8({kThumbnail, kThumbnail}, t.methods[m], gl::TextureFilter::Linear);
  }
  resetAll(ctx);
  if (options_.startAsVisitor) session_->visitorInput();
}

void ExhibitExtension::detach(engine::DesktopContext&) {
  storyTexture_ = {};
  for (Thumbnails& t : thumbnails_) {
    t.datasetTexture = {};
    for (gl::Texture2D& m : t.methodTextures) m = {};
  }
  layer_.reset();
}

void ExhibitExtension::showDataset(engine::DesktopContext& ctx, std::size_t index) {
  index = std::min(index, options_.datasets.size() - 1);
  const ExhibitShownDataset& d = options_.datasets[index];
  engine::TeachingSession& s = ctx.scene.session;
  if (current_ != index || s.volumePtr() != d.volume) {
    s.setVolume(d.volume, d.scene.volume);
    ++counters_.datasetSwitches;
  }
  s.setTransferFunction(d.scene.transferFunction);
  s.setRenderSettings(withCut(d.scene.render, cut_, d.camera));
  s.setModel(d.scene.model);
  s.setVirtualScreen(d.scene.virtualScreen);
  storyMovedScreen_ = false;
  ctx.orbit.setCamera(d.camera);
  current_ = index;
}

void ExhibitExtension::applyLook(engine::DesktopContext& ctx, std::optional<Compositing> compositing,
                                 const std::string& tf, const std::string& cut, bool rays) {
  const ExhibitShownDataset& d = options_.datasets[current_];
  engine::TeachingSession& s = ctx.scene.session;
  RenderSettings r = d.scene.render;
  if (compositing) r.compositing = *compositing;
  cut_ = cut;
  s.setRenderSettings(withCut(r, cut_, d.camera));
  TransferFunction transfer = d.scene.transferFunction;
  if (!tf.empty()) {
    try {
      transfer = tf.rfind("preset:", 0) == 0 ? TransferFunction::preset(tf.substr(7)) : TransferFunction::fromFile(tf);
    } catch (const InputError& e) {
      say(std::string("tour: ") + e.what() + "; the dataset's own transfer function is shown");
    }
  }
  s.setTransferFunction(transfer);
  // Only where a story step moved the virtual camera: at a headset station the room's fit has
  // placed it beside the volume, and a reset here (a session starting) would undo that fit.
  if (storyMovedScreen_) s.setVirtualScreen(d.scene.virtualScreen);
  storyMovedScreen_ = false;
  ctx.scene.sceneOptions.selectedPixel.reset();
  if (rays != rays_) ctx.scene.animation.reset();
  rays_ = rays;
  engine::RayAnimationSettings a = ctx.scene.animation.settings();
  a.enabled = true;
  a.loop = true;
  a.mode = engine::RayAnimationMode::AllAtOnce;
  ctx.scene.animation.setSettings(a);
}

void ExhibitExtension::applyStoryLookNow(engine::DesktopContext& ctx, const StoryLook& look, const std::string& cut) {
  // The look over the dataset's own scene (exhibit_story.h), the way the tutorial's step does it.
  const ExhibitShownDataset& d = options_.datasets[current_];
  engine::TeachingSession& s = ctx.scene.session;
  Scene scene = d.scene;
  StoryView view;
  applyStoryLook(look, scene, view);
  cut_ = cut;
  s.setRenderSettings(withCut(scene.render, cut_, d.camera));
  s.setTransferFunction(scene.transferFunction);
  s.setVirtualScreen(scene.virtualScreen);
  storyMovedScreen_ = true;
  ctx.scene.sceneOptions.selectedPixel = view.selectedPixel;
  engine::RayAnimationSettings a = ctx.scene.animation.settings();
  const engine::RayAnimationMode mode =
      view.sequential ? engine::RayAnimationMode::Sequential : engine::RayAnimationMode::AllAtOnce;
  if (view.rays != rays_ || a.mode != mode) ctx.scene.animation.reset();
  rays_ = view.rays;
  a.enabled = true;
  a.loop = true;
  a.mode = mode;
  ctx.scene.animation.setSettings(a);
}

void ExhibitExtension::showStoryStep(engine::DesktopContext& ctx, std::size_t index) {
  if (index >= story_.size()) return;
  storyStep_ = index;
  const ShownStoryStep& st = story_[index];
  const std::size_t dataset = st.dataset == kStoryStart ? storyStartDataset_ : st.dataset;
  if (dataset != current_) {
    cut_.clear();
    showDataset(ctx, dataset);
  }
  applyStoryLookNow(ctx, st.basis->look, st.step->cut);
  ctx.orbit.setCamera(
      touredCamera(options_.datasets[current_].camera, st.step->orbitDegrees, st.step->elevationDegrees));
}

void ExhibitExtension::resetAll(engine::DesktopContext& ctx) {
  cut_.clear();
  storyStep_ = 0;
  storyOpen_ = false;
  rays_ = false;
  tourStep_ = tourDataset_ = ~0ul;
  options_.strings.setLanguage(options_.config->language);
  showDataset(ctx, 0);
  ctx.scene.sceneOptions.selectedPixel.reset();
  ctx.scene.sceneOptions.showGrid = false;  // the object is the focus
}

void ExhibitExtension::runTour(engine::DesktopContext& ctx) {
  const TourPosition p = tour_->at(session_->attractSeconds());
  const TourStep& step = tour_->step(p);
  if (p.dataset != tourDataset_) {
    cut_.clear();
    showDataset(ctx, p.dataset);
    tourDataset_ = p.dataset;
    tourStep_ = ~0ul;
  }
  if (p.step != tourStep_) {
    if (step.storyStep >= 0 && std::size_t(step.storyStep) < options_.config->story.size()) {
      const StoryStep& st = options_.config->story[std::size_t(step.storyStep)];
      if (const StoryBasis* b = findStoryBasis(st.basis)) applyStoryLookNow(ctx, b->look, st.cut);
    } else {
      applyLook(ctx, step.compositing, step.transferFunction, step.cut, step.rays);
    }
    tourStep_ = p.step;
  }
  ctx.orbit.setCamera(touredCamera(options_.datasets[current_].camera, p.turnDegrees, p.riseDegrees));
}

void ExhibitExtension::handleInput(engine::DesktopContext& ctx) {
  bool visitor = false;
  static const std::vector<engine::InputEvent> none;
  // The operator's corner (top-left, in window coordinates as the events' cursor is).
  int windowWidth = 0, windowHeight = 0;
  glfwGetWindowSize(ctx.window.window(), &windowWidth, &windowHeight);
  const double corner = std::max(48.0, 0.08 * double(std::min(windowWidth, windowHeight)));
  for (const engine::InputEvent& e : ctx.inputEvents ? *ctx.inputEvents : none) {
    using Kind = engine::InputEvent::Kind;
    if (e.kind == Kind::MouseButton && e.code == GLFW_MOUSE_BUTTON_LEFT)
      cornerDown_ =
          e.action == GLFW_PRESS && e.value.x >= 0 && e.value.y >= 0 && e.value.x < corner && e.value.y < corner;
    if (e.kind == Kind::Key && e.action == GLFW_PRESS && e.code == GLFW_KEY_O && (e.mods & GLFW_MOD_CONTROL) &&
        (e.mods & GLFW_MOD_SHIFT)) {
      session_->operatorChord();
      continue;
    }
    if (session_->pinPadOpen() || session_->operatorMenuOpen()) session_->operatorActivity();
    if (session_->pinPadOpen()) {
      if (e.kind == Kind::Char && e.code >= '0' && e.code <= '9') session_->pinDigit(char(e.code));
      else if (e.kind == Kind::Key && e.action == GLFW_PRESS && e.code == GLFW_KEY_BACKSPACE) session_->pinBackspace();
      else if (e.kind == Kind::Key && e.action == GLFW_PRESS && e.code == GLFW_KEY_ESCAPE) session_->closeOperator();
      continue;
    }
    if (session_->operatorMenuOpen()) continue;
    // Modifier keys alone are not a visitor (the operator's chord begins with them).
    const bool modifier = e.kind == Kind::Key && e.code >= GLFW_KEY_LEFT_SHIFT && e.code <= GLFW_KEY_RIGHT_SUPER;
    if ((e.kind == Kind::Key && e.action == GLFW_PRESS && !modifier) || e.kind == Kind::MouseButton ||
        e.kind == Kind::Scroll)
      visitor = true;
  }
  if (visitor) session_->visitorInput();
  session_->cornerHeld(cornerDown_);
}

void ExhibitExtension::handleEvents(engine::DesktopContext& ctx) {
  for (const ExhibitEvent& e : session_->takeEvents()) {
    if (options_.onEvent) options_.onEvent(e);
    switch (e.kind) {
      case ExhibitEvent::Kind::SessionStarted:
        say("visitor: session " + std::to_string(session_->sessions()) + " started");
        // The visitor starts where the tour was, without its cut or rays.
        applyLook(ctx, std::nullopt, "", "", false);
        ctx.orbit.setCamera(options_.datasets[current_].camera);
        break;
      case ExhibitEvent::Kind::SessionEnded: {
        char line[128];
        std::snprintf(line, sizeof line, "attract: session ended (%s) after %.0f s", e.reason.c_str(),
                      e.sessionSeconds);
        say(line);
        if (e.reason == "idle") ++counters_.idleTimeouts;
        else ++counters_.limitEnds;
        resetAll(ctx);
        break;
      }
      case ExhibitEvent::Kind::OperatorOpened: say("operator: menu opened"); break;
      case ExhibitEvent::Kind::PinRejected:
        ++counters_.pinRejected;
        pinRejectedShown_ = true;
        say("operator: wrong PIN");
        break;
      case ExhibitEvent::Kind::Quit:
        say("operator: quit");
        counters_.quitRequested = true;
        ctx.quit = true;
        break;
      case ExhibitEvent::Kind::Reload:
        say("operator: reload");
        counters_.reloadRequested = true;
        ctx.quit = true;  // the command reads the config again and starts over
        break;
    }
  }
  counters_.sessions = session_->sessions();
  counters_.visitorSeconds = session_->visitorSecondsTotal();
}

void ExhibitExtension::beginFrame(engine::DesktopContext& ctx) {
  // The frame budget holds always, not only while the view moves: a still view at full quality
  // can take seconds a frame on software GL, and a visitor's touch must answer within a frame.
  // On a GPU that draws full quality within the budget the finest level is what is drawn.
  ctx.moved = true;
  if (options_.onFrame && ctx.frame > 0) options_.onFrame(ctx.dt * 1000.0);
  if (options_.steppedClock) options_.steppedClock->advance(options_.stepSeconds);
  handleInput(ctx);
  followHeadset();
  session_->update();
  handleEvents(ctx);
  if (session_->mode() == ExhibitMode::Attract) runTour(ctx);
  // A synthetic visitor's presses (tests): only where the buttons are, in visitor mode.
  for (const VisitorAction& a : queued_)
    if (session_->mode() == ExhibitMode::Visitor && !session_->pinPadOpen() && !session_->operatorMenuOpen())
      act(ctx, a);
  queued_.clear();
  if (!layer_) {
    capturesMouse_ = session_->mode() == ExhibitMode::Attract;
    return;
  }
  layer_->newFrame(ctx.dt);
  const ImGuiIO& io = ImGui::GetIO();
  const glm::vec2 display(io.DisplaySize.x, io.DisplaySize.y);
  if (session_->mode() == ExhibitMode::Attract) {
    drawAttract(display);
    drawStationInvite(display);
  } else if (mirrorShown()) {
    drawStation(display);
  } else {
    drawVisitor(ctx, display);
  }
  drawCountdown(display);
  drawOperator(display);
  drawFade(display);
  // Clicks on the buttons count as input too (handleInput saw them); drags in the free part of
  // the screen turn the object in visitor mode, never in attract mode.
  capturesMouse_ = session_->mode() == ExhibitMode::Attract || io.WantCaptureMouse || session_->pinPadOpen() ||
                   session_->operatorMenuOpen();
  layer_->endFrame();
  handleEvents(ctx);  // the buttons' own (the operator's menu)
}

void ExhibitExtension::endFrame(engine::DesktopContext& ctx) {
  // Constrained interaction: a visitor's drag, wheel or pan cannot take the object out of view;
  // what went past the limits this frame is pulled back before the next.
  if (session_->mode() != ExhibitMode::Visitor || ctx.orbit.flying()) return;
  const Camera now = ctx.orbit.camera();
  const Camera held =
      limitVisitorCamera(now, options_.datasets[current_].camera, options_.datasets[current_].config->pointsOfInterest);
  if (held.eye != now.eye || held.target != now.target) ctx.orbit.setCamera(held);
}

bool ExhibitExtension::drawScene(engine::DesktopContext& ctx, const engine::RenderTarget& target) {
  // The headset's wearer's view while one wears it (the queue watches), else the object, and the
  // virtual camera's rays only when the tour or the visitor asks for them.
  if (mirrorShown() && options_.drawHeadsetMirror && options_.drawHeadsetMirror(ctx, target)) return true;
  ctx.scene.draw(ctx.renderer, ctx.views, target, ctx.frameInput(rays_), false);
  return true;
}

void ExhibitExtension::drawOverlay(engine::DesktopContext&, const engine::RenderTarget&) {
  if (layer_) layer_->render();
}

const std::vector<std::string>& ExhibitExtension::visitorCuts() {
  static const std::vector<std::string> cuts = {"", "front", "top", "side"};
  return cuts;
}

void ExhibitExtension::act(engine::DesktopContext& ctx, const VisitorAction& a) {
  // What each of the visitor's buttons does (the buttons and a test's synthetic visitor alike).
  const Compositing now = ctx.scene.session.scene().render.compositing;
  switch (a.kind) {
    case VisitorAction::Kind::Dataset:
      if (a.index >= options_.datasets.size()) return;
      cut_.clear();
      storyStep_ = 0;
      storyOpen_ = false;
      showDataset(ctx, a.index);
      break;
    case VisitorAction::Kind::Method:
      if (a.index < methods().size()) applyLook(ctx, methods()[a.index].first, "", cut_, rays_);
      break;
    case VisitorAction::Kind::Cut:
      if (a.index < visitorCuts().size()) applyLook(ctx, now, "", visitorCuts()[a.index], rays_);
      break;
    case VisitorAction::Kind::Rays: applyLook(ctx, now, "", cut_, !rays_); break;
    case VisitorAction::Kind::Story:
      if (story_.empty()) return;
      storyOpen_ = !storyOpen_;
      if (storyOpen_) {
        storyStartDataset_ = current_;
        showStoryStep(ctx, 0);
      } else {
        storyStep_ = 0;
      }
      break;
    case VisitorAction::Kind::StoryBack:
      if (storyOpen_ && storyStep_ > 0) showStoryStep(ctx, storyStep_ - 1);
      break;
    case VisitorAction::Kind::StoryNext:
      if (!storyOpen_ || story_.empty()) return;
      if (storyStep_ + 1 >= story_.size()) {
        storyOpen_ = false;  // Done: the last step stays on the screen to play with
        storyStep_ = 0;
        break;
      }
      showStoryStep(ctx, storyStep_ + 1);
      break;
    case VisitorAction::Kind::Language: {
      const std::vector<std::string>& langs = options_.strings.languages();
      if (langs.size() < 2) return;
      const auto at = std::find(langs.begin(), langs.end(), options_.strings.language());
      const std::string next = (at == langs.end() || at + 1 == langs.end()) ? langs.front() : *(at + 1);
      options_.strings.setLanguage(next);
      say("visitor: language " + next);
      break;
    }
  }
}

void ExhibitExtension::drawAttract(glm::vec2 display) {
  const ExhibitStrings& s = options_.strings;
  const TourPosition p = tour_->at(session_->attractSeconds());
  const TourStep& step = tour_->step(p);
  const ExhibitDataset& d = tour_->dataset(p.dataset);
  if (!options_.config->title.empty())
    bandText(big_, s.text(options_.config->title), {display.x * 0.5f, display.y * 0.08f});
  bandText(medium_, s.text(d.title), {display.x * 0.5f, display.y * 0.18f});
  // A caption fades in and out with its shot.
  const double fadeIn = std::min(1.0, p.stepSeconds / 0.8),
               fadeOut = std::min(1.0, (step.seconds - p.stepSeconds) / 0.8);
  std::string caption = step.caption;
  if (caption.empty() && step.storyStep >= 0 && std::size_t(step.storyStep) < options_.config->story.size())
    caption = storyCaption(options_.config->story[std::size_t(step.storyStep)]);
  if (!caption.empty())
    bandText(medium_, s.text(caption), {display.x * 0.5f, display.y * 0.80f}, float(std::min(fadeIn, fadeOut)));
  const float pulse = 0.65f + 0.35f * float(std::sin(session_->attractSeconds() * 2.5));
  bandText(big_, s.text("ui.touch_to_start"), {display.x * 0.5f, display.y * 0.92f}, pulse);
}

void ExhibitExtension::drawVisitor(engine::DesktopContext& ctx, glm::vec2 display) {
  const ExhibitStrings& s = options_.strings;
  const ImGuiWindowFlags fixed = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove |
                                 ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoBringToFrontOnFocus;
  const float side = std::max(200.0f, display.x * 0.19f);
  const float pic = std::min(side - 48.0f, display.y * 0.16f);
  ImGui::PushStyleVar(ImGuiStyleVar_WindowRounding, 0.0f);
  ImGui::PushStyleColor(ImGuiCol_WindowBg, ImVec4(0.05f, 0.06f, 0.08f, 0.75f));

  // Left: the datasets, as pictures with their names.
  ImGui::SetNextWindowPos(ImVec2(0, 0));
  ImGui::SetNextWindowSize(ImVec2(side, display.y));
  ImGui::Begin("##datasets", nullptr, fixed);
  ImGui::PushFont(medium_);
  ImGui::TextUnformatted(s.text("ui.datasets").c_str());
  ImGui::Separator();
  for (std::size_t i = 0; i < options_.datasets.size(); ++i) {
    ImGui::PushID(int(i));
    if (ImGui::ImageButton(textureId(thumbnails_[i].datasetTexture), ImVec2(pic, pic), ImVec2(0, 0), ImVec2(1, 1), 6))
      act(ctx, {VisitorAction::Kind::Dataset, i});
    if (i == current_) markChosen();
    ImGui::TextWrapped("%s", s.text(options_.datasets[i].config->title).c_str());
    ImGui::Spacing();
    ImGui::PopID();
  }
  ImGui::PopFont();
  ImGui::End();

  // Right: how to look (the methods as pictures), the cut-aways, the rays, the story, language.
  ImGui::SetNextWindowPos(ImVec2(display.x - side, 0));
  ImGui::SetNextWindowSize(ImVec2(side, display.y));
  ImGui::Begin("##look", nullptr, fixed);
  ImGui::PushFont(medium_);
  ImGui::TextUnformatted(s.text("ui.methods").c_str());
  ImGui::Separator();
  const Compositing now = ctx.scene.session.scene().render.compositing;
  // Two columns at fixed places (a label wider than its picture does not push the next along).
  const ImGuiStyle& style = ImGui::GetStyle();
  const float column = (side - 2 * style.WindowPadding.x - style.ItemSpacing.x) / 2.0f;
  const float small = column - 2 * 4.0f;
  for (std::size_t m = 0; m < methods().size(); ++m) {
    ImGui::PushID(int(100 + m));
    if (m % 2 == 1) ImGui::SameLine(style.WindowPadding.x + column + style.ItemSpacing.x);
    ImGui::BeginGroup();
    if (ImGui::ImageButton(textureId(thumbnails_[current_].methodTextures[m]), ImVec2(small, small), ImVec2(0, 0),
                           ImVec2(1, 1), 4))
      act(ctx, {VisitorAction::Kind::Method, m});
    if (methods()[m].first == now) markChosen();
    ImGui::PushTextWrapPos(ImGui::GetCursorPosX() + column);
    ImGui::TextWrapped("%s", s.text(methods()[m].second).c_str());
    ImGui::PopTextWrapPos();
    ImGui::EndGroup();
    ImGui::PopID();
  }
  ImGui::Spacing();
  ImGui::TextUnformatted(s.text("ui.cut").c_str());
  ImGui::Separator();
  const ImVec2 half(column, display.y * 0.06f);
  const std::vector<std::string>& cuts = visitorCuts();
  for (std::size_t c = 0; c < cuts.size(); ++c) {
    const bool chosen = cuts[c] == cut_;
    if (chosen) ImGui::PushStyleColor(ImGuiCol_Button, ImVec4(0.75f, 0.55f, 0.15f, 1.0f));
    const std::string label = s.text(cuts[c].empty() ? "cut.none" : "cut." + cuts[c]) + "##cut" + std::to_string(c);
    if (ImGui::Button(label.c_str(), half)) act(ctx, {VisitorAction::Kind::Cut, c});
    if (chosen) ImGui::PopStyleColor();
    if (c % 2 == 0) ImGui::SameLine(style.WindowPadding.x + column + style.ItemSpacing.x);
  }
  ImGui::Spacing();
  const ImVec2 wide(side - 2 * style.WindowPadding.x, display.y * 0.06f);
  if (rays_) ImGui::PushStyleColor(ImGuiCol_Button, ImVec4(0.75f, 0.55f, 0.15f, 1.0f));
  if (ImGui::Button((s.text("ui.rays") + "##rays").c_str(), wide)) act(ctx, {VisitorAction::Kind::Rays});
  if (rays_) ImGui::PopStyleColor();
  if (!story_.empty()) {
    // The story as a picture button with its name beside it (the whole row presses it).
    ImGui::Spacing();
    ImGui::PushID("story");
    const bool pressed =
        ImGui::ImageButton(textureId(storyTexture_), ImVec2(small * 0.7f, small * 0.7f), ImVec2(0, 0), ImVec2(1, 1), 4);
    if (storyOpen_) markChosen();
    ImGui::SameLine();
    const float rest = wide.x - small * 0.7f - 2 * 4.0f - style.ItemSpacing.x;
    const bool label = ImGui::Button((s.text("ui.story") + "##storylabel").c_str(),
                                     ImVec2(std::max(40.0f, rest), small * 0.7f + 8.0f));
    if (pressed || label) act(ctx, {VisitorAction::Kind::Story});
    ImGui::PopID();
  }
  // The language button names the language it switches to, in that language.
  const std::vector<std::string>& langs = options_.strings.languages();
  if (langs.size() > 1) {
    const auto at = std::find(langs.begin(), langs.end(), options_.strings.language());
    const std::string next = (at == langs.end() || at + 1 == langs.end()) ? langs.front() : *(at + 1);
    ExhibitStrings preview = options_.strings;
    preview.setLanguage(next);
    // At the foot of the column, or under the rest where the column is full.
    ImGui::SetCursorPosY(std::max(ImGui::GetCursorPosY(), display.y - wide.y - style.WindowPadding.y));
    if (ImGui::Button((preview.text("language.name") + "##language").c_str(), wide))
      act(ctx, {VisitorAction::Kind::Language});
  }
  ImGui::PopFont();
  ImGui::End();
  ImGui::PopStyleColor();
  ImGui::PopStyleVar();
  if (storyOpen_) drawStory(ctx, display);
  // The object's name at the top of the free middle.
  bandText(medium_, s.text(options_.datasets[current_].config->title), {display.x * 0.5f, display.y * 0.06f});
}

void ExhibitExtension::drawStory(engine::DesktopContext& ctx, glm::vec2 display) {
  const ExhibitStrings& s = options_.strings;
  const std::vector<ShownStoryStep>& story = story_;
  if (story.empty()) return;
  storyStep_ = std::min(storyStep_, story.size() - 1);
  const float side = std::max(200.0f, display.x * 0.19f);
  const float width = display.x - 2 * side - 80.0f;
  ImGui::SetNextWindowPos(ImVec2(side + 40.0f, display.y * 0.70f));
  ImGui::SetNextWindowSize(ImVec2(width, display.y * 0.27f));
  ImGui::Begin("##story", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings);
  ImGui::PushFont(medium_);
  ImGui::Text("%s  %zu / %zu", s.text("ui.story").c_str(), storyStep_ + 1, story.size());
  ImGui::Separator();
  ImGui::TextWrapped("%s", s.text(storyCaption(*story[storyStep_].step)).c_str());
  const ImVec2 button(width * 0.3f, display.y * 0.06f);
  ImGui::SetCursorPosY(display.y * 0.27f - button.y - ImGui::GetStyle().WindowPadding.y);
  if (storyStep_ > 0) {
    if (ImGui::Button((s.text("ui.back") + "##storyback").c_str(), button)) act(ctx, {VisitorAction::Kind::StoryBack});
    ImGui::SameLine();
  }
  const bool last = storyStep_ + 1 == story.size();
  if (ImGui::Button((s.text(last ? "ui.story_done" : "ui.next") + "##storynext").c_str(), button))
    act(ctx, {VisitorAction::Kind::StoryNext});
  ImGui::PopFont();
  ImGui::End();
}

void ExhibitExtension::drawCountdown(glm::vec2 display) {
  const std::optional<ExhibitSession::Countdown> c = session_->countdown();
  if (!c) return;
  const char* key = c->kind == ExhibitSession::Countdown::Kind::Idle ? "ui.still_there" : "ui.session_ends";
  bandText(medium_, options_.strings.text(key, c->secondsLeft), {display.x * 0.5f, display.y * 0.5f});
}

void ExhibitExtension::drawOperator(glm::vec2 display) {
  if (!session_->pinPadOpen() && !session_->operatorMenuOpen()) return;
  const ExhibitStrings& s = options_.strings;
  const ImVec2 size(display.y * 0.5f, display.y * 0.7f);
  ImGui::SetNextWindowPos(ImVec2(0.5f * (display.x - size.x), 0.5f * (display.y - size.y)));
  ImGui::SetNextWindowSize(size);
  ImGui::Begin("##operator", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings);
  ImGui::PushFont(medium_);
  ImGui::TextUnformatted(s.text("operator.title").c_str());
  ImGui::Separator();
  const float pad = ImGui::GetStyle().WindowPadding.x, gap = ImGui::GetStyle().ItemSpacing.x;
  const ImVec2 key((size.x - 2 * pad - 2 * gap) / 3.0f, size.y * 0.11f);
  if (session_->pinPadOpen()) {
    ImGui::TextUnformatted(s.text("operator.pin").c_str());
    if (pinRejectedShown_ && session_->pinLength() > 0) pinRejectedShown_ = false;
    if (pinRejectedShown_) {
      ImGui::SameLine();
      ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.35f, 1.0f), "%s", s.text("operator.wrong_pin").c_str());
    }
    ImGui::Text("%s", std::string(session_->pinLength(), '*').c_str());
    const char* keys = "123456789";
    for (int k = 0; k < 9; ++k) {
      const char label[2] = {keys[k], 0};
      if (ImGui::Button(label, key)) session_->pinDigit(keys[k]);
      if (k % 3 != 2) ImGui::SameLine();
    }
    if (ImGui::Button("<", key)) session_->pinBackspace();
    ImGui::SameLine();
    if (ImGui::Button("0", key)) session_->pinDigit('0');
    ImGui::SameLine();
    if (ImGui::Button((s.text("operator.cancel") + "##pincancel").c_str(), key)) session_->closeOperator();
  } else {
    const ImVec2 wide(size.x - 2 * pad, size.y * 0.12f);
    ImGui::TextUnformatted(s.text("operator.stats", counters_.sessions).c_str());
    if (ImGui::Button((s.text("operator.reload") + "##reload").c_str(), wide)) session_->requestReload();
    if (ImGui::Button((s.text("operator.quit") + "##quit").c_str(), wide)) session_->requestQuit();
    if (ImGui::Button((s.text("operator.close") + "##close").c_str(), wide)) session_->closeOperator();
  }
  ImGui::PopFont();
  ImGui::End();
}

void ExhibitExtension::drawFade(glm::vec2 display) {
  const double f = session_->fade();
  if (f <= 0) return;
  ImGui::GetForegroundDrawList()->AddRectFilled(ImVec2(0, 0), ImVec2(display.x, display.y),
                                                IM_COL32(0, 0, 0, int(std::lround(255.0 * f))));
}

}  // namespace vvrt::ui
