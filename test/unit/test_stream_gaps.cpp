// StreamGapDetector against hand-worked arrival times.
#include <gtest/gtest.h>

#include <stdexcept>

#include "synil/core/stream_gaps.h"

namespace synil {
namespace {

TEST(StreamGapDetector, CountsOnlyPausesLongerThanTheThreshold) {
  StreamGapDetector d(0.5);
  // 100 Hz for 1 s, a 2 s freeze, 100 Hz again, then a 0.5 s pause (not longer: no stall) and a
  // 0.75 s one.
  double t = 10.0;
  EXPECT_EQ(d.observe(t), 0.0);  // the first message ends no pause
  for (int i = 0; i < 100; ++i) EXPECT_EQ(d.observe(t += 0.01), 0.0);
  EXPECT_NEAR(d.observe(t += 2.0), 2.0, 1e-12);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(d.observe(t += 0.01), 0.0);
  EXPECT_EQ(d.observe(t += 0.5), 0.0);
  EXPECT_NEAR(d.observe(t += 0.75), 0.75, 1e-12);
  EXPECT_EQ(d.stalls().count, 2);
  EXPECT_NEAR(d.stalls().totalSeconds, 2.75, 1e-12);
  EXPECT_NEAR(d.stalls().longestSeconds, 2.0, 1e-12);
}

TEST(StreamGapDetector, ResetAndClockStepsMeasureNoPause) {
  StreamGapDetector d(0.1);
  d.observe(1.0);
  d.reset();
  EXPECT_EQ(d.observe(50.0), 0.0);  // 49 s later, but a new stream
  EXPECT_EQ(d.observe(3.0), 0.0);   // the clock went back: no stall, measured from 3 s on
  EXPECT_NEAR(d.observe(3.5), 0.5, 1e-12);
  EXPECT_EQ(d.stalls().count, 1);
}

TEST(StreamGapDetector, RefusesANonPositiveThreshold) {
  EXPECT_THROW(StreamGapDetector(0.0), std::invalid_argument);
  EXPECT_THROW(StreamGapDetector(-1.0), std::invalid_argument);
}

}  // namespace
}  // namespace synil
