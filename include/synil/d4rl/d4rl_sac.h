// SAC behaviour data for the D4RL locomotion datasets (docs/d4rl.md, "SAC behaviour data"): the
// robot as SAC's environment, the learner's replay buffer as episodes (medium-replay), and the
// stochastic actor as a behaviour whose actions are sampled, as D4RL's collect_data.py did.
#pragma once

#include <cstdint>

#include "synil/d4rl/d4rl_behaviour.h"
#include "synil/learning/sac.h"

namespace synil {

// rlkit's constants (sac.h) with the robot's episode seeds kept apart from the datasets':
// episode i of the run resets with kSacTrainingSeedBase + seed + i.
constexpr uint32_t kSacTrainingSeedBase = 5000000;
SacConfig defaultSacConfig(uint32_t seed, long envSteps);

// The task as SAC sees it: a fall is a terminal, the time limit a timeout.
SacEnvironment locomotionSacEnvironment(LocomotionTask& task);

// Transitions [0, upTo) of the replay as episodes in run order, each with its reset seed, its
// terminal flag (info.success) and its last next state; an episode open at upTo is cut there
// (neither terminal nor timeout, as D4RL's last episode). actionLogProbs: the replay's.
Dataset sacReplayEpisodes(const SacReplay& replay, long upTo, const SacConfig& config);

// Actions sampled from the tanh-Gaussian (std::mt19937(seed), portable draws).
LocomotionPolicy sampledSacPolicy(const SacPolicy& policy, uint32_t seed);
// The same draws with each action's log density (the recorded datasets' action_log_probs).
LocomotionSampler sampledSacSampler(const SacPolicy& policy, uint32_t seed);
// The deterministic action tanh(mean) (the evaluations that pick the snapshots).
LocomotionPolicy meanSacPolicy(const SacPolicy& policy);

}  // namespace synil
