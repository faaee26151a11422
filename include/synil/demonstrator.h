// Scripted operators for the arm task: seeded stochastic controllers over the task stages whose
// skill shows in their motion (smoothness, directness, tremor, hesitation, overshoot, failed
// grasps), standing in for Robomimic's multi-human operators (docs/architecture.md).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "synil/arm_task.h"

namespace synil {

// Motor-behaviour parameters of one operator (config/operators.yaml). Distances in m, times in
// control steps (50 ms) unless named otherwise.
struct OperatorParams {
  std::string name;
  std::string tier;                  // "better" | "okay" | "worse"; metadata for evaluation only
  uint32_t seed_offset = 0;          // decorrelates operators that run the same task seeds
  double peak_speed = 0.4;           // peak eef speed of a minimum-jerk movement [m/s]
  int submovements = 1;              // a movement is split into this many stop-and-go pieces
  int pause_min = 0, pause_max = 0;  // pause between pieces
  double hesitation_prob = 0.0;      // chance per movement of pausing before it
  int hesitation_min = 0, hesitation_max = 0;
  double tremor_amplitude = 0.0;  // std of band-limited positional tremor
  double tremor_freq_hz = 5.0;    // centre and width of the tremor band (20 Hz sampling)
  double tremor_bandwidth_hz = 2.0;
  double rot_tremor = 0.0;       // std of orientation tremor [rad]
  double overshoot = 0.0;        // lateral overshoot as a fraction of the move, then corrected
  double curvature = 0.0;        // sideways bow of the path as a fraction of its length
  double aim_error = 0.0;        // std of the grasp aim point in x and y
  double grasp_fail_prob = 0.0;  // chance an attempt closes too high and misses the can
  int max_failed_grasps = 2;     // deliberate misses per episode at most
  int grip_close_steps = 6;      // steps spent closing before lifting
  int release_steps = 4;
};

// Loads all operators from YAML (a top-level `operators:` map keyed by name). Throws
// synil::InputError naming the file and the field on a missing or invalid entry.
std::vector<OperatorParams> loadOperatorParams(const std::string& yaml_path);
// The entry named `name`; throws InputError listing the known names if absent.
const OperatorParams& findOperator(const std::vector<OperatorParams>& all, const std::string& name);
// The six Robomimic MH operator names, better first.
const std::vector<std::string>& operatorNames();

class ScriptedOperator {
 public:
  explicit ScriptedOperator(OperatorParams params);
  ~ScriptedOperator();
  ScriptedOperator(ScriptedOperator&&) noexcept;
  ScriptedOperator& operator=(ScriptedOperator&&) noexcept;

  // Start a new attempt; the operator's randomness is a function of (episode seed, seed_offset).
  void reset(uint32_t episode_seed);
  // The action for this observation (call once per control step).
  Action act(const Observation& obs);

  const OperatorParams& params() const;
  const std::string& name() const { return params().name; }
  int failedGrasps() const;  // attempts that closed on nothing or dropped the can
  std::string stageName() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct EpisodeRecord {
  std::string operator_name;
  std::string tier;
  uint32_t seed = 0;
  std::vector<Observation> observations;  // observations[t] is what actions[t] was applied to
  std::vector<Action> actions;
  std::vector<double> dense_progress;  // denseProgress() after actions[t]
  std::vector<double> sparse_rewards;  // sparseReward() after actions[t]
  Observation final_observation{};     // after the last action
  bool success = false;
  int length = 0;  // actions taken
  int failed_grasps = 0;
  int sim_warnings = 0;  // ArmTask::simulationWarnings() at the end; 0 in a sound episode
};

// One attempt: reset task and operator with `seed`, act until success() or max_steps.
EpisodeRecord runEpisode(ArmTask& task, ScriptedOperator& op, uint32_t seed, int max_steps);

// Motion statistics over the eef positions of an episode (observations plus the final one).
// Mean squared jerk: third finite difference / dt^3, squared norm, mean [m^2/s^6].
double meanSquaredJerk(const EpisodeRecord& episode);
double eefPathLength(const EpisodeRecord& episode);  // [m]

}  // namespace synil
