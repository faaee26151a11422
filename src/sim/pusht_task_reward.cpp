#include "synil/sim/pusht_task_reward.h"

namespace synil {

PlanarPose pushTBlockPose(const PushTState& state) { return {state[2], state[3], state[4]}; }

PushTOutcome pushTOutcome(const PushTState& state, const PlanarPose& goal) {
  PushTOutcome out;
  out.coverage = pushTCoverage(pushTBlockPose(state), goal);
  out.reward = pushTReward(out.coverage);
  out.success = out.coverage > kPushTSuccessCoverage;
  return out;
}

}  // namespace synil
