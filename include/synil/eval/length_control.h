// Does a ranking say anything about the labels beyond episode length? (synil_validate,
// docs/validate.md). Two audits of label-free demonstration scorers found that most of them
// mostly measure length; these statistics take length out. Pure statistics, no ROS.
#pragma once

#include <string>
#include <vector>

#include "synil/eval/rank_agreement.h"

namespace synil {

// The least-squares residuals of y on [1, z] (y - a - b z). A constant z leaves y minus its mean.
std::vector<double> residualsOn(const std::vector<double>& y, const std::vector<double>& z);

// Partial Spearman of x and y given z: the average ranks of x and of y (ties averaged) each
// residualised on the average ranks of z by least squares with an intercept, then the Pearson
// correlation of the two residuals. NaN when a residual has no variance left (e.g. x is z).
double partialSpearman(const std::vector<double>& x, const std::vector<double>& y,
                       const std::vector<double>& z);

constexpr int kDurationBins = 3;  // terciles

// The duration bin of each episode: episodes sorted by duration (ties in episode order), the one
// at position p of n goes to bin floor(kDurationBins p / n): sizes differ by at most one, and
// episodes of equal duration can straddle a boundary.
std::vector<int> durationBins(const std::vector<double>& durations);

struct LengthControl {
  double partial = 0.0;  // partial Spearman with the labels given duration, on all episodes
  Interval partialInterval;
  long usedResamples = 0;           // draws where the partial was defined
  std::vector<double> binSpearman;  // Spearman with the labels within each duration bin
  // "carries information beyond length" only when partialInterval.low > 0, else "no evidence
  // beyond length".
  std::string verdict;
};

extern const char* const kBeyondLength;
extern const char* const kNoEvidenceBeyondLength;

// `oriented` (higher = better), labels and durations (steps) per episode; `draws` from
// bootstrapDraws.
LengthControl lengthControl(const std::vector<double>& oriented, const std::vector<double>& labels,
                            const std::vector<double>& durations,
                            const std::vector<std::vector<int>>& draws, double level);

}  // namespace synil
