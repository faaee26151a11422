// The D4RL locomotion robots (docs/d4rl.md): planar MuJoCo 2.2 hopper, half-cheetah and biped
// walker with the Gym v2 reward, termination, reset noise and observation layout. ROS-free and
// headless; MuJoCo stays behind a pimpl as in ArmTask.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "synil/sim/locomotion_spec.h"

namespace synil {

struct LocomotionStep {
  std::vector<double> observation;  // after the step
  double reward = 0.0;              // forward_reward + healthy_reward - ctrl_cost
  double forward_reward = 0.0;      // Δx / dt of the root
  double ctrl_cost = 0.0;
  double healthy_reward = 0.0;
  bool terminal = false;  // unhealthy after the step (hopper, walker2d only): D4RL "terminals"
  bool timeout = false;   // the time limit reached without a terminal: D4RL "timeouts"
};

class LocomotionTask {
 public:
  // Loads the MJCF and checks it against the spec (nq, nv, nu, timestep, root joints); throws
  // std::runtime_error naming the file on failure.
  LocomotionTask(LocomotionRobot robot, const std::string& mjcf_path);
  // The robot's MJCF from the package's config/mujoco/.
  explicit LocomotionTask(LocomotionRobot robot);
  ~LocomotionTask();
  LocomotionTask(LocomotionTask&&) noexcept;
  LocomotionTask& operator=(LocomotionTask&&) noexcept;
  LocomotionTask(const LocomotionTask&) = delete;
  LocomotionTask& operator=(const LocomotionTask&) = delete;

  const LocomotionSpec& spec() const { return *spec_; }
  double dt() const;  // timestep × frame_skip: the control period [s]

  // The model's initial state plus noise drawn from std::mt19937(seed) with our portable
  // mapping: hopper, walker2d: qpos and qvel each + U(-c, c); half_cheetah: qpos + U(-c, c),
  // qvel + c·N(0, 1); c = spec().reset_noise. Returns the observation.
  std::vector<double> reset(uint32_t seed);

  // One control step: the action is clamped to [-1, 1] (a non-finite entry counts as 0), the
  // control cost is taken on the clamped action, then frame_skip physics steps run. Throws
  // std::invalid_argument on a wrong action size and std::logic_error after the episode ended
  // (terminal or timeout) without a reset.
  LocomotionStep step(const std::vector<double>& action);

  std::vector<double> observation() const;
  // Hopper: every state entry finite, |qpos[2:], qvel| < 100, height > 0.7, |angle| < 0.2;
  // walker2d: 0.8 < height < 2.0, |angle| < 1.0; half_cheetah: always (finite state).
  bool healthy() const;
  int stepCount() const { return steps_; }
  std::vector<double> qpos() const;
  std::vector<double> qvel() const;
  // Sets the state (sizes nq, nv) and keeps the step count: scripted tests and replays.
  void setState(const std::vector<double>& qpos, const std::vector<double>& qvel);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  const LocomotionSpec* spec_;
  int steps_ = 0;
  bool ended_ = false;
};

}  // namespace synil
