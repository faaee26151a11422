// Rescaling of the per-step reward IQL trains on (docs/reward_scale.md). IQL's advantage weights
// exp(beta * A) only depend on the reward through its scale, so a reward model whose values span
// 0.01 leaves every weight near 1 (the actor is then BC); the IQL reference implementation
// rescales D4RL locomotion rewards so that the episode returns span 1000.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace synil {

enum class RewardNormalization {
  kNone,         // r as computed
  kReturnRange,  // r * 1000 / (max episode return - min episode return): the IQL reference
  kStandardize,  // (r - mean) / std over every step of the training episodes
};

// "none" | "return_range" | "standardize"; throws InputError naming `where` otherwise.
RewardNormalization parseRewardNormalization(const std::string& text, const std::string& where);
const char* rewardNormalizationName(RewardNormalization method);

// Where the learned reward's zero lies (docs/reward_scale.md, "Offset"). Synergy scores are
// negative, so the SSRR reward is negative at every step: ending an episode early stops the cost.
enum class RewardOffset {
  kNone,              // as the normalisation leaves it (success-terminal tasks: the arm)
  kShiftNonNegative,  // minus the smallest normalised reward over the training steps: every
                      // step >= 0, the order kept (failure-terminal tasks: falls in locomotion)
};
// "none" | "shift_nonnegative"; throws InputError naming `where` otherwise.
RewardOffset parseRewardOffset(const std::string& text, const std::string& where);
const char* rewardOffsetName(RewardOffset offset);

// The episode-return span return_range maps to (IQL reference, D4RL locomotion).
constexpr double kReturnRangeTarget = 1000.0;
// A return span or per-step std below this is degenerate (e.g. sparse reward, every demo a
// success: all returns equal): the scale falls back to 1 with a warning instead of dividing.
constexpr double kDegenerateRewardSpread = 1e-12;

// r' = scale * (r - offset).
struct RewardScaling {
  RewardNormalization method = RewardNormalization::kNone;
  double scale = 1.0;
  double offset = 0.0;
  bool degenerate = false;  // the spread was below kDegenerateRewardSpread; scale left at 1
  RewardOffset offsetMode = RewardOffset::kNone;  // kShiftNonNegative: offset = min r
  double apply(double r) const { return scale * (r - offset); }
};

// The factor and offset for one reward vector per episode. Episode returns are the undiscounted
// sums of the per-step rewards, as in the IQL reference. Throws std::invalid_argument when
// there are no rewards at all.
// With kShiftNonNegative the factor is the normalisation's (computed on the rewards as they
// are) and the offset becomes the smallest reward, so that min r' = 0.
RewardScaling computeRewardScaling(RewardNormalization method,
                                   const std::vector<Eigen::VectorXd>& episodeRewards,
                                   RewardOffset offset = RewardOffset::kNone);

// In place on every episode's rewards.
void applyRewardScaling(const RewardScaling& scaling, std::vector<Eigen::VectorXd>& episodeRewards);

// One line for logs: "return_range: r * 12.5" / "standardize: (r - 0.1) * 3" / "none".
std::string describeRewardScaling(const RewardScaling& scaling);

}  // namespace synil
