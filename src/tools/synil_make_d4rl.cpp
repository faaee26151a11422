// synil_make_d4rl: trains a behaviour learner (ARS over linear policies, or SAC as D4RL did) on
// one locomotion robot and writes D4RL's five datasets of graded quality for it, with the
// reference returns for normalised scores.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "synil/cli/command_line.h"
#include "synil/core/duration_text.h"
#include "synil/core/errors.h"
#include "synil/core/version.h"
#include "synil/d4rl/d4rl_behaviour.h"
#include "synil/d4rl/d4rl_sac.h"
#include "synil/d4rl/d4rl_sac_bundle.h"
#include "synil/io/hdf5_io.h"
#include "synil/io/json_io.h"

namespace {

const char* kUsage =
    R"(usage: synil_make_d4rl --robot hopper|half_cheetah|walker2d --out-dir DIR
                       [--behaviour ars|sac] [--transitions N] [--eval-episodes E]
                       [--replay-transitions N] [--seed S] [--quiet]
                       ARS:  [--iterations N] [--eval-every K]
                       SAC:  [--env-steps N] [--eval-every-steps K] [--checkpoint-every C]
                             [--random-steps R] [--threads T] [--restart]
       synil_make_d4rl --robot ROBOT --out-dir RUN_DIR --export-bundle BUNDLE_DIR
       synil_make_d4rl --robot ROBOT --out-dir DIR --from-bundle BUNDLE_DIR

--behaviour ars (default, minutes): a linear policy trained with ARS V2-t (Mania et al. 2018
hyperparameters) for N iterations (default 100), evaluated every K iterations (default 10) on E
episodes (default 5), each evaluated snapshot saved to DIR/policies/iter_*.json.
--behaviour sac (hours): SAC as rlkit's (2 x 256 tanh-Gaussian actor, twin Q, learned
temperature; docs/d4rl.md) for N environment steps (default 300000), the first R (default 10000)
uniformly random, evaluated every K steps (default 10000) on E episodes with the mean action,
each evaluated snapshot saved to DIR/policies/sac_*.json. The whole learner state goes to
DIR/sac_checkpoint.pt every C steps (default 10000) and at the end; a run started again on the
same DIR resumes from it (--restart: start over). The datasets' actions are sampled from the
stochastic actor, as D4RL's.
The best snapshot is the expert; the one closest to a third of its return is the medium. Writes,
in D4RL's HDF5 schema:
  DIR/ROBOT-random.hdf5         uniform random actions, N transitions (default 100000)
  DIR/ROBOT-medium.hdf5         the medium policy, N transitions
  DIR/ROBOT-expert.hdf5         the expert policy, N transitions
  DIR/ROBOT-medium-replay.hdf5  ARS: every rollout up to the medium snapshot; SAC: every
                                transition of the replay buffer up to it, in order
  DIR/ROBOT-medium-expert.hdf5  medium then expert (2N transitions)
