// The policy's state input (docs/method.md §6): standardised with std + epsilon (CORL) or raw
// (policy.input_normalization: none, robomimic). Scales and actions against hand-computed values,
// the mode's round trip through the policy file and the profile, training that with raw inputs
// cannot depend on the statistics, and refused older policy formats.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <random>

#include "synil/core/errors.h"
#include "synil/learning/iql.h"
#include "synil/learning/learning_config.h"
#include "test_util.h"

namespace synil {
namespace {

using synil_test::TempDir;

Eigen::VectorXd vec(std::initializer_list<double> values) {
  Eigen::VectorXd v(values.size());
  int i = 0;
  for (double x : values) v[i++] = x;
  return v;
}

// A one-layer identity actor: act() returns tanh of its prepared input itself.
Policy identityPolicy(const NormalizationStats& stats,
                      InputNormalization mode = InputNormalization::kStandardize) {
  PolicyInfo info;
  info.stateDim = stats.stateDim;
  info.actionDim = stats.stateDim;
  info.algo = "bc";
  info.config.inputNormalization = mode;
  ActorWeights actor;
  actor.weights.push_back(FloatMatrix::Identity(stats.stateDim, stats.stateDim));
  actor.biases.push_back(FloatVector::Zero(stats.stateDim));
  actor.logStd = FloatVector::Zero(stats.stateDim);
  return Policy(stats, info, actor);
}

// States: nearly constant, ordinary, constant.
NormalizationStats threeDimStats() {
  NormalizationStats stats;
  stats.stateDim = stats.actionDim = 3;
  stats.count = 10;
  stats.mean = vec({1.0, -2.0, 0.5, 0.0, 0.0, 0.0});
  stats.std = vec({0.002, 4.0, 0.0, 1.0, 1.0, 1.0});
  stats.scale = vec({0.002, 4.0, 1.0, 1.0, 1.0, 1.0});
  stats.names = {"s_0", "s_1", "s_2", "a_0", "a_1", "a_2"};
  return stats;
}

TEST(InputNormalization, StandardisingAddsTheEpsilonToTheStd) {
  const NormalizationStats stats = threeDimStats();
  // By hand: scales 0.002 + 0.001, 4.001 and 1 (a constant dimension is only centred).
  const Eigen::VectorXd scale = policyInputScale(stats);
  EXPECT_DOUBLE_EQ(scale[0], 0.003);
  EXPECT_DOUBLE_EQ(scale[1], 4.001);
  EXPECT_DOUBLE_EQ(scale[2], 1.0);
  Policy policy = identityPolicy(stats);
  const double obs[3] = {1.0 + 0.003, -2.0 - 4.001 * 0.5, 0.5 + 0.25};
  double action[3];
  policy.act(obs, action);
  EXPECT_NEAR(action[0], std::tanh(1.0), 1e-5);  // without the epsilon: tanh(1.5)
  EXPECT_NEAR(action[1], std::tanh(-0.5), 1e-5);
  EXPECT_NEAR(action[2], std::tanh(0.25), 1e-5);
}

TEST(InputNormalization, RawModeFeedsTheObservationUnchanged) {
  const NormalizationStats stats = threeDimStats();
  const Eigen::VectorXd scale = policyInputScale(stats, InputNormalization::kNone);
  const Eigen::VectorXd mean = policyInputMean(stats, InputNormalization::kNone);
  for (int d = 0; d < 3; ++d) {
    EXPECT_EQ(scale[d], 1.0);
    EXPECT_EQ(mean[d], 0.0);
  }
  // A drift of the nearly constant dimension by 0.1: standardised it is 33 "sigma", raw 0.1.
  const double obs[3] = {1.1, -2.0, 0.5};
  double raw[3], standardised[3];
  identityPolicy(stats, InputNormalization::kNone).act(obs, raw);
  identityPolicy(stats).act(obs, standardised);
  EXPECT_NEAR(raw[0], std::tanh(1.1), 1e-6);
  EXPECT_NEAR(raw[1], std::tanh(-2.0), 1e-6);
  EXPECT_NEAR(raw[2], std::tanh(0.5), 1e-6);
  EXPECT_NEAR(standardised[0], std::tanh(0.1 / 0.003), 1e-6);
}

TEST(InputNormalization, ModeSurvivesThePolicyFile) {
  TempDir dir;
  const NormalizationStats stats = threeDimStats();
  for (InputNormalization mode : {InputNormalization::kNone, InputNormalization::kStandardize}) {
    Policy policy = identityPolicy(stats, mode);
    policy.save(dir.file("p.pt"));
    Policy loaded = Policy::load(dir.file("p.pt"));
    EXPECT_EQ(loaded.info().config.inputNormalization, mode);
    const double obs[3] = {1.02, 3.0, -0.4};
    double a[3], b[3];
    policy.act(obs, a);
    loaded.act(obs, b);
    for (int d = 0; d < 3; ++d) EXPECT_EQ(a[d], b[d]) << inputNormalizationName(mode) << " " << d;
  }
}

TEST(InputNormalization, ProfileFieldIsOptionalWithTheStandardiseDefault) {
  TempDir dir;
  const std::string quick = std::string(SYNIL_SOURCE_DIR) + "/config/quick.yaml";
  // The arm-task profile trains on raw observations, as robomimic.
  EXPECT_EQ(loadLearningConfig(quick).policy.inputNormalization, InputNormalization::kNone);
  const synil_test::ProfileWithLine profile(dir, quick, "  input_normalization: none");
  EXPECT_EQ(loadLearningConfig(profile.with("")).policy.inputNormalization,
            InputNormalization::kStandardize);
  EXPECT_EQ(loadLearningConfig(profile.with("  input_normalization: standardize"))
                .policy.inputNormalization,
            InputNormalization::kStandardize);
  const std::string error = synil_test::inputErrorOf(
      [&] { loadLearningConfig(profile.with("  input_normalization: minmax")); });
  EXPECT_NE(error.find("'policy.input_normalization': 'minmax' is not standardize or none"),
            std::string::npos)
      << error;
}

// A small BC problem: action = 0.3 s_0 - 0.2 s_1 with s_1 nearly constant.
Dataset linearDataset() {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Dataset d;
  d.stateDim = 2;
  d.actionDim = 1;
  for (int i = 0; i < 40; ++i) {
    Episode e;
    e.name = "ep" + std::to_string(i);
    e.states.resize(5, 2);
    e.actions.resize(5, 1);
    for (int t = 0; t < 5; ++t) {
      e.states(t, 0) = uniform(rng);
      e.states(t, 1) = 0.5 + 0.001 * uniform(rng);
      e.actions(t, 0) = 0.3 * e.states(t, 0) - 0.2 * e.states(t, 1);
    }
    e.info.success = true;
    d.episodes.push_back(e);
  }
  return d;
}

// With raw inputs the learner never looks at the statistics' mean and std, so training with
// different statistics gives the same policy bit for bit; standardised inputs do depend on them.
TEST(InputNormalization, RawInputTrainingDoesNotDependOnTheStatistics) {
  torch::set_num_threads(1);
  const Dataset d = linearDataset();
  const Transitions t =
      buildTransitions(d, episodeRewards(d, RewardSource{RewardKind::kNone, ""}, "test"));
  const NormalizationStats stats = computeStats(d);
  NormalizationStats shifted = stats;
  shifted.mean.head(2) += vec({3.0, -1.0});
  shifted.std.head(2) *= 7.0;
  shifted.scale.head(2) *= 7.0;
  PolicyInfo info;
  info.stateDim = 2;
  info.actionDim = 1;
  info.algo = "bc";
  info.rewardSource = "none";
  IqlConfig config;
  config.steps = 40;
  config.batch = 32;
  config.hidden = 16;
  config.evalEvery = 0;
  config.checkpointEvery = 0;
  const auto trained = [&](const NormalizationStats& s, InputNormalization mode) {
    IqlConfig c = config;
    c.inputNormalization = mode;
    IqlLearner learner(t, s, c, info, 7);
    learner.train({false, "", nullptr});
    return learner.policy();
  };
  RowMatrix obs(9, 2);
  for (int i = 0; i < 9; ++i) obs.row(i) << -1.0 + 0.25 * i, 0.5;
  const RowMatrix rawA = trained(stats, InputNormalization::kNone).actBatch(obs);
  const RowMatrix rawB = trained(shifted, InputNormalization::kNone).actBatch(obs);
  const RowMatrix stdA = trained(stats, InputNormalization::kStandardize).actBatch(obs);
  const RowMatrix stdB = trained(shifted, InputNormalization::kStandardize).actBatch(obs);
  for (int i = 0; i < 9; ++i) EXPECT_EQ(rawA(i, 0), rawB(i, 0)) << i;
  EXPECT_GT((stdA - stdB).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_EQ(trained(stats, InputNormalization::kNone).info().config.inputNormalization,
            InputNormalization::kNone);
}

// Older files are refused with the format named: format 1 divided by the raw std, format 2 did
// not record the input normalisation (a raw-input policy would be standardised).
TEST(InputNormalization, OlderPolicyFormatsAreRefused) {
  TempDir dir;
  NormalizationStats stats;
  stats.stateDim = stats.actionDim = 1;
  stats.count = 1;
  stats.mean = vec({0.0, 0.0});
  stats.std = stats.scale = vec({1.0, 1.0});
  stats.names = {"s_0", "a_0"};
  identityPolicy(stats).save(dir.file("new.pt"));
  EXPECT_NO_THROW(Policy::load(dir.file("new.pt")));
  for (const std::string oldFormat : {"1", "2", "3"}) {
    torch::serialize::InputArchive in;
    in.load_from(dir.file("new.pt"));
    torch::serialize::OutputArchive out;
    for (const std::string& key : in.keys()) {
      c10::IValue value;
      ASSERT_TRUE(in.try_read(key, value)) << key;
      if (key == "meta") {
        std::string meta = value.toStringRef();
        const size_t at = meta.find("format: 4");
        ASSERT_NE(at, std::string::npos) << meta;
        meta.replace(at, 9, "format: " + oldFormat);
        value = c10::IValue(meta);
      }
      if (value.isTensor())
        out.write(key, value.toTensor());
      else
        out.write(key, value);
    }
    out.save_to(dir.file("old.pt"));
    try {
      Policy::load(dir.file("old.pt"));
      FAIL() << "a format-" << oldFormat << " policy loaded";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("format " + oldFormat), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace synil
