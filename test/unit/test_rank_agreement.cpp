// synil_validate's statistics: Spearman (ties) and Kendall tau-b against SciPy on the same
// numbers, the bootstrap's reproducibility and its group resampling, and every bad-label error.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "synil/core/correlation.h"
#include "synil/core/errors.h"
#include "synil/eval/episode_labels.h"
#include "synil/eval/rank_agreement.h"
#include "test_util.h"

namespace synil {
namespace {

std::string writeFile(const std::string& name, const std::string& text) {
  static const std::string dir = synil_test::freshTempDir("synil_rank_agreement");
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(KendallTauB, HandCounted) {
  // Pairs (1,2) concordant, (1,3) concordant, (2,3) discordant: (2 - 1) / 3.
  EXPECT_NEAR(kendallTauB({1, 2, 3}, {1, 3, 2}), 1.0 / 3.0, 1e-15);
  // x ties on (1,2): n0 = 3, ties_x = 1, ties_y = 0; concordant 2: 2 / sqrt(2 * 3).
  EXPECT_NEAR(kendallTauB({1, 1, 2}, {1, 2, 3}), 2.0 / std::sqrt(6.0), 1e-15);
  EXPECT_TRUE(std::isnan(kendallTauB({1, 1, 1}, {1, 2, 3})));
}

TEST(RankStatistics, SpearmanWithTiesAndKendallMatchScipy) {
  // Many ties on both sides (values rounded to a coarse grid).
  std::vector<double> x, y;
  for (int i = 0; i < 40; ++i) {
    x.push_back(std::round(3.0 * std::sin(0.7 * i)));
    y.push_back(std::round(2.0 * std::sin(0.7 * i + 0.9) + 0.5 * std::cos(1.3 * i)));
  }
  std::ostringstream xs, ys;
  xs.precision(17), ys.precision(17);
  for (std::size_t i = 0; i < x.size(); ++i)
    xs << (i ? "," : "") << x[i], ys << (i ? "," : "") << y[i];
  const std::string script = writeFile(
      "scipy_check.py", "import scipy.stats as s\nx=[" + xs.str() + "]\ny=[" + ys.str() +
                            "]\nprint(repr(s.spearmanr(x,y)[0]), repr(s.kendalltau(x,y)[0]))\n");
  const std::string dir = synil_test::freshTempDir("synil_rank_scipy");
  const synil_test::RunResult r =
      synil_test::runCapture(std::string(SYNIL_PYTHON) + " " + script, dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  double scipyRho = 0.0, scipyTau = 0.0;
  ASSERT_EQ(std::sscanf(r.out.c_str(), "%lf %lf", &scipyRho, &scipyTau), 2) << r.out;
  EXPECT_NEAR(spearman(x, y), scipyRho, 1e-12);
  EXPECT_NEAR(kendallTauB(x, y), scipyTau, 1e-12);
  EXPECT_GT(std::abs(scipyTau), 0.05);  // not a trivial case
}

std::vector<double> noisy(int n, double phase) {
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(i + 6.0 * std::sin(2.3 * i + phase));
  return v;
}

TEST(Bootstrap, ReproducibleFromTheSeed) {
  const std::vector<double> labels = noisy(30, 0.0);
  const std::vector<std::vector<double>> rankings{noisy(30, 1.0), noisy(30, 2.0)};
  const auto units = resamplingUnits(30, {});
  BootstrapOptions o;
  o.resamples = 300;
  o.seed = 7;
  const auto a = bootstrapAgreement(rankings, labels, units, o, 1);
  const auto b = bootstrapAgreement(rankings, labels, units, o, 1);
  o.seed = 8;
  const auto c = bootstrapAgreement(rankings, labels, units, o, 1);
  EXPECT_EQ(a[0].spearmanInterval.low, b[0].spearmanInterval.low);
  EXPECT_EQ(a[0].kendallInterval.high, b[0].kendallInterval.high);
  EXPECT_EQ(a[0].beatsReferenceShare, b[0].beatsReferenceShare);
  EXPECT_NE(a[0].spearmanInterval.low, c[0].spearmanInterval.low);
  EXPECT_EQ(a[0].spearman, c[0].spearman);  // the point estimate does not resample
  EXPECT_LE(a[0].spearmanInterval.low, a[0].spearman);
  EXPECT_GE(a[0].spearmanInterval.high, a[0].spearman);
}

TEST(Bootstrap, BeatsTheReferenceShare) {
  const std::vector<double> labels = noisy(25, 0.0);
  const auto units = resamplingUnits(25, {});
  BootstrapOptions o;
  o.resamples = 200;
  // The labels themselves (rho = 1 on every resample) against a noisy reference.
  const auto a = bootstrapAgreement({labels, noisy(25, 4.0)}, labels, units, o, 1);
  EXPECT_DOUBLE_EQ(a[0].beatsReferenceShare, 1.0);
  EXPECT_DOUBLE_EQ(a[1].beatsReferenceShare, 0.0);  // never strictly above itself
}

// The interval endpoints against an independent computation on the same resample indices:
// SciPy's Spearman and Kendall per draw, NumPy's percentile
// (test/scripts/check_bootstrap_numpy.py). Tied values (rounded rankings) and a few operators'
// groups make the draws non-trivial.
TEST(Bootstrap, EndpointsMatchNumPyOnTheSameDraws) {
  std::vector<double> labels = noisy(40, 0.0), a = noisy(40, 1.0), b = noisy(40, 2.5);
  for (double& v : a) v = std::round(v / 4.0);  // ties
  std::vector<std::string> groups;
  for (int i = 0; i < 40; ++i) groups.push_back("op" + std::to_string(i % 8));
  const auto units = resamplingUnits(40, groups);
  BootstrapOptions o;
  o.resamples = 400;
  o.seed = 11;
  const std::vector<std::vector<int>> draws = bootstrapDraws(units, o);
  const auto ours = bootstrapAgreement({a, b}, labels, units, o, -1);
  const std::string path = writeFile(
      "bootstrap.json",
      nlohmann::json(
          {{"rankings", {a, b}}, {"labels", labels}, {"draws", draws}, {"level", o.level}})
          .dump());
  const synil_test::RunResult r =
      synil_test::runCapture(std::string(SYNIL_PYTHON) + " " + SYNIL_SOURCE_DIR +
                                 "/test/scripts/check_bootstrap_numpy.py " + path,
                             synil_test::freshTempDir("synil_bootstrap_numpy"));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const nlohmann::json numpy = nlohmann::json::parse(r.out);
  for (std::size_t k = 0; k < ours.size(); ++k) {
    EXPECT_EQ(ours[k].usedResamples, numpy["used"][k].get<long>()) << k;
    EXPECT_NEAR(ours[k].spearmanInterval.low, numpy["spearman"][k][0].get<double>(), 1e-12) << k;
    EXPECT_NEAR(ours[k].spearmanInterval.high, numpy["spearman"][k][1].get<double>(), 1e-12) << k;
    EXPECT_NEAR(ours[k].kendallInterval.low, numpy["kendall"][k][0].get<double>(), 1e-12) << k;
    EXPECT_NEAR(ours[k].kendallInterval.high, numpy["kendall"][k][1].get<double>(), 1e-12) << k;
    EXPECT_LT(ours[k].spearmanInterval.low, ours[k].spearmanInterval.high) << "a degenerate case";
  }
}

TEST(Bootstrap, GroupResamplingWidensWhenGroupsDominate) {
  // 6 operators with 12 demos each; a demo's label and ranking are its operator's values plus a
  // little noise: effectively 6 independent points, not 72. Per-demo resampling treats them as
  // 72 and is too narrow; resampling whole operators is wider.
  const double groupRank[6] = {0.1, 0.9, 0.4, 0.6, 0.2, 0.5};
  const double groupLabel[6] = {0.3, 0.7, 0.1, 0.8, 0.5, 0.2};
  std::vector<double> ranking, labels;
  std::vector<std::string> groups;
  for (int g = 0; g < 6; ++g)
    for (int k = 0; k < 12; ++k) {
      ranking.push_back(groupRank[g] + 0.01 * std::sin(3.1 * k + g));
      labels.push_back(groupLabel[g] + 0.01 * std::cos(1.7 * k + 2 * g));
      groups.push_back("operator_" + std::to_string(g));
    }
  ASSERT_EQ(resamplingUnits(72, groups).size(), 6u);
  BootstrapOptions o;
  o.resamples = 1000;
  const auto perDemo = bootstrapAgreement({ranking}, labels, resamplingUnits(72, {}), o, -1);
  const auto perGroup = bootstrapAgreement({ranking}, labels, resamplingUnits(72, groups), o, -1);
  const double narrow = perDemo[0].spearmanInterval.high - perDemo[0].spearmanInterval.low;
  const double wide = perGroup[0].spearmanInterval.high - perGroup[0].spearmanInterval.low;
  EXPECT_GT(wide, 2.0 * narrow) << "per demo " << narrow << ", per group " << wide;
  EXPECT_EQ(perDemo[0].spearman, perGroup[0].spearman);
}

// ---- labels ----

Dataset threeEpisodes() {
  Dataset d;
  d.stateDim = 1;
  d.actionDim = 1;
  for (const char* name : {"a", "b", "c"}) {
    Episode e;
    e.name = name;
    e.states = RowMatrix::Zero(4, 1);
    e.actions = RowMatrix::Zero(4, 1);
    d.episodes.push_back(e);
  }
  return d;
}

std::string labelError(const std::string& text) {
  try {
    readLabelsCsv(writeFile("labels.csv", text), threeEpisodes());
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(LabelsCsv, ReadsLabelsAndGroups) {
  const EpisodeLabels l = readLabelsCsv(
      writeFile("ok.csv", "episode,label,group\nc,3,op1\na,1.5,op2\nb,-2,op1\n"), threeEpisodes());
  EXPECT_EQ(l.values, (std::vector<double>{1.5, -2, 3}));
  EXPECT_EQ(l.groups, (std::vector<std::string>{"op2", "op1", "op1"}));
}

TEST(LabelsCsv, EveryBadLabelIsNamedWithItsLine) {
  EXPECT_NE(labelError("episode,label\na,1\nb,2\n").find("no line for episode 'c'"),
            std::string::npos);
  EXPECT_NE(labelError("episode,label\na,1\nb,2\nc,3\na,4\n")
                .find(":5: episode 'a' is labelled twice (first on line 2)"),
            std::string::npos);
  EXPECT_NE(labelError("episode,label\na,1\nb,good\nc,3\n")
                .find(":3: label 'good' of episode 'b' is not a finite number"),
            std::string::npos);
  EXPECT_NE(labelError("episode,label\na,1\nb,nan\nc,3\n").find(":3: label 'nan'"),
            std::string::npos);
  EXPECT_NE(labelError("episode,label\na,2\nb,2\nc,2\n").find("every label is 2"),
            std::string::npos);
  EXPECT_NE(labelError("episode,label\na,1\nz,2\n").find(":3: episode 'z' is not in the dataset"),
            std::string::npos);
  EXPECT_NE(labelError("name,score\na,1\n").find(":1: header"), std::string::npos);
  EXPECT_NE(labelError("episode,label\na,1,x\n").find(":2: 3 fields"), std::string::npos);
}

TEST(LabelsFromDataset, ReturnsTiersAndTheirErrors) {
  Dataset d = threeEpisodes();
  EXPECT_EQ(defaultLabelKind(d), "");
  const char* tiers[] = {"worse", "better", "okay"};
  for (int i = 0; i < 3; ++i) d.episodes[i].info.tier = tiers[i];
  EXPECT_EQ(defaultLabelKind(d), "tier");
  EXPECT_EQ(labelsFromDataset(d, "tier", "x").values, (std::vector<double>{1, 3, 2}));
  try {
    labelsFromDataset(d, "return", "x.hdf5");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("episode 'a' has no per-step rewards"), std::string::npos);
  }
  for (int i = 0; i < 3; ++i)
    d.episodes[i].rewards = Eigen::VectorXd::Constant(4, i == 1 ? 2.0 : 1.0);
  EXPECT_EQ(defaultLabelKind(d), "return");
  EXPECT_EQ(labelsFromDataset(d, "return", "x").values, (std::vector<double>{4, 8, 4}));
  EXPECT_EQ(labelsFromDataset(d, "max-reward", "x").values, (std::vector<double>{1, 2, 1}));
  for (int i = 0; i < 3; ++i) d.episodes[i].info.success = true;
  EXPECT_THROW(labelsFromDataset(d, "success", "x"), InputError);  // constant
  EXPECT_THROW(labelsFromDataset(d, "rating", "x"), InputError);
}

}  // namespace
}  // namespace synil
