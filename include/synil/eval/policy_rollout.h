// Rollouts of a trained policy on the built-in arm task, in-process (synil_evaluate, the
// pipeline's periodic evaluation). The ROS path (policy node + arm bridge) runs the same actor
// on the same sim code and must reach the same outcome for the same seed.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "synil/learning/policy.h"
#include "synil/sim/arm_task.h"

namespace synil {

// Task seeds of evaluation group g, rollout k: far from the seeds demonstrations are collected
// with (0, 1, 2, ...), so a policy is never evaluated on a scene it was trained on.
constexpr uint32_t kEvaluationSeedBase = 1000000;
constexpr uint32_t kEvaluationSeedsPerGroup = 10000;
uint32_t evaluationTaskSeed(uint32_t group, int rollout);

struct RolloutResult {
  uint32_t taskSeed = 0;
  bool success = false;
  int length = 0;  // actions taken (success ends the rollout)
  // The highest ArmTask::stageIndex() seen, numStages() on success: where a failed rollout
  // got stuck (a dropped object can fall back to an earlier stage; this keeps the furthest).
  int furthestStage = 0;
};

// Throws InputError if the policy's dims are not the arm task's.
RolloutResult rolloutPolicy(ArmTask& task, Policy& policy, uint32_t taskSeed, int horizon);

struct EvaluationGroup {
  uint32_t group = 0;
  std::vector<RolloutResult> rollouts;
  double successRate = 0.0;
  double meanLength = 0.0;
  double wallSeconds = 0.0;
  // furthestStageCounts[s]: rollouts whose furthest stage was s; numStages() + 1 entries, the
  // last one the successes.
  std::vector<int> furthestStageCounts;
};

EvaluationGroup evaluatePolicy(ArmTask& task, Policy& policy, uint32_t group, int episodes,
                               int horizon);

}  // namespace synil
