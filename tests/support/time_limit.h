// Wall-clock limits in tests are hang guards only (a loop that never ends, a loader that reads a
// claimed 10^15 voxels), never speed claims: those are printed, or measured in tests/bench.
// A guard's limit is written for the release build and scaled by VVRT_TEST_TIME_SCALE, which the
// sanitizer build sets (tests/CMakeLists.txt): a Debug build under ASan and UBSan runs the same
// code several times slower, and the guard must still tell slow from stuck.
#pragma once

#include <chrono>

#ifndef VVRT_TEST_TIME_SCALE
#define VVRT_TEST_TIME_SCALE 1
#endif

namespace vvrt::test {

inline constexpr int kTimeScale = VVRT_TEST_TIME_SCALE;

template <class Rep, class Period>
constexpr std::chrono::duration<Rep, Period> scaledTimeLimit(std::chrono::duration<Rep, Period> releaseLimit) {
  return releaseLimit * kTimeScale;
}

}  // namespace vvrt::test
