#include "synil/learning/reward_normalization.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "synil/core/errors.h"

namespace synil {

RewardNormalization parseRewardNormalization(const std::string& text, const std::string& where) {
  if (text == "none") return RewardNormalization::kNone;
  if (text == "return_range") return RewardNormalization::kReturnRange;
  if (text == "standardize") return RewardNormalization::kStandardize;
  throw InputError(where + ": '" + text + "' is not one of none, return_range, standardize");
}

const char* rewardNormalizationName(RewardNormalization method) {
  switch (method) {
    case RewardNormalization::kReturnRange:
      return "return_range";
    case RewardNormalization::kStandardize:
      return "standardize";
    case RewardNormalization::kNone:
      break;
  }
  return "none";
}

RewardOffset parseRewardOffset(const std::string& text, const std::string& where) {
  if (text == "none") return RewardOffset::kNone;
  if (text == "shift_nonnegative") return RewardOffset::kShiftNonNegative;
  throw InputError(where + ": '" + text + "' is not one of none, shift_nonnegative");
}

const char* rewardOffsetName(RewardOffset offset) {
  return offset == RewardOffset::kShiftNonNegative ? "shift_nonnegative" : "none";
}

RewardScaling computeRewardScaling(RewardNormalization method,
                                   const std::vector<Eigen::VectorXd>& episodeRewards,
                                   RewardOffset offset) {
  RewardScaling s;
  s.method = method;
  s.offsetMode = offset;
  long steps = 0;
  for (const Eigen::VectorXd& r : episodeRewards) steps += r.size();
  if (steps == 0) throw std::invalid_argument("computeRewardScaling: no rewards");
  if (method == RewardNormalization::kReturnRange) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const Eigen::VectorXd& r : episodeRewards) {
      const double ret = r.sum();
      lo = std::min(lo, ret);
      hi = std::max(hi, ret);
    }
    if (hi - lo < kDegenerateRewardSpread)
      s.degenerate = true;
    else
      s.scale = kReturnRangeTarget / (hi - lo);
  } else if (method == RewardNormalization::kStandardize) {
    // Two passes: mean, then squared deviations (population std, ddof 0).
    double sum = 0.0;
    for (const Eigen::VectorXd& r : episodeRewards) sum += r.sum();
    s.offset = sum / static_cast<double>(steps);
    double squared = 0.0;
    for (const Eigen::VectorXd& r : episodeRewards)
      squared += (r.array() - s.offset).square().sum();
    const double std = std::sqrt(squared / static_cast<double>(steps));
    if (std < kDegenerateRewardSpread)
      s.degenerate = true;
    else
      s.scale = 1.0 / std;
  }
  if (s.degenerate)
    std::fprintf(stderr,
                 "warning: reward normalisation %s: the %s is 0 (every episode scores the same), "
                 "so the rewards are %s, not rescaled\n",
                 rewardNormalizationName(method),
                 method == RewardNormalization::kReturnRange ? "episode-return range"
                                                             : "per-step reward std",
                 method == RewardNormalization::kReturnRange ? "kept as they are" : "only centred");
  if (offset == RewardOffset::kShiftNonNegative) {
    // scale > 0, so scale * (r - offset) - min_r(scale * (r - offset)) = scale * (r - min r).
    double lo = std::numeric_limits<double>::infinity();
    for (const Eigen::VectorXd& r : episodeRewards)
      if (r.size() > 0) lo = std::min(lo, r.minCoeff());
    s.offset = lo;
  }
  return s;
}

void applyRewardScaling(const RewardScaling& scaling,
                        std::vector<Eigen::VectorXd>& episodeRewards) {
  for (Eigen::VectorXd& r : episodeRewards) r = scaling.scale * (r.array() - scaling.offset);
}

std::string describeRewardScaling(const RewardScaling& scaling) {
  char text[200];
  std::snprintf(text, sizeof text, "%s%s: %s(r - %.6g) * %.6g",
                rewardNormalizationName(scaling.method),
                scaling.offsetMode == RewardOffset::kNone ? "" : ", shift_nonnegative",
                scaling.degenerate ? "degenerate, " : "", scaling.offset, scaling.scale);
  return scaling.method == RewardNormalization::kNone && scaling.offsetMode == RewardOffset::kNone
             ? std::string("none")
             : std::string(text);
}

}  // namespace synil
