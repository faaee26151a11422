// The label-free criterion and the oracle (synil/eval/synergy_tuning.h), checked against
// closed-form windows, direct scoring, and label scrambling.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "synil/core/correlation.h"
#include "synil/eval/synergy_tuning.h"

namespace {

using synil::Degradation;

// Identity statistics: the test's windows are already in normalised units.
synil::NormalizationStats identityStats(int stateDim, int actionDim) {
  synil::NormalizationStats s;
  s.stateDim = stateDim;
  s.actionDim = actionDim;
  const int n = stateDim + actionDim;
  s.mean = Eigen::VectorXd::Zero(n);
  s.std = s.scale = Eigen::VectorXd::Ones(n);
  for (int i = 0; i < n; ++i) s.names.push_back("x_" + std::to_string(i));
  return s;
}

// One 4-step window x_t = a u_t e1 + b v_t e2 with u, v orthogonal, zero-mean, unit-variance:
// its covariance is diag(a², b²), so ζ = (max(a², b²) / (a² + b²) + 1) / 2 and σ̄ = (a + b) / 2.
synil::Episode window(double a, double b, const std::string& name) {
  const double u[4] = {1, 1, -1, -1}, v[4] = {1, -1, 1, -1};
  synil::Episode e;
  e.name = name;
  e.states.resize(4, 1);
  e.actions.resize(4, 1);
  for (int t = 0; t < 4; ++t) e.states(t, 0) = a * u[t], e.actions(t, 0) = b * v[t];
  return e;
}

double closedFormScore(double a, double b, double eta) {
  const double zeta = (std::max(a * a, b * b) / (a * a + b * b) + 1.0) / 2.0;
  return std::log(zeta) + eta * std::log((a + b) / 2.0);
}

TEST(SynergyTuning, RecoversTheKnownBestEtaOfConstructedPairs) {
  // Each pair is a demonstration (a, b) and a copy (a', b'): the demonstration outranks its copy
  // exactly for η on one side of a threshold. "slow" copies are smaller and slightly more
  // coordinated (won for η above 0.029), "noise" copies larger and less coordinated (won for η
  // below 0.220), "correction" copies smaller and clearly more coordinated (won above 0.103).
  // Only η in (0.103, 0.220) wins all three: of the grid below, η = 0.2.
  struct Case {
    double a, b, a2, b2;
    Degradation kind;
  };
  const std::vector<Case> cases{{1.0, 0.3, 0.5, 0.1, Degradation::kSlowSegment},
                                {1.0, 0.3, 1.3, 0.8, Degradation::kActionNoise},
                                {1.0, 0.5, 0.7, 0.25, Degradation::kCorrection}};
  synil::Dataset data;
  data.stateDim = data.actionDim = 1;
  std::vector<synil::DegradedPair> pairs;
  for (size_t i = 0; i < cases.size(); ++i) {
    data.episodes.push_back(window(cases[i].a, cases[i].b, "demo" + std::to_string(i)));
    pairs.push_back({i, cases[i].kind, window(cases[i].a2, cases[i].b2, "copy")});
  }
  const std::vector<Degradation> kinds{Degradation::kSlowSegment, Degradation::kActionNoise,
                                       Degradation::kCorrection};
  const std::vector<double> etas{0.0, 0.01, 0.05, 0.1, 0.2, 0.5, 1.0};
  std::vector<synil::SynergyParams> grid;
  for (double eta : etas) grid.push_back({4, 4, eta});
  const auto criteria = synil::evaluateCriterion(data, identityStats(1, 1), pairs, kinds, grid);
  ASSERT_EQ(criteria.size(), etas.size());
  for (size_t c = 0; c < etas.size(); ++c) {
    double wins = 0;
    for (const Case& k : cases) {
      const double o = closedFormScore(k.a, k.b, etas[c]), d = closedFormScore(k.a2, k.b2, etas[c]);
      wins += o > d ? 1.0 : o == d ? 0.5 : 0.0;
    }
    EXPECT_NEAR(criteria[c].auc, wins / 3.0, 1e-12) << "eta " << etas[c];
    EXPECT_EQ(criteria[c].pairs, 3);
  }
  EXPECT_DOUBLE_EQ(criteria[synil::bestCandidate(criteria)].params.eta, 0.2);
  EXPECT_DOUBLE_EQ(criteria[4].auc, 1.0);
}

TEST(SynergyTuning, NoMotionWindowsCountAsTheLowestScore) {
  // The demonstration has a coordinated window and a less coordinated one; its copy keeps the
  // first and stands still in the second. Were still windows skipped, the copy's mean would be
  // the coordinated window alone and beat the demonstration; with the guard it counts as the
  // run's lowest valid score (a third, isotropic episode), and the demonstration wins.
  synil::Dataset data;
  data.stateDim = data.actionDim = 1;
  auto join = [](const synil::Episode& x, const synil::Episode& y) {
    synil::Episode e = x;
    e.states.conservativeResize(8, 1);
    e.actions.conservativeResize(8, 1);
    e.states.bottomRows(4) = y.states;
    e.actions.bottomRows(4) = y.actions;
    return e;
  };
  data.episodes.push_back(join(window(1.0, 0.1, ""), window(1.0, 0.6, "")));
  data.episodes.push_back(window(1.0, 1.0, "isotropic"));
  synil::Episode still = window(0.0, 0.0, "");
  still.states.setConstant(0.5);
  const synil::Episode copy = join(window(1.0, 0.1, ""), still);
  const std::vector<Degradation> kinds{Degradation::kIdleBout};
  const auto criteria =
      synil::evaluateCriterion(data, identityStats(1, 1), {{0, Degradation::kIdleBout, copy}},
                               kinds, {{4, 4, 0.0}, {4, 4, 0.05}, {4, 4, 1.0}});
  for (const auto& c : criteria) {
    EXPECT_DOUBLE_EQ(c.auc, 1.0) << "eta " << c.params.eta;
    EXPECT_NEAR(c.invalidFraction, 0.0, 1e-15);  // the originals all move
  }
}

// A synthetic multi-operator set: smooth reaches through a 2-D latent, mixed into 6 dims, with
// operator-specific noise; labels set as a real dataset would carry them.
synil::Dataset syntheticDemos(uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  synil::Dataset data;
  data.stateDim = 4;
  data.actionDim = 2;
  Eigen::MatrixXd mix(6, 2);
  for (int i = 0; i < 12; ++i) mix(i % 6, i / 6) = normal(rng);
  for (int e = 0; e < 12; ++e) {
    const long steps = 120 + 10 * (e % 4);
    synil::Episode ep;
    ep.name = "demo_" + std::to_string(e);
    ep.states.resize(steps, 4);
    ep.actions.resize(steps, 2);
    ep.rewards.resize(steps);
    const double noise = 0.02 * (1 + e % 3);
    for (long t = 0; t < steps; ++t) {
      const double u = 3.0 * t / steps;
      const Eigen::Vector2d latent(std::sin(u + e), u * u);
      Eigen::VectorXd x = mix * latent;
      for (int j = 0; j < 6; ++j) x[j] += noise * normal(rng);
      ep.states.row(t) = x.head(4).transpose();
      ep.actions.row(t) = x.tail(2).transpose();
      ep.rewards[t] = 0.01 * t;
    }
    ep.info.tier = e % 3 == 0 ? "better" : e % 3 == 1 ? "okay" : "worse";
    ep.info.success = true;
    ep.info.operatorId = "op" + std::to_string(e % 6);
    data.episodes.push_back(ep);
  }
  return data;
}

TEST(SynergyTuning, NeverReadsRewardsSuccessTierOrOperator) {
  const synil::Dataset data = syntheticDemos(1);
  synil::Dataset scrambled = data;
  std::mt19937_64 rng(99);
  const char* tiers[] = {"better", "okay", "worse", ""};
  for (synil::Episode& e : scrambled.episodes) {
    for (long t = 0; t < e.rewards.size(); ++t) e.rewards[t] = static_cast<double>(rng() % 1000);
    e.info.success = rng() % 2;
    e.info.tier = tiers[rng() % 4];
    e.info.operatorId = "x" + std::to_string(rng() % 17);
    e.info.seed = static_cast<uint32_t>(rng());
  }
  const auto grid = synil::candidateGrid({10, 20, 40}, {0.0, 0.05, 0.2, 1.0});
  auto criteria = [&](const synil::Dataset& d) {
    const synil::NormalizationStats stats = synil::computeStats(d);
    const auto pairs = synil::degradeDataset(d, synil::allDegradations(), 3);
    return synil::evaluateCriterion(d, stats, pairs, synil::allDegradations(), grid);
  };
  const auto a = criteria(data), b = criteria(scrambled);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].auc, b[i].auc);
    EXPECT_EQ(a[i].aucByKind, b[i].aucByKind);
  }
  EXPECT_EQ(synil::bestCandidate(a), synil::bestCandidate(b));
  // And the criterion is not trivially flat: degradations are told apart.
  double lo = 1, hi = 0;
  for (const auto& c : a) lo = std::min(lo, c.auc), hi = std::max(hi, c.auc);
  EXPECT_GT(hi, lo);
  EXPECT_GT(hi, 0.5);
}

