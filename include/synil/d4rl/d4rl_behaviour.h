// D4RL-style behaviour data for the locomotion robots (docs/d4rl.md): ARS trained on a
// LocomotionTask with its rollouts recorded (the learner's replay), snapshots of graded quality,
// and datasets collected from a policy. Built on LocomotionTask (sim) and Ars (learning).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "synil/core/dataset.h"
#include "synil/learning/ars.h"
#include "synil/sim/locomotion_task.h"

namespace synil {

// ARS V2-t hyperparameters of Mania et al. 2018 (their table of tuned values for the v1 Gym
// robots): hopper N 8, b 4, α 0.01, ν 0.025; half_cheetah N 32, b 4, α 0.02, ν 0.03; walker2d
// N 40, b 30, α 0.03, ν 0.025. The survival bonus (1) is shifted out of the training reward of
// hopper and walker2d, as theirs.
ArsConfig defaultArsConfig(LocomotionRobot robot, uint32_t seed);

// D4RL's published reference returns of the Gym robot (d4rl/infos.py REF_MIN_SCORE and
// REF_MAX_SCORE): random and expert, for comparison with ours (never used to choose anything).
struct PublishedReference {
  double random_return;
  double expert_return;
};
PublishedReference d4rlPublishedReference(LocomotionRobot robot);

// Every transition the learner's rollouts made, episode by episode, each tagged with the ARS
// iteration (0-based) it was collected in.
struct RecordedRollouts {
  Dataset data;
  std::vector<int> iteration;  // per episode of data
};

// The task as ARS's environment. With `record`, every rollout is appended to it, tagged with
// *current_iteration. Episodes carry rewards, info.success = terminal (D4RL's terminals), seed.
ArsEnvironment locomotionEnvironment(LocomotionTask& task, RecordedRollouts* record = nullptr,
                                     const int* current_iteration = nullptr);

using LocomotionPolicy = std::function<Eigen::VectorXd(const Eigen::VectorXd& observation)>;
// Uniform actions in [-1, 1]^m from std::mt19937(seed) (portable draws): the random behaviour.
LocomotionPolicy uniformRandomPolicy(int action_dim, uint32_t seed);

// Episodes from reset(seed0), reset(seed0 + 1), … until exactly `transitions` steps; the last
// episode is cut at the budget (neither terminal nor timeout, as D4RL's last episode).
Dataset collectLocomotionDataset(LocomotionTask& task, const LocomotionPolicy& policy,
                                 long transitions, uint32_t seed0);
// A stochastic behaviour that also gives the log density of the action it returns.
using LocomotionSampler =
    std::function<Eigen::VectorXd(const Eigen::VectorXd& observation, double* logProb)>;
// As above, with each action's log density in Episode::actionLogProbs (D4RL's
// infos/action_log_probs).
Dataset collectLocomotionDataset(LocomotionTask& task, const LocomotionSampler& sampler,
                                 long transitions, uint32_t seed0);
// Every k-th episode (k = ceil(total transitions / target), from the first), so that about
// `target` transitions remain, spread evenly over the data's order (the learner's replay keeps
// its early and late rollouts alike). target <= 0 or a dataset within it: unchanged.
Dataset thinEpisodes(const Dataset& data, long target);
// Mean undiscounted return over `episodes` full episodes from reset(seed0 + i).
double meanLocomotionReturn(LocomotionTask& task, const LocomotionPolicy& policy, int episodes,
                            uint32_t seed0);

// A saved linear policy: weights, observation filter, the robot, training point and ARS
// hyperparameters, synil version (docs/formats.md).
struct LinearPolicySnapshot {
  std::string robot;
  int iteration = 0;
  long env_steps = 0;
  double eval_return = 0.0;
  ArsConfig ars;
  LinearPolicy policy;
};
void saveLinearPolicy(const std::string& path, const LinearPolicySnapshot& snapshot);
// InputError naming the file and field on a missing field, wrong sizes, or another robot than
// `expected_robot` (if not empty).
LinearPolicySnapshot loadLinearPolicy(const std::string& path,
                                      const std::string& expected_robot = "");

// The same choices on the snapshots' evaluation returns, in training order (any learner).
int expertReturnIndex(const std::vector<double>& returns);
int mediumReturnIndex(const std::vector<double>& returns, int expert_index);

// The snapshot chosen as "medium": among those at or before the expert's, the one whose
// evaluation return is closest to a third of the expert's (D4RL's medium ≈ 1/3 expert).
int mediumSnapshotIndex(const std::vector<LinearPolicySnapshot>& snapshots, int expert_index);
// The expert: the best evaluation return (the first on ties).
int expertSnapshotIndex(const std::vector<LinearPolicySnapshot>& snapshots);

}  // namespace synil
