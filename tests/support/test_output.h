// The one folder for files a test leaves for a developer to look at (what a GL test drew, golden
// diff images, a saved scene): <build>/test_output/<module>/, e.g. build/release/test_output/ui/.
// Scratch files a test deletes again belong in a temporary folder instead.
#pragma once

#include <filesystem>
#include <string>

namespace vvrt::test {

// Created on first use; `module` is the test's folder under tests/ (raycast, engine, ui, ...).
inline std::filesystem::path outputDir(const std::string& module) {
  const std::filesystem::path dir = std::filesystem::path(VVRT_BINARY_DIR) / "test_output" / module;
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace vvrt::test
