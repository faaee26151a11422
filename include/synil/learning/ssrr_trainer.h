// SSRR on synergy scores (docs/method.md §5): fit r_theta so that the sum of its rewards
// over each window of H steps matches the window's synergy score xi.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "synil/core/dataset.h"
#include "synil/core/normalizer.h"
#include "synil/core/synergy.h"
#include "synil/learning/learning_config.h"
#include "synil/learning/reward_model.h"
#include "synil/learning/training_runtime.h"

namespace synil {

// One regression target: steps [start, start + H) of episode `episode` should sum to `target`.
struct SsrrWindow {
  int episode = 0;
  long start = 0;
  double target = 0.0;
};

struct SsrrWindows {
  std::vector<SsrrWindow> windows;         // the valid ones
  long invalid = 0;                        // degenerate windows (no movement): excluded, counted
  std::vector<std::string> shortEpisodes;  // episodes shorter than H: no window (named)
};

// Windows of H steps with stride S from every episode, scored by SynergyScorer on data normalised
// with `stats` (docs/method.md §3–4).
SsrrWindows synergyWindows(const Dataset& dataset, const NormalizationStats& stats,
                           const SynergyParams& params);

struct SsrrOptions {
  uint64_t seed = 0;
  bool progress = true;  // progress bar on stderr
  // Device and data parallelism: with a group every rank shuffles the same order, takes its
  // slice of each batch, and the gradients are summed weighted by slice size (the 1-process
  // gradient of the batch); the model starts with rank 0's weights and ends on the CPU.
  TrainingRuntime runtime{};
};

struct SsrrResult {
  // Mean batch loss of each epoch, and the held-out loss after it (empty when nothing is held
  // out); both in the conditioned targets' units (docs/method.md §5).
  std::vector<double> lossHistory, heldOutLossHistory;
  long windows = 0;  // training windows
  long steps = 0;    // gradient steps taken
  double seconds = 0.0;
  SsrrFit fit;  // also stored in the model's info
};

// The early-stopping rule (docs/method.md §5): an epoch improves when its held-out loss is below
// the best so far by more than kMinRelativeImprovement of it; training stops after `patience`
// epochs in a row without one. patience 0 never stops.
class EarlyStopping {
 public:
  static constexpr double kMinRelativeImprovement = 1e-3;
  explicit EarlyStopping(int patience) : patience_(patience) {}
  // Records the next epoch's loss; true when it is the new best (keep its weights).
  bool record(double loss);
  bool shouldStop() const { return patience_ > 0 && sinceBest_ >= patience_; }
  int bestEpoch() const { return bestEpoch_; }  // 1-based; 0 before the first record
  double bestLoss() const { return best_; }

 private:
  int patience_;
  int epochs_ = 0, bestEpoch_ = 0, sinceBest_ = 0;
  double best_ = 0.0;
};

// Which episodes are held out: a seeded round(fraction x E) of the E episodes that have windows
// (at least 1 when fraction > 0 and E >= 2, never all of them). Indexed by episode.
std::vector<bool> heldOutEpisodes(const std::vector<SsrrWindow>& windows, int episodes,
                                  double fraction, uint64_t seed);

// The three splits by episode, indexed by episode. Validation: heldOutEpisodes(validation
// fraction), so the validation split does not move when a test split is added. Test: a seeded
// round(testFraction x E) of the remaining episodes with windows, drawn from their own stream, at
// least 1 when testFraction > 0 and never the last training episode. Train: the rest.
struct EpisodeSplit {
  std::vector<bool> validation, test;
};
EpisodeSplit splitEpisodes(const std::vector<SsrrWindow>& windows, int episodes,
                           double validationFraction, double testFraction, uint64_t seed);

// Pearson, Spearman, R² and the means and population stds of predicted window sums against
// their targets (NaN where undefined).
SsrrFitStats windowFitStats(const std::vector<double>& predicted,
                            const std::vector<double>& targets);

// The model's reward summed over each window (through predict(), as every user sees it).
std::vector<double> windowSums(const RewardModel& model, const Dataset& dataset,
                               const std::vector<SsrrWindow>& windows, int horizon);

// Trains `model` in place (Adam with the configured L2 weight decay, batches of windows, shuffled
// per epoch by a seeded RNG) on the training episodes of splitEpisodes (config
// validation_fraction, test_fraction), with the targets conditioned (config target_scaling) and,
// with a patience, early stopping on the validation loss; the test episodes are only scored.
// Then sets the model's output affine and fit record. `horizon` is the length of every window.
// Deterministic on CPU for a given seed and thread count.
SsrrResult trainSsrr(RewardModel& model, const Dataset& dataset,
                     const std::vector<SsrrWindow>& windows, int horizon, const SsrrConfig& config,
                     const SsrrOptions& options = {});

// Mean squared error of the window sums against xi (in its units) of `model` over `windows` (no
// training).
double ssrrLoss(const RewardModel& model, const Dataset& dataset,
                const std::vector<SsrrWindow>& windows, int horizon);

}  // namespace synil
