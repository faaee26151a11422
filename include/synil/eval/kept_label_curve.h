// The kept-label curve (synil_validate, docs/validate.md): the mean label of the episodes a
// ranking keeps as its worst-ranked ones are removed one at a time, the way curation is judged
// (DemInf, CUPID, SCIZOR report it for operator tiers). Pure statistics, no ROS.
#pragma once

#include <vector>

#include "synil/eval/rank_agreement.h"

namespace synil {

// How many of n episodes a keep fraction F in (0, 1] keeps: round half up of F n, at least 1
// (floor(F n + 1/2) in double precision). synil_curate's rule, and where the curve is read at
// "keep 2/3" and "keep 1/3".
long keptCountForFraction(double fraction, long n);

struct KeptLabelCurve {
  // meanLabel[k], k = 0 .. n-1: the mean label of the n - k best-ranked episodes. Tied values are
  // averaged over their orders: where the cut falls inside a tie, the tied episodes count with
  // their mean label (the expectation under random tie-breaking), so a constant ranking gives
  // the flat mean label.
  std::vector<double> meanLabel;
  // The mean over the removal steps k = 1 .. n-1 of (meanLabel[k] - meanLabel[0]), in label
  // units: 0 for the random curve (its expectation is the flat mean label), > 0 when the removed
  // episodes were worse than average. NaN for fewer than 2 episodes.
  double area = 0.0;
};

// `oriented`: higher = better (EpisodeRanking::oriented()); one value per label.
KeptLabelCurve keptLabelCurve(const std::vector<double>& oriented,
                              const std::vector<double>& labels);

struct KeptLabelBand {
  KeptLabelCurve curve;           // on all episodes
  std::vector<double> low, high;  // per removal step k of the full curve
  Interval areaInterval;
};

// The curve with a percentile bootstrap band: each draw (episode indices, bootstrapDraws) gives
// a curve of its own size m, read at the full curve's kept fraction (n - k) / n as the
// keptCountForFraction of m (so with episode resampling, m = n, at the same step k).
KeptLabelBand keptLabelBand(const std::vector<double>& oriented, const std::vector<double>& labels,
                            const std::vector<std::vector<int>>& draws, double level);

}  // namespace synil
