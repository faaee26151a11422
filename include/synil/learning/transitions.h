// The offline-RL view of a dataset (docs/method.md §6): (s, a, r, s', done) per step, the reward
// taken from one of three sources.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "synil/core/dataset.h"
#include "synil/learning/reward_normalization.h"

namespace synil {

enum class RewardKind {
  kSynergy,   // a synil reward model r_theta(s, a) (SynIL)
  kSparse,    // 1 on the last transition of a successful episode, else 0 (IQL-sparse)
  kDataset,   // the dataset's own per-step rewards (D4RL)
  kNone,      // BC: no reward needed (all zero)
  kConstant,  // the same value every step: the time-penalty (-1) and survival (+1) controls
  kShuffled,  // a reward model's per-step rewards permuted across the whole dataset: the null
              // control for the synergy signal (same values, no relation to the step)
};

struct RewardSource {
  RewardKind kind = RewardKind::kSparse;
  std::string modelPath;     // kSynergy, kShuffled
  double constant = 0.0;     // kConstant
  uint64_t shuffleSeed = 0;  // kShuffled: the permutation's seed (synil_train_policy's --seed)
  bool learned() const { return kind == RewardKind::kSynergy || kind == RewardKind::kShuffled; }
  // "synergy:PATH" | "shuffled:PATH (seed N)" | "constant:V" | "sparse" | "dataset" | "none"
  std::string describe() const;
};

// Parses "synergy:PATH|shuffled:PATH|constant:V|sparse|dataset|none"; throws InputError
// otherwise. V is a finite number.
RewardSource parseRewardSource(const std::string& text);

// The values of `rewards` (one vector per episode) permuted across all steps of all episodes by
// a seeded Fisher-Yates shuffle, and cut back into the episodes' lengths.
std::vector<Eigen::VectorXd> shuffledAcrossSteps(const std::vector<Eigen::VectorXd>& rewards,
                                                 uint64_t seed);

// One reward vector (size T) per episode. Throws InputError naming the file/episode when the
// source cannot give one (no rewards in the dataset, model dims differ). For kShuffled these are
// the model's rewards in their own order: scaledRewards permutes them after normalising.
std::vector<Eigen::VectorXd> episodeRewards(const Dataset& dataset, const RewardSource& source,
                                            const std::string& dataPath);

struct ScaledRewards {
  std::vector<Eigen::VectorXd> rewards;  // one vector per episode, as IQL trains on them
  RewardScaling scaling;
};

// The rewards IQL trains on: episodeRewards, normalised by the factor and offset computed on
// them, and for kShuffled permuted only then. So the shuffled control has SynIL's own scale
// factor and offset (a permutation changes the episode returns a return_range factor is read
// from) and differs from SynIL in the order of the values alone.
ScaledRewards scaledRewards(const Dataset& dataset, const RewardSource& source,
                            RewardNormalization normalization, RewardOffset offset,
                            const std::string& dataPath);

struct Transitions {
  RowMatrix states;         // M x dim(s), raw
  RowMatrix actions;        // M x dim(a), raw (the actor's range is [-1, 1])
  RowMatrix nextStates;     // M x dim(s), raw
  Eigen::VectorXd rewards;  // M
  Eigen::VectorXd dones;    // M: 1 only on the last transition of a successful episode
  long size() const { return static_cast<long>(states.rows()); }
};

// One transition per step, except that an episode ending in a timeout (not a success) without a
// recorded final state s_T loses its last step: it has no next state to bootstrap from
// (D4RL's qlearning_dataset drops it too). Terminal (done = 1): the last step of a success.
Transitions buildTransitions(const Dataset& dataset, const std::vector<Eigen::VectorXd>& rewards);

// Count of action values outside [-1, 1] (the tanh actor cannot reach them; tools warn).
long actionsOutsideUnitRange(const Dataset& dataset);

}  // namespace synil
