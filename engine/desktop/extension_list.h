// The frame loop's calls into its extensions (desktop_extension.h), each over all of them in the
// order they were given.
#pragma once

#include <vector>

#include "vvrt/engine/desktop/desktop_extension.h"

namespace vvrt::engine {

class ExtensionList {
 public:
  explicit ExtensionList(std::vector<DesktopExtension*> extensions) : extensions_(std::move(extensions)) {}

  void attach(DesktopContext& ctx);
  void beginFrame(DesktopContext& ctx);
  bool capturesMouse() const;     // any of them
  bool capturesKeyboard() const;  // any of them
  void renderOffscreen(DesktopContext& ctx);
  // The first extension that draws the window's scene (true) replaces the observer's view.
  bool drawScene(DesktopContext& ctx, const RenderTarget& target);
  void drawOverlay(DesktopContext& ctx, const RenderTarget& target);
  void endFrame(DesktopContext& ctx);
  void detach(DesktopContext& ctx);

 private:
  std::vector<DesktopExtension*> extensions_;
};

}  // namespace vvrt::engine
