// Push-T's coverage reward against overlaps worked out by hand from the T's bar (x in [-60, 60],
// y in [0, 30]) and stem (x in [-15, 15], y in [30, 120]), area 6300.
#include <gtest/gtest.h>

#include <cmath>

#include "synil/sim/pusht_coverage.h"

namespace {

using synil::PlanarPose;
using synil::pushTCoverage;

// The goal moved by (dx, dy) in the goal's own body axes and turned by `turn` about its origin.
PlanarPose offsetFromGoal(double dx, double dy, double turn = 0.0) {
  const PlanarPose g = synil::kPushTGoalPose;
  const double c = std::cos(g.angle), s = std::sin(g.angle);
  return {g.x + c * dx - s * dy, g.y + s * dx + c * dy, g.angle + turn};
}

TEST(PushTCoverage, TheOutlineHasTheTsArea) {
  double twiceArea = 0.0;
  const auto outline = synil::pushTOutline();
  for (size_t i = 0; i < outline.size(); ++i) {
    const auto& a = outline[i];
    const auto& b = outline[(i + 1) % outline.size()];
    twiceArea += a[0] * b[1] - b[0] * a[1];
  }
  EXPECT_DOUBLE_EQ(twiceArea / 2.0, synil::kPushTArea);
}

TEST(PushTCoverage, TheGoalPoseCoversItself) {
  EXPECT_NEAR(pushTCoverage(synil::kPushTGoalPose), 1.0, 1e-12);
  EXPECT_NEAR(pushTCoverage({100.0, 50.0, -2.0}, {100.0, 50.0, -2.0}), 1.0, 1e-12);
}

TEST(PushTCoverage, AlongTheBar) {
  // 10 px along the bar: bars overlap 110 x 30, stems 20 x 90.
  EXPECT_NEAR(pushTCoverage(offsetFromGoal(10, 0)), (110 * 30 + 20 * 90) / 6300.0, 1e-9);
  EXPECT_NEAR(pushTCoverage(offsetFromGoal(-10, 0)), (110 * 30 + 20 * 90) / 6300.0, 1e-9);
  // 70 px: the stems no longer meet; bars overlap 50 x 30.
  EXPECT_NEAR(pushTCoverage(offsetFromGoal(70, 0)), 50 * 30 / 6300.0, 1e-9);
}

TEST(PushTCoverage, AlongTheStem) {
  // 10 px up the stem: bars 120 x 20, stems 30 x 80, the moved bar over the stem's foot 30 x 10.
  EXPECT_NEAR(pushTCoverage(offsetFromGoal(0, 10)), (2400 + 2400 + 300) / 6300.0, 1e-9);
  // 10 px down: bars 120 x 20, stems 30 x 80, the moved stem's foot over the bar 30 x 10.
  EXPECT_NEAR(pushTCoverage(offsetFromGoal(0, -10)), (2400 + 2400 + 300) / 6300.0, 1e-9);
}

TEST(PushTCoverage, TurnedAboutTheBodyOrigin) {
  // By pi the T lies in y <= 0: it only touches the goal along a line.
  EXPECT_NEAR(pushTCoverage(offsetFromGoal(0, 0, M_PI)), 0.0, 1e-9);
  // By pi/2 (either way): bar over bar 30 x 30, bar over stem 15 x 30, stem over bar 30 x 15.
  // Turning about the centre of gravity (0, 45) instead would give another value.
  EXPECT_NEAR(pushTCoverage(offsetFromGoal(0, 0, M_PI / 2)), 1800 / 6300.0, 1e-9);
  EXPECT_NEAR(pushTCoverage(offsetFromGoal(0, 0, -M_PI / 2)), 1800 / 6300.0, 1e-9);
  // A full turn is no turn.
  EXPECT_NEAR(pushTCoverage(offsetFromGoal(0, 0, 2 * M_PI)), 1.0, 1e-9);
}

// Independent of Boost: the share of a fine grid over the goal T (in its body axes) whose points
// fall inside the block's T (two rectangles in the block's body axes), for poses around the goal.
double gridCoverage(const PlanarPose& block) {
  const PlanarPose g = synil::kPushTGoalPose;
  const double step = 0.25;
  long inside = 0, total = 0;
  const auto inT = [](double x, double y) {
    return (x >= -60 && x <= 60 && y >= 0 && y <= 30) ||
           (x >= -15 && x <= 15 && y >= 30 && y <= 120);
  };
  for (double u = -60 + step / 2; u < 60; u += step)
    for (double v = step / 2; v < 120; v += step) {
      if (!inT(u, v)) continue;
      ++total;
      const double wx = g.x + std::cos(g.angle) * u - std::sin(g.angle) * v;
      const double wy = g.y + std::sin(g.angle) * u + std::cos(g.angle) * v;
      const double dx = wx - block.x, dy = wy - block.y;
      const double c = std::cos(block.angle), s = std::sin(block.angle);
      inside += inT(c * dx + s * dy, -s * dx + c * dy);
    }
  return static_cast<double>(inside) / total;
}

TEST(PushTCoverage, MatchesAGridCountAtArbitraryPoses) {
  for (int i = 0; i < 12; ++i) {
    const PlanarPose pose{256.0 + 40.0 * std::sin(1.7 * i), 256.0 + 35.0 * std::cos(2.3 * i),
                          0.785 + 1.9 * std::sin(0.9 * i + 0.4)};
    EXPECT_NEAR(pushTCoverage(pose), gridCoverage(pose), 3e-3) << "pose " << i;
  }
}

TEST(PushTCoverage, FarAwayCoversNothing) { EXPECT_EQ(pushTCoverage({-1000.0, 3000.0, 0.3}), 0.0); }

TEST(PushTCoverage, RewardIsCoverageOverTheThresholdClipped) {
  EXPECT_DOUBLE_EQ(synil::pushTReward(0.0), 0.0);
  EXPECT_DOUBLE_EQ(synil::pushTReward(0.475), 0.5);
  EXPECT_DOUBLE_EQ(synil::pushTReward(0.95), 1.0);
  EXPECT_DOUBLE_EQ(synil::pushTReward(1.0), 1.0);
}

}  // namespace
