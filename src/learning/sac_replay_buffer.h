// Private to the learning library: SAC's replay buffer. Every transition of the run in order
// (float64, exactly what the environment gave and took: medium-replay is made from it), batches
// sampled from it as float32 tensors, and its part of the checkpoint.
#pragma once

#include <torch/torch.h>

#include <random>
#include <string>
#include <vector>

#include "synil/learning/sac.h"

namespace synil {
namespace detail {

class SacReplayBuffer {
 public:
  SacReplayBuffer() = default;
  SacReplayBuffer(int observationDim, int actionDim);

  void add(const std::vector<double>& observation, const std::vector<double>& action,
           const SacEnvironment::Step& step, double logProb);
  long size() const { return static_cast<long>(rewards_.size()); }
  // Episodes that have ended (a terminal or a timeout); the next reset starts episode episodes().
  long episodes() const { return ended_; }

  struct Batch {
    torch::Tensor states, actions, rewards, nextStates, terminals;
  };
  // `count` rows drawn uniformly with replacement (rng() % size).
  Batch sample(int count, std::mt19937_64& rng) const;

  // After a resume: the open episode (rows after the last end) replayed from its seed with its
  // stored actions, so that the environment is where the run left it; returns the observation
  // to act on, or empty when no episode is open. InputError when the replay does not reproduce
  // the stored observations (another environment or model than the checkpoint's).
  std::vector<double> resumeEpisode(const SacEnvironment& env, uint32_t envSeed) const;

  SacReplay exported() const;
  void write(torch::serialize::OutputArchive& archive) const;
  void read(torch::serialize::InputArchive& archive, const std::string& path);

 private:
  int ds_ = 0, da_ = 0;
  long ended_ = 0;
  std::vector<double> states_, actions_, nextStates_, rewards_, logProbs_;
  std::vector<uint8_t> terminals_, timeouts_;
  std::vector<int64_t> episode_;
};

}  // namespace detail
}  // namespace synil
