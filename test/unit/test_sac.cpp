// SAC (sac.h): the tanh-Gaussian log density against its closed form and a numeric integral;
// the critic, actor and temperature losses on a tiny batch against a float64 re-computation
// from the learner's own weights; the soft Q of one-step MDPs against its analytic value, with a
// terminal (no bootstrap) and a time-limit cut (bootstrap); a run of K steps equal to K/2 steps,
// a checkpoint, a resume in a new learner and K/2 more, also from a checkpoint of the format
// before the flat optimisers; snapshot files round-trip.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>
#include <string>

#include "synil/core/portable_random.h"
#include "synil/learning/sac.h"
#include "test_util.h"

namespace synil {
namespace {

using synil_test::inputErrorOf;
using synil_test::TempDir;

constexpr double kPi = 3.14159265358979323846;

// log N(u; m, e^l) - log(1 - tanh(u)^2), the textbook form (not the stable one the code uses).
double closedFormLogProb(double m, double l, double u) {
  const double z = (u - m) / std::exp(l);
  return -0.5 * z * z - l - 0.5 * std::log(2.0 * kPi) - std::log(1.0 - std::tanh(u) * std::tanh(u));
}

TEST(SacLogProb, MatchesTheClosedFormPerEntrySummedOverTheRow) {
  RowMatrix mean(3, 2), logStd(3, 2), u(3, 2);
  mean << 0.0, 0.5, -1.0, 0.2, 0.3, -0.4;
  logStd << 0.0, -1.0, 0.5, -0.3, -2.0, 0.1;
  u << 0.1, -0.7, 1.5, 0.0, 0.35, -2.0;
  const std::vector<double> lp = tanhGaussianLogProb(mean, logStd, u);
  ASSERT_EQ(lp.size(), 3u);
  for (int r = 0; r < 3; ++r) {
    double exact = 0.0;
    for (int k = 0; k < 2; ++k) exact += closedFormLogProb(mean(r, k), logStd(r, k), u(r, k));
    EXPECT_NEAR(lp[r], exact, 1e-4 * (1.0 + std::abs(exact))) << "row " << r;
  }
}

TEST(SacLogProb, DensityOfTheSquashedActionIntegratesToOne) {
  // a = tanh(u) in (-1, 1): the density exp(log pi(a)) over a fine grid of a sums to 1.
  const int n = 20000;
  RowMatrix mean = RowMatrix::Constant(n, 1, 0.4), logStd = RowMatrix::Constant(n, 1, -0.2);
  RowMatrix u(n, 1);
  const double da = 2.0 / n;
  for (int i = 0; i < n; ++i) u(i, 0) = std::atanh(-1.0 + (i + 0.5) * da);
  const std::vector<double> lp = tanhGaussianLogProb(mean, logStd, u);
  double integral = 0.0;
  for (double v : lp) integral += std::exp(v) * da;
  EXPECT_NEAR(integral, 1.0, 2e-3);
}

// A float64 MLP with ReLU between layers (the learner's networks, re-evaluated independently).
Eigen::VectorXd forward(const std::vector<SacLayer>& layers, Eigen::VectorXd x) {
  for (size_t i = 0; i < layers.size(); ++i) {
    x = layers[i].weight * x + layers[i].bias;
    if (i + 1 < layers.size()) x = x.cwiseMax(0.0);
  }
  return x;
}

struct ActorSample {
  Eigen::VectorXd action;
  double logProb = 0.0;
};

ActorSample sampleActor(const std::vector<SacLayer>& actor, const Eigen::VectorXd& s,
                        const Eigen::VectorXd& eps) {
  const Eigen::VectorXd out = forward(actor, s);
  const long m = eps.size();
  ActorSample a;
  a.action.resize(m);
  for (long k = 0; k < m; ++k) {
    const double l = std::min(std::max(out[m + k], kSacLogStdMin), kSacLogStdMax);
    const double u = out[k] + std::exp(l) * eps[k];
    a.action[k] = std::tanh(u);
    a.logProb += closedFormLogProb(out[k], l, u);
  }
  return a;
}

double q(const std::vector<SacLayer>& net, const Eigen::VectorXd& s, const Eigen::VectorXd& a) {
  Eigen::VectorXd sa(s.size() + a.size());
  sa << s, a;
  return forward(net, sa)[0];
}

TEST(SacLosses, EqualAFloat64RecomputationOnATinyBatch) {
  const int ds = 3, da = 2, n = 5;
  SacConfig config;
  config.hidden = 6;
  config.seed = 4;
  SacLearner learner(ds, da, config);
  std::mt19937 g(9);
  SacBatch b;
  b.states.resize(n, ds), b.nextStates.resize(n, ds), b.actions.resize(n, da);
  b.rewards.resize(n), b.terminals.resize(n);
  RowMatrix noise(n, da), nextNoise(n, da);
  for (int r = 0; r < n; ++r) {
    for (int k = 0; k < ds; ++k)
      b.states(r, k) = detail::normal(g), b.nextStates(r, k) = detail::normal(g);
    for (int k = 0; k < da; ++k) {
      b.actions(r, k) = detail::uniform(g, -1.0, 1.0);
      noise(r, k) = detail::normal(g), nextNoise(r, k) = detail::normal(g);
    }
    b.rewards[r] = detail::normal(g);
    b.terminals[r] = r % 2 == 0 ? 1.0 : 0.0;
  }
  // One update first: log alpha leaves 0 and the targets leave the online critics, so every term
  // of the reference matters.
  learner.update(b, noise, nextNoise);
  const SacLosses got = learner.losses(b, noise, nextNoise);

  const auto actor = learner.layers("actor"), q1 = learner.layers("q1"), q2 = learner.layers("q2"),
             q1t = learner.layers("q1_target"), q2t = learner.layers("q2_target");
  const double alpha = learner.alpha();
  EXPECT_NE(alpha, 1.0);
  double critic1 = 0.0, critic2 = 0.0, actorLoss = 0.0, temperature = 0.0, entropy = 0.0;
  for (int r = 0; r < n; ++r) {
    const Eigen::VectorXd s = b.states.row(r).transpose(), s2 = b.nextStates.row(r).transpose(),
                          a = b.actions.row(r).transpose();
    const ActorSample now = sampleActor(actor, s, noise.row(r).transpose());
    const ActorSample next = sampleActor(actor, s2, nextNoise.row(r).transpose());
    const double softV =
        std::min(q(q1t, s2, next.action), q(q2t, s2, next.action)) - alpha * next.logProb;
    const double y = b.rewards[r] + config.gamma * (1.0 - b.terminals[r]) * softV;
    critic1 += std::pow(q(q1, s, a) - y, 2) / n;
    critic2 += std::pow(q(q2, s, a) - y, 2) / n;
    actorLoss += (alpha * now.logProb - std::min(q(q1, s, now.action), q(q2, s, now.action))) / n;
    temperature += -std::log(alpha) * (now.logProb - da) / n;
    entropy += -now.logProb / n;
  }
  auto close = [](double got, double want, const char* what) {
    EXPECT_NEAR(got, want, 1e-4 * (1.0 + std::abs(want))) << what;
  };
  close(got.critic, critic1 + critic2, "critic");
  close(got.actor, actorLoss, "actor");
  close(got.temperature, temperature, "temperature");
  close(got.alpha, alpha, "alpha");
  close(got.entropy, entropy, "entropy");
}

// One state (observation 0), one action dimension, reward 1, every episode one step long.
SacEnvironment oneStepMdp(bool terminal) {
  SacEnvironment env;
  env.observationDim = env.actionDim = 1;
  env.reset = [](uint32_t) { return std::vector<double>{0.0}; };
  env.step = [terminal](const std::vector<double>&) {
    SacEnvironment::Step s;
    s.observation = {0.0};
    s.reward = 1.0;
    s.terminal = terminal;
    s.timeout = !terminal;
    return s;
  };
  return env;
}

SacConfig toyConfig() {
  SacConfig c;
  c.hidden = 32, c.batch = 64, c.lr = 1e-3, c.gamma = 0.9, c.polyak = 0.05;
  c.randomSteps = 200, c.steps = 3000, c.evalEvery = 0, c.checkpointEvery = 0;
  c.autoTemperature = false, c.fixedAlpha = 0.2;
  return c;
}

// Q(0, a) at a few actions, and E[log pi(a|0)] of the final policy by Monte Carlo.
void learnOneStep(bool terminal, std::vector<double>& qs, double& meanLogProb) {
  SacLearner learner(1, 1, toyConfig());
  learner.run(oneStepMdp(terminal), {false, "", nullptr});
  RowMatrix s = RowMatrix::Zero(3, 1), a(3, 1);
  a << -0.5, 0.0, 0.5;
  qs = learner.q1(s, a);
  const SacPolicy policy = learner.policy();
  std::mt19937 g(1);
  meanLogProb = 0.0;
  const int draws = 20000;
  for (int i = 0; i < draws; ++i) {
    double lp = 0.0;
    policy.sample(Eigen::VectorXd::Zero(1), g, &lp);
    meanLogProb += lp / draws;
  }
}

TEST(SacToyMdp, TerminalStepHasTheRewardAsItsSoftQ) {
  // A fall after one step: no bootstrap, Q(0, a) = r = 1 whatever the policy.
  std::vector<double> qs;
  double meanLogProb = 0.0;
  learnOneStep(true, qs, meanLogProb);
  for (double v : qs) EXPECT_NEAR(v, 1.0, 0.05);
}

TEST(SacToyMdp, TimeLimitCutBootstrapsToTheSoftValue) {
  // A time-limit cut bootstraps: Q = r + gamma (Q - alpha E[log pi]) for an action-independent
  // reward, so Q = (r - gamma alpha E[log pi]) / (1 - gamma) = about 10, not the terminal's 1.
  std::vector<double> qs;
  double meanLogProb = 0.0;
  learnOneStep(false, qs, meanLogProb);
  const SacConfig c = toyConfig();
  const double exact = (1.0 - c.gamma * c.fixedAlpha * meanLogProb) / (1.0 - c.gamma);
  for (double v : qs) EXPECT_NEAR(v, exact, 0.05 * std::abs(exact));
}

// A point in the plane pushed by the action: reward -|x|^2, a fall beyond radius 1.5, a time
// limit of 20 steps; deterministic from the reset seed.
struct PointMass {
  std::vector<double> x;
  int t = 0;
  SacEnvironment environment() {
    SacEnvironment env;
    env.observationDim = env.actionDim = 2;
    env.reset = [this](uint32_t seed) {
      std::mt19937 g(seed);
      x = {detail::uniform(g, -1.0, 1.0), detail::uniform(g, -1.0, 1.0)};
      t = 0;
      return x;
    };
    env.step = [this](const std::vector<double>& a) {
      for (int k = 0; k < 2; ++k) x[k] += 0.2 * a[k];
      ++t;
      SacEnvironment::Step s;
      s.observation = x;
      s.reward = -(x[0] * x[0] + x[1] * x[1]);
      s.terminal = -s.reward > 1.5 * 1.5;
      s.timeout = !s.terminal && t == 20;
      return s;
    };
    return env;
  }
};

SacConfig resumeConfig(long steps) {
  SacConfig c;
  c.hidden = 16, c.batch = 32, c.randomSteps = 60, c.steps = steps;
  c.evalEvery = 50, c.checkpointEvery = 70, c.seed = 3, c.envSeed = 100;
  return c;
}

double evaluateOnce(long, const SacPolicy& policy) {
  PointMass p;
  const SacEnvironment env = p.environment();
  std::vector<double> obs = env.reset(7);
  double sum = 0.0;
  for (;;) {
    const Eigen::VectorXd a = policy.mean(Eigen::Map<const Eigen::VectorXd>(obs.data(), 2));
    const SacEnvironment::Step s = env.step({a[0], a[1]});
    sum += s.reward;
    obs = s.observation;
    if (s.terminal || s.timeout) return sum;
  }
}

TEST(SacCheckpoint, HalfARunResumedFromItsCheckpointEqualsTheWholeRun) {
  TempDir dir("synil_sac");
  const long k = 250;  // the half, 125, falls inside an episode: the resume must replay it
  PointMass whole;
  SacLearner a(2, 2, resumeConfig(k));
  a.run(whole.environment(), {false, "", evaluateOnce});

  PointMass first, second;
  SacLearner b(2, 2, resumeConfig(k / 2));
  b.run(first.environment(), {false, dir.file("sac.pt"), evaluateOnce});
  SacLearner c(2, 2, resumeConfig(k));
  c.loadCheckpoint(dir.file("sac.pt"));
  EXPECT_EQ(c.envSteps(), k / 2);
  c.run(second.environment(), {false, dir.file("sac.pt"), evaluateOnce});

  EXPECT_EQ(a.updates(), c.updates());
  EXPECT_EQ(a.allWeights(), c.allWeights());
  const SacReplay ra = a.replay(), rc = c.replay();
  EXPECT_EQ(ra.states, rc.states);
  EXPECT_EQ(ra.actions, rc.actions);
  EXPECT_EQ(ra.episode, rc.episode);
  ASSERT_EQ(a.evaluations().size(), c.evaluations().size());
  for (size_t i = 0; i < a.evaluations().size(); ++i) {
    EXPECT_EQ(a.evaluations()[i].envSteps, c.evaluations()[i].envSteps);
    EXPECT_EQ(a.evaluations()[i].meanReturn, c.evaluations()[i].meanReturn);
  }
}

// test/data/sac_checkpoint_format1.pt is the half run's checkpoint of the test above as the
// per-parameter Adam build wrote it (format 1, 65 updates in): DISABLED_WriteTheHalfRunCheckpoint
// below, run with that build's libsynil_learning.so first on LD_LIBRARY_PATH, made it. Resumed by
// this build (its optimiser state converted to the flat buffers), it must end bit-identical to
// this build's whole run: the conversion and the flat optimiser both change nothing.
const std::string kFormat1Checkpoint =
    std::string(SYNIL_SOURCE_DIR) + "/test/data/sac_checkpoint_format1.pt";
constexpr long kResumeSteps = 250;

TEST(SacCheckpoint, AFormat1CheckpointResumesAsTheWholeRun) {
  TempDir dir("synil_sac");
  PointMass whole, rest;
  SacLearner a(2, 2, resumeConfig(kResumeSteps));
  a.run(whole.environment(), {false, "", evaluateOnce});
  SacLearner c(2, 2, resumeConfig(kResumeSteps));
  c.loadCheckpoint(kFormat1Checkpoint);
  ASSERT_EQ(c.envSteps(), kResumeSteps / 2);
  ASSERT_GT(c.updates(), 0);  // the optimisers' state was there to convert
  c.run(rest.environment(), {false, dir.file("sac.pt"), evaluateOnce});
  EXPECT_EQ(a.updates(), c.updates());
  EXPECT_EQ(a.allWeights(), c.allWeights());
}

TEST(SacCheckpoint, DISABLED_WriteTheHalfRunCheckpoint) {
  const char* out = std::getenv("SYNIL_WRITE_SAC_CHECKPOINT");
  if (out == nullptr) GTEST_SKIP() << "set SYNIL_WRITE_SAC_CHECKPOINT to the file to write";
  PointMass first;
  SacLearner b(2, 2, resumeConfig(kResumeSteps / 2));
  b.run(first.environment(), {false, out, evaluateOnce});
}

TEST(SacCheckpoint, OtherSettingsOrAMissingFileAreNamedErrors) {
  TempDir dir("synil_sac");
  PointMass p;
  SacLearner a(2, 2, resumeConfig(80));
  a.run(p.environment(), {false, dir.file("sac.pt"), nullptr});
  SacConfig other = resumeConfig(80);
  other.gamma = 0.9;
  SacLearner b(2, 2, other);
  EXPECT_NE(inputErrorOf([&] { b.loadCheckpoint(dir.file("sac.pt")); }).find("sac.pt"),
            std::string::npos);
  EXPECT_NE(inputErrorOf([&] { b.loadCheckpoint(dir.file("none.pt")); }).find("none.pt"),
            std::string::npos);
}

TEST(SacSnapshot, RoundTripsAndActsAsTheLearner) {
  TempDir dir("synil_sac");
  SacConfig config = resumeConfig(10);
  SacLearner learner(2, 2, config);
  SacSnapshot s;
  s.robot = "hopper";
  s.envSteps = 10;
  s.evalReturn = 1.5;
  s.config = config;
  s.policy = learner.policy();
  saveSacSnapshot(dir.file("p.json"), s);
  const SacSnapshot back = loadSacSnapshot(dir.file("p.json"), "hopper");
  EXPECT_EQ(back.envSteps, 10);
  EXPECT_EQ(back.evalReturn, 1.5);
  const Eigen::Vector2d obs(0.3, -0.2);
  EXPECT_EQ(back.policy.mean(obs), s.policy.mean(obs));
  EXPECT_NE(inputErrorOf([&] { loadSacSnapshot(dir.file("p.json"), "walker2d"); }).find("walker2d"),
            std::string::npos);
}

}  // namespace
}  // namespace synil
