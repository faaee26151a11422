// synil_validate's curation statistics: the kept-label curve and its area on hand-worked
// examples (ties included), its bootstrap band, the keep-count rounding, and the partial Spearman
// given duration and the tercile Spearman against SciPy and NumPy on the same numbers
// (test/scripts/check_partial_spearman.py).
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "synil/eval/kept_label_curve.h"
#include "synil/eval/length_control.h"
#include "test_util.h"

namespace synil {
namespace {

TEST(KeptLabelCurve, HandWorked) {
  // Best first: episode 0 (label 4), 2 (2), 1 (0), 3 (2). Kept 4: mean 2; 3: (4+2+0)/3 = 2;
  // 2: 3; 1: 4. Area: ((2-2) + (3-2) + (4-2)) / 3 = 1.
  const KeptLabelCurve c = keptLabelCurve({3, 1, 2, 0}, {4, 0, 2, 2});
  ASSERT_EQ(c.meanLabel.size(), 4u);
  EXPECT_DOUBLE_EQ(c.meanLabel[0], 2.0);
  EXPECT_DOUBLE_EQ(c.meanLabel[1], 2.0);
  EXPECT_DOUBLE_EQ(c.meanLabel[2], 3.0);
  EXPECT_DOUBLE_EQ(c.meanLabel[3], 4.0);
  EXPECT_DOUBLE_EQ(c.area, 1.0);
  // The reversed ranking removes the best first: kept 3: (2+0+2)/3, 2: 1, 1: 2.
  const KeptLabelCurve worst = keptLabelCurve({-3, -1, -2, 0}, {4, 0, 2, 2});
  EXPECT_DOUBLE_EQ(worst.meanLabel[1], 4.0 / 3.0);
  EXPECT_DOUBLE_EQ(worst.meanLabel[2], 1.0);
  EXPECT_DOUBLE_EQ(worst.meanLabel[3], 2.0);
  EXPECT_NEAR(worst.area, ((4.0 / 3.0 - 2.0) + (1.0 - 2.0) + 0.0) / 3.0, 1e-15);
}

TEST(KeptLabelCurve, TiesCountWithTheirMeanLabel) {
  // Episodes 0 and 1 tie at the top (labels 3 and 0: mean 1.5), episode 2 last (label 0).
  // Kept 3: 1; kept 2: 1.5; kept 1: one of the tied pair, expected 1.5. Area (0.5 + 0.5) / 2.
  const KeptLabelCurve c = keptLabelCurve({1, 1, 0}, {3, 0, 0});
  EXPECT_DOUBLE_EQ(c.meanLabel[0], 1.0);
  EXPECT_DOUBLE_EQ(c.meanLabel[1], 1.5);
  EXPECT_DOUBLE_EQ(c.meanLabel[2], 1.5);
  EXPECT_DOUBLE_EQ(c.area, 0.5);
  // Dataset order does not decide a tie here: the pair swapped gives the same curve.
  const KeptLabelCurve swapped = keptLabelCurve({1, 1, 0}, {0, 3, 0});
  EXPECT_EQ(c.meanLabel, swapped.meanLabel);
  // A constant ranking is the random curve's expectation: flat, area 0.
  const KeptLabelCurve flat = keptLabelCurve({7, 7, 7, 7, 7}, {1, 5, 2, 2, 0});
  for (double v : flat.meanLabel) EXPECT_DOUBLE_EQ(v, 2.0);
  EXPECT_DOUBLE_EQ(flat.area, 0.0);
  EXPECT_TRUE(std::isnan(keptLabelCurve({1}, {2}).area));
}

TEST(KeptLabelCurve, BandOfOneDrawIsThatDrawsCurve) {
  const std::vector<double> x{3, 1, 2, 0}, y{4, 0, 2, 2};
  // The identity draw gives the curve itself.
  const KeptLabelBand same = keptLabelBand(x, y, {{0, 1, 2, 3}}, 0.95);
  EXPECT_EQ(same.low, same.curve.meanLabel);
  EXPECT_EQ(same.high, same.curve.meanLabel);
  EXPECT_DOUBLE_EQ(same.areaInterval.low, 1.0);
  // A draw of 2 episodes (0: label 4, 1: label 0; a group resample can be smaller) is read at
  // the full curve's kept fractions 4/4, 3/4, 2/4, 1/4: kept 2, 2 (1.5 rounds up), 1, 1.
  const KeptLabelBand small = keptLabelBand(x, y, {{0, 1}}, 0.95);
  EXPECT_EQ(small.low, (std::vector<double>{2.0, 2.0, 4.0, 4.0}));
  EXPECT_DOUBLE_EQ(small.areaInterval.high, 2.0);  // its own curve [2, 4]: area 2
}

TEST(KeptCount, RoundHalfUpAtLeastOne) {
  EXPECT_EQ(keptCountForFraction(2.0 / 3.0, 300), 200);  // 200.00000000000003 is not 201
  EXPECT_EQ(keptCountForFraction(1.0 / 3.0, 300), 100);
  EXPECT_EQ(keptCountForFraction(0.5, 3), 2);   // 1.5 rounds up
  EXPECT_EQ(keptCountForFraction(0.5, 5), 3);   // 2.5 rounds up
  EXPECT_EQ(keptCountForFraction(0.25, 6), 2);  // 1.5
  EXPECT_EQ(keptCountForFraction(0.7, 10), 7);
  EXPECT_EQ(keptCountForFraction(0.2, 7), 1);    // 1.4
  EXPECT_EQ(keptCountForFraction(0.01, 10), 1);  // never nothing
  EXPECT_EQ(keptCountForFraction(1.0, 7), 7);
}

TEST(LengthControl, ResidualsAndBins) {
  const std::vector<double> r = residualsOn({1, 3, 5, 7}, {0, 1, 2, 3});
  for (double v : r) EXPECT_NEAR(v, 0.0, 1e-14);
  const std::vector<double> left = residualsOn({1, 2, 0}, {4, 4, 4});  // constant z: centred
  EXPECT_DOUBLE_EQ(left[0], 0.0);
  EXPECT_DOUBLE_EQ(left[2], -1.0);
  // Sorted by duration (ties in episode order): 2 (1), 0 (3), 4 (3), 1 (5), 3 (9), 5 (9), 6 (9):
  // positions 0..6 -> bins floor(3 p / 7) = 0 0 0 1 1 2 2.
  EXPECT_EQ(durationBins({3, 5, 1, 9, 3, 9, 9}), (std::vector<int>{0, 1, 0, 1, 0, 2, 2}));
  // Duration against itself leaves nothing to correlate.
  EXPECT_TRUE(std::isnan(partialSpearman({1, 2, 3, 4}, {2, 1, 4, 3}, {1, 2, 3, 4})));
}

struct Case {
  std::vector<double> x, y, z;
};

std::vector<Case> cases() {
  std::vector<Case> out;
  // Label = a length trend plus a part only x sees; ties on every side (rounded values).
  Case a;
  for (int i = 0; i < 45; ++i) {
    const double u = std::sin(1.7 * i), d = 40 + (i * 37) % 90;
    a.z.push_back(d);
    a.y.push_back(std::round(4.0 * u - 0.03 * d));
    a.x.push_back(std::round(3.0 * u + std::cos(2.9 * i)));
  }
  out.push_back(a);
  // x is mostly length; the durations tie in runs.
  Case b;
  for (int i = 0; i < 30; ++i) {
    const double d = 10.0 * ((i * 7) % 6);
    b.z.push_back(d);
    b.x.push_back(-d + 4.0 * std::sin(0.9 * i));
    b.y.push_back(-d + 6.0 * std::cos(1.3 * i) + 3.0 * std::sin(0.9 * i));
  }
  out.push_back(b);
  return out;
}

TEST(LengthControl, AgreesWithScipy) {
  const synil_test::TempDir dir("synil_partial_spearman");
  nlohmann::json data;
  for (const Case& c : cases()) data["cases"].push_back({{"x", c.x}, {"y", c.y}, {"z", c.z}});
  synil_test::writeFile(dir.file("data.json"), data.dump());
  const synil_test::RunResult r =
      synil_test::runCapture(std::string(SYNIL_PYTHON) + " " + SYNIL_SOURCE_DIR +
                                 "/test/scripts/check_partial_spearman.py " + dir.file("data.json"),
                             dir.path());
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const nlohmann::json scipy = nlohmann::json::parse(r.out);
  const std::vector<Case> all = cases();
  for (std::size_t i = 0; i < all.size(); ++i) {
    const Case& c = all[i];
    const double partial = partialSpearman(c.x, c.y, c.z);
    EXPECT_NEAR(partial, scipy["partial"][i].get<double>(), 1e-12) << i;
    EXPECT_NEAR(partial, scipy["closed_form"][i].get<double>(), 1e-12) << i;
    EXPECT_GT(std::abs(partial), 0.05) << i;  // not a trivial case
    const LengthControl l = lengthControl(c.x, c.y, c.z, {}, 0.95);
    ASSERT_EQ(l.binSpearman.size(), 3u);
    for (int b = 0; b < 3; ++b)
      EXPECT_NEAR(l.binSpearman[b], scipy["terciles"][i][b].get<double>(), 1e-12) << i << b;
  }
}

TEST(LengthControl, TheStatementFollowsThePartialInterval) {
  // Case a: x shares the label's part that length does not explain: the interval lies above 0.
  const std::vector<Case> all = cases();
  const Case& a = all[0];
  const auto units = resamplingUnits(a.x.size(), {});
  BootstrapOptions o;
  o.resamples = 500;
  const LengthControl beyond = lengthControl(a.x, a.y, a.z, bootstrapDraws(units, o), 0.95);
  EXPECT_GT(beyond.partialInterval.low, 0.0);
  EXPECT_EQ(beyond.verdict, kBeyondLength);
  EXPECT_EQ(beyond.usedResamples, 500);
  // Length itself (with noise the label does not share): no evidence beyond length.
  std::vector<double> lengthOnly, sameOrder;
  for (std::size_t i = 0; i < a.z.size(); ++i) {
    lengthOnly.push_back(-a.z[i] + 12.0 * std::sin(5.3 * i));
    sameOrder.push_back(-a.z[i] + 0.4 * std::sin(5.3 * i));  // spacing >= 1: z's own order
  }
  const LengthControl none = lengthControl(lengthOnly, a.y, a.z, bootstrapDraws(units, o), 0.95);
  EXPECT_LE(none.partialInterval.low, 0.0);
  EXPECT_GE(none.partialInterval.high, 0.0);
  EXPECT_EQ(none.verdict, kNoEvidenceBeyondLength);
  // Exactly length's order: nothing left to correlate, no interval, no evidence.
  const LengthControl same = lengthControl(sameOrder, a.y, a.z, bootstrapDraws(units, o), 0.95);
  EXPECT_TRUE(std::isnan(same.partial));
  EXPECT_EQ(same.usedResamples, 0);
  EXPECT_EQ(same.verdict, kNoEvidenceBeyondLength);
}

}  // namespace
}  // namespace synil
