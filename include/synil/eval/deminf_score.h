// DemInf's per-episode quality score (Hejna et al. 2025, "Robot Data Curation with Mutual
// Information Estimators"; reference code jhejna/demonstration-information,
// scripts/quality/quality_estimators.py): each sample's share of a KSG estimate of I(S;A) in
// random batches, clipped, standardised and averaged per episode (docs/peer_scorers.md).
//
// The representation is the caller's: DemInf feeds the means of two VAEs' encoders (states,
// actions); any pair of per-sample vectors works here.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "synil/core/dataset.h"

namespace synil {

// The reference's values (estimate_quality.py, get_dataset_and_score_fn for "ksg").
struct DemInfParams {
  std::vector<int> ks{5, 6, 7};    // np.arange(5, 8), averaged
  long batchSize = 1024;           // --batch_size default; min(batchSize, samples) is used
  int repeats = 4;                 // the dataset streamed 4 times, each in a fresh random order
  double clipLowPercentile = 1.0;  // every sample score clipped to [P1, P99] …
  double clipHighPercentile = 99.0;
  std::uint32_t seed = 0;  // the shuffles (std::mt19937, portable_random.h)
};

struct DemInfResult {
  // Per episode: the mean of its samples' clipped, standardised scores, a sample counting once
  // per batch it was scored in (NaN for an episode none of whose samples was scored).
  Eigen::VectorXd episodeScores;
  long batchSize = 0;        // the batch size used
  long batches = 0;          // full batches scored (the stream's remainder is dropped)
  long scores = 0;           // (sample, batch) scores kept
  long undefinedScores = 0;  // dropped: ε = 0 for some k (k or more copies of the sample)
};

// zs, za: one row per sample (the same number of rows); episodeOf[i] in [0, episodes) is the
// episode of row i. Per batch of B rows, a sample's score is −mean over k of
// [ψ(n_s + 1) + ψ(n_a + 1)], its KSG contribution less the batch's constant mean ψ(k) + ψ(B).
// Throws std::invalid_argument on mismatched sizes or fewer than max(ks) + 1 samples.
DemInfResult demInfEpisodeScores(const RowMatrix& zs, const RowMatrix& za,
                                 const std::vector<int>& episodeOf, int episodes,
                                 const DemInfParams& params = {});

// numpy.percentile's default (linear interpolation between order statistics), p in [0, 100].
double linearPercentile(std::vector<double> values, double p);

// Each column less its mean, over its standard deviation (population); a constant column is 0.
RowMatrix standardizedColumns(const RowMatrix& m);

}  // namespace synil
