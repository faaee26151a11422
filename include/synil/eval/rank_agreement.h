// How well a label-free ranking of episodes agrees with labels (synil_validate): Spearman and
// Kendall tau-b with percentile bootstrap intervals, resampling episodes or whole groups (one
// operator's demos are not independent). Pure statistics, no ROS.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace synil {

// Kendall's tau-b (ties on either side corrected, as scipy.stats.kendalltau's default); NaN when
// fewer than 2 values or a side is constant.
double kendallTauB(const std::vector<double>& x, const std::vector<double>& y);

struct Interval {
  double low = 0.0, high = 0.0;
};

struct BootstrapOptions {
  int resamples = 2000;
  uint64_t seed = 1;
  double level = 0.95;
};

// The units resampling draws: each is the list of episode indices it contributes. `groups`
// empty: one unit per episode (size n); else one unit per distinct group, in first-seen order.
std::vector<std::vector<int>> resamplingUnits(std::size_t episodes,
                                              const std::vector<std::string>& groups);

// The episode indices of every bootstrap resample: `options.resamples` draws of as many units as
// there are, with replacement, from a std::mt19937 seeded with options.seed. Every statistic of
// synil_validate uses these same draws (bootstrapAgreement draws them so too).
std::vector<std::vector<int>> bootstrapDraws(const std::vector<std::vector<int>>& units,
                                             const BootstrapOptions& options);

// Linear interpolation between order statistics (numpy's default percentile); NaN when empty.
double percentileOf(std::vector<double> values, double q);

struct RankAgreement {
  double spearman = 0.0, kendall = 0.0;  // on all episodes
  Interval spearmanInterval, kendallInterval;
  long usedResamples = 0;  // resamples where both sides varied (the others are left out)
  // Share of resamples in which this ranking's Spearman exceeds the reference ranking's (NaN
  // when there is no reference).
  double beatsReferenceShare = 0.0;
};

// Every ranking (values oriented so that higher predicts a higher label) against `labels`, each
// resample drawn once for all rankings so that they are compared on the same episodes; `reference`
// is the index of the ranking the others are compared with (-1: none). Deterministic in the seed.
std::vector<RankAgreement> bootstrapAgreement(const std::vector<std::vector<double>>& rankings,
                                              const std::vector<double>& labels,
                                              const std::vector<std::vector<int>>& units,
                                              const BootstrapOptions& options, int reference);

}  // namespace synil
