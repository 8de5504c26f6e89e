#include "vvrt/app/commands/asset_dir.h"

#include <filesystem>
#include <system_error>

namespace vvrt::cli {

std::string assetDir() {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "vvrt";
    if (fs::is_regular_file(installed / "scenes" / "default.json", ec)) return installed.string();
  }
  return VVRT_ASSET_DIR;
}

}  // namespace vvrt::cli
