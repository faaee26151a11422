#include "synil/eval/locomotion_rollout.h"

#include <chrono>
#include <cmath>
#include <string>

#include "synil/core/errors.h"
#include "synil/eval/policy_rollout.h"
#include "synil/io/json_io.h"

namespace synil {

LocomotionRolloutResult rolloutPolicy(LocomotionTask& task, Policy& policy, uint32_t taskSeed) {
  const LocomotionSpec& spec = task.spec();
  policy.checkCompatible(spec.observation_dim, spec.action_dim, "the " + spec.name + " robot");
  LocomotionRolloutResult result;
  result.taskSeed = taskSeed;
  std::vector<double> obs = task.reset(taskSeed), action(spec.action_dim);
  for (;;) {
    policy.act(obs.data(), action.data());
    const LocomotionStep s = task.step(action);
    result.totalReward += s.reward;
    ++result.length;
    obs = s.observation;
    if (s.terminal || s.timeout) {
      result.terminal = s.terminal;
      break;
    }
  }
  return result;
}

LocomotionEvaluationGroup evaluatePolicy(LocomotionTask& task, Policy& policy, uint32_t group,
                                         int episodes) {
  LocomotionEvaluationGroup g;
  g.group = group;
  const auto start = std::chrono::steady_clock::now();
  double returns = 0.0, lengths = 0.0;
  for (int k = 0; k < episodes; ++k) {
    g.rollouts.push_back(rolloutPolicy(task, policy, evaluationTaskSeed(group, k)));
    returns += g.rollouts.back().totalReward;
    lengths += g.rollouts.back().length;
  }
  g.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  g.meanReturn = episodes > 0 ? returns / episodes : 0.0;
  g.meanLength = episodes > 0 ? lengths / episodes : 0.0;
  return g;
}

double normalizedScore(double totalReward, double randomReturn, double expertReturn) {
  if (!std::isfinite(randomReturn) || !std::isfinite(expertReturn) ||
      !(expertReturn > randomReturn)) {
    throw InputError("reference returns: need finite random < expert, got random " +
                     std::to_string(randomReturn) + ", expert " + std::to_string(expertReturn));
  }
  return 100.0 * (totalReward - randomReturn) / (expertReturn - randomReturn);
}

ReferenceReturns readReferenceReturns(const std::string& path, LocomotionRobot robot) {
  const nlohmann::json ref = readJsonFile(path, "reference returns");
  ReferenceReturns r;
  try {
    const std::string named = jsonField(ref, path, "robot").get<std::string>();
    if (named != locomotionSpec(robot).name)
      throw InputError(path + ": reference returns of robot '" + named + "', not '" +
                       locomotionSpec(robot).name + "'");
    r.randomReturn = jsonField(ref, path, "random_return").get<double>();
    r.expertReturn = jsonField(ref, path, "expert_return").get<double>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": " + e.what());
  }
  try {
    normalizedScore(0.0, r.randomReturn, r.expertReturn);  // checks the pair
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
  return r;
}

}  // namespace synil
