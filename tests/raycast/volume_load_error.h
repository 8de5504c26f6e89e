// The loader tests' check of a refused file: the VolumeError's message, which must name the file
// and say each of `parts`.
#pragma once

#include <gtest/gtest.h>

#include <initializer_list>
#include <string>

#include "vvrt/raycast/error.h"
#include "vvrt/raycast/volume_io.h"

namespace vvrt::testfiles {

inline std::string loadError(const std::string& path, std::initializer_list<std::string> parts = {},
                             const VolumeLoadOptions& options = {}) {
  std::string message;
  try {
    (void)loadVolume(path, options);
    ADD_FAILURE() << "expected a VolumeError for " << path;
    return "";
  } catch (const VolumeError& e) {
    message = e.what();
  }
  EXPECT_NE(message.find(path), std::string::npos) << "message does not name the file: " << message;
  for (const std::string& part : parts) {
    EXPECT_NE(message.find(part), std::string::npos) << "message lacks '" << part << "': " << message;
  }
  return message;
}

}  // namespace vvrt::testfiles
