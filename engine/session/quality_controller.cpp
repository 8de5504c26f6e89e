// The motion-triggered quality controller (quality_controller.h).
#include "vvrt/engine/session/quality_controller.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace vvrt::engine {

namespace {
// The volume pass's cost at a level relative to full quality: its pixels times its samples.
double relativeCost(const QualityLevel& l) {
  return double(l.renderScale) * double(l.renderScale) / double(l.stepFactor);
}

std::string levelText(const QualityLevel& l) {
  char text[96];
  std::snprintf(text, sizeof text, "%d %% resolution, step x%.3g", int(std::lround(l.renderScale * 100.0f)),
                double(l.stepFactor));
  return text;
}
}  // namespace

std::string QualityError::describe() const {
  char text[160];
  std::snprintf(text, sizeof text, "up to %d/255, %.1f %% of pixels beyond 1/255, RMSE %.2f/255", maxDelta,
                fractionOver1 * 100.0, rmse);
  return text;
}

std::optional<QualityError> compareFrames(const std::vector<std::uint8_t>& reduced,
                                          const std::vector<std::uint8_t>& full, QualityLevel level) {
  if (reduced.empty() || reduced.size() != full.size() || reduced.size() % 3 != 0) return std::nullopt;
  QualityError e;
  e.level = level;
  std::size_t over = 0;
  double sum = 0.0;
  for (std::size_t i = 0; i < reduced.size(); i += 3) {
    int worst = 0;
    for (std::size_t c = 0; c < 3; ++c) {
      const int d = std::abs(int(reduced[i + c]) - int(full[i + c]));
      worst = std::max(worst, d);
      sum += double(d) * double(d);
    }
    e.maxDelta = std::max(e.maxDelta, worst);
    over += worst > 1 ? 1 : 0;
  }
  const std::size_t pixels = reduced.size() / 3;
  e.fractionOver1 = double(over) / double(pixels);
  e.rmse = std::sqrt(sum / double(reduced.size()));
  return e;
}

const std::vector<QualityLevel>& QualityController::ladder() {
  static const std::vector<QualityLevel> levels = {
      {1.0f, 1.0f},  {0.75f, 1.0f}, {0.5f, 1.0f},  {0.5f, 1.5f},   {0.5f, 2.0f},
      {0.35f, 2.0f}, {0.25f, 2.0f}, {0.25f, 4.0f}, {0.125f, 4.0f},
  };
  return levels;
}

QualityController::QualityController(QualityOptions options) : options_(options) {
  // A still view is drawn at full quality from the first frame; the start level is where the
  // first motion begins.
  moving_ = options_.startLevel = std::clamp(options_.startLevel, 0, int(ladder().size()) - 1);
}

void QualityController::setBudget(double ms) {
  if (std::isfinite(ms) && ms > 0.0) options_.budgetMs = ms;
}

QualityLevel QualityController::beginFrame(double now, bool moved) {
  captureReduced_ = captureFull_ = false;
  if (!options_.adaptive) {
    phase_ = Phase::Full;
    current_ = 0;
    return level();
  }
  if (moved) {
    lastMotion_ = now;
    reducedCaptured_ = false;
    if (phase_ != Phase::Moving) {
      phase_ = Phase::Moving;
      if (moving_ == 0 && !fullRecent_.empty()) {
        std::vector<double> v = fullRecent_;
        std::sort(v.begin(), v.end());
        if (v[v.size() / 2] > options_.budgetMs) moving_ = coarserFor(v[v.size() / 2], 0);
      }
      current_ = moving_;
      recent_.clear();
    }
  } else if (phase_ == Phase::Moving) {
    // The first still frame, still at the moving level: the image the full one will replace.
    phase_ = Phase::Settling;
    captureReduced_ = reducedCaptured_ = current_ != 0;
  } else if (phase_ == Phase::Settling && now - lastMotion_ >= options_.settleSeconds) {
    phase_ = Phase::Full;
    current_ = 0;
    captureFull_ = reducedCaptured_;
    reducedCaptured_ = false;
  }
  return level();
}

double QualityController::medianOfRecent() const {
  std::vector<double> v = recent_;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

int QualityController::coarserFor(double t, int from) const {
  // The finest coarser level whose time, predicted as if all of `t` scaled with the volume pass
  // (an underestimate: the rest does not shrink), fits the budget; at least one step. Not
  // coarser than needed, and the next judgement steps on if it still does not fit.
  const int last = int(ladder().size()) - 1;
  int to = std::min(from + 1, last);
  const double base = relativeCost(ladder()[std::size_t(from)]);
  while (to < last && t * relativeCost(ladder()[std::size_t(to)]) / base > options_.budgetMs) ++to;
  return to;
}

void QualityController::endFrame(double frameMs) {
  if (!std::isfinite(frameMs) || frameMs < 0.0) return;
  if (phase_ == Phase::Full) {
    // Full frames while still: what motion would cost at full quality, to start it coarse enough.
    fullRecent_.push_back(frameMs);
    if (fullRecent_.size() > 3) fullRecent_.erase(fullRecent_.begin());
    return;
  }
  if (phase_ != Phase::Moving) return;
  recent_.push_back(frameMs);
  if (int(recent_.size()) < std::max(1, options_.framesToJudge)) return;
  const double t = medianOfRecent();
  if (t > options_.budgetMs && current_ < int(ladder().size()) - 1) {
    current_ = coarserFor(t, current_);
  } else if (current_ > 0) {
    // Finer only when the finer level, predicted from this one's time as if all of it scaled
    // with the volume pass (an overestimate: no flip-flopping), would still fit.
    const double predicted = t * relativeCost(ladder()[std::size_t(current_ - 1)]) / relativeCost(level());
    if (predicted < options_.headroom * options_.budgetMs) --current_;
  }
  moving_ = current_;
  recent_.clear();
}

std::string QualityController::describe() const {
  std::string s;
  switch (phase_) {
    case Phase::Full: s = "full quality"; break;
    case Phase::Moving: s = "moving: " + levelText(level()); break;
    case Phase::Settling: s = "settling: " + levelText(level()); break;
  }
  char budget[48];
  std::snprintf(budget, sizeof budget, " (budget %.1f ms)", options_.budgetMs);
  s += budget;
  if (error_) s += "; at rest, " + levelText(error_->level) + " was off by " + error_->describe();
  return s;
}

}  // namespace vvrt::engine
