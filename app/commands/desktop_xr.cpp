// Wiring of the xr module into the desktop window (desktop_plugins.h): `vvrt --xr` starts the
// headset mode (xr/xr_extension.h) in the window's frame loop; --xr-mirror picks what the
// window shows meanwhile, --xr-retry how often a missing or lost headset is looked for again.
#include <cmath>

#include "vvrt/app/commands/asset_dir.h"
#include "vvrt/app/commands/commands.h"
#include "vvrt/app/commands/desktop_plugins.h"
#include "vvrt/raycast/error.h"
#include "vvrt/xr/xr_extension.h"

namespace vvrt::cli {

namespace {
class Plugin final : public DesktopPlugin {
 public:
  void addFlags(CLI::App& app) override {
    app.add_flag("--xr", enabled_,
                 "start in headset mode (OpenXR); without a runtime or headset the window runs as usual");
    app.add_option("--xr-mirror", mirror_,
                   "what the window shows in headset mode: left, both or spectator (key M cycles)");
    app.add_option("--xr-retry", retrySeconds_,
                   "seconds between looks for a missing or lost headset (0: only when X is pressed)");
  }

  std::unique_ptr<engine::DesktopExtension> create(const Scene&, engine::DesktopOptions&) override {
    xr::XrOptions options;
    if (!xr::parseMirrorMode(mirror_, options.mirror)) {
      throw UsageError("--xr-mirror: expected left, both or spectator, got '" + mirror_ + "'");
    }
    if (!(std::isfinite(retrySeconds_) && retrySeconds_ >= 0.0))
      throw UsageError("--xr-retry: must be 0 or more seconds");
    options.retrySeconds = retrySeconds_;
    options.meshDir = assetDir() + "/meshes";  // the room's and hands' models, installed or in the tree
    if (!enabled_) return nullptr;
    return std::make_unique<xr::XrExtension>(options);
  }

 private:
  bool enabled_ = false;
  std::string mirror_ = "left";
  double retrySeconds_ = 2.0;
};
}  // namespace

std::unique_ptr<DesktopPlugin> makeXrPlugin() { return std::make_unique<Plugin>(); }

}  // namespace vvrt::cli
