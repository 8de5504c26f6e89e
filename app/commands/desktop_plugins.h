// The parts of the app that join the desktop window (desktop_extension.h): each adds its flags
// to `vvrt` and, when those flags ask for it, an extension to the window's frame loop. The
// headset mode lives in xr/ (wired in desktop_xr.cpp), the panels in ui/ (desktop_ui.cpp).
#pragma once

#include <memory>

#include <CLI/CLI.hpp>

#include "vvrt/engine/desktop/desktop_app.h"
#include "vvrt/engine/desktop/desktop_extension.h"
#include "vvrt/raycast/scene.h"

namespace vvrt::cli {

class DesktopPlugin {
 public:
  virtual ~DesktopPlugin() = default;
  virtual void addFlags(CLI::App& app) = 0;
  // The extension for this run, or null when the flags leave it out. May adjust the window's
  // options (e.g. the headset mode's mirror). Throws InputError for a bad flag value.
  virtual std::unique_ptr<engine::DesktopExtension> create(const Scene& scene, engine::DesktopOptions& options) = 0;
};

std::unique_ptr<DesktopPlugin> makeXrPlugin();  // desktop_xr.cpp
std::unique_ptr<DesktopPlugin> makeUiPlugin();  // desktop_ui.cpp

}  // namespace vvrt::cli
