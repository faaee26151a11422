// Scores in reference terms (synil/core/score_reference.h, synil/io/score_reference_io.h):
// percentiles and grades against a hand-computed five-window reference (ties, below the minimum,
// above the maximum, empty), and the reference file's checks against live parameters.
#include <gtest/gtest.h>

#include <cmath>

#include "synil/core/errors.h"
#include "synil/core/score_reference.h"
#include "synil/io/score_reference_io.h"
#include "test_util.h"

namespace {

// Sorted: -0.5, -0.3, -0.3, -0.1, 0.0 (n = 5); mid-rank percentile 100 * (below + equal / 2) / 5.
synil::ScoreReference fiveWindows() { return synil::ScoreReference({0.0, -0.3, -0.5, -0.1, -0.3}); }

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const synil::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ScoreReference, PercentileIsTheMidRankAmongValidWindows) {
  const synil::ScoreReference ref = fiveWindows();
  EXPECT_EQ(ref.size(), 5);
  EXPECT_DOUBLE_EQ(ref.min(), -0.5);
  EXPECT_DOUBLE_EQ(ref.max(), 0.0);
  EXPECT_DOUBLE_EQ(ref.percentile(-0.3), 40.0);  // tie: 1 below, 2 equal -> (1 + 1) / 5
  EXPECT_DOUBLE_EQ(ref.percentile(-0.5), 10.0);  // the minimum: (0 + 0.5) / 5
  EXPECT_DOUBLE_EQ(ref.percentile(0.0), 90.0);   // the maximum: (4 + 0.5) / 5
  EXPECT_DOUBLE_EQ(ref.percentile(-0.2), 60.0);  // between: 3 below
  EXPECT_DOUBLE_EQ(ref.percentile(-0.6), 0.0);   // below the minimum
  EXPECT_DOUBLE_EQ(ref.percentile(0.1), 100.0);  // above the maximum
  EXPECT_TRUE(std::isnan(ref.percentile(std::nan(""))));
}

TEST(ScoreReference, EmptyReferenceGivesNaN) {
  const synil::ScoreReference empty;
  EXPECT_TRUE(empty.empty());
  EXPECT_TRUE(std::isnan(empty.percentile(0.0)));
  EXPECT_TRUE(std::isnan(empty.scoreAt(50.0)));
  EXPECT_TRUE(std::isnan(empty.min()));
  EXPECT_EQ(synil::gradeOf(empty.percentile(0.0), {}), synil::Grade::kNone);
  EXPECT_THROW(synil::ScoreReference({0.0, std::nan("")}), std::invalid_argument);
}

TEST(ScoreReference, ScoreAtInterpolatesOrderStatistics) {
  const synil::ScoreReference ref = fiveWindows();
  EXPECT_DOUBLE_EQ(ref.scoreAt(0.0), -0.5);
  EXPECT_DOUBLE_EQ(ref.scoreAt(100.0), 0.0);
  EXPECT_DOUBLE_EQ(ref.scoreAt(50.0), -0.3);
  EXPECT_NEAR(ref.scoreAt(10.0), -0.42, 1e-12);  // h = 0.4: -0.5 + 0.4 * 0.2
  EXPECT_NEAR(ref.scoreAt(90.0), -0.04, 1e-12);  // h = 3.6: -0.1 + 0.6 * 0.1
  EXPECT_TRUE(std::isnan(ref.scoreAt(101.0)));
}

TEST(ScoreReference, GradeBoundariesAreMiddle) {
  const synil::GradeThresholds t;  // 10 / 10
  EXPECT_EQ(synil::gradeOf(9.99, t), synil::Grade::kLow);
  EXPECT_EQ(synil::gradeOf(10.0, t), synil::Grade::kMiddle);
  EXPECT_EQ(synil::gradeOf(90.0, t), synil::Grade::kMiddle);
  EXPECT_EQ(synil::gradeOf(90.01, t), synil::Grade::kHigh);
  EXPECT_EQ(synil::gradeOf(0.0, t), synil::Grade::kLow);
  EXPECT_EQ(synil::gradeOf(100.0, t), synil::Grade::kHigh);
  EXPECT_EQ(synil::gradeOf(std::nan(""), t), synil::Grade::kNone);
  const synil::GradeThresholds quartiles{25.0, 25.0};
  const synil::ScoreReference ref = fiveWindows();
  EXPECT_EQ(synil::gradeOf(ref.percentile(-0.5), quartiles), synil::Grade::kLow);     // p10
  EXPECT_EQ(synil::gradeOf(ref.percentile(-0.3), quartiles), synil::Grade::kMiddle);  // p40
  EXPECT_EQ(synil::gradeOf(ref.percentile(0.0), quartiles), synil::Grade::kHigh);     // p90
  EXPECT_STREQ(synil::gradeName(synil::Grade::kMiddle), "middle");
  EXPECT_STREQ(synil::gradeName(synil::Grade::kNone), "-");
}

