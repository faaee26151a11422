#include "pusht_replay.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "synil/core/errors.h"

namespace synil {

using namespace pusht;

std::vector<PushTDemo> pushTDemos(const Dataset& data, const std::string& source) {
  if (data.stateDim != kStateDim || data.actionDim != kActionDim)
    throw InputError(source + ": state " + std::to_string(data.stateDim) + " and action " +
                     std::to_string(data.actionDim) +
                     " columns; Push-T has 5 (agent x, y; block x, y, angle) and 2 (target x, y)");
  std::vector<PushTDemo> out;
  for (const Episode& e : data.episodes) {
    PushTDemo d;
    d.name = e.name;
    if (e.name.rfind("demo_", 0) == 0) {
      char* end = nullptr;
      const long n = std::strtol(e.name.c_str() + 5, &end, 10);
      if (end != e.name.c_str() + 5 && *end == '\0' && n >= 0) d.seed = n;
    }
    for (long t = 0; t < e.steps(); ++t) {
      PushTState s;
      for (int k = 0; k < kStateDim; ++k) s[k] = e.states(t, k);
      d.states.push_back(s);
      d.actions.push_back({e.actions(t, 0), e.actions(t, 1)});
    }
    if (d.states.size() < 2)
      throw InputError(source + ": episode " + e.name + " has " + std::to_string(e.steps()) +
                       " step(s); a replay needs at least 2");
    out.push_back(std::move(d));
  }
  return out;
}

namespace {

constexpr double kControlDt = 1.0 / kControlHz;

double wrapAngle(double a) { return std::remainder(a, 2 * M_PI); }

// One axis of the agent alone over one control step (the agent is kinematic: contacts never
// move it), the recurrence of PushTTask::step.
void agentAxis(double& x, double& v, double target) {
  for (int i = 0; i < kSubsteps; ++i) {
    v = v + (kKp * (target - x) + kKv * (0.0 - v)) * kPhysicsDt;
    x = x + v * kPhysicsDt;
  }
}

// The velocity at the end of control step t-1 that the PD law implies, given p_{t-1}, p_t and
// action t-1: the end position is linear in the unknown start velocity.
double pdConsistentVelocity(double x_prev, double x_now, double target) {
  double x0 = x_prev, v0 = 0.0, x1 = x_prev, v1 = 1.0;
  agentAxis(x0, v0, target);
  agentAxis(x1, v1, target);
  const double start_v = (x_now - x0) / (x1 - x0);
  return v0 + start_v * (v1 - v0);
}

std::array<double, 2> cogWorld(const PushTState& s, const std::array<double, 2>& cog) {
  const double c = std::cos(s[4]), sn = std::sin(s[4]);
  return {s[2] + c * cog[0] - sn * cog[1], s[3] + sn * cog[0] + c * cog[1]};
}

}  // namespace

PushTVelocity assumedVelocity(const PushTDemo& demo, size_t t, const PushTVelocityAssumption& a,
                              const std::array<double, 2>& block_cog) {
  PushTVelocity v;
  if (t == 0) return v;
  const PushTState& prev = demo.states[t - 1];
  const PushTState& now = demo.states[t];
  if (a.agent == PushTVelocitySource::kFiniteDifference) {
    v.agent_vx = (now[0] - prev[0]) / kControlDt;
    v.agent_vy = (now[1] - prev[1]) / kControlDt;
  } else if (a.agent == PushTVelocitySource::kPdConsistent) {
    v.agent_vx = pdConsistentVelocity(prev[0], now[0], demo.actions[t - 1][0]);
    v.agent_vy = pdConsistentVelocity(prev[1], now[1], demo.actions[t - 1][1]);
  }
  if (a.block != PushTVelocitySource::kZero) {
    const auto c0 = cogWorld(prev, block_cog), c1 = cogWorld(now, block_cog);
    v.block_vx = (c1[0] - c0[0]) / kControlDt;
    v.block_vy = (c1[1] - c0[1]) / kControlDt;
    v.block_w = (now[4] - prev[4]) / kControlDt;
  }
  return v;
}

void PushTStateErrors::add(const PushTState& sim, const PushTState& rec) {
  block_position.push_back(std::hypot(sim[2] - rec[2], sim[3] - rec[3]));
  block_angle.push_back(std::abs(wrapAngle(sim[4] - rec[4])));
  agent_position.push_back(std::hypot(sim[0] - rec[0], sim[1] - rec[1]));
}

void PushTStateErrors::append(const PushTStateErrors& o) {
  block_position.insert(block_position.end(), o.block_position.begin(), o.block_position.end());
  block_angle.insert(block_angle.end(), o.block_angle.begin(), o.block_angle.end());
  agent_position.insert(agent_position.end(), o.agent_position.begin(), o.agent_position.end());
}

PushTOpenLoop replayOpenLoop(const PushTDemo& demo) {
  PushTOpenLoop out;
  PushTTask task;
  task.resetToState(demo.states[0]);
  for (size_t t = 0; t + 1 < demo.states.size(); ++t) {
    task.step(demo.actions[t]);
    out.errors.add(task.state(), demo.states[t + 1]);
  }
  out.final_simulated = task.state();
  task.step(demo.actions.back());
  out.terminal_simulated = task.state();
  return out;
}

PushTStateErrors replayOneStep(const PushTDemo& demo, const PushTVelocityAssumption& a) {
  PushTStateErrors out;
  PushTTask task;
  const auto cog = task.blockCenterOfGravity();
  for (size_t t = 0; t + 1 < demo.states.size(); ++t) {
    // The first recorded state is a reset's: zero velocities and _set_state's physics step.
    if (t == 0)
      task.resetToState(demo.states[0]);
    else
      task.setState(demo.states[t], assumedVelocity(demo, t, a, cog));
    task.step(demo.actions[t]);
    out.add(task.state(), demo.states[t + 1]);
  }
  return out;
}

PushTStateErrors replayOneStepFromReplay(const PushTDemo& demo) {
  PushTStateErrors out;
  PushTTask replay, fresh;
  replay.resetToState(demo.states[0]);
  replay.step(demo.actions[0]);
  for (size_t t = 1; t + 1 < demo.states.size(); ++t) {
    fresh.setState(replay.state(), replay.velocity());
    fresh.step(demo.actions[t]);
    replay.step(demo.actions[t]);
    out.add(fresh.state(), replay.state());
  }
  return out;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

}  // namespace synil
