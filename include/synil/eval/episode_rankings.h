// The label-free rankings of episodes synil_validate compares with labels: the synergy score's
// parts averaged over an episode's windows, and the one-line baselines a skeptic tries first.
// Each states which way it points. Pure computation on a loaded Dataset, no ROS.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "synil/core/dataset.h"
#include "synil/core/normalizer.h"
#include "synil/core/synergy.h"

namespace synil {

struct EpisodeRanking {
  std::string name;            // e.g. "mean_xi"
  bool higherIsBetter = true;  // the direction the ranking claims
  std::vector<double> values;  // per episode in dataset order; NaN: not scored (no valid window)
  std::string direction() const { return higherIsBetter ? "higher = better" : "lower = better"; }
  // Values turned so that higher always predicts better; unscored episodes rank last.
  std::vector<double> oriented() const;
  long unscored() const;
};

struct RankingParams {
  SynergyParams synergy;
  std::vector<int> pathDims;  // state columns for path length, idle share and jerk; empty: all
  double idleMotion = 1e-3;   // a step moving less than this (dataset std units, max over the
                              // dims) is idle: synil_doctor's idle rule (CheckParams::idleMotion)
};

// In this order: mean_xi, mean_ln_zeta, mean_ln_sigma (higher = better: the paper's reading of
// xi = ln zeta + eta ln sigma), then the baselines duration, path_length, idle_share,
// mean_squared_jerk (lower = better). Path length, idle and jerk are measured in each state
// dimension's dataset std (from `stats`), so dimensions of different units add up.
std::vector<EpisodeRanking> episodeRankings(const Dataset& data, const NormalizationStats& stats,
                                            const RankingParams& params);

// Per-step predicted rewards summed per episode and averaged per step (the SSRR rankings).
std::vector<EpisodeRanking> rewardRankings(const std::vector<Eigen::VectorXd>& perStep);

// Every window (H, stride S) of the episodes with per-step true rewards: the true reward summed
// over the window, xi and its parts (NaN if invalid) and, when `predicted` is non-empty (one per
// episode), the predicted reward summed. What synil_reward_correlation and synil_validate
// correlate.
struct WindowSums {
  std::vector<int> episode;  // index into data.episodes
  std::vector<long> start;
  std::vector<double> truth, xi, predicted;
  std::vector<WindowScoreParts> parts;
};
WindowSums windowSums(const Dataset& data, const NormalizationStats& stats,
                      const SynergyParams& params, const std::vector<Eigen::VectorXd>& predicted);

}  // namespace synil
