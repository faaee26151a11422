// SAC as synil_make_d4rl's behaviour learner, and a SAC bundle's behaviour (sac_training.h).
#include "synil/d4rl/sac_training.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

#include "synil/core/errors.h"
#include "training_text.h"

namespace synil {
namespace {

std::string sacSnapshotPath(const D4rlMakeOptions& o, long env_steps) {
  char name[64];
  std::snprintf(name, sizeof(name), "/policies/sac_%09ld.json", env_steps);
  return o.out_dir + name;
}

}  // namespace

TrainedBehaviour trainSacBehaviour(const D4rlMakeOptions& o, LocomotionRobot robot) {
  const LocomotionSpec& spec = locomotionSpec(robot);
  LocomotionTask train_task(robot), eval_task(robot);
  SacConfig config = defaultSacConfig(o.seed, o.env_steps);
  config.evalEvery = o.eval_every_steps;
  config.checkpointEvery = o.checkpoint_every;
  config.randomSteps = o.random_steps;
  config.threads = o.threads;
  if (o.env_steps < o.eval_every_steps)
    throw InputError("--env-steps " + std::to_string(o.env_steps) +
                     " is below --eval-every-steps " + std::to_string(o.eval_every_steps) +
                     ": no snapshot would be evaluated");
  SacLearner learner(spec.observation_dim, spec.action_dim, config);
  const std::string checkpoint = o.out_dir + "/sac_checkpoint.pt";
  if (!o.restart && std::filesystem::exists(checkpoint)) {
    learner.loadCheckpoint(checkpoint);
    if (!o.quiet)
      std::fprintf(stderr, "[synil_make_d4rl] %s SAC resumed from %s at env step %ld of %ld\n",
                   spec.name.c_str(), checkpoint.c_str(), learner.envSteps(), config.steps);
  }
  const uint32_t eval_seed = 1000000 + o.seed;
  SacRunOptions run;
  run.progress = !o.quiet;
  run.checkpointPath = checkpoint;
  run.evaluate = [&](long env_steps, const SacPolicy& policy) {
    SacSnapshot s;
    s.robot = spec.name;
    s.envSteps = env_steps;
    s.config = config;
    s.policy = policy;
    s.evalReturn =
        meanLocomotionReturn(eval_task, meanSacPolicy(policy), o.eval_episodes, eval_seed);
    saveSacSnapshot(sacSnapshotPath(o, env_steps), s);
    return s.evalReturn;
  };
  learner.run(locomotionSacEnvironment(train_task), run);

  std::vector<double> returns;
  std::ofstream curve(o.out_dir + "/training.csv");
  curve << "env_steps,eval_return\n";
  for (const SacEvaluation& e : learner.evaluations()) {
    returns.push_back(e.meanReturn);
    curve << e.envSteps << ',' << fixedDecimals(e.meanReturn, 3) << '\n';
  }
  const int expert = expertReturnIndex(returns);
  const int medium = mediumReturnIndex(returns, expert);
  const long expert_steps = learner.evaluations()[expert].envSteps;
  const long medium_steps = learner.evaluations()[medium].envSteps;
  const SacPolicy expert_policy =
      loadSacSnapshot(sacSnapshotPath(o, expert_steps), spec.name).policy;
  const SacPolicy medium_policy =
      loadSacSnapshot(sacSnapshotPath(o, medium_steps), spec.name).policy;
  TrainedBehaviour b;
  b.expert = [expert_policy](uint32_t seed) { return sampledSacPolicy(expert_policy, seed); };
  b.medium = [medium_policy](uint32_t seed) { return sampledSacPolicy(medium_policy, seed); };
  b.expert_sampler = [expert_policy](uint32_t seed) {
    return sampledSacSampler(expert_policy, seed);
  };
  b.medium_sampler = [medium_policy](uint32_t seed) {
    return sampledSacSampler(medium_policy, seed);
  };
  b.replay = sacReplayEpisodes(learner.replay(), medium_steps, config);
  b.meta["behaviour"] = "sac";
  b.meta["sac"] = {{"env_steps", config.steps},
                   {"random_steps", config.randomSteps},
                   {"hidden", config.hidden},
                   {"hidden_layers", 2},
                   {"lr", config.lr},
                   {"batch", config.batch},
                   {"gamma", config.gamma},
                   {"polyak", config.polyak},
                   {"target_entropy", -spec.action_dim},
                   {"updates_per_env_step", 1},
                   {"eval_every", config.evalEvery},
                   {"seed", config.seed},
                   {"env_seed", config.envSeed},
                   {"actions", "sampled"}};
  b.meta["expert_snapshot"] = {{"env_steps", expert_steps}, {"eval_return", returns[expert]}};
  b.meta["medium_snapshot"] = {{"env_steps", medium_steps}, {"eval_return", returns[medium]}};
  b.env_steps = learner.envSteps();
  return b;
}

// The behaviour of a finished SAC run, from its bundle: no training.
TrainedBehaviour bundleBehaviour(const SacBundle& bundle, LocomotionRobot robot) {
  LocomotionTask task(robot);
  TrainedBehaviour b;
  const SacPolicy expert = bundle.expert.policy, medium = bundle.medium.policy;
  b.expert = [expert](uint32_t seed) { return sampledSacPolicy(expert, seed); };
  b.medium = [medium](uint32_t seed) { return sampledSacPolicy(medium, seed); };
  b.expert_sampler = [expert](uint32_t seed) { return sampledSacSampler(expert, seed); };
  b.medium_sampler = [medium](uint32_t seed) { return sampledSacSampler(medium, seed); };
  b.replay = resimulateSacReplay(task, bundle);
  for (const char* key : {"behaviour", "sac", "expert_snapshot", "medium_snapshot"})
    if (bundle.meta.contains(key)) b.meta[key] = bundle.meta[key];
  b.env_steps = bundle.meta.value("training_env_steps", 0L);
  return b;
}

}  // namespace synil
