// The exhibit's headset station (docs/exhibit.md, config "headset": "auto" or "required"): the
// headset mode (xr/xr_extension.h) in its station form — no keys, retried forever with a backoff,
// fitted for each wearer, its mirror drawn when the exhibit asks — joined to the exhibit
// (ui/exhibit_extension.h): its worn state switches the modes, the mirror shows the queue what the
// wearer sees, and each session's end resets the room for the next visitor. The wiring only: the
// OpenXR calls are xr/'s, the screen's drawing ui/'s.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "vvrt/ui/exhibit_extension.h"
#include "vvrt/ui/model/exhibit_config.h"
#include "vvrt/xr/xr_extension.h"

namespace vvrt::cli {

struct ExhibitStationOptions {
  double retrySeconds = 2.0;      // the backoff's first delay
  double retryMaxSeconds = 30.0;  // and its cap
};

class ExhibitStation {
 public:
  // Nothing when the config's headset is off.
  ExhibitStation(const ui::ExhibitConfig& config, std::function<void(const std::string&)> log,
                 ExhibitStationOptions options = {});
  // The headset's extension for the window's loop (after the exhibit's, so that the scene the
  // exhibit sets in a frame is the one the eyes see); null when off.
  xr::XrExtension* extension() { return xr_.get(); }
  // The exhibit's side: the headset's state, its mirror, the reset after each session (the
  // options' onEvent is kept and called first).
  void wire(ui::ExhibitOptions& options);

 private:
  std::unique_ptr<xr::XrExtension> xr_;
};

}  // namespace vvrt::cli
