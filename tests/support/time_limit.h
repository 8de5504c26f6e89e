// Time limits in tests are hang guards only (a loop that never ends, a loader that reads a
// claimed 10^15 voxels), never speed claims: those are printed, or measured in tests/bench.
// They are taken in this process's CPU time (ProcessCpuClock), not wall time, so that other
// processes' load on a shared 2-core machine (other builds, ctest -j2) cannot fail them, while a
// loop that never ends still does.
// A guard's limit is written for the release build and scaled by VVRT_TEST_TIME_SCALE, which the
// sanitizer build sets (tests/CMakeLists.txt): a Debug build under ASan and UBSan runs the same
// code several times slower, and the guard must still tell slow from stuck.
#pragma once

#include <chrono>

#include <time.h>

#ifndef VVRT_TEST_TIME_SCALE
#define VVRT_TEST_TIME_SCALE 1
#endif

namespace vvrt::test {

inline constexpr int kTimeScale = VVRT_TEST_TIME_SCALE;

// The CPU time of every thread of this process as a std::chrono clock
// (clock_gettime(CLOCK_PROCESS_CPUTIME_ID)).
struct ProcessCpuClock {
  using duration = std::chrono::nanoseconds;
  using rep = duration::rep;
  using period = duration::period;
  using time_point = std::chrono::time_point<ProcessCpuClock>;
  static constexpr bool is_steady = true;
  static time_point now() noexcept {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return time_point(std::chrono::seconds(t.tv_sec) + std::chrono::nanoseconds(t.tv_nsec));
  }
};

template <class Rep, class Period>
constexpr std::chrono::duration<Rep, Period> scaledTimeLimit(std::chrono::duration<Rep, Period> releaseLimit) {
  return releaseLimit * kTimeScale;
}

}  // namespace vvrt::test
