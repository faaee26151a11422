// SAC behaviour data for the D4RL datasets (d4rl_sac.h).
#include "synil/d4rl/d4rl_sac.h"

#include <memory>
#include <random>

namespace synil {

SacConfig defaultSacConfig(uint32_t seed, long envSteps) {
  SacConfig c;
  c.seed = seed;
  c.envSeed = kSacTrainingSeedBase + seed;
  c.steps = envSteps;
  return c;
}

SacEnvironment locomotionSacEnvironment(LocomotionTask& task) {
  SacEnvironment env;
  env.observationDim = task.spec().observation_dim;
  env.actionDim = task.spec().action_dim;
  env.reset = [&task](uint32_t seed) { return task.reset(seed); };
  env.step = [&task](const std::vector<double>& action) {
    const LocomotionStep s = task.step(action);
    SacEnvironment::Step out;
    out.observation = s.observation;
    out.reward = s.reward;
    out.terminal = s.terminal;
    out.timeout = s.timeout;
    return out;
  };
  return env;
}

Dataset sacReplayEpisodes(const SacReplay& replay, long upTo, const SacConfig& config) {
  Dataset d;
  d.stateDim = static_cast<int>(replay.states.cols());
  d.actionDim = static_cast<int>(replay.actions.cols());
  for (int i = 0; i < d.stateDim; ++i) d.stateNames.push_back("s_" + std::to_string(i));
  for (int i = 0; i < d.actionDim; ++i) d.actionNames.push_back("a_" + std::to_string(i));
  const long end = std::min(upTo, replay.size());
  for (long first = 0; first < end;) {
    long last = first;  // the episode's rows are [first, last]
    while (last + 1 < end && replay.episode[last + 1] == replay.episode[first]) ++last;
    const long T = last - first + 1;
    Episode e;
    e.name = "replay_" + std::to_string(d.episodes.size());
    e.states = replay.states.middleRows(first, T);
    e.actions = replay.actions.middleRows(first, T);
    e.rewards = replay.rewards.segment(first, T);
    e.actionLogProbs = replay.logProbs.segment(first, T);
    e.finalState = replay.nextStates.row(last);
    e.info.success = replay.terminals[last] != 0;
    e.info.seed = config.envSeed + static_cast<uint32_t>(replay.episode[first]);
    d.episodes.push_back(std::move(e));
    first = last + 1;
  }
  return d;
}

LocomotionPolicy sampledSacPolicy(const SacPolicy& policy, uint32_t seed) {
  auto gen = std::make_shared<std::mt19937>(seed);
  return [policy, gen](const Eigen::VectorXd& o) { return policy.sample(o, *gen); };
}

LocomotionSampler sampledSacSampler(const SacPolicy& policy, uint32_t seed) {
  auto gen = std::make_shared<std::mt19937>(seed);
  return [policy, gen](const Eigen::VectorXd& o, double* logProb) {
    return policy.sample(o, *gen, logProb);
  };
}

LocomotionPolicy meanSacPolicy(const SacPolicy& policy) {
  return [policy](const Eigen::VectorXd& o) { return policy.mean(o); };
}

}  // namespace synil
