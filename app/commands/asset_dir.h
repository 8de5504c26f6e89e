// Where the bundled assets (scenes, transfer functions, volumes) are for this binary.
#pragma once

#include <string>

namespace vvrt::cli {

// Installed: <prefix>/share/vvrt beside the binary's <prefix>/bin (the .deb puts them in
// /usr/share/vvrt, scripts/package.sh), found from the binary's own path so that a package
// extracted anywhere works. Otherwise the source tree this binary was built from. Either may be
// missing (a relocated binary): the default scene then falls back to a builtin volume.
std::string assetDir();

}  // namespace vvrt::cli
