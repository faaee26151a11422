// DemInf's `mutual_information` scorer on a whole dataset: a β-VAE for the states and one for
// the actions (trained with a held-out share of the episodes), then DemInf's KSG score over the
// pairs of encoder means (docs/peer_scorers.md).
#pragma once

#include <vector>

#include "synil/core/dataset.h"
#include "synil/eval/deminf_score.h"
#include "synil/learning/vae.h"

namespace synil {

struct DemInfScorerParams {
  DemInfParams ksg;
  // latentDim 0: the input size − 1 (at least 1), as the reference's robomimic state VAEs
  // (13 → 12 state, 7 → 6 action). The action VAE is seeded with vae.seed + 1.
  VaeParams vae;
  double heldOutFraction = 0.1;  // of the episodes (at least 1), chosen with vae.seed
};

// Seconds of one phase: wall clock, and the process's CPU time (std::clock), which a loaded
// machine inflates less.
struct PhaseSeconds {
  double wall = 0.0, cpu = 0.0;
};

// Where the time goes (synil_bench_deminf prints it).
struct DemInfTimings {
  PhaseSeconds stateVae, actionVae;  // Vae::train, held-out checks included
  PhaseSeconds encode;               // the encoder means of every sample
  PhaseSeconds ksg;                  // demInfEpisodeScores: the neighbour counts, the aggregation
};

struct DemInfScorerResult {
  DemInfResult scores;  // every episode is scored, the held-out ones included
  VaeFit stateFit, actionFit;
  std::vector<int> heldOutEpisodes;
  DemInfTimings timings;
};

// Throws InputError when the dataset has fewer than 2 episodes.
DemInfScorerResult demInfScoreDataset(const Dataset& data, const DemInfScorerParams& params = {});

}  // namespace synil