With --replay-transitions N the medium-replay file keeps every k-th of those episodes, about N
transitions spread over the whole run.
Writes also DIR/reference_returns.json (random and expert mean returns over 10 episodes, for
100 × (R − R_random) / (R_expert − R_random); the behaviour and its parameters), DIR/training.csv
(the learning curve).
--export-bundle BUNDLE_DIR: from the finished SAC run in --out-dir, writes the snapshot bundle
(docs/formats.md "SAC snapshot bundle": the medium and expert actors and medium-replay's seeds,
actions and log densities; megabytes, not the datasets' size).
--from-bundle BUNDLE_DIR: rebuilds the five datasets and reference_returns.json from a bundle
in minutes, without training, deterministically (the recording seeds come from the bundle's
--seed; --transitions is the bundle's).
)";

std::string fixed(double v, int digits = 1) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

struct Options {
  std::string robot_name, out_dir, behaviour = "ars";
  int iterations = 100, eval_every = 10, eval_episodes = 5, threads = 1;
  long transitions = 100000, replay_transitions = 0;
  long env_steps = 300000, eval_every_steps = 10000, checkpoint_every = 10000;
  long random_steps = synil::kSacRandomSteps;
  uint32_t seed = 0;
  bool quiet = false, restart = false;
  std::string export_bundle, from_bundle;
};

// What a behaviour learner leaves for the datasets.
struct Behaviour {
  std::function<synil::LocomotionPolicy(uint32_t seed)> medium, expert;  // seed: sampled actions
  // Stochastic behaviours: the same draws with their log densities (empty: deterministic).
  std::function<synil::LocomotionSampler(uint32_t seed)> medium_sampler, expert_sampler;
  synil::Dataset replay;  // everything the learner stored up to the medium snapshot
  nlohmann::json meta;    // behaviour, its parameters, the chosen snapshots
  long env_steps = 0;
};

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

Behaviour trainArs(const Options& o, synil::LocomotionRobot robot) {
  using namespace synil;
  const LocomotionSpec& spec = locomotionSpec(robot);
  LocomotionTask train_task(robot), eval_task(robot);
  RecordedRollouts replay;
  int iteration = 0;
  const ArsEnvironment env = locomotionEnvironment(train_task, &replay, &iteration);
  const ArsConfig config = defaultArsConfig(robot, o.seed);
  Ars ars(spec.observation_dim, spec.action_dim, config);
  std::vector<LinearPolicySnapshot> snapshots;
  std::ofstream curve(o.out_dir + "/training.csv");
  curve << "iteration,env_steps,seconds,mean_rollout_return,eval_return\n";
  const auto start = Clock::now();
  double last_print = -1e9, last_eval = 0.0;
  // Iterations get slower as episodes get longer: the ETA uses recent iterations' pace.
  double seconds_per_iteration = 0.0, previous_t = 0.0;
  const uint32_t eval_seed = 1000000 + o.seed;
  for (iteration = 0; iteration < o.iterations; ++iteration) {
    const ArsIteration it = ars.iterate(env);
    const bool evaluate = (iteration + 1) % o.eval_every == 0 || iteration + 1 == o.iterations;
    if (evaluate) {
      const LinearPolicy p = ars.policy();
      LinearPolicySnapshot s;
      s.robot = spec.name;
      s.iteration = iteration + 1;
      s.env_steps = it.env_steps;
      s.ars = config;
      s.policy = p;
      s.eval_return = meanLocomotionReturn(
          eval_task, [&p](const Eigen::VectorXd& x) { return p.act(x); }, o.eval_episodes,
          eval_seed);
      last_eval = s.eval_return;
      char name[64];
      std::snprintf(name, sizeof(name), "/policies/iter_%05d.json", s.iteration);
      saveLinearPolicy(o.out_dir + name, s);
      snapshots.push_back(s);
    }
    curve << iteration + 1 << ',' << it.env_steps << ',' << fixed(secondsSince(start), 2) << ','
          << fixed(it.mean_return, 3) << ',' << (evaluate ? fixed(last_eval, 3) : "") << '\n';
    const double t = secondsSince(start);
    const double pace = t - previous_t;
    previous_t = t;
    seconds_per_iteration = iteration == 0 ? pace : 0.9 * seconds_per_iteration + 0.1 * pace;
    if (!o.quiet && (t - last_print >= 10.0 || iteration + 1 == o.iterations)) {
      last_print = t;
      const double eta = seconds_per_iteration * (o.iterations - iteration - 1);
      std::fprintf(stderr,
                   "[synil_make_d4rl] %s ARS iteration %d/%d | %ld env steps (%.0f/s) | "
                   "rollout return %.1f | last eval %.1f | elapsed %s | ETA %s\n",
                   spec.name.c_str(), iteration + 1, o.iterations, it.env_steps,
                   it.env_steps / std::max(t, 1e-9), it.mean_return, last_eval,
                   formatDuration(t).c_str(), formatDuration(eta).c_str());
    }
  }
  const int expert = expertSnapshotIndex(snapshots);
  const int medium = mediumSnapshotIndex(snapshots, expert);
  Behaviour b;
  const LinearPolicy expert_policy = snapshots[expert].policy;
  const LinearPolicy medium_policy = snapshots[medium].policy;
  auto deterministic = [](const LinearPolicy& p) {
    return [p](uint32_t) -> LocomotionPolicy {
      return [p](const Eigen::VectorXd& x) { return p.act(x); };
    };
  };
  b.expert = deterministic(expert_policy);
  b.medium = deterministic(medium_policy);
  b.replay.stateDim = replay.data.stateDim;
  b.replay.actionDim = replay.data.actionDim;
  b.replay.stateNames = replay.data.stateNames;
  b.replay.actionNames = replay.data.actionNames;
  for (size_t i = 0; i < replay.data.episodes.size(); ++i)
    if (replay.iteration[i] < snapshots[medium].iteration)
      b.replay.episodes.push_back(replay.data.episodes[i]);
  b.meta["behaviour"] = "ars";
  b.meta["expert_snapshot"] = {{"iteration", snapshots[expert].iteration},
                               {"env_steps", snapshots[expert].env_steps}};
  b.meta["medium_snapshot"] = {{"iteration", snapshots[medium].iteration},
                               {"env_steps", snapshots[medium].env_steps}};
  b.env_steps = ars.envSteps();
  return b;
}

std::string sacSnapshotPath(const Options& o, long env_steps) {
  char name[64];
  std::snprintf(name, sizeof(name), "/policies/sac_%09ld.json", env_steps);
  return o.out_dir + name;
}

Behaviour trainSac(const Options& o, synil::LocomotionRobot robot) {
  using namespace synil;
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
    curve << e.envSteps << ',' << fixed(e.meanReturn, 3) << '\n';
  }
  const int expert = expertReturnIndex(returns);
  const int medium = mediumReturnIndex(returns, expert);
  const long expert_steps = learner.evaluations()[expert].envSteps;
  const long medium_steps = learner.evaluations()[medium].envSteps;
  const SacPolicy expert_policy =
      loadSacSnapshot(sacSnapshotPath(o, expert_steps), spec.name).policy;
  const SacPolicy medium_policy =
      loadSacSnapshot(sacSnapshotPath(o, medium_steps), spec.name).policy;
  Behaviour b;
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
Behaviour bundleBehaviour(const synil::SacBundle& bundle, synil::LocomotionRobot robot) {
  using namespace synil;
  LocomotionTask task(robot);
  Behaviour b;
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

}  // namespace

int main(int argc, char** argv) {
  using namespace synil;
  Options o;
  try {
    CommandLine args(argc, argv, kUsage, {"--quiet", "--restart"});
    while (args.next()) {
      if (args.is("--robot"))
        o.robot_name = args.value();
      else if (args.is("--out-dir"))
        o.out_dir = args.value();
      else if (args.is("--behaviour"))
        o.behaviour = args.value();
      else if (args.is("--iterations"))
        o.iterations = args.integer(1);
      else if (args.is("--transitions"))
        o.transitions = args.integer(1);
      else if (args.is("--replay-transitions"))
        o.replay_transitions = args.integer(1);
      else if (args.is("--eval-every"))
        o.eval_every = args.integer(1);
      else if (args.is("--eval-episodes"))
        o.eval_episodes = args.integer(1);
      else if (args.is("--env-steps"))
        o.env_steps = args.integer(1);
      else if (args.is("--eval-every-steps"))
        o.eval_every_steps = args.integer(1);
      else if (args.is("--checkpoint-every"))
        o.checkpoint_every = args.integer(1);
      else if (args.is("--random-steps"))
        o.random_steps = args.integer(0);
      else if (args.is("--threads"))
        o.threads = args.integer(1);
      else if (args.is("--seed"))
        o.seed = static_cast<uint32_t>(args.unsignedInteger());
      else if (args.is("--export-bundle"))
        o.export_bundle = args.value();
      else if (args.is("--from-bundle"))
        o.from_bundle = args.value();
      else if (args.is("--quiet"))
        o.quiet = true;
      else if (args.is("--restart"))
        o.restart = true;
      else
        args.unknown();
    }
    requireOption(o.robot_name, "--robot");
    requireOption(o.out_dir, "--out-dir");
    if (o.behaviour != "ars" && o.behaviour != "sac")
      throw InputError("--behaviour: '" + o.behaviour + "' is neither ars nor sac");
    LocomotionRobot robot;
    try {
      robot = locomotionRobotFromName(o.robot_name);
    } catch (const std::invalid_argument& e) {
      throw InputError(std::string("--robot: ") + e.what());
    }
    const LocomotionSpec& spec = locomotionSpec(robot);
    if (!o.export_bundle.empty()) {
      const SacBundle bundle = exportSacBundle(o.out_dir, o.replay_transitions);
      if (bundle.robot != spec.name)
        throw InputError(o.out_dir + ": a run of " + bundle.robot + ", not of " + spec.name);
      writeSacBundle(o.export_bundle, bundle);
      std::printf("%s: wrote the SAC bundle %s (%zu medium-replay episodes, %ld transitions)\n",
                  spec.name.c_str(), o.export_bundle.c_str(), bundle.replayEpisodes.size(),
                  static_cast<long>(bundle.replayActions.rows()));
      return 0;
    }
    SacBundle bundle;
    if (!o.from_bundle.empty()) {
      bundle = readSacBundle(o.from_bundle, spec.name);
      o.seed = bundle.seed;
      o.transitions = bundle.transitions;
      o.replay_transitions = 0;  // the bundle holds medium-replay as thinned
      o.behaviour = "sac";
    }
    std::filesystem::create_directories(o.out_dir + "/policies");
    const auto start = Clock::now();
    const Behaviour behaviour = !o.from_bundle.empty() ? bundleBehaviour(bundle, robot)
                                : o.behaviour == "sac" ? trainSac(o, robot)
                                                       : trainArs(o, robot);
    const double training_seconds = secondsSince(start);

    LocomotionTask eval_task(robot);
    const uint32_t eval_seed = 1000000 + o.seed, seed = o.seed;
    auto say = [&](const std::string& what) {
      if (!o.quiet)
        std::fprintf(stderr, "[synil_make_d4rl] %s: %s (elapsed %s)\n", spec.name.c_str(),
                     what.c_str(), formatDuration(secondsSince(start)).c_str());
    };
    constexpr int kReferenceEpisodes = 10;
    say("reference returns over " + std::to_string(kReferenceEpisodes) + " episodes");
    const double random_return =
        meanLocomotionReturn(eval_task, uniformRandomPolicy(spec.action_dim, seed + 7),
                             kReferenceEpisodes, eval_seed + 100);
    const double expert_return = meanLocomotionReturn(eval_task, behaviour.expert(seed + 8),
                                                      kReferenceEpisodes, eval_seed + 100);
    const double medium_return = meanLocomotionReturn(eval_task, behaviour.medium(seed + 9),
                                                      kReferenceEpisodes, eval_seed + 100);

    auto write = [&](const std::string& kind, const Dataset& d) {
      const std::string path = o.out_dir + "/" + spec.name + "-" + kind + ".hdf5";
      writeD4rlHdf5(path, d);
      say("wrote " + path + " (" + std::to_string(d.totalSteps()) + " transitions, " +
          std::to_string(d.episodes.size()) + " episodes)");
    };
    const long n = o.transitions;
    say("recording random (" + std::to_string(n) + " transitions)");
    write("random",
          collectLocomotionDataset(eval_task, uniformRandomPolicy(spec.action_dim, seed + 11), n,
                                   2000000 + seed));
    say("recording medium (" + std::to_string(n) + " transitions)");
    // A stochastic behaviour's datasets carry each action's log density (D4RL's infos).
    auto collect = [&](const auto& policy, const auto& sampler, uint32_t s, uint32_t seed0) {
      return sampler ? collectLocomotionDataset(eval_task, sampler(s), n, seed0)
                     : collectLocomotionDataset(eval_task, policy(s), n, seed0);
    };
    const Dataset medium_data =
        collect(behaviour.medium, behaviour.medium_sampler, seed + 12, 3000000 + seed);
    write("medium", medium_data);
    say("recording expert (" + std::to_string(n) + " transitions)");
    const Dataset expert_data =
        collect(behaviour.expert, behaviour.expert_sampler, seed + 13, 4000000 + seed);
    write("expert", expert_data);
    Dataset medium_expert = medium_data;
    for (const Episode& e : expert_data.episodes) medium_expert.episodes.push_back(e);
    write("medium-expert", medium_expert);
    const long replay_total = behaviour.replay.totalSteps();
    const Dataset medium_replay = thinEpisodes(behaviour.replay, o.replay_transitions);
    write("medium-replay", medium_replay);

    nlohmann::json ref = behaviour.meta;
    ref["robot"] = spec.name;
    ref["synil_version"] = kSynilVersion;
    ref["episodes"] = kReferenceEpisodes;
    ref["random_return"] = random_return;
    ref["expert_return"] = expert_return;
    ref["medium_return"] = medium_return;
    const PublishedReference published = d4rlPublishedReference(robot);
    ref["d4rl_published"] = {{"random_return", published.random_return},
                             {"expert_return", published.expert_return},
                             {"our_expert_fraction", expert_return / published.expert_return}};
    ref["transitions"] = o.transitions;
    ref["medium_replay"] = {{"transitions", medium_replay.totalSteps()},
                            {"replay_transitions", o.replay_transitions},
                            {"episodes", medium_replay.episodes.size()},
                            {"replay_transitions_before_thinning", replay_total}};
    if (!o.from_bundle.empty()) {  // the run's own counts, and where these files came from
      ref["medium_replay"] = bundle.meta.value("medium_replay", ref["medium_replay"]);
      ref["rebuilt_from_bundle"] = {{"format", "synil_sac_bundle"}, {"version", kSacBundleVersion}};
    }
    ref["training_env_steps"] = behaviour.env_steps;
    ref["training_seconds"] = training_seconds;
    writeJsonAtomically(o.out_dir + "/reference_returns.json", ref);
    std::printf("%s (%s): random %.1f, medium %.1f, expert %.1f, %ld training env steps in %s\n",
                spec.name.c_str(), o.behaviour.c_str(), random_return, medium_return, expert_return,
                behaviour.env_steps, formatDuration(training_seconds).c_str());
    return 0;
  } catch (const InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "internal error: %s\n", e.what());
    return 1;
  }
}
