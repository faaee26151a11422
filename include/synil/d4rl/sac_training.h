// SAC as the behaviour learner of synil_make_d4rl (docs/d4rl.md "SAC behaviour data"), and the
// behaviour of a finished SAC run rebuilt from its snapshot bundle.
#pragma once

#include "synil/d4rl/behaviour_training.h"
#include "synil/d4rl/d4rl_sac_bundle.h"

namespace synil {

// SAC for o.env_steps, resumed from o.out_dir/sac_checkpoint.pt unless o.restart, each
// evaluated snapshot saved to o.out_dir/policies/sac_*.json, the evaluations to
// o.out_dir/training.csv. Actions of the medium and expert behaviours are sampled; the replay is
// the replay buffer up to the medium snapshot. InputError if no snapshot would be evaluated.
TrainedBehaviour trainSacBehaviour(const D4rlMakeOptions& o, LocomotionRobot robot);

// The behaviour of a finished SAC run, from its bundle: no training.
TrainedBehaviour bundleBehaviour(const SacBundle& bundle, LocomotionRobot robot);

}  // namespace synil