TEST(SynergyTuning, GridUsesHalfHorizonStrides) {
  const auto grid = synil::candidateGrid({10, 3, 2}, {0.0, 0.5});
  ASSERT_EQ(grid.size(), 6u);
  EXPECT_EQ(grid[0].stride, 5);
  EXPECT_EQ(grid[2].stride, 1);
  EXPECT_EQ(grid[4].stride, 1);
  EXPECT_DOUBLE_EQ(grid[5].eta, 0.5);
}

TEST(SynergyTuning, TooShortEpisodesGiveNoCriterion) {
  const synil::Dataset data = syntheticDemos(2);
  const synil::NormalizationStats stats = synil::computeStats(data);
  const auto pairs = synil::degradeDataset(data, {Degradation::kActionNoise}, 0);
  const auto criteria = synil::evaluateCriterion(data, stats, pairs, {Degradation::kActionNoise},
                                                 synil::candidateGrid({500}, {0.05}));
  EXPECT_TRUE(std::isnan(criteria[0].auc));
  EXPECT_THROW(synil::bestCandidate(criteria), std::exception);
}

TEST(SynergyTuning, OracleMatchesDirectScoringAndWindowSums) {
  const synil::Dataset data = syntheticDemos(4);
  const synil::NormalizationStats stats = synil::computeStats(data);
  const auto grid = synil::candidateGrid({10, 30}, {0.0, 0.3});
  const auto oracle = synil::evaluateOracle(data, stats, synil::cumulativeRewardSignal(data), grid);
  for (size_t c = 0; c < grid.size(); ++c) {
    // Independently: score each window with a scorer of this η, sum the rewards inside it.
    synil::SynergyScorer scorer(data.dims(), grid[c].horizon, grid[c].eta);
    std::vector<double> scores, sums, means, tiers;
    for (const synil::Episode& e : data.episodes) {
      synil::RowMatrix rows = synil::stateActionRows(e);
      stats.normalizeRows(rows);
      double total = 0;
      long n = 0;
      for (long start : synil::windowStarts(e.steps(), grid[c].horizon, grid[c].stride)) {
        const synil::WindowScore w = scorer.scoreWindow(rows.middleRows(start, grid[c].horizon));
        ASSERT_TRUE(w.valid);
        scores.push_back(w.score);
        sums.push_back(e.rewards.segment(start, grid[c].horizon).sum());
        total += w.score;
        ++n;
      }
      means.push_back(total / n);
      tiers.push_back(e.info.tier == "better" ? 2 : e.info.tier == "okay" ? 1 : 0);
    }
    EXPECT_EQ(oracle[c].windows, static_cast<long>(scores.size()));
    EXPECT_NEAR(oracle[c].spearman, synil::spearman(scores, sums), 1e-12);
    EXPECT_NEAR(oracle[c].pearson, synil::pearson(scores, sums), 1e-12);
    EXPECT_NEAR(oracle[c].tierSpearman, synil::spearman(means, tiers), 1e-12);
  }
  const size_t best = synil::oracleCandidate(oracle);
  for (const auto& o : oracle) EXPECT_LE(o.spearman, oracle[best].spearman);
}

}  // namespace
