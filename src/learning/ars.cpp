// ARS V2-t (Mania et al. 2018, Algorithm 2): linear policy, online state normalisation, top-b
// directions, update step scaled by the std of the returns used.
#include "synil/learning/ars.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>

#include "synil/core/normalizer.h"
#include "synil/core/portable_random.h"

namespace synil {

Eigen::VectorXd LinearPolicy::act(const Eigen::VectorXd& observation) const {
  const Eigen::VectorXd x = (observation - mean).cwiseQuotient(scale);
  return (weights * x).cwiseMax(-1.0).cwiseMin(1.0);
}

Eigen::MatrixXd arsUpdate(const Eigen::MatrixXd& weights,
                          const std::vector<Eigen::MatrixXd>& deltas,
                          const std::vector<double>& returns_plus,
                          const std::vector<double>& returns_minus, int top_directions,
                          double step_size) {
  const int n = static_cast<int>(deltas.size());
  if (n == 0 || static_cast<int>(returns_plus.size()) != n ||
      static_cast<int>(returns_minus.size()) != n || top_directions < 1 || top_directions > n) {
    throw std::invalid_argument("arsUpdate: need N >= 1 deltas, N returns each way, 1 <= b <= N");
  }
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return std::max(returns_plus[a], returns_minus[a]) >
           std::max(returns_plus[b], returns_minus[b]);
  });
  double sum = 0.0, sum_sq = 0.0;
  for (int k = 0; k < top_directions; ++k) {
    for (double r : {returns_plus[order[k]], returns_minus[order[k]]}) {
      sum += r;
      sum_sq += r * r;
    }
  }
  const double count = 2.0 * top_directions;
  const double mean = sum / count;
  const double sigma = std::sqrt(std::max(0.0, sum_sq / count - mean * mean));
  if (!(sigma > 0.0)) return weights;
  Eigen::MatrixXd step = Eigen::MatrixXd::Zero(weights.rows(), weights.cols());
  for (int k = 0; k < top_directions; ++k) {
    step += (returns_plus[order[k]] - returns_minus[order[k]]) * deltas[order[k]];
  }
  return weights + step_size / (top_directions * sigma) * step;
}

Ars::Ars(int observation_dim, int action_dim, const ArsConfig& config)
    : config_(config),
      weights_(Eigen::MatrixXd::Zero(action_dim, observation_dim)),
      filter_(observation_dim, 0) {
  if (observation_dim < 1 || action_dim < 1 || config.directions < 1 || config.top_directions < 1 ||
      config.top_directions > config.directions || config.max_episode_steps < 1 ||
      !(config.step_size > 0) || !(config.noise > 0)) {
    throw std::invalid_argument(
        "ARS: dimensions, directions, max_episode_steps, step_size and noise must be positive "
        "and top_directions <= directions");
  }
}

LinearPolicy Ars::policy() const {
  LinearPolicy p;
  p.weights = weights_;
  if (config_.normalize_observations && filter_.count() > 1) {
    const NormalizationStats stats = filter_.snapshot();
    p.mean = stats.mean;
    p.scale = stats.scale;
  } else {
    p.mean = Eigen::VectorXd::Zero(weights_.cols());
    p.scale = Eigen::VectorXd::Ones(weights_.cols());
  }
  return p;
}

double Ars::rollout(const ArsEnvironment& env, const LinearPolicy& policy, uint32_t seed,
                    int max_steps, int* steps) {
  Eigen::VectorXd obs = env.reset(seed);
  double total = 0.0;
  int t = 0;
  while (t < max_steps) {
    const ArsEnvironment::Step s = env.step(policy.act(obs));
    total += s.reward;
    ++t;
    obs = s.observation;
    if (s.done) break;
  }
  if (env.end_episode) env.end_episode();
  if (steps) *steps = t;
  return total;
}

double Ars::perturbedRollout(const ArsEnvironment& env, const LinearPolicy& policy, uint32_t seed,
                             std::vector<Eigen::VectorXd>* visited) {
  Eigen::VectorXd obs = env.reset(seed);
  double total = 0.0;
  for (int t = 0; t < config_.max_episode_steps; ++t) {
    visited->push_back(obs);
    const ArsEnvironment::Step s = env.step(policy.act(obs));
    total += s.reward - config_.reward_shift;
    ++env_steps_;
    obs = s.observation;
    if (s.done) break;
  }
  if (env.end_episode) env.end_episode();
  return total;
}

ArsIteration Ars::iterate(const ArsEnvironment& env) {
  if (env.observation_dim != weights_.cols() || env.action_dim != weights_.rows()) {
    throw std::invalid_argument("ARS: environment dimensions differ from the learner's");
  }
  const int n = config_.directions;
  std::seed_seq seq{config_.seed, static_cast<uint32_t>(iteration_)};
  std::mt19937 gen(seq);
  const LinearPolicy base = policy();
  std::vector<Eigen::MatrixXd> deltas(n);
  std::vector<double> plus(n), minus(n);
  std::vector<Eigen::VectorXd> visited;
  double sum_unshifted = 0.0, max_unshifted = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < n; ++k) {
    deltas[k].resize(weights_.rows(), weights_.cols());
    for (int i = 0; i < deltas[k].size(); ++i) deltas[k].data()[i] = detail::normal(gen);
    // Both signs start from the same environment seed (common random numbers).
    const uint32_t env_seed = gen();
    LinearPolicy p = base;
    const long before = env_steps_;
    p.weights = weights_ + config_.noise * deltas[k];
    plus[k] = perturbedRollout(env, p, env_seed, &visited);
    const long steps_plus = env_steps_ - before;
    p.weights = weights_ - config_.noise * deltas[k];
    minus[k] = perturbedRollout(env, p, env_seed, &visited);
    const long steps_minus = env_steps_ - before - steps_plus;
    const double up = plus[k] + config_.reward_shift * steps_plus;
    const double down = minus[k] + config_.reward_shift * steps_minus;
    sum_unshifted += up + down;
    max_unshifted = std::max({max_unshifted, up, down});
  }
  weights_ = arsUpdate(weights_, deltas, plus, minus, config_.top_directions, config_.step_size);
  for (const auto& x : visited) filter_.add(x.data());
  ++iteration_;
  ArsIteration out;
  out.iteration = iteration_;
  out.env_steps = env_steps_;
  out.mean_return = sum_unshifted / (2.0 * n);
  out.max_return = max_unshifted;
  return out;
}

}  // namespace synil
