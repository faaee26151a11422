// Soft Actor-Critic (Haarnoja et al. 2018, the automatic-temperature version) as rlkit's SAC,
// which made D4RL's MuJoCo behaviour data, and CORL/SpinningUp write it: twin Q networks with
// Polyak-averaged targets, a tanh-Gaussian actor, a learned temperature aiming at entropy
// -dim(a), uniform random actions first, then one gradient step per environment step. The
// replay buffer keeps every transition in order (no eviction: it is the medium-replay data).
// Checkpoints hold the whole learner state, so a killed run resumes where it stopped. LibTorch
// stays behind the pimpl.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "synil/core/dataset.h"

namespace synil {

// The standard constants (rlkit's SAC defaults; D4RL's collection scripts kept them).
constexpr int kSacHidden = 256;            // 2 hidden ReLU layers of this width, every network
constexpr double kSacLearningRate = 3e-4;  // Adam, actor, critics and temperature alike
constexpr int kSacBatch = 256;
constexpr double kSacGamma = 0.99;
constexpr double kSacPolyak = 0.005;     // tau of the target networks' soft update
constexpr long kSacRandomSteps = 10000;  // uniform random actions before the actor acts
constexpr double kSacLogStdMin = -20.0;  // rlkit LOG_SIG_MIN
constexpr double kSacLogStdMax = 2.0;    // rlkit LOG_SIG_MAX

struct SacConfig {
  int hidden = kSacHidden;
  double lr = kSacLearningRate;
  int batch = kSacBatch;
  double gamma = kSacGamma;
  double polyak = kSacPolyak;
  long randomSteps = kSacRandomSteps;
  // Learned log alpha towards entropy -dim(a); false: alpha stays `fixedAlpha`.
  bool autoTemperature = true;
  double fixedAlpha = 1.0;       // also the initial alpha of the learned temperature (log alpha 0)
  long steps = 300000;           // environment steps of the whole run
  long evalEvery = 10000;        // evaluation (and snapshot) every this many env steps; 0: never
  long checkpointEvery = 10000;  // checkpoint every this many env steps (with a path)
  int threads = 1;               // torch intra-op threads (and the BLAS's)
  uint32_t seed = 0;             // networks, noise, batches and random actions
  uint32_t envSeed = 0;          // episode i of the run resets the environment with envSeed + i
};

// The environment as SAC sees it (e.g. a LocomotionTask): a reset from a seed and a step.
// `terminal`: the MDP ended (a fall), no bootstrap; `timeout`: the time limit cut the episode,
// the target still bootstraps from the next state.
struct SacEnvironment {
  int observationDim = 0, actionDim = 0;
  struct Step {
    std::vector<double> observation;
    double reward = 0.0;
    bool terminal = false, timeout = false;
  };
  std::function<std::vector<double>(uint32_t seed)> reset;
  std::function<Step(const std::vector<double>& action)> step;
};

// Transitions given explicitly (the loss tests; rows are transitions).
struct SacBatch {
  RowMatrix states, actions, nextStates;
  Eigen::VectorXd rewards, terminals;  // terminals 1: no bootstrap
};

struct SacLosses {
  double critic = 0.0;       // sum of the twin Q MSEs towards the soft target
  double actor = 0.0;        // mean alpha log pi(a~|s) - min Q(s, a~)
  double temperature = 0.0;  // mean -log alpha (log pi(a~|s) + target entropy)
  double alpha = 0.0;        // exp(log alpha) the losses used
  double entropy = 0.0;      // mean -log pi(a~|s) of the batch
};

// The replay buffer: every transition of the run in the order it happened.
struct SacReplay {
  RowMatrix states, actions, nextStates;
  Eigen::VectorXd rewards;
  Eigen::VectorXd logProbs;  // log density of the action taken (uniform: -dim(a) log 2)
  std::vector<uint8_t> terminals, timeouts;
  std::vector<long> episode;  // index i of the episode (its reset seed is envSeed + i)
  long size() const { return static_cast<long>(rewards.size()); }
};

struct SacEvaluation {
  long envSteps = 0;
  double meanReturn = 0.0;
};

// One linear layer, float64 copies of the float32 weights (out x in, out).
struct SacLayer {
  RowMatrix weight;
  Eigen::VectorXd bias;
};

// The tanh-Gaussian actor without LibTorch: what snapshots hold and the datasets are collected
// with. Its MLP outputs [mean, log std] (log std clamped to [kSacLogStdMin, kSacLogStdMax]).
class SacPolicy {
 public:
  SacPolicy() = default;
  explicit SacPolicy(std::vector<SacLayer> layers);
  int observationDim() const;
  int actionDim() const;
  // tanh(mean): the deterministic action of evaluation.
  Eigen::VectorXd mean(const Eigen::VectorXd& observation) const;
  // tanh(mean + std * eps), eps ~ N(0, I) from `rng` (portable Box-Muller); with logProb, the
  // action's log density including the tanh correction.
  Eigen::VectorXd sample(const Eigen::VectorXd& observation, std::mt19937& rng,
                         double* logProb = nullptr) const;
  const std::vector<SacLayer>& layers() const { return layers_; }

