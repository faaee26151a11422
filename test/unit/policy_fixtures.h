// Policies with known actions for rollout tests (no training needed).
#pragma once

#include <vector>

#include "synil/learning/policy.h"

namespace synil {

// An actor whose hidden layer is all zero: mean action = tanh(output bias) whatever the state.
inline Policy constantPolicy(int stateDim, const std::vector<float>& preTanh) {
  const int m = static_cast<int>(preTanh.size());
  NormalizationStats stats;
  stats.stateDim = stateDim;
  stats.actionDim = m;
  stats.count = 10;
  stats.mean = Eigen::VectorXd::Zero(stateDim + m);
  stats.std = Eigen::VectorXd::Ones(stateDim + m);
  stats.scale = Eigen::VectorXd::Ones(stateDim + m);
  PolicyInfo info;
  info.stateDim = stateDim;
  info.actionDim = m;
  info.algo = "bc";
  ActorWeights actor;
  actor.weights = {FloatMatrix::Zero(4, stateDim), FloatMatrix::Zero(m, 4)};
  FloatVector b1(m);
  for (int i = 0; i < m; ++i) b1[i] = preTanh[i];
  actor.biases = {FloatVector::Zero(4), b1};
  actor.logStd = FloatVector::Zero(m);
  return Policy(stats, info, actor);
}

}  // namespace synil
