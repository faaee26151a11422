#include "synil/learning/transitions.h"

#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

#include "synil/core/errors.h"
#include "synil/learning/reward_model.h"

namespace synil {

std::string RewardSource::describe() const {
  switch (kind) {
    case RewardKind::kSynergy:
      return "synergy:" + modelPath;
    case RewardKind::kSparse:
      return "sparse";
    case RewardKind::kDataset:
      return "dataset";
    case RewardKind::kConstant: {
      char text[48];
      std::snprintf(text, sizeof text, "constant:%g", constant);
      return text;
    }
    case RewardKind::kShuffled:
      return "shuffled:" + modelPath + " (seed " + std::to_string(shuffleSeed) + ")";
    case RewardKind::kNone:
      break;
  }
  return "none";
}

std::vector<Eigen::VectorXd> shuffledAcrossSteps(const std::vector<Eigen::VectorXd>& rewards,
                                                 uint64_t seed) {
  std::vector<double> all;
  for (const Eigen::VectorXd& r : rewards) all.insert(all.end(), r.data(), r.data() + r.size());
  // Fisher-Yates with our own draw: the same permutation on every platform for a given seed.
  std::mt19937_64 rng(seed);
  for (size_t i = all.size(); i > 1; --i) std::swap(all[i - 1], all[rng() % i]);
  std::vector<Eigen::VectorXd> out;
  size_t next = 0;
  for (const Eigen::VectorXd& r : rewards) {
    out.push_back(Eigen::Map<const Eigen::VectorXd>(all.data() + next, r.size()));
    next += r.size();
  }
  return out;
}

RewardSource parseRewardSource(const std::string& text) {
  const std::string synergyPrefix = "synergy:", shuffledPrefix = "shuffled:",
                    constantPrefix = "constant:";
  RewardSource source;
  if (text.rfind(synergyPrefix, 0) == 0 || text.rfind(shuffledPrefix, 0) == 0) {
    const bool shuffled = text.rfind(shuffledPrefix, 0) == 0;
    source.kind = shuffled ? RewardKind::kShuffled : RewardKind::kSynergy;
    source.modelPath = text.substr((shuffled ? shuffledPrefix : synergyPrefix).size());
    if (source.modelPath.empty())
      throw InputError("--reward " + std::string(shuffled ? "shuffled" : "synergy") +
                       ":PATH needs the reward model's path after the colon");
  } else if (text.rfind(constantPrefix, 0) == 0) {
    source.kind = RewardKind::kConstant;
    const std::string value = text.substr(constantPrefix.size());
    size_t used = 0;
    try {
      source.constant = std::stod(value, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (value.empty() || used != value.size() || !std::isfinite(source.constant))
      throw InputError("--reward constant:V needs a finite number V, got '" + value + "'");
  } else if (text == "sparse") {
    source.kind = RewardKind::kSparse;
  } else if (text == "dataset") {
    source.kind = RewardKind::kDataset;
  } else if (text == "none") {
    source.kind = RewardKind::kNone;
  } else {
    throw InputError("--reward: '" + text +
                     "' is not one of synergy:PATH, shuffled:PATH, constant:V, sparse, dataset, "
                     "none");
  }
  return source;
}

std::vector<Eigen::VectorXd> episodeRewards(const Dataset& dataset, const RewardSource& source,
                                            const std::string& dataPath) {
  std::vector<Eigen::VectorXd> out;
  if (source.learned()) {
    const RewardModel model = RewardModel::load(source.modelPath);
    model.checkCompatible(dataset, dataPath);
    for (const Episode& e : dataset.episodes) out.push_back(model.predictEpisode(e));
    return out;
  }
  for (const Episode& e : dataset.episodes) {
    Eigen::VectorXd r = Eigen::VectorXd::Zero(e.steps());
    if (source.kind == RewardKind::kConstant) r.setConstant(source.constant);
    if (source.kind == RewardKind::kSparse && e.info.success && e.steps() > 0) r[e.steps() - 1] = 1;
    if (source.kind == RewardKind::kDataset) {
      if (e.rewards.size() != e.steps())
        throw InputError(dataPath + ": episode '" + e.name + "' has " +
                         std::to_string(e.rewards.size()) + " rewards for " +
                         std::to_string(e.steps()) +
                         " steps (--reward dataset needs the dataset's own rewards)");
      r = e.rewards;
    }
    out.push_back(r);
  }
  return out;
}

ScaledRewards scaledRewards(const Dataset& dataset, const RewardSource& source,
                            RewardNormalization normalization, RewardOffset offset,
                            const std::string& dataPath) {
  ScaledRewards out;
  out.rewards = episodeRewards(dataset, source, dataPath);
  out.scaling = computeRewardScaling(normalization, out.rewards, offset);
  applyRewardScaling(out.scaling, out.rewards);
  if (source.kind == RewardKind::kShuffled)
    out.rewards = shuffledAcrossSteps(out.rewards, source.shuffleSeed);
  return out;
}

namespace {

// The last step of an episode that neither reached a terminal nor recorded s_T has no next state
// (nextState() would repeat s_{T-1}); D4RL's qlearning_dataset drops such timeout transitions.
bool lastTransitionKept(const Episode& e) { return e.info.success || e.finalState.size() > 0; }

}  // namespace

Transitions buildTransitions(const Dataset& dataset, const std::vector<Eigen::VectorXd>& rewards) {
  if (rewards.size() != dataset.episodes.size())
    throw std::invalid_argument("buildTransitions: one reward vector per episode needed");
  long m = 0;
  for (const Episode& e : dataset.episodes)
    m += e.steps() > 0 && !lastTransitionKept(e) ? e.steps() - 1 : e.steps();
  Transitions t;
  t.states.resize(m, dataset.stateDim);
  t.actions.resize(m, dataset.actionDim);
  t.nextStates.resize(m, dataset.stateDim);
  t.rewards.resize(m);
  t.dones = Eigen::VectorXd::Zero(m);
  long row = 0;
  for (size_t i = 0; i < dataset.episodes.size(); ++i) {
    const Episode& e = dataset.episodes[i];
    if (rewards[i].size() != e.steps())
      throw std::invalid_argument("buildTransitions: episode '" + e.name + "' reward size");
    const long steps = e.steps() > 0 && !lastTransitionKept(e) ? e.steps() - 1 : e.steps();
    t.states.middleRows(row, steps) = e.states.topRows(steps);
    t.actions.middleRows(row, steps) = e.actions.topRows(steps);
    for (long s = 0; s < steps; ++s) t.nextStates.row(row + s) = e.nextState(s);
    t.rewards.segment(row, steps) = rewards[i].head(steps);
    // docs/method.md §6: terminal only where the episode ended in success (for D4RL: at the
    // dataset's terminal flag); timeouts are never terminals, their last transition bootstraps
    // V(s_T).
    if (e.info.success && steps > 0) t.dones[row + steps - 1] = 1.0;
    row += steps;
  }
  return t;
}

long actionsOutsideUnitRange(const Dataset& dataset) {
  long count = 0;
  for (const Episode& e : dataset.episodes) count += (e.actions.array().abs() > 1.0).count();
  return count;
}

}  // namespace synil
