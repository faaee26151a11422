// synil_tune's output file (tuned.yaml): the chosen synergy parameters and what they were chosen
// on, read back by synil_score --params, the scoring node's `params` parameter and the pipeline,
// so that live scores are made with the parameters the reward model was trained on.
#pragma once

#include <string>
#include <vector>

#include "synil/core/dataset.h"
#include "synil/core/synergy.h"

namespace synil {

struct TunedParams {
  SynergyParams synergy;
  int stateDim = 0;  // of the data the parameters were chosen on
  int actionDim = 0;
  // Provenance (not needed to use the parameters).
  std::string input;
  std::string criterion;  // e.g. "paired_auc"
  double criterionValue = 0.0;
  long candidates = 0;
  long episodes = 0;
  unsigned long long seed = 0;
  std::vector<std::string> degradations;
};

// Writes with the synil version; doubles keep 17 significant digits (a round trip is exact).
void saveTunedParams(const std::string& path, const TunedParams& params);
// Throws InputError naming the file and the missing or bad field.
TunedParams loadTunedParams(const std::string& path);
// Throws InputError when the parameters were chosen on data of other dimensions.
void checkTunedParamsMatch(const TunedParams& params, int stateDim, int actionDim,
                           const std::string& paramsPath, const std::string& dataPath);

}  // namespace synil
