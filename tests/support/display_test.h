// The fixture of window tests: the display DISPLAY names, or — when it is unset — a private Xvfb
// (tests/engine/xvfb_server.h) with DISPLAY pointing at it for the test. Skips when Xvfb is not
// installed; fails when it is but does not start. Header-only, for tests.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>

#include "vvrt/tests/engine/xvfb_server.h"
#include "vvrt/tests/support/scoped_env.h"

namespace vvrt::test {

class DisplayTest : public ::testing::Test {
 protected:
  void SetUp() override { useDisplay(); }
  void TearDown() override {
    display_.reset();
    xvfb_.stop();
  }

  // For fixtures with a SetUp of their own: check IsSkipped() / HasFatalFailure() after it.
  void useDisplay() {
    const char* display = std::getenv("DISPLAY");
    if (display != nullptr && *display != '\0') return;
    std::string error;
    if (!xvfb_.start(error)) {
      if (error.find("not found") != std::string::npos) GTEST_SKIP() << error;
      FAIL() << error;
    }
    display_.emplace("DISPLAY", xvfb_.display());
    std::cout << "started Xvfb on " << xvfb_.display() << "\n";
  }

  XvfbServer xvfb_;
  std::optional<ScopedEnv> display_;
};

}  // namespace vvrt::test
