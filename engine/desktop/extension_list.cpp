#include "vvrt/engine/desktop/extension_list.h"

#include <algorithm>

namespace vvrt::engine {

void ExtensionList::attach(DesktopContext& ctx) {
  for (DesktopExtension* e : extensions_) e->attach(ctx);
}

void ExtensionList::beginFrame(DesktopContext& ctx) {
  for (DesktopExtension* e : extensions_) e->beginFrame(ctx);
}

bool ExtensionList::capturesMouse() const {
  return std::any_of(extensions_.begin(), extensions_.end(),
                     [](const DesktopExtension* e) { return e->capturesMouse(); });
}

bool ExtensionList::capturesKeyboard() const {
  return std::any_of(extensions_.begin(), extensions_.end(),
                     [](const DesktopExtension* e) { return e->capturesKeyboard(); });
}

void ExtensionList::renderOffscreen(DesktopContext& ctx) {
  for (DesktopExtension* e : extensions_) e->renderOffscreen(ctx);
}

bool ExtensionList::drawScene(DesktopContext& ctx, const RenderTarget& target) {
  return std::any_of(extensions_.begin(), extensions_.end(),
                     [&](DesktopExtension* e) { return e->drawScene(ctx, target); });
}

void ExtensionList::drawOverlay(DesktopContext& ctx, const RenderTarget& target) {
  for (DesktopExtension* e : extensions_) e->drawOverlay(ctx, target);
}

void ExtensionList::endFrame(DesktopContext& ctx) {
  for (DesktopExtension* e : extensions_) e->endFrame(ctx);
}

void ExtensionList::detach(DesktopContext& ctx) {
  for (DesktopExtension* e : extensions_) e->detach(ctx);
}

}  // namespace vvrt::engine
