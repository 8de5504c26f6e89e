// The frame budget, then exact: while the view or the settings move, the live volume is drawn
// at a lower resolution (render scale, then scaled up) and with a longer step, coarse enough to
// hold a target frame time; once everything has been still for a moment it is drawn at full
// quality again, and stays so while nothing moves (motion-triggered, as SlicerVR's volume
// rendering does). Full quality is the current settings exactly: scale 1 and the settings' own
// step, so a still view equals a full-quality render of it (RENDERING.md §8).
//
// The target: in the headset the runtime's predicted display period, on the desktop 33 ms
// (`--frame-budget MS`). The controller knows no GL and no clock: the frame loop tells it the
// time, whether anything moved, and how long frames took (tests drive it with fake ones).
//
// It also keeps what a reduced level cost, measured: when the view comes to rest the loop reads
// back the last reduced frame and the first full one of the same still view and hands both
// here (compareFrames); the readout shows that error beside the level.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace vvrt::engine {

// How the volume pass is drawn this frame.
struct QualityLevel {
  float renderScale = 1.0f;  // fraction of the view's resolution (scaled up afterwards)
  float stepFactor = 1.0f;   // the settings' step is multiplied by this
  bool operator==(const QualityLevel&) const = default;
  bool full() const { return renderScale >= 1.0f && stepFactor <= 1.0f; }
};

struct QualityOptions {
  bool adaptive = true;        // false: always full quality
  double budgetMs = 33.0;      // the frame time to hold while moving
  double settleSeconds = 0.2;  // still this long, then full quality
  // Frames measured at a level before the controller judges it (its time is a median of them).
  int framesToJudge = 3;
  // Coarser when a frame takes more than budget, finer when it takes less than this fraction
  // of the budget at the finer level's predicted cost.
  double headroom = 0.8;
  // The ladder's level (0 finest) that motion starts at before any frame was measured. 0 suits a
  // GPU; an installation that may run on software GL starts coarse (full quality at 1920×1080
  // takes tens of seconds a frame on llvmpipe, and the controller needs framesToJudge frames at
  // a level before it moves on), and steps finer within a few frames where there is time.
  int startLevel = 0;
};

// The error of a reduced frame against the full-quality frame of the same view (8-bit RGB).
struct QualityError {
  QualityLevel level;
  int maxDelta = 0;              // largest |Δ| of any channel, /255
  double fractionOver1 = 0.0;    // pixels with a channel off by more than 1/255
  double rmse = 0.0;             // over all channels, in /255 units
  std::string describe() const;  // "up to 37/255, 12.0 % of pixels beyond 1/255, RMSE 4.1/255"
};

// Compares two RGB8 images of the same size; nullopt when the sizes differ or they are empty.
std::optional<QualityError> compareFrames(const std::vector<std::uint8_t>& reduced,
                                          const std::vector<std::uint8_t>& full, QualityLevel level);

class QualityController {
 public:
  // The levels, finest first: full quality, then the render scale lowered and the step raised
  // in turn (each roughly 1.5–2× cheaper in the volume pass than the one before).
  static const std::vector<QualityLevel>& ladder();

  explicit QualityController(QualityOptions options = {});

  const QualityOptions& options() const { return options_; }
  void setBudget(double ms);  // the headset's display period, once known

  enum class Phase { Full, Moving, Settling };

  // Before drawing a frame: the time now (seconds, any monotonic clock) and whether anything
  // the image depends on changed since the last frame (head, camera, settings, window). Returns
  // the level to draw with.
  QualityLevel beginFrame(double nowSeconds, bool moved);
  // After the frame: how long it took (ms: the loop's work, not time spent waiting for vsync or
  // the runtime), drawn at the level beginFrame returned.
  void endFrame(double frameMs);

  Phase phase() const { return phase_; }
  QualityLevel level() const { return ladder()[std::size_t(current_)]; }
  int levelIndex() const { return current_; }
  // The level motion starts from next time (the last one that held the budget).
  int movingLevelIndex() const { return moving_; }

  // This frame is the first still frame drawn reduced: the loop should capture it. And the
  // first full frame after it (nothing moved in between): capture and compare.
  bool captureReducedNow() const { return captureReduced_; }
  bool captureFullNow() const { return captureFull_; }
  void setMeasuredError(const QualityError& e) { error_ = e; }
  const std::optional<QualityError>& measuredError() const { return error_; }

  // One line for the readout: the level, the phase, the measured error.
  std::string describe() const;

 private:
  double medianOfRecent() const;
  int coarserFor(double frameMs, int from) const;

  QualityOptions options_;
  Phase phase_ = Phase::Full;
  int current_ = 0;  // index into ladder()
  int moving_ = 0;   // the level to draw while moving
  double lastMotion_ = -1e300;
  std::vector<double> recent_;      // frame times at moving_ since it was chosen
  std::vector<double> fullRecent_;  // the last few full-quality frame times (while still)
  bool captureReduced_ = false, captureFull_ = false;
  bool reducedCaptured_ = false;  // a reduced still frame was captured, awaiting the full one
  std::optional<QualityError> error_;
};

}  // namespace vvrt::engine
