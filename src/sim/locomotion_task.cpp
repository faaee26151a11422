// MuJoCo implementation of synil::LocomotionTask. The constants are the Gym v2 environments'
// (gym/envs/mujoco/{hopper,half_cheetah,walker2d}.py), which D4RL's locomotion datasets use.
#include "synil/sim/locomotion_task.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "synil/core/package_paths.h"
#include "synil/core/portable_random.h"

namespace synil {
namespace {

constexpr double kObservedVelocityLimit = 10.0;  // Gym's clip of qvel in the observation
constexpr double kHopperStateLimit = 100.0;      // Gym's healthy range of qpos[2:], qvel
constexpr double kHopperMinHeight = 0.7, kHopperMaxAngle = 0.2;
constexpr double kWalkerMinHeight = 0.8, kWalkerMaxHeight = 2.0, kWalkerMaxAngle = 1.0;
}  // namespace

struct LocomotionTask::Impl {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  std::string path;
  ~Impl() {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }
};

LocomotionTask::LocomotionTask(LocomotionRobot robot)
    : LocomotionTask(robot, sharePath(locomotionSpec(robot).mjcf_file)) {}

LocomotionTask::LocomotionTask(LocomotionRobot robot, const std::string& mjcf_path)
    : impl_(std::make_unique<Impl>()), spec_(&locomotionSpec(robot)) {
  char error[1000] = "";
  impl_->path = mjcf_path;
  impl_->m = mj_loadXML(mjcf_path.c_str(), nullptr, error, sizeof(error));
  const std::string where = spec_->name + " MJCF '" + mjcf_path + "'";
  if (!impl_->m) throw std::runtime_error("cannot load " + where + ": " + error);
  const mjModel* m = impl_->m;
  if (m->nq != spec_->nq || m->nv != spec_->nv || m->nu != spec_->action_dim) {
    throw std::runtime_error(where + ": nq, nv, nu are " + std::to_string(m->nq) + ", " +
                             std::to_string(m->nv) + ", " + std::to_string(m->nu) +
                             "; the robot needs " + std::to_string(spec_->nq) + ", " +
                             std::to_string(spec_->nv) + ", " + std::to_string(spec_->action_dim));
  }
  if (std::abs(m->opt.timestep - spec_->timestep) > 1e-12) {
    throw std::runtime_error(where + ": timestep must be " + std::to_string(spec_->timestep));
  }
  // The reward and the observation read the root joints by qpos index.
  const char* roots[3] = {"rootx", "rootz", "rooty"};
  for (int i = 0; i < 3; ++i) {
    const int j = mj_name2id(m, mjOBJ_JOINT, roots[i]);
    if (j < 0 || m->jnt_qposadr[j] != i) {
      throw std::runtime_error(where + ": joint " + roots[i] + " must be qpos[" +
                               std::to_string(i) + "]");
    }
  }
  impl_->d = mj_makeData(m);
  reset(0);
}

LocomotionTask::~LocomotionTask() = default;
LocomotionTask::LocomotionTask(LocomotionTask&&) noexcept = default;
LocomotionTask& LocomotionTask::operator=(LocomotionTask&&) noexcept = default;

double LocomotionTask::dt() const { return spec_->controlPeriod(); }

std::vector<double> LocomotionTask::reset(uint32_t seed) {
  const mjModel* m = impl_->m;
  mjData* d = impl_->d;
  mj_resetData(m, d);
  std::mt19937 gen(seed);
  const double c = spec_->reset_noise;
  for (int i = 0; i < m->nq; ++i) d->qpos[i] = m->qpos0[i] + detail::uniform(gen, -c, c);
  for (int i = 0; i < m->nv; ++i) {
    d->qvel[i] = spec_->robot == LocomotionRobot::kHalfCheetah ? c * detail::normal(gen)
                                                               : detail::uniform(gen, -c, c);
  }
  mj_forward(m, d);
  steps_ = 0;
  ended_ = false;
  return observation();
}

LocomotionStep LocomotionTask::step(const std::vector<double>& action) {
  const mjModel* m = impl_->m;
  mjData* d = impl_->d;
  if (static_cast<int>(action.size()) != spec_->action_dim) {
    throw std::invalid_argument(spec_->name + " action has " + std::to_string(action.size()) +
                                " entries; expected " + std::to_string(spec_->action_dim));
  }
  if (ended_) {
    throw std::logic_error(spec_->name + " episode ended at step " + std::to_string(steps_) +
                           "; reset() before stepping again");
  }
  LocomotionStep out;
  double sum_sq = 0.0;
  for (int i = 0; i < spec_->action_dim; ++i) {
    const double a = std::isfinite(action[i]) ? std::clamp(action[i], -1.0, 1.0) : 0.0;
    d->ctrl[i] = a;
    sum_sq += a * a;
  }
  const double x_before = d->qpos[0];
  for (int k = 0; k < spec_->frame_skip; ++k) mj_step(m, d);
  ++steps_;
  out.forward_reward = (d->qpos[0] - x_before) / dt();
  out.ctrl_cost = spec_->ctrl_cost_weight * sum_sq;
  out.healthy_reward = spec_->healthy_reward;
  out.reward = out.forward_reward + out.healthy_reward - out.ctrl_cost;
  out.terminal = spec_->terminates && !healthy();
  out.timeout = !out.terminal && steps_ >= spec_->max_episode_steps;
  ended_ = out.terminal || out.timeout;
  out.observation = observation();
  return out;
}

std::vector<double> LocomotionTask::observation() const {
  const mjModel* m = impl_->m;
  const mjData* d = impl_->d;
  std::vector<double> obs;
  obs.reserve(spec_->observation_dim);
  for (int i = 1; i < m->nq; ++i) obs.push_back(d->qpos[i]);
  for (int i = 0; i < m->nv; ++i) {
    obs.push_back(spec_->clip_observed_velocity
                      ? std::clamp(d->qvel[i], -kObservedVelocityLimit, kObservedVelocityLimit)
                      : d->qvel[i]);
  }
  return obs;
}

bool LocomotionTask::healthy() const {
  const mjModel* m = impl_->m;
  const mjData* d = impl_->d;
  for (int i = 0; i < m->nq; ++i) {
    if (!std::isfinite(d->qpos[i])) return false;
  }
  for (int i = 0; i < m->nv; ++i) {
    if (!std::isfinite(d->qvel[i])) return false;
  }
  const double height = d->qpos[1], angle = d->qpos[2];
  switch (spec_->robot) {
    case LocomotionRobot::kHopper:
      for (int i = 2; i < m->nq; ++i) {
        if (std::abs(d->qpos[i]) >= kHopperStateLimit) return false;
      }
      for (int i = 0; i < m->nv; ++i) {
        if (std::abs(d->qvel[i]) >= kHopperStateLimit) return false;
      }
      return height > kHopperMinHeight && std::abs(angle) < kHopperMaxAngle;
    case LocomotionRobot::kWalker2d:
      return height > kWalkerMinHeight && height < kWalkerMaxHeight &&
             std::abs(angle) < kWalkerMaxAngle;
    case LocomotionRobot::kHalfCheetah:
      return true;
  }
  return true;
}

std::vector<double> LocomotionTask::qpos() const {
  return std::vector<double>(impl_->d->qpos, impl_->d->qpos + impl_->m->nq);
}

std::vector<double> LocomotionTask::qvel() const {
  return std::vector<double>(impl_->d->qvel, impl_->d->qvel + impl_->m->nv);
}

void LocomotionTask::setState(const std::vector<double>& qpos, const std::vector<double>& qvel) {
  const mjModel* m = impl_->m;
  mjData* d = impl_->d;
  if (static_cast<int>(qpos.size()) != m->nq || static_cast<int>(qvel.size()) != m->nv) {
    throw std::invalid_argument(spec_->name + " state needs " + std::to_string(m->nq) +
                                " qpos and " + std::to_string(m->nv) + " qvel entries");
  }
  std::copy(qpos.begin(), qpos.end(), d->qpos);
  std::copy(qvel.begin(), qvel.end(), d->qvel);
  mj_forward(m, d);
}

}  // namespace synil
