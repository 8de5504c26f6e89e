// What the file-based libFuzzer targets share: a scratch folder of their own (per process, so
// that parallel fuzzers never read each other's files) and a one-line way to write a file there.
// The loaders take paths, not bytes, so each input must be written before it is loaded.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>
#include <string_view>

#include "vvrt/tests/fuzz/volume_io_test_files.h"

namespace vvrt::fuzz {

inline const std::filesystem::path& scratchDir(const char* target) {
  static const std::filesystem::path dir = [target] {
    const auto d =
        std::filesystem::temp_directory_path() / (std::string("vvrt_") + target + "_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

// Writes bytes to the scratch folder as `name` and returns the full path.
inline std::string put(const char* target, const std::string& name, std::string_view bytes) {
  const auto path = scratchDir(target) / name;
  testfiles::writeFile(path, bytes);
  return path.string();
}

}  // namespace vvrt::fuzz
