// The SSRR regression does its job (docs/method.md §5): on episodes whose per-step reward is a
// known function of (s, a), with window targets as small and as close together as synergy scores
// are (std ~0.01 around -0.1), the shipped quick profiles' budgets reproduce held-out targets;
// the target scaling is undone exactly; the early-stopping rule stops on a plateau and is
// reproducible; the hold-out split, the fit statistics and the per-step reading of sigma match
// hand computations.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "synil/core/normalizer.h"
#include "synil/core/synergy.h"
#include "synil/learning/learning_config.h"
#include "synil/learning/reward_model.h"
#include "synil/learning/ssrr_trainer.h"

namespace {

using synil::RowMatrix;

// Episodes with a style each (an offset of the states) and smooth AR(1) motion, so window sums
// differ between episodes and along them, as demonstrations do. State dim 3, action dim 2.
synil::Dataset smoothDataset(int episodes, long steps, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  synil::Dataset d;
  d.stateDim = 3;
  d.actionDim = 2;
  for (int i = 0; i < episodes; ++i) {
    synil::Episode e;
    e.name = "ep" + std::to_string(i);
    e.states = RowMatrix(steps, 3);
    e.actions = RowMatrix(steps, 2);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(5), style(5);
    for (int k = 0; k < 5; ++k) style[k] = 0.7 * normal(rng);
    for (long t = 0; t < steps; ++t) {
      for (int k = 0; k < 5; ++k) x[k] = 0.95 * x[k] + 0.3 * normal(rng);
      e.states.row(t) = (style.head(3) + x.head(3)).transpose();
      e.actions.row(t) = (style.tail(2) + x.tail(2)).transpose();
    }
    d.episodes.push_back(e);
  }
  return d;
}

// The known per-step reward, before the affine map that gives its window sums xi's scale.
double knownReward(const synil::Episode& e, long t) {
  return 0.5 * e.states(t, 0) - 0.3 * e.actions(t, 1) + 0.4 * std::tanh(e.states(t, 1)) +
         0.2 * e.states(t, 2) * e.actions(t, 0);
}

struct Targets {
  std::vector<synil::SsrrWindow> windows;
  double scale = 1.0, shift = 0.0;  // per-step reward = scale * knownReward + shift / H
};

// Windows of H steps (stride S) whose targets are the known reward's sums mapped onto mean -0.1
// and std 0.01 (an affine map of the per-step reward, so still exactly a window sum).
Targets synergyScaleTargets(const synil::Dataset& data, int horizon, int stride) {
  Targets t;
  std::vector<double> sums;
  for (int i = 0; i < static_cast<int>(data.episodes.size()); ++i) {
    const synil::Episode& e = data.episodes[i];
    for (long start : synil::windowStarts(e.steps(), horizon, stride)) {
      double sum = 0.0;
      for (long k = start; k < start + horizon; ++k) sum += knownReward(e, k);
      t.windows.push_back({i, start, sum});
      sums.push_back(sum);
    }
  }
  double mean = 0.0, sq = 0.0;
  for (double v : sums) mean += v;
  mean /= sums.size();
  for (double v : sums) sq += (v - mean) * (v - mean);
  t.scale = 0.01 / std::sqrt(sq / sums.size());
  t.shift = -0.1 - t.scale * mean;
  for (synil::SsrrWindow& w : t.windows) w.target = t.scale * w.target + t.shift;
  return t;
}

// Pearson in float64, two passes, written here so the check does not reuse the code it checks.
double referencePearson(const std::vector<double>& x, const std::vector<double>& y) {
  double mx = 0, my = 0;
  for (size_t i = 0; i < x.size(); ++i) mx += x[i], my += y[i];
  mx /= x.size();
  my /= y.size();
  double sxy = 0, sxx = 0, syy = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  return sxy / std::sqrt(sxx * syy);
}

synil::RewardModel makeModel(const synil::Dataset& data, const synil::SsrrConfig& config,
                             uint64_t seed) {
  synil::RewardModelInfo info;
  info.training = config;
  info.seed = seed;
  return synil::RewardModel(synil::computeStats(data), info);
}

// Window sums of `model` and the targets over the windows of the held-out episodes.
void heldOutSums(const synil::RewardModel& model, const synil::Dataset& data,
                 const std::vector<synil::SsrrWindow>& windows, int horizon,
                 const std::vector<bool>& heldOut, std::vector<double>& sums,
                 std::vector<double>& targets) {
  for (const synil::SsrrWindow& w : windows) {
    if (!heldOut[w.episode]) continue;
    const Eigen::VectorXd r = model.predictEpisode(data.episodes[w.episode]);
    sums.push_back(r.segment(w.start, horizon).sum());
    targets.push_back(w.target);
  }
}

class SsrrFitTest : public testing::Test {
 protected:
  void SetUp() override { torch::set_num_threads(1); }

