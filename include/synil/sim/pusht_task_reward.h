// Push-T's reward on a PushTTask state (sim/pusht_task.h): the coverage of pusht_coverage.h on
// the state's block pose, the reward clip(coverage / 0.95, 0, 1) and the environment's done
// (coverage > 0.95), as PushTEnv.step() computes them. In the eval layer because the coverage
// geometry is here and the sim layer may not use eval; only the sim header's types are used.
#pragma once

#include "synil/sim/pusht_coverage.h"
#include "synil/sim/pusht_task.h"

namespace synil {

struct PushTOutcome {
  double coverage = 0.0;  // area(block T ∩ goal T) / area(goal T)
  double reward = 0.0;    // clip(coverage / 0.95, 0, 1)
  bool success = false;   // coverage > 0.95, PushTEnv's done
};

// The block pose of a state (x, y, angle at indices 2, 3, 4).
PlanarPose pushTBlockPose(const PushTState& state);
PushTOutcome pushTOutcome(const PushTState& state, const PlanarPose& goal = kPushTGoalPose);

}  // namespace synil
