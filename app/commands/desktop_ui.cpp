// Wiring of the ui module into the desktop window (desktop_plugins.h): the panels are on by
// default in the window; --no-ui leaves the bare scene (and the window's own keys) alone;
// --ui-scale sizes them (the monitor's content scale by default), --layout keeps their layout.
#include <cstdlib>
#include <string>

#include "vvrt/app/commands/asset_dir.h"
#include "vvrt/app/commands/desktop_plugins.h"
#include "vvrt/ui/desktop_ui_extension.h"

namespace vvrt::cli {

namespace {
class Plugin final : public DesktopPlugin {
 public:
  void addFlags(CLI::App& app) override {
    app_ = &app;
    app.add_flag("--no-ui", noUi_, "the window without the teaching panels");
    app.add_flag("--no-tutorial", noTutorial_, "start with the tutorial panel closed");
    app.add_option("--ui-scale", uiScale_,
                   "the panels' size (fonts, spacing) as a multiple of the default; 0: the monitor's content scale "
                   "(2 on a 4K monitor at 200 %)")
        ->check(CLI::Range(0.0f, 4.0f));
    app.add_option("--layout", layout_,
                   "the file that keeps the panel layout between runs (default: $XDG_CONFIG_HOME/vvrt/layout.json, "
                   "else ~/.config/vvrt/layout.json; 'none': not kept)");
  }
  std::unique_ptr<engine::DesktopExtension> create(const Scene&, engine::DesktopOptions&) override {
    if (noUi_) return nullptr;
    ui::UiOptions options;
    options.assetDir = assetDir();
    options.showTutorial = !noTutorial_;
    // The bundled scene opens with the teaching step; a step or a scene of the user's stays.
    const auto given = [&](const char* name) {
      const CLI::Option* o = app_->get_option_no_throw(name);
      return o != nullptr && o->count() > 0;
    };
    options.teachingStart = !given("--step") && !given("--scene");
    options.frameAtStart = !given("--eye") && !given("--target");
    options.uiScale = uiScale_;
    // --layout, else VVRT_LAYOUT (a kiosk's image, or the test suite, which sets it to none so that
    // no test reads a layout another test left), else the user's config folder.
    const char* env = std::getenv("VVRT_LAYOUT");
    const std::string chosen = !layout_.empty() ? layout_ : (env != nullptr && *env != '\0') ? std::string(env) : "";
    options.layoutFile = chosen == "none" ? std::string() : !chosen.empty() ? chosen : defaultLayoutFile();
    return std::make_unique<ui::DesktopUiExtension>(options);
  }

 private:
  CLI::App* app_ = nullptr;
  bool noUi_ = false;
  bool noTutorial_ = false;
  float uiScale_ = 0.0f;
  std::string layout_;

  static std::string defaultLayoutFile() {
    const char* xdg = std::getenv("XDG_CONFIG_HOME");
    if (xdg != nullptr && *xdg != '\0') return std::string(xdg) + "/vvrt/layout.json";
    const char* home = std::getenv("HOME");
    if (home != nullptr && *home != '\0') return std::string(home) + "/.config/vvrt/layout.json";
    return {};  // nowhere to keep it
  }
};
}  // namespace

std::unique_ptr<DesktopPlugin> makeUiPlugin() { return std::make_unique<Plugin>(); }

}  // namespace vvrt::cli
