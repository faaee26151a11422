// Behaviour data for the D4RL locomotion datasets (d4rl_behaviour.h).
#include "synil/d4rl/d4rl_behaviour.h"

#include <cmath>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>

#include "synil/core/errors.h"
#include "synil/core/portable_random.h"
#include "synil/core/version.h"
#include "synil/io/json_io.h"

namespace synil {
namespace {

// Growing buffers of one episode (row-major), turned into an Episode when it ends.
struct EpisodeBuffer {
  std::vector<double> states, actions, rewards, log_probs;
  std::vector<double> final_state;
  bool open = false, terminal = false;
  uint32_t seed = 0;
};

Episode toEpisode(const EpisodeBuffer& b, int k, int m, const std::string& name) {
  Episode e;
  const long T = static_cast<long>(b.rewards.size());
  e.name = name;
  e.states = Eigen::Map<const RowMatrix>(b.states.data(), T, k);
  e.actions = Eigen::Map<const RowMatrix>(b.actions.data(), T, m);
  e.rewards = Eigen::Map<const Eigen::VectorXd>(b.rewards.data(), T);
  if (static_cast<long>(b.log_probs.size()) == T)
    e.actionLogProbs = Eigen::Map<const Eigen::VectorXd>(b.log_probs.data(), T);
  if (!b.final_state.empty())
    e.finalState = Eigen::Map<const Eigen::RowVectorXd>(b.final_state.data(), k);
  e.info.success = b.terminal;
  e.info.seed = b.seed;
  return e;
}

void nameColumns(Dataset& d) {
  for (int i = 0; i < d.stateDim; ++i) d.stateNames.push_back("s_" + std::to_string(i));
  for (int i = 0; i < d.actionDim; ++i) d.actionNames.push_back("a_" + std::to_string(i));
}

Eigen::VectorXd toEigen(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<long>(v.size()));
}

std::vector<double> toStd(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

}  // namespace

PublishedReference d4rlPublishedReference(LocomotionRobot robot) {
  switch (robot) {
    case LocomotionRobot::kHopper:
      return {-20.272305, 3234.3};
    case LocomotionRobot::kHalfCheetah:
      return {-280.178953, 12135.0};
    case LocomotionRobot::kWalker2d:
      return {1.629008, 4592.3};
  }
  return {0.0, 0.0};
}

ArsConfig defaultArsConfig(LocomotionRobot robot, uint32_t seed) {
  ArsConfig c;
  c.seed = seed;
  c.max_episode_steps = locomotionSpec(robot).max_episode_steps;
  switch (robot) {
    case LocomotionRobot::kHopper:
      c.directions = 8, c.top_directions = 4, c.step_size = 0.01, c.noise = 0.025;
      c.reward_shift = 1.0;
      break;
    case LocomotionRobot::kHalfCheetah:
      c.directions = 32, c.top_directions = 4, c.step_size = 0.02, c.noise = 0.03;
      c.reward_shift = 0.0;
      break;
    case LocomotionRobot::kWalker2d:
      c.directions = 40, c.top_directions = 30, c.step_size = 0.03, c.noise = 0.025;
      c.reward_shift = 1.0;
      break;
  }
  return c;
}

ArsEnvironment locomotionEnvironment(LocomotionTask& task, RecordedRollouts* record,
                                     const int* current_iteration) {
  const int k = task.spec().observation_dim, m = task.spec().action_dim;
  auto buffer = std::make_shared<EpisodeBuffer>();
  // An episode is stored when the learner ends the rollout (end_episode) or, failing that, at
  // the next reset; a cut episode's last observation row is its final state.
  auto flush = [record, buffer, k, m, current_iteration]() {
    if (!record || !buffer->open) return;
    const size_t T = buffer->rewards.size();
    if (T > 0) {
      if (buffer->states.size() == (T + 1) * k) {
        buffer->final_state.assign(buffer->states.end() - k, buffer->states.end());
        buffer->states.resize(T * k);
      }
      if (record->data.episodes.empty()) {
        record->data.stateDim = k;
        record->data.actionDim = m;
        nameColumns(record->data);
      }
      record->data.episodes.push_back(
          toEpisode(*buffer, k, m, "rollout_" + std::to_string(record->data.episodes.size())));
      record->iteration.push_back(current_iteration ? *current_iteration : 0);
    }
    *buffer = EpisodeBuffer();
  };
  ArsEnvironment env;
  env.observation_dim = k;
  env.action_dim = m;
  env.reset = [&task, buffer, flush, record](uint32_t seed) {
    flush();
    const Eigen::VectorXd obs = toEigen(task.reset(seed));
    if (record) {
      buffer->open = true;
      buffer->seed = seed;
      buffer->states.assign(obs.data(), obs.data() + obs.size());
    }
    return obs;
  };
  env.step = [&task, buffer, flush, record, m](const Eigen::VectorXd& a) {
    std::vector<double> action(m);
    for (int i = 0; i < m; ++i)
      action[i] = std::isfinite(a[i]) ? std::max(-1.0, std::min(1.0, a[i])) : 0.0;
    const LocomotionStep s = task.step(action);
    ArsEnvironment::Step out;
    out.observation = toEigen(s.observation);
    out.reward = s.reward;
    out.done = s.terminal || s.timeout;
    if (record && buffer->open) {
      buffer->actions.insert(buffer->actions.end(), action.begin(), action.end());
      buffer->rewards.push_back(s.reward);
      buffer->terminal = s.terminal;
      buffer->states.insert(buffer->states.end(), s.observation.begin(), s.observation.end());
    }
    return out;
  };
  env.end_episode = flush;
  return env;
}

LocomotionPolicy uniformRandomPolicy(int action_dim, uint32_t seed) {
  auto gen = std::make_shared<std::mt19937>(seed);
  return [gen, action_dim](const Eigen::VectorXd&) {
    Eigen::VectorXd a(action_dim);
    for (int i = 0; i < action_dim; ++i) a[i] = detail::uniform(*gen, -1.0, 1.0);
    return a;
  };
}

namespace {

// policy, or sampler with the log densities recorded.
Dataset collect(LocomotionTask& task, const LocomotionPolicy* policy,
                const LocomotionSampler* sampler, long transitions, uint32_t seed0) {
  const int k = task.spec().observation_dim, m = task.spec().action_dim;
  Dataset d;
  d.stateDim = k;
  d.actionDim = m;
  nameColumns(d);
  long total = 0;
  for (uint32_t seed = seed0; total < transitions; ++seed) {
    EpisodeBuffer b;
    b.seed = seed;
    std::vector<double> obs = task.reset(seed);
    while (total < transitions) {
      b.states.insert(b.states.end(), obs.begin(), obs.end());
      double log_prob = 0.0;
      const Eigen::VectorXd a =
          policy ? (*policy)(toEigen(obs)) : (*sampler)(toEigen(obs), &log_prob);
      if (sampler) b.log_probs.push_back(log_prob);
      std::vector<double> action(m);
      for (int i = 0; i < m; ++i)
        action[i] = std::isfinite(a[i]) ? std::max(-1.0, std::min(1.0, a[i])) : 0.0;
      const LocomotionStep s = task.step(action);
      b.actions.insert(b.actions.end(), action.begin(), action.end());
      b.rewards.push_back(s.reward);
      ++total;
      obs = s.observation;
      if (s.terminal || s.timeout) {
        b.terminal = s.terminal;
        break;
      }
    }
    b.final_state = obs;
    d.episodes.push_back(toEpisode(b, k, m, "episode_" + std::to_string(d.episodes.size())));
  }
  return d;
}

}  // namespace

Dataset collectLocomotionDataset(LocomotionTask& task, const LocomotionPolicy& policy,
                                 long transitions, uint32_t seed0) {
  return collect(task, &policy, nullptr, transitions, seed0);
}

Dataset collectLocomotionDataset(LocomotionTask& task, const LocomotionSampler& sampler,
                                 long transitions, uint32_t seed0) {
  return collect(task, nullptr, &sampler, transitions, seed0);
}

double meanLocomotionReturn(LocomotionTask& task, const LocomotionPolicy& policy, int episodes,
                            uint32_t seed0) {
  double sum = 0.0;
  for (int i = 0; i < episodes; ++i) {
    std::vector<double> obs = task.reset(seed0 + static_cast<uint32_t>(i));
    for (;;) {
      const Eigen::VectorXd a = policy(toEigen(obs));
      const LocomotionStep s = task.step(toStd(a));
      sum += s.reward;
      obs = s.observation;
      if (s.terminal || s.timeout) break;
    }
  }
  return episodes > 0 ? sum / episodes : 0.0;
}

void saveLinearPolicy(const std::string& path, const LinearPolicySnapshot& s) {
  nlohmann::json j;
  j["format"] = "synil_linear_policy";
  j["synil_version"] = kSynilVersion;
  j["synil_git"] = kSynilGitHash;
  j["robot"] = s.robot;
  j["iteration"] = s.iteration;
  j["env_steps"] = s.env_steps;
  j["eval_return"] = s.eval_return;
  j["ars"] = {{"directions", s.ars.directions},
              {"top_directions", s.ars.top_directions},
              {"step_size", s.ars.step_size},
              {"noise", s.ars.noise},
              {"reward_shift", s.ars.reward_shift},
              {"normalize_observations", s.ars.normalize_observations},
              {"max_episode_steps", s.ars.max_episode_steps},
              {"seed", s.ars.seed}};
  j["observation_mean"] = toStd(s.policy.mean);
  j["observation_scale"] = toStd(s.policy.scale);
  nlohmann::json rows = nlohmann::json::array();
  for (long r = 0; r < s.policy.weights.rows(); ++r) {
    rows.push_back(toStd(s.policy.weights.row(r).transpose()));
  }
  j["weights"] = rows;
  writeJsonAtomically(path, j);
}

LinearPolicySnapshot loadLinearPolicy(const std::string& path, const std::string& expected_robot) {
  const nlohmann::json j = readJsonFile(path, "policy");
  auto field = [&](const char* name) -> const nlohmann::json& { return jsonField(j, path, name); };
  LinearPolicySnapshot s;
  try {
    if (field("format").get<std::string>() != "synil_linear_policy")
      throw InputError(path + ": field 'format' is not synil_linear_policy");
    s.robot = field("robot").get<std::string>();
    if (!expected_robot.empty() && s.robot != expected_robot)
      throw InputError(path + ": a policy for robot '" + s.robot + "', not '" + expected_robot +
                       "'");
    s.iteration = field("iteration").get<int>();
    s.env_steps = field("env_steps").get<long>();
    s.eval_return = field("eval_return").get<double>();
    const auto& ars = field("ars");
    s.ars.directions = ars.at("directions").get<int>();
    s.ars.top_directions = ars.at("top_directions").get<int>();
    s.ars.step_size = ars.at("step_size").get<double>();
    s.ars.noise = ars.at("noise").get<double>();
    s.ars.reward_shift = ars.at("reward_shift").get<double>();
    s.ars.normalize_observations = ars.at("normalize_observations").get<bool>();
    s.ars.max_episode_steps = ars.at("max_episode_steps").get<int>();
    s.ars.seed = ars.at("seed").get<uint32_t>();
    s.policy.mean = toEigen(field("observation_mean").get<std::vector<double>>());
    s.policy.scale = toEigen(field("observation_scale").get<std::vector<double>>());
    const auto rows = field("weights").get<std::vector<std::vector<double>>>();
    const long n = s.policy.mean.size();
    if (s.policy.scale.size() != n || rows.empty())
      throw InputError(path + ": observation_mean, observation_scale and weights disagree in size");
    s.policy.weights.resize(static_cast<long>(rows.size()), n);
    for (size_t r = 0; r < rows.size(); ++r) {
      if (static_cast<long>(rows[r].size()) != n)
        throw InputError(path + ": weights row " + std::to_string(r) + " has " +
                         std::to_string(rows[r].size()) + " entries, expected " +
                         std::to_string(n));
      for (long c = 0; c < n; ++c) s.policy.weights(static_cast<long>(r), c) = rows[r][c];
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": " + e.what());
  }
  if (!s.robot.empty()) {
    const LocomotionSpec& spec = locomotionSpec(locomotionRobotFromName(s.robot));
    if (s.policy.weights.rows() != spec.action_dim ||
        s.policy.weights.cols() != spec.observation_dim)
      throw InputError(path + ": weights are " + std::to_string(s.policy.weights.rows()) + " x " +
                       std::to_string(s.policy.weights.cols()) + "; " + s.robot + " needs " +
                       std::to_string(spec.action_dim) + " x " +
                       std::to_string(spec.observation_dim));
  }
  return s;
}

int expertReturnIndex(const std::vector<double>& returns) {
  int best = -1;
  for (int i = 0; i < static_cast<int>(returns.size()); ++i) {
    if (best < 0 || returns[i] > returns[best]) best = i;
  }
  return best;
}

int mediumReturnIndex(const std::vector<double>& returns, int expert_index) {
  if (expert_index < 0 || expert_index >= static_cast<int>(returns.size())) return -1;
  const double target = returns[expert_index] / 3.0;
  int best = 0;
  for (int i = 1; i <= expert_index; ++i) {
    if (std::abs(returns[i] - target) < std::abs(returns[best] - target)) best = i;
  }
  return best;
}

namespace {
std::vector<double> evalReturns(const std::vector<LinearPolicySnapshot>& snapshots) {
  std::vector<double> r;
  for (const LinearPolicySnapshot& s : snapshots) r.push_back(s.eval_return);
  return r;
}
}  // namespace

int expertSnapshotIndex(const std::vector<LinearPolicySnapshot>& snapshots) {
  return expertReturnIndex(evalReturns(snapshots));
}

int mediumSnapshotIndex(const std::vector<LinearPolicySnapshot>& snapshots, int expert_index) {
  return mediumReturnIndex(evalReturns(snapshots), expert_index);
}

Dataset thinEpisodes(const Dataset& data, long target) {
  const long total = data.totalSteps();
  if (target <= 0 || total <= target) return data;
  const long every = (total + target - 1) / target;
  Dataset out = data;
  out.episodes.clear();
  for (size_t i = 0; i < data.episodes.size(); i += static_cast<size_t>(every))
    out.episodes.push_back(data.episodes[i]);
  return out;
}

}  // namespace synil
