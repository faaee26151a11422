// ARS as synil_make_d4rl's behaviour learner (behaviour_training.h).
#include "synil/d4rl/behaviour_training.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>

#include "synil/core/duration_text.h"
#include "training_text.h"

namespace synil {

std::string fixedDecimals(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

}  // namespace

TrainedBehaviour trainArsBehaviour(const D4rlMakeOptions& o, LocomotionRobot robot) {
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
    curve << iteration + 1 << ',' << it.env_steps << ',' << fixedDecimals(secondsSince(start), 2)
          << ',' << fixedDecimals(it.mean_return, 3) << ','
          << (evaluate ? fixedDecimals(last_eval, 3) : "") << '\n';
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
  TrainedBehaviour b;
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

}  // namespace synil
