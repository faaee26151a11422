// SampleCheck on hand-made samples: sizes fixed in advance or learned from the first sample,
// every wrong size and non-finite value counted once.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "synil/core/sample_check.h"

namespace synil {
namespace {

using V = SampleCheck::Verdict;

TEST(SampleCheck, LearnsTheSizesFromTheFirstSampleAndHoldsThem) {
  SampleCheck c;
  EXPECT_FALSE(c.sizesKnown());
  EXPECT_EQ(c.check({}, {1.0}), V::kWrongSize);  // an empty state teaches nothing
  EXPECT_FALSE(c.sizesKnown());
  EXPECT_EQ(c.check({1, 2, 3}, {4, 5}), V::kOk);
  EXPECT_TRUE(c.sizesJustLearned());
  EXPECT_FALSE(c.sizesJustLearned());  // said once
  EXPECT_EQ(c.stateDim(), 3);
  EXPECT_EQ(c.actionDim(), 2);
  EXPECT_EQ(c.check({1, 2}, {4, 5}), V::kWrongSize);
  EXPECT_EQ(c.check({1, 2, 3}, {4, 5, 6}), V::kWrongSize);
  EXPECT_EQ(c.check({1, 2, 3}, {4, 5}), V::kOk);
  EXPECT_EQ(c.wrongSize(), 3);
  EXPECT_EQ(c.nonFinite(), 0);
}

TEST(SampleCheck, RefusesNaNAndInfinityInStateOrAction) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  SampleCheck c(2, 1);
  EXPECT_TRUE(c.sizesKnown());
  EXPECT_FALSE(c.sizesJustLearned());
  EXPECT_EQ(c.check({nan, 0}, {0}), V::kNonFinite);
  EXPECT_EQ(c.check({0, 0}, {-inf}), V::kNonFinite);
  EXPECT_EQ(c.check({0, 1e308}, {-1e308}), V::kOk);
  EXPECT_EQ(c.check({nan}, {0}), V::kWrongSize);  // the size is checked first
  EXPECT_EQ(c.nonFinite(), 2);
  EXPECT_EQ(c.wrongSize(), 1);
}

TEST(SampleCheck, FixedSizesAreNeverReplacedByTheFirstSample) {
  SampleCheck c(4, 2);
  EXPECT_EQ(c.check({1, 2, 3}, {1, 2}), V::kWrongSize);
  EXPECT_EQ(c.stateDim(), 4);
  EXPECT_EQ(c.check({1, 2, 3, 4}, {1, 2}), V::kOk);
}

}  // namespace
}  // namespace synil
