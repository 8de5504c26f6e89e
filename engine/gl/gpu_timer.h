// GPU time per pass from GL_TIMESTAMP queries (GL 3.3 core, GL_ARB_timer_query), without
// stalling: each pass issues a pair of timestamps, and a frame's queries are read back a few
// frames later, when GL_QUERY_RESULT_AVAILABLE says they are done. A ring of `depth` frames of
// query objects is reused; a frame whose results are still not available when its slot comes
// round again is dropped (counted in dropped()), never waited for. Timestamps (not
// GL_TIME_ELAPSED) because the passes nest and repeat within a frame (two eyes, the window),
// and GL_TIME_ELAPSED queries cannot be nested.
//
// On llvmpipe (a tiling software rasteriser) a timestamp is taken as the rasteriser threads
// reach it: a pass that has its own framebuffer is timed as glFinish around it would time it
// (tests/engine/test_frame_budget.cpp prints both), while passes drawn into one framebuffer
// share their time unevenly (docs/performance.md).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace vvrt::gl {

class GpuTimer {
 public:
  static constexpr int kMaxPasses = 8;

  struct FrameTimes {
    std::uint64_t frame = 0;              // the number beginFrame gave it
    std::array<double, kMaxPasses> ms{};  // per pass, summed over its pairs in the frame
    double totalMs = 0;                   // beginFrame's timestamp to endFrame's
  };

  // Needs a current context. depth: frames in flight before a slot is reused (at least 2).
  explicit GpuTimer(int depth = 4);
  ~GpuTimer();
  GpuTimer(const GpuTimer&) = delete;
  GpuTimer& operator=(const GpuTimer&) = delete;

  // Whether the context counts time (GL_QUERY_COUNTER_BITS of GL_TIMESTAMP > 0). Without it
  // every call here does nothing and collect() returns nothing.
  bool available() const { return available_; }

  // Starts frame `frame` (a timestamp). Passes outside a begun frame are not timed.
  void beginFrame(std::uint64_t frame);
  // A pass's start (a timestamp); returns the pair to end, or -1 when it is not timed (no
  // frame begun, no timer queries, or more than kMaxPairs pairs this frame). A pass may occur
  // several times in a frame, and pairs may nest.
  int beginPass(int pass);
  void endPass(int pair);
  void endFrame();
  bool inFrame() const { return inFrame_; }

  // The frames whose results are ready, oldest first (no waiting). Each frame comes once.
  std::vector<FrameTimes> collect();
  std::uint64_t dropped() const { return dropped_; }

  static constexpr int kMaxPairs = 32;

 private:
  struct Slot {
    std::uint64_t frame = 0;
    bool pending = false;               // issued and not yet collected
    std::vector<unsigned int> queries;  // [0] frame start, [1] frame end, then pairs
    std::vector<int> passOfPair;        // per pair
    int used = 0;                       // pairs issued this frame
    std::vector<bool> ended;            // per pair: its end timestamp was issued
  };
  bool ready(const Slot& slot) const;
  FrameTimes read(const Slot& slot) const;

  bool available_ = false;
  bool inFrame_ = false;
  std::vector<Slot> slots_;
  std::size_t current_ = 0;
  std::uint64_t dropped_ = 0;
  std::vector<FrameTimes> done_;  // collected from slots as they were reused
};

// Times a pass for the scope's duration (nothing when timer is null).
class GpuPassScope {
 public:
  GpuPassScope(GpuTimer* timer, int pass) : timer_(timer), pair_(timer ? timer->beginPass(pass) : -1) {}
  ~GpuPassScope() {
    if (timer_ && pair_ >= 0) timer_->endPass(pair_);
  }
  GpuPassScope(const GpuPassScope&) = delete;
  GpuPassScope& operator=(const GpuPassScope&) = delete;

 private:
  GpuTimer* timer_;
  int pair_;
};

}  // namespace vvrt::gl
