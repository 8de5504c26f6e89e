// One piece of work on a worker thread with progress and cancel, polled from the UI thread each
// frame: volume loads and CPU renders run here so the panels stay responsive. A failure is a
// message (the exception's what()), never a crash; the previous result stays the caller's.
#pragma once

#include <atomic>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>

namespace vvrt::ui {

template <class T>
class BackgroundTask {
 public:
  struct Outcome {
    std::optional<T> value;  // set when the work finished
    std::string error;       // set when it threw (the message names what went wrong)
    bool cancelled = false;  // cancel() was asked for before it finished
  };
  // progress(fraction in [0,1]) may be called from any thread; cancel is polled by the work.
  using Work = std::function<T(const std::function<void(float)>& progress, const std::atomic<bool>& cancel)>;

  BackgroundTask() = default;
  ~BackgroundTask() {
    cancel();
    if (thread_.joinable()) thread_.join();
  }
  BackgroundTask(const BackgroundTask&) = delete;
  BackgroundTask& operator=(const BackgroundTask&) = delete;

  // False (nothing starts) while an earlier work is still running or not yet taken.
  bool start(Work work) {
    if (active_) return false;
    if (thread_.joinable()) thread_.join();
    cancel_ = false;
    done_ = false;
    progress_ = 0.0f;
    active_ = true;
    thread_ = std::thread([this, work = std::move(work)] {
      Outcome outcome;
      try {
        auto report = [this](float f) {
          // Tiles finish out of order: keep the largest fraction seen.
          float old = progress_.load();
          while (f > old && !progress_.compare_exchange_weak(old, f)) {
          }
        };
        outcome.value.emplace(work(report, cancel_));
      } catch (const std::exception& e) {
        outcome.error = e.what();
      } catch (...) {
        outcome.error = "unknown error";
      }
      outcome.cancelled = cancel_.load();
      {
        std::lock_guard<std::mutex> lock(mutex_);
        outcome_ = std::move(outcome);
      }
      done_ = true;
    });
    return true;
  }

  bool running() const { return active_ && !done_; }
  bool active() const { return active_; }  // started and not yet taken
  float progress() const { return progress_; }
  void cancel() { cancel_ = true; }

  // Once the work is done: its outcome (taken once; the task can start again). Else nothing.
  std::optional<Outcome> take() {
    if (!active_ || !done_) return std::nullopt;
    if (thread_.joinable()) thread_.join();
    active_ = false;
    std::lock_guard<std::mutex> lock(mutex_);
    return std::exchange(outcome_, Outcome{});
  }
  // Blocks until the work ends (tests), then take().
  std::optional<Outcome> wait() {
    if (!active_) return std::nullopt;
    if (thread_.joinable()) thread_.join();
    return take();
  }

 private:
  std::thread thread_;
  std::atomic<bool> cancel_{false}, done_{false}, active_{false};
  std::atomic<float> progress_{0.0f};
  std::mutex mutex_;
  Outcome outcome_;
};

}  // namespace vvrt::ui