TEST(ScoreReference, ThresholdsAreValidated) {
  EXPECT_EQ(synil::gradeThresholdsProblem({10.0, 10.0}), "");
  EXPECT_NE(synil::gradeThresholdsProblem({60.0, 50.0}).find("<= 100"), std::string::npos);
  EXPECT_NE(synil::gradeThresholdsProblem({-1.0, 10.0}).find("grade_low_percent"),
            std::string::npos);
  EXPECT_NE(synil::gradeThresholdsProblem({10.0, std::nan("")}).find("grade_high_percent"),
            std::string::npos);
}

namespace {

const char* kMeta =
    "horizon: 10\nstride: 1\neta: 0.05\nstats:\n  state_dim: 2\n  action_dim: 1\n"
    "  names: [s_0, s_1, a_0]\n";

// The five-window reference as a synil_score output, one invalid window more.
std::string writeReference(const synil_test::TempDir& dir, const std::string& meta = kMeta) {
  const std::string csv = dir.file("ref.csv");
  synil_test::writeFile(csv,
                        "episode,window_start,valid,synergy_level,mean_std,score\n"
                        "a,0,1,0.9,0.8,0\na,1,1,0.9,0.8,-0.3\na,2,0,,,\n"
                        "b,0,1,0.9,0.8,-0.5\nb,1,1,0.9,0.8,-0.1\nb,2,1,0.9,0.8,-0.3\n");
  synil_test::writeFile(csv + ".meta.yaml", meta);
  return csv;
}

}  // namespace

TEST(ScoreReferenceFile, LoadsValidWindowsAndParameters) {
  const synil_test::TempDir dir("synil_reference");
  const synil::ScoreReferenceFile ref = synil::loadScoreReference(writeReference(dir));
  EXPECT_EQ(ref.windows, 6);
  EXPECT_EQ(ref.reference.size(), 5);
  EXPECT_DOUBLE_EQ(ref.reference.percentile(-0.3), 40.0);
  EXPECT_EQ(ref.horizon, 10);
  EXPECT_DOUBLE_EQ(ref.eta, 0.05);
  EXPECT_EQ(ref.stateDim, 2);
  EXPECT_EQ(ref.actionDim, 1);
  const std::vector<std::string> names{"s_0", "s_1", "a_0"};
  EXPECT_EQ(synil::scoreReferenceMismatch(ref, 10, 0.05, 2, 1, &names, "live"), "");
}

TEST(ScoreReferenceFile, MismatchNamesFileAndField) {
  const synil_test::TempDir dir("synil_reference");
  const synil::ScoreReferenceFile ref = synil::loadScoreReference(writeReference(dir));
  const std::string meta = ref.metaPath;
  const auto has = [&](const std::string& error, const std::string& field) {
    return error.find(meta) != std::string::npos && error.find(field) != std::string::npos;
  };
  EXPECT_TRUE(
      has(synil::scoreReferenceMismatch(ref, 20, 0.05, 2, 1, nullptr, "live"), "'horizon'"));
  EXPECT_TRUE(has(synil::scoreReferenceMismatch(ref, 10, 0.1, 2, 1, nullptr, "live"), "'eta'"));
  EXPECT_TRUE(has(synil::scoreReferenceMismatch(ref, 10, 0.05, 3, 1, nullptr, "live"),
                  "'stats.state_dim'"));
  EXPECT_TRUE(has(synil::scoreReferenceMismatch(ref, 10, 0.05, 2, 2, nullptr, "live"),
                  "'stats.action_dim'"));
  // Dimensions not known yet (online statistics before the first message): H and eta only.
  EXPECT_EQ(synil::scoreReferenceMismatch(ref, 10, 0.05, -1, -1, nullptr, "live"), "");
  EXPECT_TRUE(
      has(synil::scoreReferenceMismatch(ref, 5, 0.05, -1, -1, nullptr, "live"), "'horizon'"));
  const std::vector<std::string> other{"s_0", "x", "a_0"};
  EXPECT_TRUE(
      has(synil::scoreReferenceMismatch(ref, 10, 0.05, 2, 1, &other, "live"), "'stats.names'"));
}

TEST(ScoreReferenceFile, BadFilesAreNamedErrors) {
  const synil_test::TempDir dir("synil_reference");
  const std::string missing = dir.file("none.csv");
  EXPECT_NE(errorOf([&] { synil::loadScoreReference(missing); }).find(missing + ".meta.yaml"),
            std::string::npos);
  const std::string noEta = writeReference(dir, "horizon: 10\nstride: 1\nstats: {}\n");
  EXPECT_NE(errorOf([&] { synil::loadScoreReference(noEta); }).find("'eta'"), std::string::npos);
  const std::string csv = dir.file("invalid.csv");
  synil_test::writeFile(csv, "episode,window_start,valid,synergy_level,mean_std,score\na,0,0,,,\n");
  synil_test::writeFile(csv + ".meta.yaml", kMeta);
  const std::string error = errorOf([&] { synil::loadScoreReference(csv); });
  EXPECT_NE(error.find("no valid window"), std::string::npos) << error;
  EXPECT_NE(error.find(csv), std::string::npos) << error;
}
