// The Gym v2 constants of the D4RL locomotion robots (gym/envs/mujoco/{hopper,half_cheetah,
// walker2d}.py), which D4RL's locomotion datasets use. Header-only and MuJoCo-free, so that a
// planner can read a robot's control rate without linking the simulator (locomotion_task.h).
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace synil {

enum class LocomotionRobot { kHopper, kHalfCheetah, kWalker2d };

struct LocomotionSpec {
  LocomotionRobot robot;
  std::string name;       // "hopper", "half_cheetah", "walker2d"
  std::string mjcf_file;  // relative to the share dir, e.g. "config/mujoco/hopper.xml"
  int nq, nv, action_dim, observation_dim;  // observation = qpos[1:] then qvel
  double timestep;                          // MuJoCo timestep the MJCF must declare [s]
  int frame_skip;                           // physics steps per action
  double ctrl_cost_weight;                  // reward -= weight · Σ a²
  double healthy_reward;                    // reward += this every step (0: none)
  bool terminates;                          // episode ends when unhealthy
  bool clip_observed_velocity;              // qvel clipped to ±10 in the observation
  double reset_noise;                       // scale of the reset noise (LocomotionTask::reset)
  int max_episode_steps;                    // time limit; reaching it sets `timeout`

  double controlPeriod() const { return timestep * frame_skip; }  // one action [s]
  double controlRateHz() const { return 1.0 / controlPeriod(); }  // a dataset's sampling rate
};

inline const std::vector<LocomotionSpec>& locomotionSpecs() {
  constexpr int kEpisodeSteps = 1000;  // Gym's TimeLimit for all three
  static const std::vector<LocomotionSpec> all = {
      {LocomotionRobot::kHopper, "hopper", "config/mujoco/hopper.xml", 6, 6, 3, 11, 0.002, 4, 1e-3,
       1.0, true, true, 5e-3, kEpisodeSteps},
      {LocomotionRobot::kHalfCheetah, "half_cheetah", "config/mujoco/half_cheetah.xml", 9, 9, 6, 17,
       0.01, 5, 0.1, 0.0, false, false, 0.1, kEpisodeSteps},
      {LocomotionRobot::kWalker2d, "walker2d", "config/mujoco/walker2d.xml", 9, 9, 6, 17, 0.002, 4,
       1e-3, 1.0, true, true, 5e-3, kEpisodeSteps},
  };
  return all;
}

inline const LocomotionSpec& locomotionSpec(LocomotionRobot robot) {
  for (const LocomotionSpec& s : locomotionSpecs())
    if (s.robot == robot) return s;
  throw std::invalid_argument("unknown locomotion robot");
}

inline const std::vector<std::string>& locomotionRobotNames() {
  static const std::vector<std::string> names = {"hopper", "half_cheetah", "walker2d"};
  return names;
}

// "hopper", "half_cheetah" (also "halfcheetah", D4RL's spelling), "walker2d"; throws
// std::invalid_argument listing the names otherwise.
inline LocomotionRobot locomotionRobotFromName(const std::string& name) {
  if (name == "halfcheetah") return LocomotionRobot::kHalfCheetah;
  for (const LocomotionSpec& s : locomotionSpecs())
    if (s.name == name) return s.robot;
  throw std::invalid_argument("unknown locomotion robot '" + name +
                              "' (hopper, half_cheetah or walker2d)");
}

}  // namespace synil
