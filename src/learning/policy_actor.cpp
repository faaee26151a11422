// The policy's inference, plain Eigen on float32 weights: no torch in this file, so the
// allocation-free check (test/unit/test_policy_act.cpp) compiles it on its own with
// EIGEN_RUNTIME_NO_MALLOC. Reading and writing policy files (torch archives) is policy.cpp.
#include <cmath>
#include <stdexcept>

#include "synil/core/errors.h"
#include "synil/learning/policy.h"
#include "synil/learning/reward_model.h"

namespace synil {

Eigen::VectorXd policyInputScale(const NormalizationStats& stats, InputNormalization mode) {
  Eigen::VectorXd scale = Eigen::VectorXd::Ones(stats.stateDim);
  if (mode == InputNormalization::kNone) return scale;
  for (int d = 0; d < stats.stateDim; ++d)
    scale[d] = stats.std[d] < kConstantDimensionStd ? 1.0 : stats.std[d] + kPolicyInputStdEpsilon;
  return scale;
}

Eigen::VectorXd policyInputMean(const NormalizationStats& stats, InputNormalization mode) {
  if (mode == InputNormalization::kNone) return Eigen::VectorXd::Zero(stats.stateDim);
  return stats.mean.head(stats.stateDim);
}

Policy::Policy(const NormalizationStats& stats, const PolicyInfo& info, const ActorWeights& actor)
    : stats_(stats), info_(info), actor_(actor) {
  if (info_.synilVersion.empty()) info_.synilVersion = synilVersionString();
  const size_t layers = actor_.weights.size();
  if (layers == 0 || actor_.biases.size() != layers)
    throw std::invalid_argument("Policy: actor needs matching weights and biases");
  if (actor_.weights.front().cols() != info_.stateDim ||
      actor_.weights.back().rows() != info_.actionDim || stats_.stateDim != info_.stateDim ||
      stats_.actionDim != info_.actionDim || stats_.std.size() != stats_.dims())
    throw std::invalid_argument("Policy: actor, statistics and dims disagree");
  stateMean_ = policyInputMean(stats_, info_.config.inputNormalization).cast<float>();
  stateScale_ = policyInputScale(stats_, info_.config.inputNormalization).cast<float>();
  input_.resize(info_.stateDim);
  for (const FloatMatrix& w : actor_.weights) activation_.emplace_back(w.rows());
}

void Policy::act(const double* observation, double* action) {
  for (int d = 0; d < info_.stateDim; ++d)
    input_[d] = (static_cast<float>(observation[d]) - stateMean_[d]) / stateScale_[d];
  const FloatVector* x = &input_;
  const size_t layers = actor_.weights.size();
  for (size_t l = 0; l < layers; ++l) {
    FloatVector& y = activation_[l];
    y.noalias() = actor_.weights[l] * *x;
    y += actor_.biases[l];
    if (l + 1 < layers) y = y.cwiseMax(0.0f);
    x = &y;
  }
  for (int d = 0; d < info_.actionDim; ++d) action[d] = std::tanh(static_cast<double>((*x)[d]));
}

RowMatrix Policy::actBatch(const RowMatrix& observations) {
  checkCompatible(static_cast<int>(observations.cols()), info_.actionDim, "observations");
  RowMatrix actions(observations.rows(), info_.actionDim);
  for (Eigen::Index r = 0; r < observations.rows(); ++r)
    act(observations.row(r).data(), actions.row(r).data());
  return actions;
}

void Policy::checkCompatible(int stateDim, int actionDim, const std::string& what) const {
  if (stateDim == info_.stateDim && actionDim == info_.actionDim) return;
  throw InputError(what + " has state dim " + std::to_string(stateDim) + " and action dim " +
                   std::to_string(actionDim) + ", but the policy expects state dim " +
                   std::to_string(info_.stateDim) + " and action dim " +
                   std::to_string(info_.actionDim));
}

}  // namespace synil
