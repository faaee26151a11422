// A score reference from disk: a synil_score output (scores CSV) and its SCORES.meta.yaml, whose
// H, η and dimensions must be those of the scores it is compared with (docs/formats.md).
#pragma once

#include <string>
#include <vector>

#include "synil/core/score_reference.h"

namespace synil {

struct ScoreReferenceFile {
  std::string path;          // the scores CSV
  std::string metaPath;      // path + ".meta.yaml"
  ScoreReference reference;  // its valid windows
  long windows = 0;          // all windows, valid or not
  int horizon = 0, stride = 0;
  double eta = 0.0;
  int stateDim = 0, actionDim = 0;
  std::vector<std::string> names;  // of [s; a], from the statistics block
};

// Throws InputError naming the file (and field) for an unreadable CSV or sidecar, a missing or
// mistyped field, or a reference without a single valid window.
ScoreReferenceFile loadScoreReference(const std::string& csvPath);

// "" when live scores of these parameters are comparable with the reference; else an error naming
// the sidecar, the field and both values. `names` null: not known (online statistics), unchecked;
// stateDim < 0: dimensions not known yet, only H and eta checked.
std::string scoreReferenceMismatch(const ScoreReferenceFile& ref, int horizon, double eta,
                                   int stateDim, int actionDim,
                                   const std::vector<std::string>* names,
                                   const std::string& liveSource);

}  // namespace synil
