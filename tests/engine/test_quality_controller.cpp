// The frame-budget controller (engine/session/quality_controller.h) with a fake clock and fake
// frame times: coarser while moving until the budget holds, finer when there is room, full
// quality within a second of stillness (and the capture of the reduced and full still frames
// that measures what the reduced level cost), and nothing reduced when it is switched off.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "vvrt/engine/session/quality_controller.h"

namespace vvrt::engine {
namespace {

// A frame's time at a level: a fixed part plus the volume pass, which scales with its pixels
// and samples (the controller's own cost model is not told this).
double fakeFrameMs(const QualityLevel& l, double fixedMs, double fullVolumeMs) {
  return fixedMs + fullVolumeMs * double(l.renderScale) * double(l.renderScale) / double(l.stepFactor);
}

struct Drive {
  QualityController controller;
  double now = 0.0;
  QualityLevel frame(bool moved, double fixedMs, double fullVolumeMs, double dt = 0.05) {
    const QualityLevel l = controller.beginFrame(now, moved);
    controller.endFrame(fakeFrameMs(l, fixedMs, fullVolumeMs));
    now += dt;
    return l;
  }
};

TEST(QualityController, StillFromTheStartIsFullQuality) {
  Drive r;
  for (int i = 0; i < 20; ++i) EXPECT_TRUE(r.frame(false, 10, 150).full());
  EXPECT_EQ(r.controller.phase(), QualityController::Phase::Full);
}

TEST(QualityController, MovingLowersTheLevelUntilTheBudgetHolds) {
  QualityOptions o;
  o.budgetMs = 33;
  Drive r{QualityController(o)};
  QualityLevel l;
  for (int i = 0; i < 60; ++i) l = r.frame(true, 10, 150);
  EXPECT_FALSE(l.full());
  EXPECT_LE(fakeFrameMs(l, 10, 150), 33.0) << r.controller.describe();
  // And not coarser than needed: the next finer level would miss the budget.
  const int k = r.controller.levelIndex();
  ASSERT_GT(k, 0);
  EXPECT_GT(fakeFrameMs(QualityController::ladder()[std::size_t(k - 1)], 10, 150), 33.0 * o.headroom);
  // It raised the step as well as lowering the resolution for this much work.
  EXPECT_LT(l.renderScale, 1.0f);
}

TEST(QualityController, AStartLevelIsWhereTheFirstMotionBeginsAndItClimbsFromThere) {
  QualityOptions o;
  o.budgetMs = 33;
  o.startLevel = int(QualityController::ladder().size()) - 1;
  Drive r{QualityController(o)};
  // Still: full quality, whatever the start level.
  EXPECT_TRUE(r.frame(false, 10, 150).full());
  // The first moving frame is drawn at the start level, not at full quality (which would take
  // 160 ms here, tens of seconds on software GL at 1920×1080).
  EXPECT_EQ(r.frame(true, 2, 20), QualityController::ladder().back());
  // Light work: it climbs to full quality, a level per judgement.
  for (int i = 0; i < 40; ++i) r.frame(true, 2, 20);
  EXPECT_EQ(r.controller.levelIndex(), 0);
  // Out of range: clamped to the ladder.
  o.startLevel = 99;
  EXPECT_EQ(QualityController(o).options().startLevel, int(QualityController::ladder().size()) - 1);
}

TEST(QualityController, RoomInTheBudgetRaisesTheLevelAgain) {
  QualityOptions o;
  o.budgetMs = 33;
  Drive r{QualityController(o)};
  for (int i = 0; i < 60; ++i) r.frame(true, 10, 600);  // heavy: the coarsest levels
  const int heavy = r.controller.levelIndex();
  for (int i = 0; i < 60; ++i) r.frame(true, 2, 20);  // the load went (a smaller window)
  EXPECT_LT(r.controller.levelIndex(), heavy);
  EXPECT_EQ(r.controller.levelIndex(), 0) << "20 ms of work at full quality fits 33 ms";
}

TEST(QualityController, FullQualityWithinOneSecondOfStillnessAndTheCaptures) {
  QualityOptions o;
  o.budgetMs = 33;
  o.settleSeconds = 0.2;
  Drive r{QualityController(o)};
  for (int i = 0; i < 30; ++i) r.frame(true, 10, 150, 0.03);
  const QualityLevel moving = r.controller.level();
  ASSERT_FALSE(moving.full());
  // The first still frame: same level, and it is the one to capture.
  const double stillSince = r.now;
  QualityLevel l = r.controller.beginFrame(r.now, false);
  EXPECT_EQ(l, moving);
  EXPECT_TRUE(r.controller.captureReducedNow());
  EXPECT_FALSE(r.controller.captureFullNow());
  r.controller.endFrame(fakeFrameMs(l, 10, 150));
  r.now += 0.03;
  // Frames until full quality; each frame is as slow as its level (a full one takes 160 ms).
  int fullFrames = 0;
  double fullAt = -1;
  bool capturedFull = false;
  while (r.now - stillSince < 1.0) {
    l = r.controller.beginFrame(r.now, false);
    EXPECT_FALSE(r.controller.captureReducedNow());
    if (r.controller.captureFullNow()) {
      EXPECT_TRUE(l.full());
      EXPECT_FALSE(capturedFull) << "the full frame is captured once";
      capturedFull = true;
    }
    const double ms = fakeFrameMs(l, 10, 150);
    r.controller.endFrame(ms);
    if (l.full()) {
      if (fullAt < 0) fullAt = r.now + ms / 1000.0;  // when the full frame is on screen
      ++fullFrames;
    }
    r.now += l.full() ? ms / 1000.0 : 0.03;
  }
  EXPECT_TRUE(capturedFull);
  EXPECT_GT(fullFrames, 0);
  EXPECT_LE(fullAt - stillSince, 1.0);
  EXPECT_EQ(r.controller.phase(), QualityController::Phase::Full);
  // Moving again starts from the level that held the budget, not from full quality.
  EXPECT_EQ(r.controller.beginFrame(r.now, true), moving);
}

TEST(QualityController, MotionDuringSettlingCancelsTheFullCapture) {
  Drive r;
  for (int i = 0; i < 30; ++i) r.frame(true, 10, 150);
  r.frame(false, 10, 150);
  EXPECT_EQ(r.controller.phase(), QualityController::Phase::Settling);
  r.frame(true, 10, 150);  // moved again: that reduced capture shows another view now
  for (int i = 0; i < 40; ++i) {
    r.controller.beginFrame(r.now, false);
    if (r.controller.phase() == QualityController::Phase::Full) break;
    EXPECT_FALSE(r.controller.captureFullNow());
    r.now += 0.05;
  }
  // The still frames after the second motion were captured afresh, so the full one is too.
  EXPECT_EQ(r.controller.phase(), QualityController::Phase::Full);
  EXPECT_TRUE(r.controller.captureFullNow());
}

TEST(QualityController, AtFullQualityWithinBudgetNothingIsReducedOrCaptured) {
  Drive r;
  for (int i = 0; i < 30; ++i) {
    EXPECT_TRUE(r.frame(true, 5, 20).full());
    EXPECT_FALSE(r.controller.captureReducedNow());
  }
  for (int i = 0; i < 30; ++i) {
    r.frame(false, 5, 20);
    EXPECT_FALSE(r.controller.captureReducedNow());
    EXPECT_FALSE(r.controller.captureFullNow());
  }
}

TEST(QualityController, SlowFullFramesMakeTheFirstMovingFrameCoarseAlready) {
  Drive r;
  for (int i = 0; i < 5; ++i) r.frame(false, 10, 150);  // still: 160 ms full frames
  const QualityLevel first = r.frame(true, 10, 150);
  EXPECT_FALSE(first.full());
  // Predicted from the full frames as if all of their time scaled: not coarser than that needs.
  EXPECT_LE(160.0 * double(first.renderScale * first.renderScale) / double(first.stepFactor), 33.0);
  const int k = r.controller.levelIndex();
  const QualityLevel finer = QualityController::ladder()[std::size_t(k - 1)];
  EXPECT_GT(160.0 * double(finer.renderScale * finer.renderScale) / double(finer.stepFactor), 33.0);
}

TEST(QualityController, SwitchedOffIsAlwaysFull) {
  QualityOptions o;
  o.adaptive = false;
  Drive r{QualityController(o)};
  for (int i = 0; i < 30; ++i) EXPECT_TRUE(r.frame(true, 10, 600).full());
}

TEST(QualityController, TheBudgetFollowsTheDisplayPeriod) {
  Drive r;
  r.controller.setBudget(11.1);
  EXPECT_DOUBLE_EQ(r.controller.options().budgetMs, 11.1);
  r.controller.setBudget(0.0);  // not a period: ignored
  r.controller.setBudget(-5.0);
  EXPECT_DOUBLE_EQ(r.controller.options().budgetMs, 11.1);
  QualityLevel l;
  for (int i = 0; i < 60; ++i) l = r.frame(true, 2, 40);
  EXPECT_LE(fakeFrameMs(l, 2, 40), 11.1);
}

TEST(QualityController, BadFrameTimesAreIgnored) {
  Drive r;
  for (int i = 0; i < 10; ++i) {
    r.controller.beginFrame(r.now, true);
    r.controller.endFrame(-1.0);
    r.controller.endFrame(std::numeric_limits<double>::quiet_NaN());
    r.now += 0.05;
  }
  EXPECT_EQ(r.controller.levelIndex(), 0);
}

TEST(QualityError, ComparesReducedAgainstFull) {
  std::vector<std::uint8_t> full(4 * 3, 100), reduced = full;
  reduced[0] = 101;  // pixel 0: within 1/255
  reduced[4] = 110;  // pixel 1: off by 10
  const auto e = compareFrames(reduced, full, {0.5f, 2.0f});
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->maxDelta, 10);
  EXPECT_DOUBLE_EQ(e->fractionOver1, 0.25);
  EXPECT_NEAR(e->rmse, std::sqrt(101.0 / 12.0), 1e-12);
  EXPECT_EQ(e->level, (QualityLevel{0.5f, 2.0f}));
  EXPECT_FALSE(compareFrames(reduced, std::vector<std::uint8_t>(6, 0), {}).has_value());
  EXPECT_FALSE(compareFrames({}, {}, {}).has_value());
}

}  // namespace
}  // namespace vvrt::engine
