// The trained actor (docs/method.md §6) as policy node and evaluator run it: raw observation in,
// the Gaussian's mean action (through tanh, so in [-1, 1]) out. Inference is plain Eigen on
// weights copied out of LibTorch, with every buffer allocated at load: act() allocates nothing.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "synil/core/normalizer.h"
#include "synil/learning/awr_diagnostics.h"
#include "synil/learning/learning_config.h"
#include "synil/learning/reward_normalization.h"

namespace synil {

using FloatMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic>;
using FloatVector = Eigen::VectorXf;

// The actor MLP: state -> hidden -> ReLU -> hidden -> ReLU -> action mean (pre-tanh).
struct ActorWeights {
  std::vector<FloatMatrix> weights;  // layer l: out x in (torch's Linear layout)
  std::vector<FloatVector> biases;
  FloatVector logStd;  // state-independent, already clipped
};

// Added to the std of every non-constant state dimension before the actor's (and critics')
// input is standardised, as CORL's IQL does (std + 1e-3): a nearly constant dimension is not
// amplified 10^3-10^6x. Constant dimensions (std < kConstantDimensionStd) stay only centred.
// The synergy scores keep their own statistics (normalizer.h) without it.
constexpr double kPolicyInputStdEpsilon = 1e-3;
// Per state dimension: std + kPolicyInputStdEpsilon, or 1 for a constant dimension; all 1 for
// InputNormalization::kNone.
Eigen::VectorXd policyInputScale(const NormalizationStats& stats,
                                 InputNormalization mode = InputNormalization::kStandardize);
// The mean subtracted first: the state mean, or 0 for InputNormalization::kNone.
Eigen::VectorXd policyInputMean(const NormalizationStats& stats,
                                InputNormalization mode = InputNormalization::kStandardize);

struct PolicyInfo {
  int stateDim = 0;
  int actionDim = 0;
  std::string algo;          // "iql" | "bc"
  std::string rewardSource;  // "synergy:PATH" | "sparse" | "dataset" | "none" (bc)
  IqlConfig config;
  uint64_t seed = 0;
  long stepsTrained = 0;
  std::string trainedOn;
  std::string synilVersion;
  RewardScaling rewardScaling;  // applied to the training reward (config.rewardNormalization)
  bool hasDiagnostics = false;  // IQL only: the weight diagnostics of the last evaluation point
  AwrDiagnostics diagnostics;
};

class Policy {
 public:
  Policy(const NormalizationStats& stats, const PolicyInfo& info, const ActorWeights& actor);

  // Mean action for one raw observation (stateDim values) into `action` (actionDim values).
  // Not thread-safe (shared workspace); allocation-free.
  void act(const double* observation, double* action);
  // Rows of raw observations -> rows of actions (convenience for tests and evaluation).
  RowMatrix actBatch(const RowMatrix& observations);

  // One file: actor weights + full [s; a] statistics + dims + hyperparameters + reward source +
  // synil version.
  void save(const std::string& path) const;
  // Throws InputError naming the file when it is missing or not a synil policy.
  static Policy load(const std::string& path);
  // A TorchScript module (normalisation baked in): forward(obs [B, stateDim], any float dtype)
  // -> mean action [B, actionDim] float32. Loadable by torch.jit.load / torch::jit::load.
  void exportTorchScript(const std::string& path) const;

  // Throws InputError naming both dims when they differ from the policy's.
  void checkCompatible(int stateDim, int actionDim, const std::string& what) const;

  int stateDim() const { return info_.stateDim; }
  int actionDim() const { return info_.actionDim; }
  const PolicyInfo& info() const { return info_; }
  const NormalizationStats& stats() const { return stats_; }
  const ActorWeights& actor() const { return actor_; }

 private:
  NormalizationStats stats_;
  PolicyInfo info_;
  ActorWeights actor_;
  FloatVector stateMean_, stateScale_;
  FloatVector input_;                    // workspace: normalised observation
  std::vector<FloatVector> activation_;  // workspace: per-layer outputs
};

}  // namespace synil
