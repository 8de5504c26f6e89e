// Wiring of the ui module into the desktop window (desktop_plugins.h). Until the module's
// extension lands, the plugin adds no flags and no extension.
#include "commands/desktop_plugins.h"

namespace vvrt::cli {

namespace {
class Plugin final : public DesktopPlugin {
 public:
  void addFlags(CLI::App&) override {}
  std::unique_ptr<engine::DesktopExtension> create(const Scene&, engine::DesktopOptions&) override { return nullptr; }
};
}  // namespace

std::unique_ptr<DesktopPlugin> makeUiPlugin() { return std::make_unique<Plugin>(); }

}  // namespace vvrt::cli
