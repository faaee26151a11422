// The SSRR reward model (docs/method.md §5): training lowers the example data's loss, recovers a
// known per-step reward from window sums, round-trips through its file exactly, refuses data of
// other dims; and the learning config loader.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <fstream>
#include <random>

#include "synil/core/errors.h"
#include "synil/data/dataset_io.h"
#include "synil/learning/learning_config.h"
#include "synil/learning/reward_model.h"
#include "synil/learning/ssrr_trainer.h"
#include "test_util.h"

namespace {

using synil::RowMatrix;

using synil_test::tempPath;

synil::RewardModel makeModel(const synil::NormalizationStats& stats, int hidden, uint64_t seed) {
  synil::RewardModelInfo info;
  info.training.hidden = hidden;
  info.seed = seed;
  return synil::RewardModel(stats, info);
}

// Episodes of uniform random (s, a), state dim 2, action dim 1.
synil::Dataset randomDataset(int episodes, long steps, int stateDim, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  synil::Dataset d;
  d.stateDim = stateDim;
  d.actionDim = 1;
  for (int i = 0; i < episodes; ++i) {
    synil::Episode e;
    e.name = "ep" + std::to_string(i);
    e.states = RowMatrix(steps, stateDim);
    e.actions = RowMatrix(steps, 1);
    for (long k = 0; k < e.states.size(); ++k) e.states.data()[k] = uniform(rng);
    for (long k = 0; k < e.actions.size(); ++k) e.actions.data()[k] = uniform(rng);
    d.episodes.push_back(e);
  }
  return d;
}

// The per-step reward the hand-made window targets are built from.
double knownReward(const synil::Episode& e, long t) {
  return 0.5 * e.states(t, 0) - 0.3 * e.actions(t, 0) + 0.4 * e.states(t, 1) * e.states(t, 1);
}

class RewardModelTest : public testing::Test {
 protected:
  void SetUp() override { torch::set_num_threads(1); }
};

TEST_F(RewardModelTest, SsrrLossGoesDownOnTheExampleDataset) {
  const std::string csv = tempPath("example.csv");
  const std::string command = std::string(SYNIL_PYTHON) + " " + SYNIL_SOURCE_DIR +
                              "/scripts/make_example_dataset.py --episodes 3 --output " + csv +
                              " > /dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const synil::Dataset data = synil::loadDataset(csv);
  const synil::NormalizationStats stats = synil::computeStats(data);
  const synil::SynergyParams params;  // H = S = 20, eta 0.05
  const synil::SsrrWindows windows = synil::synergyWindows(data, stats, params);
  ASSERT_GT(windows.windows.size(), 20u);
  EXPECT_GE(windows.invalid, 1);                // the example has an episode that never moves
  EXPECT_EQ(windows.shortEpisodes.size(), 1u);  // and one too short to score

  synil::RewardModel model = makeModel(stats, 64, 3);
  const double before = synil::ssrrLoss(model, data, windows.windows, params.horizon);
  synil::SsrrConfig config;
  config.hidden = 64;
  config.epochs = 60;
  config.lr = 1e-3;
  const synil::SsrrResult result =
      synil::trainSsrr(model, data, windows.windows, params.horizon, config, {3, false});
  const double after = synil::ssrrLoss(model, data, windows.windows, params.horizon);
  ASSERT_EQ(result.lossHistory.size(), 60u);
  // Standardised targets and a zero output layer: the first epoch starts at their variance,
  // about 1; 120 steps must take off at least half of it.
  EXPECT_NEAR(result.lossHistory.front(), 1.0, 0.1);
  EXPECT_LT(result.lossHistory.back(), 0.5 * result.lossHistory.front());
  EXPECT_LT(after, 0.1 * before) << "before " << before << " after " << after;
}

TEST_F(RewardModelTest, RecoversPerStepRewardsFromWindowSums) {
  constexpr int kHorizon = 5;
  // Stated tolerance: RMS error of the per-step reward below 10% of the reward's std.
  constexpr double kRelativeTolerance = 0.10;
  const synil::Dataset data = randomDataset(60, 40, 2, 11);
  std::vector<synil::SsrrWindow> windows;
  for (int i = 0; i < static_cast<int>(data.episodes.size()); ++i) {
    const synil::Episode& e = data.episodes[i];
    for (long start : synil::windowStarts(e.steps(), kHorizon, 1)) {
      double sum = 0.0;
      for (long t = start; t < start + kHorizon; ++t) sum += knownReward(e, t);
      windows.push_back({i, start, sum});
    }
  }
  const synil::NormalizationStats stats = synil::computeStats(data);
  synil::RewardModel model = makeModel(stats, 64, 5);
  synil::SsrrConfig config;
  config.hidden = 64;
  config.epochs = 40;
  config.lr = 1e-3;
  synil::trainSsrr(model, data, windows, kHorizon, config, {5, false});

  // Held-out episodes: the model must have learnt r(s, a), not the training windows.
  const synil::Dataset test = randomDataset(10, 40, 2, 99);
  double squaredError = 0.0, sum = 0.0, sumSquares = 0.0;
  long n = 0;
  for (const synil::Episode& e : test.episodes) {
    const Eigen::VectorXd predicted = model.predictEpisode(e);
    for (long t = 0; t < e.steps(); ++t, ++n) {
      const double truth = knownReward(e, t);
      squaredError += std::pow(predicted[t] - truth, 2);
      sum += truth;
      sumSquares += truth * truth;
    }
  }
  const double rms = std::sqrt(squaredError / n);
  const double stdTruth = std::sqrt(sumSquares / n - std::pow(sum / n, 2));
  EXPECT_LT(rms, kRelativeTolerance * stdTruth) << "rms " << rms << ", reward std " << stdTruth;
}

TEST_F(RewardModelTest, SaveLoadGivesIdenticalOutputsAndMetadata) {
  const synil::Dataset data = randomDataset(3, 30, 2, 1);
  synil::RewardModelInfo info;
  info.training.hidden = 32;
  info.training.epochs = 7;
  info.synergy = {12, 6, 0.07};
  info.seed = 42;
  info.trainedOn = "demo.csv";
  info.synergy.meanStd = synil::MeanStdReading::kPerStep;
  info.training.targetScaling = synil::SsrrConfig::TargetScaling::kNone;
  info.training.validationFraction = 0.2;
  info.training.patience = 9;
  info.outputScale = 0.25;
  info.outputOffset = -0.0125;
  info.fit.epochsRun = 31;
  info.fit.bestEpoch = 21;
  info.fit.steps = 1234;
  info.fit.stop = "plateau";
  info.training.testFraction = 0.15;
  info.fit.validationEpisodes = 2;
  info.fit.validation.windows = 17;
  info.fit.validation.r2 = 0.875;
  info.fit.validation.pearson = 0.9375;
  info.fit.testEpisodes = 3;
  info.fit.test.windows = 31;
  info.fit.test.r2 = 0.625;
  info.fit.train.windows = 100;
  info.fit.train.targetStd = 0.0123;
  synil::RewardModel model(synil::computeStats(data), info);
  const std::string path = tempPath("model.pt");
  model.save(path);
  const synil::RewardModel loaded = synil::RewardModel::load(path);
  for (const synil::Episode& e : data.episodes) {
    const Eigen::VectorXd a = model.predictEpisode(e), b = loaded.predictEpisode(e);
    ASSERT_EQ(a.size(), b.size());
    for (long t = 0; t < a.size(); ++t) EXPECT_EQ(a[t], b[t]);
  }
  EXPECT_EQ(loaded.stateDim(), 2);
  EXPECT_EQ(loaded.actionDim(), 1);
  EXPECT_EQ(loaded.info().synergy.horizon, 12);
  EXPECT_EQ(loaded.info().synergy.stride, 6);
  EXPECT_EQ(loaded.info().synergy.eta, 0.07);
  EXPECT_EQ(loaded.info().training.hidden, 32);
  EXPECT_EQ(loaded.info().training.epochs, 7);
  EXPECT_EQ(loaded.info().seed, 42u);
  EXPECT_EQ(loaded.info().trainedOn, "demo.csv");
  EXPECT_EQ(loaded.info().synergy.meanStd, synil::MeanStdReading::kPerStep);
  EXPECT_EQ(loaded.info().training.targetScaling, synil::SsrrConfig::TargetScaling::kNone);
  EXPECT_EQ(loaded.info().training.validationFraction, 0.2);
  EXPECT_EQ(loaded.info().training.patience, 9);
  EXPECT_EQ(loaded.info().outputScale, 0.25);
  EXPECT_EQ(loaded.info().outputOffset, -0.0125);
  const synil::SsrrFit& fit = loaded.info().fit;
  EXPECT_EQ(fit.epochsRun, 31);
  EXPECT_EQ(fit.bestEpoch, 21);
  EXPECT_EQ(fit.steps, 1234);
  EXPECT_EQ(fit.stop, "plateau");
  EXPECT_EQ(loaded.info().training.testFraction, 0.15);
  EXPECT_EQ(fit.validationEpisodes, 2);
  EXPECT_EQ(fit.validation.windows, 17);
  EXPECT_EQ(fit.validation.r2, 0.875);
  EXPECT_EQ(fit.validation.pearson, 0.9375);
  EXPECT_TRUE(std::isnan(fit.validation.spearman));  // unset: stored as null, read back as NaN
  EXPECT_EQ(fit.testEpisodes, 3);
  EXPECT_EQ(fit.test.windows, 31);
  EXPECT_EQ(fit.test.r2, 0.625);
  EXPECT_EQ(synil::reportedTestR2(fit), 0.625);
  EXPECT_EQ(fit.train.windows, 100);
  EXPECT_EQ(fit.train.targetStd, 0.0123);
  EXPECT_EQ(loaded.info().synilVersion, synil::synilVersionString());
  for (int d = 0; d < 3; ++d) {
    EXPECT_EQ(loaded.stats().mean[d], model.stats().mean[d]);
    EXPECT_EQ(loaded.stats().scale[d], model.stats().scale[d]);
    EXPECT_EQ(loaded.stats().names[d], model.stats().names[d]);
  }
  // One row versus a batch: float32 matmuls block differently, so equal to ~1e-7, not bit-equal.
  EXPECT_NEAR(model.predictOne(data.episodes[0].states.row(0).data(),
                               data.episodes[0].actions.row(0).data()),
              loaded.predictEpisode(data.episodes[0])[0], 1e-6);
}

TEST_F(RewardModelTest, MismatchedDimsFailClearly) {
  const synil::Dataset data = randomDataset(2, 10, 2, 1);
  const synil::RewardModel model = makeModel(synil::computeStats(data), 16, 0);
  const synil::Dataset other = randomDataset(2, 10, 3, 1);
  try {
    model.checkCompatible(other, "other.csv");
    FAIL() << "no error";
  } catch (const synil::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("other.csv has state dim 3"), std::string::npos) << what;
    EXPECT_NE(what.find("trained on state dim 2"), std::string::npos) << what;
  }
  EXPECT_THROW(model.predict(other.episodes[0].states, other.episodes[0].actions),
               synil::InputError);
  const std::string notAModel = tempPath("not_a_model.pt");
  std::ofstream(notAModel) << "hello";
  try {
    synil::RewardModel::load(notAModel);
    FAIL() << "no error";
  } catch (const synil::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(notAModel), std::string::npos) << e.what();
  }
}

