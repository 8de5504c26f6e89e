// ctest-labels: xr gl window hostile
// An OpenXR runtime that goes away mid-session, scripted in the test runtime (tests/xr_runtime):
// instance loss (XR_TYPE_EVENT_DATA_INSTANCE_LOSS_PENDING, then XR_ERROR_INSTANCE_LOST) and a
// runtime that fails without warning (XR_ERROR_RUNTIME_FAILURE from one frame on, xrPollEvent
// included). Either way the window runs all its frames on the desktop and says once why; the
// session loss of loss_pending is covered in test_xr_app_runtime.cpp. Skips when the test runtime
// is not built.
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <sstream>

#include "vvrt/engine/desktop/desktop_app.h"
#include "vvrt/tests/support/lsan_mesa.h"
#include "vvrt/tests/xr/xr_app_fixture.h"
#include "vvrt/xr/xr_extension.h"

namespace vvrt::xr {
namespace {

using test::pose;
using test::sphereScene;
using test::sphereVolume;

struct HeadsetRun {
  engine::DesktopResult desktop;
  XrStatus status;
  std::string err;  // what the run wrote on stderr
};
HeadsetRun runHeadset(int frames) {
  engine::DesktopOptions d;
  d.frames = frames;
  d.windowSize = glm::ivec2(160, 100);
  d.animate = false;
  XrOptions options;
  options.retrySeconds = 0.0;  // no automatic retry: the desktop carries on alone
  XrExtension xr(options);
  HeadsetRun r;
  std::ostringstream err;
  std::streambuf* const previous = std::cerr.rdbuf(err.rdbuf());
  r.desktop = engine::runDesktop(sphereScene(), sphereVolume(), d, {&xr});
  std::cerr.rdbuf(previous);
  r.err = err.str();
  std::cerr << r.err;
  r.status = xr.status();
  return r;
}

std::size_t countContaining(const std::vector<std::string>& lines, const std::string& needle) {
  return std::size_t(std::count_if(lines.begin(), lines.end(),
                                   [&](const std::string& l) { return l.find(needle) != std::string::npos; }));
}

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& l : lines) out += l + "\n";
  return out;
}

class XrFaults : public test::XrRuntimeTest {};

TEST_F(XrFaults, AnInstanceLossMidSessionFallsBackToTheDesktopWithOneMessage) {
  useScript({{"keyframes", {{{"frame", 0}, {"head", pose({0, 1.6f, 0})}}}},
             {"events", {{{"frame", 6}, {"instance_loss", true}}}}});
  const HeadsetRun run = runHeadset(20);
  ASSERT_TRUE(run.desktop.opened);
  EXPECT_EQ(run.desktop.framesRendered, 20) << "the window ran on after the loss";
  EXPECT_GT(run.status.framesSubmitted, 0u) << "the headset never ran before the loss";
  EXPECT_FALSE(run.status.running);
  EXPECT_TRUE(run.status.lost);
  EXPECT_EQ(countContaining(run.status.messages, "running on the desktop"), 1u) << joined(run.status.messages);
  EXPECT_EQ(countContaining(run.status.messages, "INSTANCE_LOSS_PENDING"), 1u) << joined(run.status.messages);
}

TEST_F(XrFaults, ARuntimeFailureMidSessionFallsBackToTheDesktopWithOneMessage) {
  useScript({{"keyframes", {{{"frame", 0}, {"head", pose({0, 1.6f, 0})}}}},
             {"events", {{{"frame", 6}, {"runtime_failure", true}}}}});
  const HeadsetRun run = runHeadset(20);
  ASSERT_TRUE(run.desktop.opened);
  EXPECT_EQ(run.desktop.framesRendered, 20) << "the window ran on after the failure";
  EXPECT_GT(run.status.framesSubmitted, 0u) << "the headset never ran before the failure";
  EXPECT_LT(run.status.framesSubmitted, 8u) << "frames were submitted after the runtime failed";
  EXPECT_FALSE(run.status.running);
  // One line about it: the failure, not also the failed calls of an orderly shutdown after it.
  EXPECT_EQ(run.err.find("failed"), std::string::npos) << run.err;
  EXPECT_EQ(countContaining(run.status.messages, "XR_ERROR_RUNTIME_FAILURE"), 1u) << joined(run.status.messages);
  EXPECT_EQ(countContaining(run.status.messages, "running on the desktop"), 1u) << joined(run.status.messages);
}

}  // namespace
}  // namespace vvrt::xr
