// A behaviour learner trained on one locomotion robot for its D4RL datasets (synil_make_d4rl,
// docs/d4rl.md): the run's settings, and what the learner leaves for the datasets. ARS here
// (synil_d4rl, no torch); SAC and a SAC bundle's behaviour in sac_training.h (synil_d4rl_sac).
#pragma once

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "synil/core/dataset.h"
#include "synil/d4rl/d4rl_behaviour.h"
#include "synil/learning/sac.h"

namespace synil {

// synil_make_d4rl's options (its --help says what each does).
struct D4rlMakeOptions {
  std::string robot_name, out_dir, behaviour = "ars";
  int iterations = 100, eval_every = 10, eval_episodes = 5, threads = 1;
  long transitions = 100000, replay_transitions = 0;
  long env_steps = 300000, eval_every_steps = 10000, checkpoint_every = 10000;
  long random_steps = kSacRandomSteps;
  uint32_t seed = 0;
  bool quiet = false, restart = false;
  std::string export_bundle, from_bundle;
};

// What a behaviour learner leaves for the datasets.
struct TrainedBehaviour {
  std::function<LocomotionPolicy(uint32_t seed)> medium, expert;  // seed: sampled actions
  // Stochastic behaviours: the same draws with their log densities (empty: deterministic).
  std::function<LocomotionSampler(uint32_t seed)> medium_sampler, expert_sampler;
  Dataset replay;       // everything the learner stored up to the medium snapshot
  nlohmann::json meta;  // behaviour, its parameters, the chosen snapshots
  long env_steps = 0;
};

// ARS for o.iterations, each o.eval_every-th snapshot evaluated and saved to
// o.out_dir/policies/iter_*.json, the learning curve to o.out_dir/training.csv; progress on
// stderr unless o.quiet. The best snapshot is the expert, the one closest to a third of its
// return the medium; the replay is every rollout before the medium snapshot.
TrainedBehaviour trainArsBehaviour(const D4rlMakeOptions& o, LocomotionRobot robot);

}  // namespace synil
