// Reward scale and what IQL's weights do with it (docs/reward_scale.md): normalisation factors
// and AWR weight diagnostics against hand-computed values, the toy MDP where a negative per-step
// reward prefers the short path (terminal at success) or the early fall (terminal at failure),
// and the dropped timeout transition (the policy's input normalisation: test_input_normalization).
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include "synil/core/errors.h"
#include "synil/core/normalizer.h"
#include "synil/learning/awr_diagnostics.h"
#include "synil/learning/iql.h"
#include "synil/learning/learning_config.h"
#include "synil/learning/reward_model.h"
#include "synil/learning/reward_normalization.h"
#include "synil/learning/transitions.h"
#include "test_util.h"

namespace synil {
namespace {

namespace fs = std::filesystem;

using synil_test::TempDir;

Eigen::VectorXd vec(std::initializer_list<double> values) {
  Eigen::VectorXd v(values.size());
  int i = 0;
  for (double x : values) v[i++] = x;
  return v;
}

TEST(RewardNormalization, ReturnRangeFactorByHand) {
  // Returns 6, -1 and 0.5: range 7, factor 1000 / 7.
  std::vector<Eigen::VectorXd> r{vec({1, 2, 3}), vec({-1, 0}), vec({0.5})};
  const RewardScaling s = computeRewardScaling(RewardNormalization::kReturnRange, r);
  EXPECT_FALSE(s.degenerate);
  EXPECT_DOUBLE_EQ(s.offset, 0.0);
  EXPECT_NEAR(s.scale, 1000.0 / 7.0, 1e-12);
  applyRewardScaling(s, r);
  EXPECT_NEAR(r[0][2], 3000.0 / 7.0, 1e-9);
  EXPECT_NEAR(r[1][0], -1000.0 / 7.0, 1e-9);
  EXPECT_NEAR(r[0].sum() - r[1].sum(), 1000.0, 1e-9);  // the returns now span 1000
}

TEST(RewardNormalization, StandardizeByHand) {
  // Steps 1..5: mean 3, population variance (4 + 1 + 0 + 1 + 4) / 5 = 2.
  std::vector<Eigen::VectorXd> r{vec({1, 2}), vec({3, 4, 5})};
  const RewardScaling s = computeRewardScaling(RewardNormalization::kStandardize, r);
  EXPECT_FALSE(s.degenerate);
  EXPECT_NEAR(s.offset, 3.0, 1e-12);
  EXPECT_NEAR(s.scale, 1.0 / std::sqrt(2.0), 1e-12);
  applyRewardScaling(s, r);
  EXPECT_NEAR(r[0][0], -2.0 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(r[1][2], 2.0 / std::sqrt(2.0), 1e-12);
}

TEST(RewardNormalization, NoneAndDegenerateCasesLeaveTheScale) {
  std::vector<Eigen::VectorXd> r{vec({-0.25, 4})};
  const RewardScaling none = computeRewardScaling(RewardNormalization::kNone, r);
  EXPECT_EQ(none.scale, 1.0);
  EXPECT_EQ(none.offset, 0.0);
  applyRewardScaling(none, r);
  EXPECT_EQ(r[0][0], -0.25);

  // Sparse reward with every demo a success: all returns 1, the range is 0.
  const std::vector<Eigen::VectorXd> sparse{vec({0, 0, 1}), vec({0, 1})};
  const RewardScaling range = computeRewardScaling(RewardNormalization::kReturnRange, sparse);
  EXPECT_TRUE(range.degenerate);
  EXPECT_EQ(range.scale, 1.0);
  // The same rewards still have a per-step spread: mean 2/5, variance 2/5 - 4/25 = 6/25.
  const RewardScaling standard = computeRewardScaling(RewardNormalization::kStandardize, sparse);
  EXPECT_FALSE(standard.degenerate);
  EXPECT_NEAR(standard.offset, 0.4, 1e-12);
  EXPECT_NEAR(standard.scale, 1.0 / std::sqrt(6.0 / 25.0), 1e-12);
  // A constant reward has no std: only centred.
  const RewardScaling constant =
      computeRewardScaling(RewardNormalization::kStandardize, {vec({-2, -2, -2})});
  EXPECT_TRUE(constant.degenerate);
  EXPECT_EQ(constant.scale, 1.0);
  EXPECT_EQ(constant.offset, -2.0);
}

TEST(RewardNormalization, NamesParseAndBadNamesAreNamed) {
  for (RewardNormalization m : {RewardNormalization::kNone, RewardNormalization::kReturnRange,
                                RewardNormalization::kStandardize})
    EXPECT_EQ(parseRewardNormalization(rewardNormalizationName(m), "x"), m);
  try {
    parseRewardNormalization("zscore", "--reward-normalization");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--reward-normalization: 'zscore'"), std::string::npos);
  }
}

TEST(RewardNormalization, ProfileFieldIsOptionalWithTheReturnRangeDefault) {
  TempDir dir;
  const std::string quick = std::string(SYNIL_SOURCE_DIR) + "/config/quick.yaml";
  EXPECT_EQ(loadLearningConfig(quick).policy.rewardNormalization,
            RewardNormalization::kReturnRange);
  const synil_test::ProfileWithLine profile(dir, quick, "  reward_normalization: return_range");
  EXPECT_EQ(loadLearningConfig(profile.with("")).policy.rewardNormalization,
            RewardNormalization::kReturnRange);
  EXPECT_EQ(loadLearningConfig(profile.with("  reward_normalization: standardize"))
                .policy.rewardNormalization,
            RewardNormalization::kStandardize);
  const std::string error = synil_test::inputErrorOf(
      [&] { loadLearningConfig(profile.with("  reward_normalization: scaled")); });
  EXPECT_NE(error.find("policy.reward_normalization"), std::string::npos) << error;
}

TEST(AwrDiagnostics, HandSetValues) {
  // A = 0, -0.1, 2, 0; beta 3, clip 100: w = 1, exp(-0.3), 100 (exp(6) = 403 clipped), 1.
  const std::vector<double> q{1.0, 0.0, 2.0, -0.5}, v{1.0, 0.1, 0.0, -0.5};
  const AwrDiagnostics d = awrDiagnostics(q, v, 3.0, 100.0);
  const double w1 = std::exp(-0.3), sum = 102.0 + w1, squares = 10002.0 + w1 * w1;
  EXPECT_EQ(d.count, 4);
  EXPECT_NEAR(d.advantageMean, 1.9 / 4.0, 1e-12);
  // Deviations -0.475, -0.575, 1.525, -0.475.
  EXPECT_NEAR(d.advantageStd, std::sqrt((0.475 * 0.475 * 2 + 0.575 * 0.575 + 1.525 * 1.525) / 4.0),
              1e-12);
  EXPECT_DOUBLE_EQ(d.shareNearOne, 0.5);   // the two weights 1; exp(-0.3) = 0.74 is outside
  EXPECT_DOUBLE_EQ(d.shareClipped, 0.25);  // the 100
  EXPECT_NEAR(d.effectiveSampleSize, sum * sum / (4.0 * squares), 1e-12);
  EXPECT_NEAR(d.qMeanAbs, 3.5 / 4.0, 1e-12);
  EXPECT_NEAR(d.vMeanAbs, 1.6 / 4.0, 1e-12);

  // Equal weights: ESS is all of n. One weight carrying everything: ESS -> 1/n.
  EXPECT_DOUBLE_EQ(awrDiagnostics({0.3, 0.3, 0.3}, {0.3, 0.3, 0.3}, 3.0, 100.0).effectiveSampleSize,
                   1.0);
  EXPECT_NEAR(
      awrDiagnostics({10.0, 0.0, 0.0, 0.0}, {0.0, 0.0, 0.0, 0.0}, 3.0, 1e30).effectiveSampleSize,
      0.25, 1e-9);
  EXPECT_THROW(awrDiagnostics({1.0}, {}, 3.0, 100.0), std::invalid_argument);
}

// ---- the toy MDP ---------------------------------------------------------------------------

constexpr double kGamma = 0.9, kTau = 0.7;
constexpr double kS = 0.0, kA = 1.0, kEnd = 2.0;  // 1-D states: start, middle, end
constexpr double kQuick = 0.5, kSlow = -0.5;      // the two actions at the start

Episode episode(const std::string& name, std::vector<double> states, std::vector<double> actions,
                double finalState, bool terminal, double reward) {
  Episode e;
  e.name = name;
  e.states = RowMatrix::Map(states.data(), static_cast<long>(states.size()), 1);
  e.actions = RowMatrix::Map(actions.data(), static_cast<long>(actions.size()), 1);
  e.finalState = Eigen::RowVectorXd::Constant(1, finalState);
  e.rewards = Eigen::VectorXd::Constant(static_cast<long>(states.size()), reward);
  e.info.success = terminal;  // done = 1 on the last transition (the dataset's terminal flag)
  return e;
}

IqlConfig toyConfig() {
  IqlConfig c;
  c.steps = 1200;
  c.batch = 32;
  c.hidden = 32;
  c.lr = 1e-3;
  c.gamma = kGamma;
  c.expectile = kTau;
  c.polyak = 1.0;  // the target is the current Q: fixed-point iteration at Adam's pace
  c.threads = 1;
  c.evalEvery = 0;
  c.checkpointEvery = 0;
  c.rewardNormalization = RewardNormalization::kNone;
  return c;
}

struct ToyValues {
  double qQuick, qSlow, vStart;
};

ToyValues learnToy(const Dataset& d, RewardOffset offset = RewardOffset::kNone) {
  torch::set_num_threads(1);
  std::vector<Eigen::VectorXd> rewards =
      episodeRewards(d, RewardSource{RewardKind::kDataset, ""}, "toy");
  applyRewardScaling(computeRewardScaling(RewardNormalization::kNone, rewards, offset), rewards);
  const Transitions t = buildTransitions(d, rewards);
  PolicyInfo info;
  info.stateDim = info.actionDim = 1;
  info.algo = "iql";
  info.rewardSource = "dataset";
  IqlLearner learner(t, computeStats(d), toyConfig(), info, 1);
  learner.train({false, "", nullptr});
  RowMatrix s(2, 1), a(2, 1);
  s << kS, kS;
  a << kQuick, kSlow;
  const CriticValues c = learner.criticValues(s, a);
  return {c.q[0], c.q[1], c.v[0]};
}

// tau-expectile of two equally frequent values lo < hi: tau (hi - v) = (1 - tau) (v - lo).
double expectileOfTwo(double lo, double hi) { return kTau * hi + (1.0 - kTau) * lo; }

void expectClose(double learned, double exact, const char* what) {
  EXPECT_NEAR(learned, exact, 0.05 + 0.05 * std::abs(exact)) << what;
}

TEST(ToyMdp, NegativeRewardWithTerminalAtSuccessPrefersTheShortPath) {
  // Reward -1 per step, terminal at the goal. Quick: start -> goal in 1 step. Slow: start ->
  // middle -> goal. By hand: Q(mid) = V(mid) = -1, Q(start, quick) = -1,
  // Q(start, slow) = -1 + gamma V(mid) = -1.9, V(start) = expectile of {-1.9, -1} = -1.27.
  Dataset d;
  d.stateDim = d.actionDim = 1;
  for (int i = 0; i < 20; ++i) {
    d.episodes.push_back(episode("quick", {kS}, {kQuick}, kEnd, true, -1.0));
    d.episodes.push_back(episode("slow", {kS, kA}, {kSlow, 0.0}, kEnd, true, -1.0));
  }
  const double qQuick = -1.0, qSlow = -1.0 - kGamma, v = expectileOfTwo(qSlow, qQuick);
  const ToyValues learned = learnToy(d);
  expectClose(learned.qQuick, qQuick, "Q(start, quick)");
  expectClose(learned.qSlow, qSlow, "Q(start, slow)");
  expectClose(learned.vStart, v, "V(start)");
  EXPECT_GT(learned.qQuick - learned.vStart, 0.0) << "the short path has the positive advantage";
  EXPECT_LT(learned.qSlow - learned.vStart, 0.0);
}

TEST(ToyMdp, NegativeRewardWithTerminalAtFailurePrefersFailingEarly) {
  // Reward -1 per step. Fall: start -> terminal in 1 step (a hopper falling). Survive: start ->
  // middle, which loops on itself until a timeout (never a terminal, so it bootstraps). By hand:
  // V(mid) = -1 / (1 - gamma) = -10, Q(start, survive) = -1 + gamma (-10) = -10,
  // Q(start, fall) = -1, V(start) = expectile of {-10, -1} = -3.7: falling early wins.
  Dataset d;
  d.stateDim = d.actionDim = 1;
  for (int i = 0; i < 20; ++i) {
    d.episodes.push_back(episode("fall", {kS}, {kQuick}, kEnd, true, -1.0));
    d.episodes.push_back(
        episode("survive", {kS, kA, kA, kA, kA}, {kSlow, 0.0, 0.0, 0.0, 0.0}, kA, false, -1.0));
  }
  const double vMid = -1.0 / (1.0 - kGamma);
  const double qFall = -1.0, qSurvive = -1.0 + kGamma * vMid, v = expectileOfTwo(qSurvive, qFall);
  const ToyValues learned = learnToy(d);
  expectClose(learned.qQuick, qFall, "Q(start, fall)");
  expectClose(learned.qSlow, qSurvive, "Q(start, survive)");
  expectClose(learned.vStart, v, "V(start)");
  EXPECT_GT(learned.qQuick - learned.vStart, 0.0) << "falling early has the positive advantage";
}

// The offset modes on the toy MDP, with a learned-reward-like spread: the hasty step (falling,
// or the one-step jump to the goal) has the lower reward -1.2, every other step -1.0.
// shift_nonnegative subtracts the minimum -1.2: that step then earns 0, every other step 0.2.
constexpr double kHasty = -1.2, kCalm = -1.0, kShift = kCalm - kHasty;

Dataset hastyOrCalm(bool terminalAtHasty) {
  Dataset d;
  d.stateDim = d.actionDim = 1;
  for (int i = 0; i < 20; ++i) {
    Episode hasty = episode("hasty", {kS}, {kQuick}, kEnd, true, kHasty);
    d.episodes.push_back(hasty);
    if (terminalAtHasty) {  // the other way loops in the middle until a timeout
      d.episodes.push_back(
          episode("survive", {kS, kA, kA, kA, kA}, {kSlow, 0.0, 0.0, 0.0, 0.0}, kA, false, kCalm));
    } else {  // the other way reaches the goal in two steps
      d.episodes.push_back(episode("slow", {kS, kA}, {kSlow, 0.0}, kEnd, true, kCalm));
    }
  }
  return d;
}

TEST(ToyMdp, ShiftNonNegativeWithTerminalAtFailureNoLongerPrefersFalling) {
  const Dataset d = hastyOrCalm(true);
  // none: Q(fall) = -1.2, Q(survive) = -1 + gamma * (-1 / (1 - gamma)) = -10: falling wins.
  const ToyValues plain = learnToy(d, RewardOffset::kNone);
  expectClose(plain.qQuick, kHasty, "none: Q(start, fall)");
  expectClose(plain.qSlow, kCalm + kGamma * kCalm / (1.0 - kGamma), "none: Q(start, survive)");
  EXPECT_GT(plain.qQuick, plain.qSlow) << "with the raw negative reward IQL prefers falling";
  // shift_nonnegative: Q(fall) = 0, V(mid) = 0.2 / (1 - gamma) = 2, Q(survive) = 0.2 + 0.9 * 2.
  const double qFall = 0.0, qSurvive = kShift + kGamma * kShift / (1.0 - kGamma);
  const ToyValues shifted = learnToy(d, RewardOffset::kShiftNonNegative);
  expectClose(shifted.qQuick, qFall, "shift: Q(start, fall)");
  expectClose(shifted.qSlow, qSurvive, "shift: Q(start, survive)");
  expectClose(shifted.vStart, expectileOfTwo(qFall, qSurvive), "shift: V(start)");
  EXPECT_GT(shifted.qSlow - shifted.vStart, 0.0) << "surviving has the positive advantage";
  EXPECT_LT(shifted.qQuick - shifted.vStart, 0.0);
}

TEST(ToyMdp, ShiftNonNegativeWithTerminalAtSuccessNoLongerPrefersTheShortPath) {
  // Why the arm keeps offset none: where success ends the episode, a non-negative reward pays
  // for taking longer. none: Q(quick) = -1.2 > Q(slow) = -1 - 0.9 = -1.9. shift: Q(quick) = 0 <
  // Q(slow) = 0.2 + 0.9 * 0.2 = 0.38.
  const Dataset d = hastyOrCalm(false);
  const ToyValues plain = learnToy(d, RewardOffset::kNone);
  expectClose(plain.qQuick, kHasty, "none: Q(start, quick)");
  expectClose(plain.qSlow, kCalm + kGamma * kCalm, "none: Q(start, slow)");
  EXPECT_GT(plain.qQuick, plain.qSlow);
  const ToyValues shifted = learnToy(d, RewardOffset::kShiftNonNegative);
  expectClose(shifted.qQuick, 0.0, "shift: Q(start, quick)");
  expectClose(shifted.qSlow, kShift + kGamma * kShift, "shift: Q(start, slow)");
  EXPECT_GT(shifted.qSlow, shifted.qQuick);
}

TEST(RewardOffset, ShiftNonNegativeFactorAndShiftByHand) {
  // Episodes [-3, -1] and [-2, -2, -2]: returns -4 and -6, min step -3.
  const std::vector<Eigen::VectorXd> rewards{(Eigen::VectorXd(2) << -3, -1).finished(),
                                             Eigen::VectorXd::Constant(3, -2.0)};
  // return_range: the factor from the unshifted returns, 1000 / 2; the offset is the minimum.
  RewardScaling s = computeRewardScaling(RewardNormalization::kReturnRange, rewards,
                                         RewardOffset::kShiftNonNegative);
  EXPECT_DOUBLE_EQ(s.scale, 500.0);
  EXPECT_DOUBLE_EQ(s.offset, -3.0);
  EXPECT_EQ(s.offsetMode, RewardOffset::kShiftNonNegative);
  std::vector<Eigen::VectorXd> out = rewards;
  applyRewardScaling(s, out);
  EXPECT_DOUBLE_EQ(out[0][0], 0.0);
  EXPECT_DOUBLE_EQ(out[0][1], 1000.0);
  EXPECT_DOUBLE_EQ(out[1][2], 500.0);
  // standardize then shift: (r - mean) / std - min of it = (r - min r) / std.
  s = computeRewardScaling(RewardNormalization::kStandardize, rewards,
                           RewardOffset::kShiftNonNegative);
  const double mean = -10.0 / 5.0, std = std::sqrt((1.0 + 1.0 + 0 + 0 + 0) / 5.0);
  EXPECT_NEAR(s.scale, 1.0 / std, 1e-12);
  EXPECT_DOUBLE_EQ(s.offset, -3.0);
  EXPECT_NEAR(s.apply(-1.0), (-1.0 - mean) / std - (-3.0 - mean) / std, 1e-12);
  // none: only the shift. The order of the steps is kept in every mode.
  s = computeRewardScaling(RewardNormalization::kNone, rewards, RewardOffset::kShiftNonNegative);
  EXPECT_DOUBLE_EQ(s.scale, 1.0);
  EXPECT_DOUBLE_EQ(s.apply(-3.0), 0.0);
  EXPECT_DOUBLE_EQ(s.apply(-1.0), 2.0);
  EXPECT_EQ(parseRewardOffset("shift_nonnegative", "x"), RewardOffset::kShiftNonNegative);
  EXPECT_STREQ(rewardOffsetName(RewardOffset::kNone), "none");
  try {
    parseRewardOffset("clip", "profile.yaml: field 'policy.reward_offset'");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("policy.reward_offset"), std::string::npos) << e.what();
  }
}

TEST(RewardSources, ShuffledIsASeededPermutationAndConstantsAreConstant) {
  std::vector<Eigen::VectorXd> rewards;
  for (int e = 0; e < 4; ++e) rewards.push_back(Eigen::VectorXd::LinSpaced(10 + e, e, e + 1.0));
  const std::vector<Eigen::VectorXd> a = shuffledAcrossSteps(rewards, 7),
                                     again = shuffledAcrossSteps(rewards, 7),
                                     other = shuffledAcrossSteps(rewards, 8);
  std::vector<double> before, after, afterOther;
  bool moved = false, differs = false;
  for (size_t e = 0; e < rewards.size(); ++e) {
    ASSERT_EQ(a[e].size(), rewards[e].size()) << "episode lengths are kept";
    for (long t = 0; t < a[e].size(); ++t) {
      before.push_back(rewards[e][t]);
      after.push_back(a[e][t]);
      afterOther.push_back(other[e][t]);
      EXPECT_EQ(a[e][t], again[e][t]);
      moved = moved || a[e][t] != rewards[e][t];
      differs = differs || a[e][t] != other[e][t];
    }
  }
  EXPECT_TRUE(moved) << "a permutation that moves nothing is no null control";
  EXPECT_TRUE(differs) << "another seed, another permutation";
  std::sort(before.begin(), before.end());
  std::sort(after.begin(), after.end());
  std::sort(afterOther.begin(), afterOther.end());
  EXPECT_EQ(before, after) << "the same multiset of rewards";
  EXPECT_EQ(before, afterOther);

  const RewardSource minusOne = parseRewardSource("constant:-1");
  EXPECT_EQ(minusOne.kind, RewardKind::kConstant);
  EXPECT_EQ(minusOne.constant, -1.0);
  EXPECT_EQ(minusOne.describe(), "constant:-1");
  Dataset d;
  d.stateDim = d.actionDim = 1;
  d.episodes.push_back(episode("e", {0.0, 1.0, 2.0}, {0.0, 0.0, 0.0}, 3.0, false, 5.0));
  const std::vector<Eigen::VectorXd> r = episodeRewards(d, minusOne, "toy");
  EXPECT_EQ(r[0], Eigen::VectorXd::Constant(3, -1.0));
  EXPECT_EQ(parseRewardSource("shuffled:model.pt").kind, RewardKind::kShuffled);
  EXPECT_TRUE(parseRewardSource("shuffled:model.pt").learned());
  EXPECT_FALSE(parseRewardSource("constant:1").learned());
  for (const char* bad : {"constant:", "constant:x", "constant:inf", "shuffled:"})
    EXPECT_THROW(parseRewardSource(bad), InputError) << bad;
}

// ---- transitions, diagnostics of a learner, input epsilon, format ---------------------------

// The shuffled control against its treatment: the same reward model, normalisation and offset;
// only the order differs. Its factor is SynIL's (computed before the permutation), which a
// factor read from the permuted returns would not be.
TEST(RewardSources, ShuffledControlSharesSynilsScaleAndOffset) {
  TempDir dir;
  Dataset data;
  data.stateDim = 2;
  data.actionDim = 1;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int i = 0; i < 6; ++i) {
    Episode e;
    e.name = "ep" + std::to_string(i);
    e.states = RowMatrix(20 + 7 * i, 2);
    e.actions = RowMatrix(20 + 7 * i, 1);
    for (long k = 0; k < e.states.size(); ++k) e.states.data()[k] = uniform(rng);
    for (long k = 0; k < e.actions.size(); ++k) e.actions.data()[k] = uniform(rng);
    data.episodes.push_back(e);
  }
  RewardModelInfo info;
  info.training.hidden = 16;
  info.synergy = {10, 5, 0.05};
  RewardModel(computeStats(data), info).save(dir.file("reward.pt"));
  RewardSource synergy = parseRewardSource("synergy:" + dir.file("reward.pt"));
  RewardSource shuffled = parseRewardSource("shuffled:" + dir.file("reward.pt"));
  shuffled.shuffleSeed = 3;
  for (RewardOffset offset : {RewardOffset::kNone, RewardOffset::kShiftNonNegative}) {
    const ScaledRewards a =
        scaledRewards(data, synergy, RewardNormalization::kReturnRange, offset, "d");
    const ScaledRewards b =
        scaledRewards(data, shuffled, RewardNormalization::kReturnRange, offset, "d");
    EXPECT_EQ(a.scaling.scale, b.scaling.scale);
    EXPECT_EQ(a.scaling.offset, b.scaling.offset);
    // By hand: the factor maps SynIL's own episode-return span to 1000.
    const std::vector<Eigen::VectorXd> raw = episodeRewards(data, synergy, "d");
    double lo = 1e300, hi = -1e300;
    for (const Eigen::VectorXd& r : raw) lo = std::min(lo, r.sum()), hi = std::max(hi, r.sum());
    EXPECT_NEAR(a.scaling.scale, kReturnRangeTarget / (hi - lo), 1e-9 * a.scaling.scale);
    // The same values, in another order; permuting first would have given another factor.
    std::vector<double> va, vb;
    bool moved = false;
    for (size_t e = 0; e < a.rewards.size(); ++e) {
      ASSERT_EQ(a.rewards[e].size(), b.rewards[e].size());
      for (long t = 0; t < a.rewards[e].size(); ++t) {
        va.push_back(a.rewards[e][t]);
        vb.push_back(b.rewards[e][t]);
        moved = moved || a.rewards[e][t] != b.rewards[e][t];
      }
    }
    EXPECT_TRUE(moved);
    std::sort(va.begin(), va.end());
    std::sort(vb.begin(), vb.end());
    EXPECT_EQ(va, vb);
    const RewardScaling permutedFirst = computeRewardScaling(RewardNormalization::kReturnRange,
                                                             shuffledAcrossSteps(raw, 3), offset);
    EXPECT_GT(std::abs(permutedFirst.scale - a.scaling.scale), 1e-6 * a.scaling.scale)
        << "the control would then not share SynIL's factor; this case cannot tell";
  }
}

TEST(Transitions, TimeoutWithoutFinalStateDropsItsLastTransition) {
  Dataset d;
  d.stateDim = d.actionDim = 1;
  Episode timeout = episode("timeout", {0.0, 1.0, 2.0}, {0.1, 0.2, 0.3}, 0.0, false, -1.0);
  timeout.finalState.resize(0);  // D4RL style: no s_T
  Episode success = timeout;
  success.name = "success";
  success.info.success = true;  // terminal: s_T is never bootstrapped, the step stays
  Episode recorded = episode("recorded", {5.0, 6.0}, {0.5, 0.6}, 7.0, false, -1.0);
  d.episodes = {timeout, success, recorded};
  const Transitions t = buildTransitions(d, {vec({1, 2, 3}), vec({4, 5, 6}), vec({7, 8})});
  ASSERT_EQ(t.size(), 2 + 3 + 2);
  // timeout: (0 -> 1), (1 -> 2); its step at state 2 is gone.
  EXPECT_EQ(t.states(1, 0), 1.0);
  EXPECT_EQ(t.nextStates(1, 0), 2.0);
  EXPECT_EQ(t.rewards[1], 2.0);
  EXPECT_EQ(t.dones[1], 0.0);
  // success: all three, terminal on the last.
  EXPECT_EQ(t.states(4, 0), 2.0);
  EXPECT_EQ(t.rewards[4], 6.0);
  EXPECT_EQ(t.dones[4], 1.0);
  // recorded final state: the last step bootstraps s_T = 7, not a terminal.
  EXPECT_EQ(t.nextStates(6, 0), 7.0);
  EXPECT_EQ(t.dones[6], 0.0);
  EXPECT_EQ(t.dones.sum(), 1.0);
}

TEST(Diagnostics, LearnerReportsTheAwrFiguresOfItsCritics) {
  Dataset d;
  d.stateDim = d.actionDim = 1;
  for (int i = 0; i < 30; ++i)
    d.episodes.push_back(
        episode("e", {0.1 * i, 0.1 * i + 0.05}, {0.3, -0.2}, 4.0, i % 2 == 0, -0.1 * (i % 3)));
  const Transitions t =
      buildTransitions(d, episodeRewards(d, RewardSource{RewardKind::kDataset, ""}, "toy"));
  IqlConfig config = toyConfig();
  config.steps = 20;
  config.evalEvery = 10;
  PolicyInfo info;
  info.stateDim = info.actionDim = 1;
  info.algo = "iql";
  IqlLearner learner(t, computeStats(d), config, info, 3);
  std::vector<long> seen;
  learner.train({false, "", [&](long step, Policy&, const AwrDiagnostics* diag) {
                   EXPECT_NE(diag, nullptr);
                   if (diag) {
                     EXPECT_EQ(diag->count, t.size());
                   }
                   seen.push_back(step);
                   return std::string("ok");
                 }});
  EXPECT_EQ(seen, (std::vector<long>{10, 20}));
  // Fewer transitions than the diagnostic batch: the batch is every transition, in order, so
  // the critics on the raw rows give the same values (the same input standardisation).
  const CriticValues batch = learner.diagnosticCriticValues(),
                     raw = learner.criticValues(t.states, t.actions);
  ASSERT_EQ(batch.q.size(), static_cast<size_t>(t.size()));
  for (long i = 0; i < t.size(); ++i) {
    EXPECT_NEAR(batch.q[i], raw.q[i], 1e-6);
    EXPECT_NEAR(batch.v[i], raw.v[i], 1e-6);
  }
  const AwrDiagnostics expected = awrDiagnostics(raw.q, raw.v, config.beta, config.weightClip);
  const Policy policy = learner.policy();
  ASSERT_TRUE(policy.info().hasDiagnostics);
  EXPECT_NEAR(policy.info().diagnostics.effectiveSampleSize, expected.effectiveSampleSize, 1e-6);
  EXPECT_NEAR(policy.info().diagnostics.advantageMean, expected.advantageMean, 1e-6);
  EXPECT_NEAR(policy.info().diagnostics.qMeanAbs, expected.qMeanAbs, 1e-6);

  // The diagnostics and the reward scaling survive the policy file.
  TempDir dir;
  PolicyInfo scaled = policy.info();
  scaled.rewardScaling = {RewardNormalization::kStandardize, 2.5, -0.125, false,
                          RewardOffset::kShiftNonNegative};
  Policy(policy.stats(), scaled, policy.actor()).save(dir.file("p.pt"));
  const PolicyInfo loaded = Policy::load(dir.file("p.pt")).info();
  EXPECT_EQ(loaded.rewardScaling.method, RewardNormalization::kStandardize);
  EXPECT_EQ(loaded.rewardScaling.scale, 2.5);
  EXPECT_EQ(loaded.rewardScaling.offset, -0.125);
  EXPECT_EQ(loaded.rewardScaling.offsetMode, RewardOffset::kShiftNonNegative);
  EXPECT_EQ(loaded.diagnostics.effectiveSampleSize, policy.info().diagnostics.effectiveSampleSize);
  EXPECT_EQ(loaded.diagnostics.shareClipped, policy.info().diagnostics.shareClipped);

  // BC has no critics.
  info.algo = "bc";
  IqlLearner bc(t, computeStats(d), config, info, 3);
  EXPECT_THROW(bc.diagnostics(), std::logic_error);
  EXPECT_FALSE(bc.policy().info().hasDiagnostics);
}

}  // namespace
}  // namespace synil
