// The exhibit's headset station: the wiring (exhibit_station.h).
#include "vvrt/app/commands/exhibit_station.h"

namespace vvrt::cli {

ExhibitStation::ExhibitStation(const ui::ExhibitConfig& config, std::function<void(const std::string&)> log,
                               ExhibitStationOptions options) {
  if (config.headset == ui::ExhibitHeadset::Off) return;
  xr::XrOptions xo;
  xo.mirror = xr::MirrorMode::LeftEye;  // the wearer's view, whole: what the queue understands
  xo.retrySeconds = options.retrySeconds;
  xo.quitOnExit = false;
  xo.station.enabled = true;
  xo.station.retryMaxSeconds = options.retryMaxSeconds;
  xo.station.log = std::move(log);
  xr_ = std::make_unique<xr::XrExtension>(xo);
}

void ExhibitStation::wire(ui::ExhibitOptions& options) {
  if (!xr_) return;
  xr::XrExtension* x = xr_.get();
  options.headset = [x] { return ui::ExhibitHeadsetState{x->status().running, x->worn()}; };
  options.drawHeadsetMirror = [x](engine::DesktopContext& ctx, const engine::RenderTarget& target) {
    return x->drawMirror(ctx, target);
  };
  options.onEvent = [x, before = std::move(options.onEvent)](const ui::ExhibitEvent& e) {
    if (before) before(e);
    if (e.kind == ui::ExhibitEvent::Kind::SessionEnded) x->resetForNextVisitor();
  };
}

}  // namespace vvrt::cli
