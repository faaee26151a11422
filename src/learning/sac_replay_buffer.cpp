#include "sac_replay_buffer.h"

#include <algorithm>

#include "synil/core/errors.h"

namespace synil {
namespace detail {
namespace {

template <typename T>
torch::Tensor tensorOf(const std::vector<T>& v, torch::ScalarType type) {
  return torch::from_blob(const_cast<T*>(v.data()), {static_cast<int64_t>(v.size())}, type).clone();
}

template <typename T>
std::vector<T> vectorOf(torch::serialize::InputArchive& archive, const std::string& key,
                        torch::ScalarType type, size_t expected, const std::string& path) {
  torch::Tensor t;
  if (!archive.try_read("replay/" + key, t))
    throw InputError(path + ": missing 'replay/" + key + "' (not a SAC checkpoint)");
  if (t.scalar_type() != type || t.dim() != 1 || static_cast<size_t>(t.numel()) != expected)
    throw InputError(path + ": 'replay/" + key + "' has " + std::to_string(t.numel()) +
                     " entries of the wrong kind, expected " + std::to_string(expected));
  t = t.contiguous();
  return std::vector<T>(t.data_ptr<T>(), t.data_ptr<T>() + t.numel());
}

torch::Tensor rowsOf(const std::vector<double>& data, int width, const std::vector<int64_t>& rows) {
  torch::Tensor out = torch::empty({static_cast<int64_t>(rows.size()), width}, torch::kFloat32);
  float* p = out.data_ptr<float>();
  for (int64_t r : rows) {
    const double* from = data.data() + r * width;
    for (int k = 0; k < width; ++k) *p++ = static_cast<float>(from[k]);
  }
  return out;
}

}  // namespace

SacReplayBuffer::SacReplayBuffer(int observationDim, int actionDim)
    : ds_(observationDim), da_(actionDim) {}

void SacReplayBuffer::add(const std::vector<double>& observation, const std::vector<double>& action,
                          const SacEnvironment::Step& step, double logProb) {
  if (static_cast<int>(observation.size()) != ds_ || static_cast<int>(action.size()) != da_ ||
      static_cast<int>(step.observation.size()) != ds_)
    throw InputError("SAC: the environment returned an observation of size " +
                     std::to_string(step.observation.size()) + ", expected " + std::to_string(ds_));
  states_.insert(states_.end(), observation.begin(), observation.end());
  actions_.insert(actions_.end(), action.begin(), action.end());
  nextStates_.insert(nextStates_.end(), step.observation.begin(), step.observation.end());
  rewards_.push_back(step.reward);
  logProbs_.push_back(logProb);
  terminals_.push_back(step.terminal ? 1 : 0);
  timeouts_.push_back(step.timeout && !step.terminal ? 1 : 0);
  episode_.push_back(ended_);
  if (step.terminal || step.timeout) ++ended_;
}

SacReplayBuffer::Batch SacReplayBuffer::sample(int count, std::mt19937_64& rng) const {
  const uint64_t n = static_cast<uint64_t>(size());
  std::vector<int64_t> rows(count);
  for (int64_t& r : rows) r = static_cast<int64_t>(rng() % n);
  Batch b;
  b.states = rowsOf(states_, ds_, rows);
  b.actions = rowsOf(actions_, da_, rows);
  b.nextStates = rowsOf(nextStates_, ds_, rows);
  b.rewards = torch::empty({count}, torch::kFloat32);
  b.terminals = torch::empty({count}, torch::kFloat32);
  for (int i = 0; i < count; ++i) {
    b.rewards.data_ptr<float>()[i] = static_cast<float>(rewards_[rows[i]]);
    b.terminals.data_ptr<float>()[i] = terminals_[rows[i]];
  }
  return b;
}

std::vector<double> SacReplayBuffer::resumeEpisode(const SacEnvironment& env,
                                                   uint32_t envSeed) const {
  const long n = size();
  long first = n;
  while (first > 0 && episode_[first - 1] == ended_) --first;
  if (first == n) return {};
  const uint32_t seed = envSeed + static_cast<uint32_t>(ended_);
  std::vector<double> observation = env.reset(seed);
  for (long t = first; t < n; ++t) {
    const double* stored = states_.data() + t * ds_;
    if (!std::equal(observation.begin(), observation.end(), stored))
      throw InputError("SAC resume: episode " + std::to_string(ended_) + " (seed " +
                       std::to_string(seed) + ") does not replay at its step " +
                       std::to_string(t - first) +
                       ": the environment is not the one the checkpoint was made with");
    const double* a = actions_.data() + t * da_;
    observation = env.step(std::vector<double>(a, a + da_)).observation;
  }
  return observation;
}

SacReplay SacReplayBuffer::exported() const {
  SacReplay r;
  const long n = size();
  r.states = Eigen::Map<const RowMatrix>(states_.data(), n, ds_);
  r.actions = Eigen::Map<const RowMatrix>(actions_.data(), n, da_);
  r.nextStates = Eigen::Map<const RowMatrix>(nextStates_.data(), n, ds_);
  r.rewards = Eigen::Map<const Eigen::VectorXd>(rewards_.data(), n);
  r.logProbs = Eigen::Map<const Eigen::VectorXd>(logProbs_.data(), n);
  r.terminals = terminals_;
  r.timeouts = timeouts_;
  r.episode.assign(episode_.begin(), episode_.end());
  return r;
}

void SacReplayBuffer::write(torch::serialize::OutputArchive& archive) const {
  archive.write("replay/dims", torch::tensor({static_cast<int64_t>(ds_), static_cast<int64_t>(da_),
                                              static_cast<int64_t>(size()), ended_}));
  archive.write("replay/states", tensorOf(states_, torch::kFloat64));
  archive.write("replay/actions", tensorOf(actions_, torch::kFloat64));
  archive.write("replay/next_states", tensorOf(nextStates_, torch::kFloat64));
  archive.write("replay/rewards", tensorOf(rewards_, torch::kFloat64));
  archive.write("replay/log_probs", tensorOf(logProbs_, torch::kFloat64));
  archive.write("replay/terminals", tensorOf(terminals_, torch::kUInt8));
  archive.write("replay/timeouts", tensorOf(timeouts_, torch::kUInt8));
  archive.write("replay/episode", tensorOf(episode_, torch::kInt64));
}

void SacReplayBuffer::read(torch::serialize::InputArchive& archive, const std::string& path) {
  torch::Tensor dims;
  if (!archive.try_read("replay/dims", dims) || dims.numel() != 4)
    throw InputError(path + ": missing 'replay/dims' (not a SAC checkpoint)");
  if (dims[0].item<int64_t>() != ds_ || dims[1].item<int64_t>() != da_)
    throw InputError(path + ": replay of observation dim " +
                     std::to_string(dims[0].item<int64_t>()) + " and action dim " +
                     std::to_string(dims[1].item<int64_t>()) + ", the learner has " +
                     std::to_string(ds_) + " and " + std::to_string(da_));
  const size_t n = static_cast<size_t>(dims[2].item<int64_t>());
  ended_ = dims[3].item<int64_t>();
  states_ = vectorOf<double>(archive, "states", torch::kFloat64, n * ds_, path);
  actions_ = vectorOf<double>(archive, "actions", torch::kFloat64, n * da_, path);
  nextStates_ = vectorOf<double>(archive, "next_states", torch::kFloat64, n * ds_, path);
  rewards_ = vectorOf<double>(archive, "rewards", torch::kFloat64, n, path);
  logProbs_ = vectorOf<double>(archive, "log_probs", torch::kFloat64, n, path);
  terminals_ = vectorOf<uint8_t>(archive, "terminals", torch::kUInt8, n, path);
  timeouts_ = vectorOf<uint8_t>(archive, "timeouts", torch::kUInt8, n, path);
  episode_ = vectorOf<int64_t>(archive, "episode", torch::kInt64, n, path);
}

}  // namespace detail
}  // namespace synil