  // The quick profile's reward section, as shipped.
  static synil::SsrrConfig shippedReward(const char* profile) {
    return synil::loadLearningConfig(std::string(SYNIL_SOURCE_DIR) + "/config/" + profile + ".yaml")
        .reward;
  }

  // Trains with `config` at (H, S) on synthetic episodes; checks held-out and unseen episodes.
  static void expectHeldOutFit(const synil::SsrrConfig& config, int horizon, int stride,
                               int episodes, long steps) {
    constexpr double kMinPearson = 0.95;
    constexpr uint64_t kSeed = 4;
    const synil::Dataset data = smoothDataset(episodes, steps, 21);
    const Targets targets = synergyScaleTargets(data, horizon, stride);
    synil::RewardModel model = makeModel(data, config, kSeed);
    const synil::SsrrResult result =
        synil::trainSsrr(model, data, targets.windows, horizon, config, {kSeed, false});

    // The trainer's own record and an independent float64 Pearson on the same held-out windows.
    const std::vector<bool> heldOut = synil::heldOutEpisodes(
        targets.windows, static_cast<int>(data.episodes.size()), config.validationFraction, kSeed);
    std::vector<double> sums, xi;
    heldOutSums(model, data, targets.windows, horizon, heldOut, sums, xi);
    ASSERT_GT(sums.size(), 5u);
    EXPECT_EQ(static_cast<long>(sums.size()), result.fit.validation.windows);
    EXPECT_GE(referencePearson(sums, xi), kMinPearson)
        << "epochs " << result.fit.epochsRun << " (" << result.fit.stop << ")";
    EXPECT_NEAR(result.fit.validation.pearson, referencePearson(sums, xi), 1e-9);
    EXPECT_LE(result.fit.epochsRun, config.epochs);

    // Episodes the model never saw, made the same way.
    const synil::Dataset unseen = smoothDataset(8, steps, 77);
    std::vector<double> unseenSums, unseenXi;
    for (int i = 0; i < static_cast<int>(unseen.episodes.size()); ++i) {
      const synil::Episode& e = unseen.episodes[i];
      const Eigen::VectorXd r = model.predictEpisode(e);
      for (long start : synil::windowStarts(e.steps(), horizon, stride)) {
        double sum = 0.0;
        for (long k = start; k < start + horizon; ++k) sum += knownReward(e, k);
        unseenXi.push_back(targets.scale * sum + targets.shift);
        unseenSums.push_back(r.segment(start, horizon).sum());
      }
    }
    EXPECT_GE(referencePearson(unseenSums, unseenXi), kMinPearson);
    // In xi's own units: the sums sit where the targets do, not tens away.
    double mean = 0.0;
    for (double v : unseenSums) mean += v;
    EXPECT_NEAR(mean / unseenSums.size(), -0.1, 0.01);
  }
};

TEST_F(SsrrFitTest, D4rlQuickBudgetReproducesHeldOutTargetsAtH200) {
  expectHeldOutFit(shippedReward("d4rl_quick"), 200, 100, 40, 600);
}

TEST_F(SsrrFitTest, ArmQuickBudgetReproducesHeldOutTargetsAtH20) {
  expectHeldOutFit(shippedReward("quick"), 20, 20, 40, 200);
}

TEST_F(SsrrFitTest, TargetScalingIsUndoneExactly) {
  // Training on xi and on a * xi + b conditions both to the same targets, so the second model's
  // reward must be a * r + b / H of the first's, and its window sums a * sum + b.
  constexpr int kHorizon = 20;
  constexpr double kA = 1000.0, kB = 5.0;
  const synil::Dataset data = smoothDataset(12, 100, 3);
  const Targets targets = synergyScaleTargets(data, kHorizon, kHorizon);
  std::vector<synil::SsrrWindow> mapped = targets.windows;
  for (synil::SsrrWindow& w : mapped) w.target = kA * w.target + kB;
  synil::SsrrConfig config;
  config.hidden = 32;
  config.epochs = 15;
  synil::RewardModel first = makeModel(data, config, 8), second = makeModel(data, config, 8);
  synil::trainSsrr(first, data, targets.windows, kHorizon, config, {8, false});
  synil::trainSsrr(second, data, mapped, kHorizon, config, {8, false});
  EXPECT_NEAR(second.info().outputScale, kA * first.info().outputScale,
              1e-9 * second.info().outputScale);
  EXPECT_NEAR(second.info().outputOffset, kA * first.info().outputOffset + kB / kHorizon, 1e-9);
  double worst = 0.0;
  for (const synil::Episode& e : data.episodes) {
    const Eigen::VectorXd r1 = first.predictEpisode(e), r2 = second.predictEpisode(e);
    for (long t = 0; t < e.steps(); ++t)
      worst = std::max(worst, std::abs(r2[t] - (kA * r1[t] + kB / kHorizon)));
  }
  // The per-step reward's spread is ~kA * 0.01 / H = 0.5; float32 rounding of the identical
  // conditioned targets may differ in the last bit, nothing more.
  EXPECT_LT(worst, 1e-4) << "largest per-step difference";
  // Untrained, the standardised model's window sums are the training targets' mean exactly.
  synil::RewardModel fresh = makeModel(data, config, 8);
  synil::SsrrConfig none = config;
  none.epochs = 1;
  none.lr = 1e-12;  // one step that cannot move the weights measurably
  const synil::SsrrResult once =
      synil::trainSsrr(fresh, data, targets.windows, kHorizon, none, {8, false});
  const std::vector<double> sums = synil::windowSums(fresh, data, targets.windows, kHorizon);
  EXPECT_NEAR(sums.front(), once.fit.train.targetMean, 1e-9);
  EXPECT_NEAR(sums.back(), once.fit.train.targetMean, 1e-9);
}

TEST_F(SsrrFitTest, TargetScalingNoneRegressesXiAsItIs) {
  constexpr int kHorizon = 10;
  const synil::Dataset data = smoothDataset(6, 60, 5);
  const Targets targets = synergyScaleTargets(data, kHorizon, kHorizon);
  synil::SsrrConfig config;
  config.hidden = 16;
  config.epochs = 3;
  config.targetScaling = synil::SsrrConfig::TargetScaling::kNone;
  synil::RewardModel model = makeModel(data, config, 1);
  synil::trainSsrr(model, data, targets.windows, kHorizon, config, {1, false});
  EXPECT_EQ(model.info().outputScale, 1.0);
  EXPECT_EQ(model.info().outputOffset, 0.0);
}

TEST(EarlyStopping, StopsAfterPatienceEpochsWithoutARelativeImprovement) {
  synil::EarlyStopping rule(3);
  // 0.4 -> 0.4 is no improvement; 0.3999 is 2.5e-4 below 0.4, less than 1e-3 of it.
  const double losses[] = {1.0, 0.5, 0.4, 0.4, 0.3999, 0.41};
  const bool best[] = {true, true, true, false, false, false};
  for (int i = 0; i < 6; ++i) {
    EXPECT_FALSE(rule.shouldStop()) << "before epoch " << i + 1;
    EXPECT_EQ(rule.record(losses[i]), best[i]) << "epoch " << i + 1;
  }
  EXPECT_TRUE(rule.shouldStop());
  EXPECT_EQ(rule.bestEpoch(), 3);
  EXPECT_EQ(rule.bestLoss(), 0.4);
  synil::EarlyStopping never(0);
  for (int i = 0; i < 50; ++i) never.record(1.0);
  EXPECT_FALSE(never.shouldStop());
}

TEST_F(SsrrFitTest, StopsOnAPlateauAndIsReproducibleFromTheSeed) {
  // Targets of pure noise: nothing to learn for the held-out episodes, so their loss stops
  // improving long before the cap.
  constexpr int kHorizon = 10, kCap = 400;
  const synil::Dataset data = smoothDataset(20, 60, 9);
  std::mt19937_64 rng(13);
  std::normal_distribution<double> noise(-0.1, 0.01);
  std::vector<synil::SsrrWindow> windows;
  for (int i = 0; i < 20; ++i)
    for (long start : synil::windowStarts(60, kHorizon, kHorizon))
      windows.push_back({i, start, noise(rng)});
  synil::SsrrConfig config;
  config.hidden = 32;
  config.epochs = kCap;
  config.patience = 5;
  config.validationFraction = 0.2;
  const auto train = [&](uint64_t seed, synil::RewardModel& model) {
    return synil::trainSsrr(model, data, windows, kHorizon, config, {seed, false});
  };
  synil::RewardModel a = makeModel(data, config, 2), b = makeModel(data, config, 2);
  const synil::SsrrResult ra = train(2, a), rb = train(2, b);
  EXPECT_EQ(ra.fit.stop, "plateau") << ra.fit.epochsRun << " epochs";
  EXPECT_GT(ra.fit.epochsRun, config.patience);
  EXPECT_LT(ra.fit.epochsRun, kCap);
  EXPECT_EQ(ra.fit.epochsRun, ra.fit.bestEpoch + config.patience);
  EXPECT_EQ(static_cast<int>(ra.heldOutLossHistory.size()), ra.fit.epochsRun);
  // The kept weights are the best epoch's: its held-out loss is the lowest recorded.
  for (double loss : ra.heldOutLossHistory)
    EXPECT_GE(loss, ra.heldOutLossHistory[ra.fit.bestEpoch - 1] * (1 - 1e-3));
  EXPECT_EQ(ra.fit.epochsRun, rb.fit.epochsRun);
  EXPECT_EQ(ra.fit.steps, rb.fit.steps);
  const Eigen::VectorXd pa = a.predictEpisode(data.episodes[0]),
                        pb = b.predictEpisode(data.episodes[0]);
  for (long t = 0; t < pa.size(); ++t) ASSERT_EQ(pa[t], pb[t]) << "step " << t;
}

TEST(HeldOutEpisodes, ASeededShareOfTheEpisodesWithWindows) {
  std::vector<synil::SsrrWindow> windows;
  for (int e = 0; e < 30; ++e)
    if (e != 7) windows.push_back({e, 0, 0.0});  // episode 7 has no window
  const std::vector<bool> a = synil::heldOutEpisodes(windows, 30, 0.1, 1),
                          again = synil::heldOutEpisodes(windows, 30, 0.1, 1),
                          other = synil::heldOutEpisodes(windows, 30, 0.1, 2);
  int count = 0;
  for (bool h : a) count += h;
  EXPECT_EQ(count, 3);  // round(0.1 x 29)
  EXPECT_FALSE(a[7]);
  EXPECT_EQ(a, again);
  EXPECT_NE(a, other);
  const std::vector<bool> one = synil::heldOutEpisodes({{0, 0, 0.0}}, 1, 0.5, 1);
  EXPECT_FALSE(one[0]);  // a single episode is never held out
  const std::vector<bool> tiny =
      synil::heldOutEpisodes({{0, 0, 0.0}, {1, 0, 0.0}, {2, 0, 0.0}}, 3, 0.01, 1);
  EXPECT_EQ(tiny[0] + tiny[1] + tiny[2], 1);  // at least one when a fraction is asked for
  const std::vector<bool> zero = synil::heldOutEpisodes(windows, 30, 0.0, 1);
  for (bool h : zero) EXPECT_FALSE(h);
}

TEST(SplitEpisodes, ThreeDisjointSeededSplitsAndTheValidationOneUnmoved) {
  std::vector<synil::SsrrWindow> windows;
  for (int e = 0; e < 40; ++e)
    if (e != 7) windows.push_back({e, 0, 0.0});  // episode 7 has no window
  const synil::EpisodeSplit a = synil::splitEpisodes(windows, 40, 0.1, 0.2, 1),
                            again = synil::splitEpisodes(windows, 40, 0.1, 0.2, 1),
                            other = synil::splitEpisodes(windows, 40, 0.1, 0.2, 2);
  EXPECT_EQ(a.validation, synil::heldOutEpisodes(windows, 40, 0.1, 1))
      << "adding a test split must not move the validation split";
  int validation = 0, test = 0;
  for (int e = 0; e < 40; ++e) {
    EXPECT_FALSE(a.validation[e] && a.test[e]) << "episode " << e << " in two splits";
    validation += a.validation[e];
    test += a.test[e];
  }
  EXPECT_EQ(validation, 4);  // round(0.1 x 39)
  EXPECT_EQ(test, 8);        // round(0.2 x 39), of the 35 left
  EXPECT_FALSE(a.test[7]);
  EXPECT_EQ(a.test, again.test);
  EXPECT_NE(a.test, other.test);
  for (bool t : synil::splitEpisodes(windows, 40, 0.1, 0.0, 1).test) EXPECT_FALSE(t);
  // Two episodes with windows, one validation: the last one trains, no test episode.
  const synil::EpisodeSplit two = synil::splitEpisodes({{0, 0, 0.0}, {1, 0, 0.0}}, 2, 0.5, 0.5, 1);
  EXPECT_EQ(two.validation[0] + two.validation[1], 1);
  EXPECT_EQ(two.test[0] + two.test[1], 0);
}

// The test split is seen by neither the gradient nor early stopping: its fit is the model's
// window sums on exactly those episodes, recomputed here, and the validation split is the one
// it would be without a test split.
TEST(SplitEpisodes, TrainerReportsTheTestFitOnTheTestEpisodesOnly) {
  const synil::Dataset data = smoothDataset(30, 60, 5);
  const Targets targets = synergyScaleTargets(data, 10, 5);
  synil::SsrrConfig config;
  config.hidden = 16;
  config.epochs = 30;
  config.validationFraction = 0.1;
  config.testFraction = 0.2;
  config.patience = 5;
  synil::RewardModel model = makeModel(data, config, 3);
  const synil::SsrrResult result =
      synil::trainSsrr(model, data, targets.windows, 10, config, {3, false});
  const synil::EpisodeSplit split =
      synil::splitEpisodes(targets.windows, static_cast<int>(data.episodes.size()), 0.1, 0.2, 3);
  std::vector<double> sums, xi;
  heldOutSums(model, data, targets.windows, 10, split.test, sums, xi);
  ASSERT_GT(sums.size(), 0u);
  EXPECT_EQ(result.fit.test.windows, static_cast<long>(sums.size()));
  EXPECT_EQ(result.fit.testEpisodes, 6);  // round(0.2 x 30)
  EXPECT_EQ(result.fit.validationEpisodes, 3);
  double mean = 0.0, sse = 0.0, sst = 0.0;
  for (double v : xi) mean += v / xi.size();
  for (size_t i = 0; i < xi.size(); ++i) {
    sse += (xi[i] - sums[i]) * (xi[i] - sums[i]);
    sst += (xi[i] - mean) * (xi[i] - mean);
  }
  EXPECT_NEAR(result.fit.test.r2, 1.0 - sse / sst, 1e-9);
  EXPECT_NEAR(result.fit.test.pearson, referencePearson(sums, xi), 1e-9);
  EXPECT_EQ(result.fit.train.windows + result.fit.validation.windows + result.fit.test.windows,
            static_cast<long>(targets.windows.size()));
  // Below kMinTestWindows windows the test R² is not reported as a number.
  synil::SsrrFit few = result.fit;
  few.test.windows = synil::kMinTestWindows - 1;
  EXPECT_TRUE(std::isnan(synil::reportedTestR2(few)));
  few.test.windows = synil::kMinTestWindows;
  EXPECT_EQ(synil::reportedTestR2(few), few.test.r2);
}

TEST(WindowFitStats, MatchesAHandComputation) {
  // x = [1, 2, 3], y = [1, 2, 4]: sxy = 3, sxx = 2, syy = 42/9; SSE = 1, SST = 42/9.
  const synil::SsrrFitStats f = synil::windowFitStats({1, 2, 3}, {1, 2, 4});
  EXPECT_EQ(f.windows, 3);
  EXPECT_NEAR(f.pearson, 3.0 / std::sqrt(2.0 * 42.0 / 9.0), 1e-12);
  EXPECT_NEAR(f.spearman, 1.0, 1e-12);
  EXPECT_NEAR(f.r2, 1.0 - 9.0 / 42.0, 1e-12);
  EXPECT_NEAR(f.targetMean, 7.0 / 3.0, 1e-12);
  EXPECT_NEAR(f.targetStd, std::sqrt(42.0 / 27.0), 1e-12);
  EXPECT_NEAR(f.predictedMean, 2.0, 1e-12);
  EXPECT_NEAR(f.predictedStd, std::sqrt(2.0 / 3.0), 1e-12);
  // A constant prediction explains nothing: R² = 1 - SSE / SST < 0 when it is off the mean.
  EXPECT_NEAR(synil::windowFitStats({0, 0, 0}, {1, 2, 4}).r2, 1.0 - (1 + 4 + 16) / (42.0 / 9.0),
              1e-12);
  EXPECT_TRUE(std::isnan(synil::windowFitStats({1, 2}, {3, 3}).r2));  // no spread in xi
  EXPECT_EQ(synil::windowFitStats({}, {}).windows, 0);
}

TEST(MeanStdPerStep, MatchesAHandComputationAndEntersTheTargets) {
  RowMatrix w(3, 2);
  w << 1, 3, 0, 0, 2, 4;  // row stds across the variables: 1, 0, 1
  EXPECT_NEAR(synil::meanStdPerStep(w), 2.0 / 3.0, 1e-15);
  synil::SynergyScorer scorer(2, 3, 0.05);
  const synil::WindowScoreParts parts = synil::scoreParts(scorer, w);
  ASSERT_TRUE(parts.valid);
  // Per variable: std of [1, 0, 2] and of [3, 0, 4] over the 3 steps.
  const double perVariable = 0.5 * (std::sqrt(2.0 / 3.0) + std::sqrt(26.0 / 9.0));
  EXPECT_NEAR(parts.lnMeanStd, std::log(perVariable), 1e-12);
  EXPECT_NEAR(parts.lnMeanStdPerStep, std::log(2.0 / 3.0), 1e-12);
  EXPECT_NEAR(parts.xiPerStep - parts.xi, 0.05 * (std::log(2.0 / 3.0) - std::log(perVariable)),
              1e-12);

  // synergyWindows with the per-step reading: xi = ln zeta + eta ln sigma_step, window by window.
  const synil::Dataset data = smoothDataset(2, 40, 1);
  const synil::NormalizationStats stats = synil::computeStats(data);
  synil::SynergyParams params{10, 10, 0.05};
  const synil::SsrrWindows perVariable10 = synil::synergyWindows(data, stats, params);
  params.meanStd = synil::MeanStdReading::kPerStep;
  const synil::SsrrWindows perStep10 = synil::synergyWindows(data, stats, params);
  ASSERT_EQ(perVariable10.windows.size(), perStep10.windows.size());
  synil::SynergyScorer scorer10(data.dims(), 10, 0.05);
  for (size_t i = 0; i < perStep10.windows.size(); ++i) {
    const synil::SsrrWindow& win = perStep10.windows[i];
    RowMatrix rows = synil::stateActionRows(data.episodes[win.episode]);
    stats.normalizeRows(rows);
    const synil::WindowScoreParts p = synil::scoreParts(scorer10, rows.middleRows(win.start, 10));
    EXPECT_NEAR(win.target, p.xiPerStep, 1e-12);
    EXPECT_NEAR(perVariable10.windows[i].target, p.xi, 1e-12);
  }
}

}  // namespace
