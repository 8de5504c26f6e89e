// Wiring of the ui module into the desktop window (desktop_plugins.h): the panels are on by
// default in the window; --no-ui leaves the bare scene (and the window's own keys) alone.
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
    return std::make_unique<ui::DesktopUiExtension>(options);
  }

 private:
  CLI::App* app_ = nullptr;
  bool noUi_ = false;
  bool noTutorial_ = false;
};
}  // namespace

std::unique_ptr<DesktopPlugin> makeUiPlugin() { return std::make_unique<Plugin>(); }

}  // namespace vvrt::cli
