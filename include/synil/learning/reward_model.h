// SSRR's learned per-transition reward r_theta(s, a) (docs/method.md §5): an MLP on the normalised
// [s; a] vector, 2 hidden ReLU layers, scalar output. LibTorch lives behind a pimpl: this header
// includes no torch.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>

#include "synil/core/dataset.h"
#include "synil/core/normalizer.h"
#include "synil/core/synergy.h"
#include "synil/learning/learning_config.h"

namespace synil {

// How well the window sums of a model's rewards reproduce their targets xi (one set of windows).
struct SsrrFitStats {
  long windows = 0;
  double pearson = std::nan("");
  double spearman = std::nan("");
  double r2 = std::nan("");  // 1 - SSE / SST, in xi's own units
  double targetMean = std::nan(""), targetStd = std::nan("");
  double predictedMean = std::nan(""), predictedStd = std::nan("");
};

// The regression's record (docs/method.md §5): the fit on three splits of the episodes and how
// the convergence rule ended. Training fits the train windows; the validation windows pick the
// early-stopping epoch, so their R² is a validation score, biased upward; the test windows are
// seen by neither, and their R² is the reported fit and the quality gate. windows == 0: that
// split is empty.
struct SsrrFit {
  SsrrFitStats train, validation, test;
  long validationEpisodes = 0, testEpisodes = 0;
  int epochsRun = 0;                  // epochs trained
  int bestEpoch = 0;                  // 1-based epoch whose weights were kept
  long steps = 0;                     // gradient steps taken
  std::string stop = "fixed epochs";  // "fixed epochs" | "plateau" | "epoch cap"
};

// Test R² below this: synil_train_reward warns by name (docs/method.md §5).
constexpr double kSsrrFitWarningR2 = 0.8;
// Fewer test windows than this and the test R² is reported as too few to mean anything, not as a
// number: with a handful of windows one outlier moves it anywhere.
constexpr long kMinTestWindows = 30;
// The test R² when the test split has at least kMinTestWindows windows, else NaN.
double reportedTestR2(const SsrrFit& fit);

// Everything about a reward model except its weights: what it was trained on and how.
struct RewardModelInfo {
  int stateDim = 0;
  int actionDim = 0;
  SynergyParams synergy;  // H, S, eta of the targets it regressed
  SsrrConfig training;    // hidden size, epochs, batch, lr, weight decay, target scaling, stopping
  // r(s, a) = outputScale * net(s, a) + outputOffset, in double: the exact undo of the target
  // scaling, so that window sums are in xi's own units (identity with target_scaling none).
  double outputScale = 1.0;
  double outputOffset = 0.0;
  SsrrFit fit;
  uint64_t seed = 0;
  std::string trainedOn;     // dataset path, for provenance
  std::string synilVersion;  // version + git hash of the synil that trained it
};

// torch's intra-op threads and the BLAS's pool, process-wide, for predict(): one is the default
// of the reward service, whose process shares the cores with the nodes around it.
void setRewardInferenceThreads(int threads);

class RewardModel {
 public:
  // A freshly initialised network (torch::manual_seed(seed) first, so init is reproducible).
  RewardModel(const NormalizationStats& stats, const RewardModelInfo& info);
  ~RewardModel();
  RewardModel(RewardModel&&) noexcept;
  RewardModel& operator=(RewardModel&&) noexcept;
  RewardModel(const RewardModel&) = delete;
  RewardModel& operator=(const RewardModel&) = delete;

  // Rewards of T transitions given raw (un-normalised) T x dim(s) states and T x dim(a) actions.
  // Throws InputError when the column counts differ from the model's dims.
  Eigen::VectorXd predict(const RowMatrix& states, const RowMatrix& actions) const;
  Eigen::VectorXd predictEpisode(const Episode& episode) const;
  // One transition (for services answering single requests).
  double predictOne(const double* state, const double* action) const;

  // One file: weights + statistics + dims + hyperparameters + synergy params + synil version.
  void save(const std::string& path) const;
  // Throws InputError naming the file when it is missing, not a reward model, or inconsistent.
  static RewardModel load(const std::string& path);

  // Throws InputError naming both dims when `dataset` has other state/action dims.
  void checkCompatible(const Dataset& dataset, const std::string& dataPath = "") const;

  int stateDim() const;
  int actionDim() const;
  const NormalizationStats& stats() const;
  const RewardModelInfo& info() const;
  RewardModelInfo& mutableInfo();

  struct Impl;  // defined in src/learning/reward_model_impl.h (the trainer uses it)
  Impl& impl() { return *impl_; }
  const Impl& impl() const { return *impl_; }

 private:
  explicit RewardModel(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// "synil <version> (<git hash>)", as stored in every artefact.
std::string synilVersionString();

}  // namespace synil