 private:
  void meanAndLogStd(const Eigen::VectorXd& observation, Eigen::VectorXd& mean,
                     Eigen::VectorXd& logStd) const;
  std::vector<SacLayer> layers_;
};

// Snapshot files (JSON, docs/formats.md): the actor's layers plus where in training it was.
struct SacSnapshot {
  std::string robot;
  long envSteps = 0;
  double evalReturn = 0.0;
  SacConfig config;
  SacPolicy policy;
};
void saveSacSnapshot(const std::string& path, const SacSnapshot& snapshot);
// InputError naming the file and field on a bad file or another robot than expected_robot.
SacSnapshot loadSacSnapshot(const std::string& path, const std::string& expected_robot = "");

// log density of tanh(u), u ~ N(mean, exp(logStd)), at u, summed over the action's entries, per
// row: log N(u) - sum log(1 - tanh(u)^2) in SpinningUp's stable form 2 (log 2 - u - softplus(-2u)).
std::vector<double> tanhGaussianLogProb(const RowMatrix& mean, const RowMatrix& logStd,
                                        const RowMatrix& preTanh);

struct SacRunOptions {
  bool progress = true;
  std::string checkpointPath;  // written every config.checkpointEvery env steps and at the end
  // Called every config.evalEvery env steps (only there: a run cut short and resumed keeps the
  // same history); returns the evaluation's mean return (e.g. over a few episodes with
  // policy.mean), recorded in the evaluation history.
  std::function<double(long envSteps, const SacPolicy& policy)> evaluate;
};

class SacLearner {
 public:
  SacLearner(int observationDim, int actionDim, const SacConfig& config);
  ~SacLearner();
  SacLearner(const SacLearner&) = delete;
  SacLearner& operator=(const SacLearner&) = delete;

  // Env steps (and updates) until config.steps; continues a loaded checkpoint, replaying the
  // open episode's stored actions from its seed to bring the environment back to where it was.
  void run(const SacEnvironment& env, const SacRunOptions& options);

  // The losses on a given batch with given actor noise (rows of N(0, I), one per transition:
  // noise for a~ at the states and a' at the next states), without updating anything.
  SacLosses losses(const SacBatch& batch, const RowMatrix& noise, const RowMatrix& nextNoise);
  // One update on a given batch with given noise (the toy MDP tests); returns its losses.
  SacLosses update(const SacBatch& batch, const RowMatrix& noise, const RowMatrix& nextNoise);

  // The whole state (networks, targets, optimisers, log alpha, replay, RNGs, step count,
  // evaluation history), written atomically.
  void saveCheckpoint(const std::string& path) const;
  // InputError naming the file when it is not a SAC checkpoint of the same dimensions and
  // hyperparameters (config.steps, evalEvery and checkpointEvery may differ).
  void loadCheckpoint(const std::string& path);

  long envSteps() const;
  long updates() const;
  double alpha() const;
  const SacConfig& config() const;
  SacPolicy policy() const;
  const std::vector<SacEvaluation>& evaluations() const;
  SacReplay replay() const;
  // "actor", "q1", "q2", "q1_target", "q2_target": the layers, input to output.
  std::vector<SacLayer> layers(const std::string& network) const;
  // Soft Q of the first (online) critic on raw rows.
  std::vector<double> q1(const RowMatrix& states, const RowMatrix& actions) const;
  // Every parameter and buffer entry flattened (determinism checks).
  std::vector<float> allWeights() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace synil