TEST(LearningConfig, ShippedConfigsLoad) {
  for (const char* name : {"paper_robomimic", "d4rl_paper", "d4rl_quick", "quick"}) {
    const synil::LearningConfig c =
        synil::loadLearningConfig(std::string(SYNIL_SOURCE_DIR) + "/config/" + name + ".yaml");
    EXPECT_EQ(c.policy.batch, 256) << name;
    EXPECT_EQ(c.policy.beta, 3.0) << name;
    EXPECT_EQ(c.synergy.eta, 0.05) << name;
  }
  const auto d4rl =
      synil::loadLearningConfig(std::string(SYNIL_SOURCE_DIR) + "/config/d4rl_paper.yaml");
  EXPECT_EQ(d4rl.synergy.horizon, 200);
  EXPECT_EQ(d4rl.synergy.stride, 100);
  EXPECT_EQ(d4rl.reward.hidden, 512);
  EXPECT_EQ(d4rl.reward.weightDecay, 1e-2);
  EXPECT_EQ(d4rl.policy.steps, 1000000);
}

TEST(LearningConfig, BadValuesNameFileAndField) {
  const std::string source = std::string(SYNIL_SOURCE_DIR) + "/config/quick.yaml";
  std::ifstream in(source);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto expectError = [&](const std::string& from, const std::string& to,
                               const std::string& field) {
    std::string changed = text;
    const size_t at = changed.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    changed.replace(at, from.size(), to);
    const std::string path = tempPath("bad.yaml");
    std::ofstream(path) << changed;
    try {
      synil::loadLearningConfig(path);
      FAIL() << "no error for " << to;
    } catch (const synil::InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path), std::string::npos) << what;
      EXPECT_NE(what.find(field), std::string::npos) << what;
    }
  };
  expectError("lr: 1.0e-3", "lr: 0", "reward.lr");
  expectError("lr: 3.0e-4", "lr: -1", "policy.lr");
  expectError("epochs: 1000", "epochs: many", "reward.epochs");
  expectError("patience: 20", "patience: -1", "reward.patience");
  expectError("validation_fraction: 0.1", "validation_fraction: 0.7", "reward.validation_fraction");
  expectError("validation_fraction: 0.1", "validation_fraction: 0.1\n  test_fraction: -0.1",
              "reward.test_fraction");
  expectError("validation_fraction: 0.1", "validation_fraction: 0.5\n  test_fraction: 0.4",
              "reward.test_fraction");
  expectError("target_scaling: standardize", "target_scaling: minmax", "reward.target_scaling");
  expectError("  eta: 0.05\n", "  eta: 0.05\n  mean_std: per_column\n", "synergy.mean_std");
  expectError("gamma: 0.99", "gamma: 1.5", "policy.gamma");
  expectError("  horizon: 20\n", "", "synergy.horizon");
  EXPECT_THROW(synil::loadLearningConfig(tempPath("missing.yaml")), synil::InputError);
}

}  // namespace
