// Replaying recorded Push-T demonstrations on PushTTask (synil_pusht_fidelity and its test):
// open loop from the first recorded state, and one step from every recorded state. A recorded
// step t holds the state before the action and the action (demo_pusht.py records
// `info['pos_agent']`, `info['block_pose']` and the action, then calls env.step(action)), so
// state t+1 is what step t's action led to.
#pragma once

#include <string>
#include <vector>

#include "synil/core/dataset.h"
#include "synil/sim/pusht_task.h"

namespace synil {

struct PushTDemo {
  std::string name;
  long seed = -1;  // N of a name demo_N (demo_pusht.py records episode N with seed N), else -1
  std::vector<PushTState> states;
  std::vector<PushTAction> actions;
};

// The demos of a dataset whose state is (agent x, y, block x, y, angle) and action (x, y);
// InputError naming the dataset's dimensions otherwise.
std::vector<PushTDemo> pushTDemos(const Dataset& data, const std::string& source);

// What the velocities are when one step starts from a recorded state (velocities are not
// recorded). Agent: kZero (PushTEnv's reset_to_state), kFiniteDifference ((p_t - p_{t-1}) / 0.1 s)
// or kPdConsistent (the velocity the PD law over the previous control step must have ended
// with to carry the agent from p_{t-1} to p_t under action t-1; exact if the data follow the
// law). Block: kZero or kFiniteDifference (of the centre of gravity and the angle).
enum class PushTVelocitySource { kZero, kFiniteDifference, kPdConsistent };
struct PushTVelocityAssumption {
  PushTVelocitySource agent = PushTVelocitySource::kPdConsistent;
  PushTVelocitySource block = PushTVelocitySource::kFiniteDifference;
};
// The velocities at recorded step t under the assumption (zero at t = 0, as after a reset).
PushTVelocity assumedVelocity(const PushTDemo& demo, size_t t, const PushTVelocityAssumption& a,
                              const std::array<double, 2>& block_cog);

// Errors of simulated against recorded states.
struct PushTStateErrors {
  std::vector<double> block_position;  // |block xy error| [px]
  std::vector<double> block_angle;     // |angle error| wrapped to [0, pi] [rad]
  std::vector<double> agent_position;  // [px]
  void add(const PushTState& simulated, const PushTState& recorded);
  void append(const PushTStateErrors& other);
};

struct PushTOpenLoop {
  PushTStateErrors errors;  // steps 1 .. T-1 (step t's action applied T-1 times)
  PushTState final_simulated{};
  PushTState terminal_simulated{};  // after the last recorded action too (no recorded state)
};
// resetToState(first recorded state), then every recorded action in turn.
PushTOpenLoop replayOpenLoop(const PushTDemo& demo);

// From every recorded state t < T-1: setState(state t, assumed velocities), one step with
// action t, compared with state t+1.
PushTStateErrors replayOneStep(const PushTDemo& demo, const PushTVelocityAssumption& a);

// What a recorded state cannot carry besides velocities: from every state t >= 1 of the
// open-loop replay, a fresh space (no cached contact impulses) with the replay's own positions
// and velocities, one step with action t, against the replay's state t+1.
PushTStateErrors replayOneStepFromReplay(const PushTDemo& demo);

// Linear-interpolated quantile (NumPy's default) of a copy of `values`; NaN if empty.
double quantile(std::vector<double> values, double q);

}  // namespace synil
