// Rollouts of a trained policy (IQL / BC) on a D4RL locomotion robot, in-process, and D4RL's
// normalised score (docs/d4rl.md). Seeds as the arm task's evaluation (policy_rollout.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "synil/learning/policy.h"
#include "synil/sim/locomotion_task.h"

namespace synil {

struct LocomotionRolloutResult {
  uint32_t taskSeed = 0;
  double totalReward = 0.0;  // undiscounted return
  int length = 0;            // actions taken (a fall or the 1000-step limit ends the rollout)
  bool terminal = false;     // the robot fell
};

// Throws InputError if the policy's dims are not the robot's.
LocomotionRolloutResult rolloutPolicy(LocomotionTask& task, Policy& policy, uint32_t taskSeed);

struct LocomotionEvaluationGroup {
  uint32_t group = 0;
  std::vector<LocomotionRolloutResult> rollouts;
  double meanReturn = 0.0;
  double meanLength = 0.0;
  double wallSeconds = 0.0;
};

// `episodes` rollouts with task seeds evaluationTaskSeed(group, k).
LocomotionEvaluationGroup evaluatePolicy(LocomotionTask& task, Policy& policy, uint32_t group,
                                         int episodes);

// D4RL's normalised score 100 (R - R_random) / (R_expert - R_random); InputError if the
// reference returns are not finite or not R_expert > R_random.
double normalizedScore(double totalReward, double randomReturn, double expertReturn);

// synil_make_d4rl's reference_returns.json for `robot`: InputError naming the file if it cannot
// be read, is another robot's, or its pair is not finite random < expert.
struct ReferenceReturns {
  double randomReturn = 0.0;
  double expertReturn = 0.0;
  double normalized(double totalReward) const {
    return normalizedScore(totalReward, randomReturn, expertReturn);
  }
};
ReferenceReturns readReferenceReturns(const std::string& path, LocomotionRobot robot);

}  // namespace synil
