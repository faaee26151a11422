// Labels of episodes for synil_validate: read from a CSV `episode,label[,group]` or taken from
// the dataset itself (its returns, rewards, success flags or tiers). Every problem is an
// InputError naming the file and line (or the episode).
#pragma once

#include <string>
#include <vector>

#include "synil/core/dataset.h"

namespace synil {

struct EpisodeLabels {
  std::vector<double> values;       // one per dataset episode, in dataset order
  std::vector<std::string> groups;  // empty, or one per episode (resampled as whole groups)
  std::string source;               // e.g. "labels.csv" or "dataset: return"
};

// Header `episode,label` or `episode,label,group` (a first line naming other columns is an
// error). Errors: an episode not in the dataset, a duplicate, a non-numeric or non-finite label,
// a dataset episode without a line, all labels equal.
EpisodeLabels readLabelsCsv(const std::string& path, const Dataset& data);

// kind: "return" (sum of the per-step rewards), "max-reward", "final-reward", "success" (0/1),
// "tier" (worse 1, okay 2, better 3). Errors name the episode that lacks what `kind` needs and
// reject a constant label.
EpisodeLabels labelsFromDataset(const Dataset& data, const std::string& kind,
                                const std::string& input);
// The kind a dataset offers first: "return" if every episode has rewards, else "tier" if every
// episode has one, else "" (then the user must give --labels).
std::string defaultLabelKind(const Dataset& data);

}  // namespace synil
