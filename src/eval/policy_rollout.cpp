#include "synil/eval/policy_rollout.h"

#include <algorithm>
#include <chrono>

#include "synil/core/errors.h"

namespace synil {

uint32_t evaluationTaskSeed(uint32_t group, int rollout) {
  return kEvaluationSeedBase + group * kEvaluationSeedsPerGroup + static_cast<uint32_t>(rollout);
}

RolloutResult rolloutPolicy(ArmTask& task, Policy& policy, uint32_t taskSeed, int horizon) {
  policy.checkCompatible(kObservationDim, kActionDim, "the arm task");
  RolloutResult result;
  result.taskSeed = taskSeed;
  Observation obs = task.reset(taskSeed);
  result.furthestStage = task.stageIndex();
  Action action{};
  for (int t = 0; t < horizon; ++t) {
    policy.act(obs.data(), action.data());
    obs = task.step(action);
    result.length = t + 1;
    if (task.success()) {
      result.success = true;
      result.furthestStage = task.numStages();
      break;
    }
    result.furthestStage = std::max(result.furthestStage, task.stageIndex());
  }
  return result;
}

EvaluationGroup evaluatePolicy(ArmTask& task, Policy& policy, uint32_t group, int episodes,
                               int horizon) {
  EvaluationGroup g;
  g.group = group;
  const auto start = std::chrono::steady_clock::now();
  long lengths = 0;
  int successes = 0;
  g.furthestStageCounts.assign(task.numStages() + 1, 0);
  for (int k = 0; k < episodes; ++k) {
    g.rollouts.push_back(rolloutPolicy(task, policy, evaluationTaskSeed(group, k), horizon));
    successes += g.rollouts.back().success;
    lengths += g.rollouts.back().length;
    ++g.furthestStageCounts.at(g.rollouts.back().furthestStage);
  }
  g.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  g.successRate = episodes > 0 ? static_cast<double>(successes) / episodes : 0.0;
  g.meanLength = episodes > 0 ? static_cast<double>(lengths) / episodes : 0.0;
  return g;
}

}  // namespace synil
