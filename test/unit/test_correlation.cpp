// Pearson/Spearman against hand-computed values and SciPy-style properties.
#include <gtest/gtest.h>

#include <cmath>

#include "synil/core/correlation.h"

TEST(Correlation, HandComputedPearson) {
  // x = 1..5, y = 2, 4, 5, 4, 5: Sxy = 6, Sxx = 10, Syy = 6 -> r = 6 / sqrt(60)
  EXPECT_NEAR(synil::pearson({1, 2, 3, 4, 5}, {2, 4, 5, 4, 5}), 6.0 / std::sqrt(60.0), 1e-15);
  EXPECT_NEAR(synil::pearson({1, 2, 3}, {-2, -4, -6}), -1.0, 1e-15);
  EXPECT_TRUE(std::isnan(synil::pearson({1, 1, 1}, {1, 2, 3})));
  EXPECT_TRUE(std::isnan(synil::pearson({1}, {1})));
}

TEST(Correlation, SpearmanIsRankBasedWithAverageTies) {
  EXPECT_EQ(synil::averageRanks({10, 20, 20, 5}), (std::vector<double>{2, 3.5, 3.5, 1}));
  // Monotone but non-linear: Spearman 1, Pearson below 1.
  const std::vector<double> x{1, 2, 3, 4, 5}, y{1, 8, 27, 64, 125};
  EXPECT_NEAR(synil::spearman(x, y), 1.0, 1e-15);
  EXPECT_LT(synil::pearson(x, y), 0.99);
  // Hand case with a tie: ranks x = 1,2,3,4 and y = 1,2.5,2.5,4 -> r = 4.5 / sqrt(5 * 4.5)
  EXPECT_NEAR(synil::spearman({1, 2, 3, 4}, {0, 7, 7, 9}), 4.5 / std::sqrt(22.5), 1e-15);
}
