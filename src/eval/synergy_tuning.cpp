#include "synil/eval/synergy_tuning.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include "synil/core/correlation.h"
#include "synil/core/errors.h"

namespace synil {
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

// ζ and σ̄ of every window of one episode (η = 0: the score of any η follows from them).
std::vector<WindowScore> windowsOf(const Episode& episode, const NormalizationStats& stats,
                                   SynergyScorer& scorer, int stride) {
  RowMatrix rows = stateActionRows(episode);
  stats.normalizeRows(rows);
  std::vector<WindowScore> windows;
  scoreEpisodeWindows(scorer, rows, stride, windows);
  return windows;
}

// Candidates sharing (H, S) share their windows; only η differs.
std::map<std::pair<int, int>, std::vector<size_t>> byWindowing(
    const std::vector<SynergyParams>& candidates) {
  std::map<std::pair<int, int>, std::vector<size_t>> groups;
  for (size_t i = 0; i < candidates.size(); ++i)
    groups[{candidates[i].horizon, candidates[i].stride}].push_back(i);
  return groups;
}

// Mean of the windows' scores at η, a degenerate window counting as `floor`; NaN without windows.
double episodeValue(const std::vector<WindowScore>& windows, double eta, double floor) {
  if (windows.empty()) return kNaN;
  double sum = 0.0;
  for (const WindowScore& w : windows)
    sum += w.valid ? synergyScore(w.synergyLevel, w.meanStd, eta) : floor;
  return sum / static_cast<double>(windows.size());
}

double lowestValidScore(const std::vector<std::vector<WindowScore>>& episodes, double eta) {
  double lowest = std::numeric_limits<double>::infinity();
  for (const auto& windows : episodes)
    for (const WindowScore& w : windows)
      if (w.valid) lowest = std::min(lowest, synergyScore(w.synergyLevel, w.meanStd, eta));
  return std::isfinite(lowest) ? lowest : 0.0;  // no valid window at all: any constant will do
}

double tierRank(const std::string& tier) {
  if (tier == "worse") return 0.0;
  if (tier == "okay") return 1.0;
  if (tier == "better") return 2.0;
  return kNaN;
}

}  // namespace

int halfHorizonStride(int horizon) { return std::max(1, horizon / 2); }

std::vector<SynergyParams> candidateGrid(const std::vector<int>& horizons,
                                         const std::vector<double>& etas, int fixedStride) {
  std::vector<SynergyParams> grid;
  for (int h : horizons)
    for (double eta : etas)
      grid.push_back({h, fixedStride > 0 ? fixedStride : halfHorizonStride(h), eta});
  return grid;
}

std::vector<DegradedPair> degradeDataset(const Dataset& dataset,
                                         const std::vector<Degradation>& kinds, uint64_t seed,
                                         const DegradationSizes& sizes) {
  const Eigen::VectorXd delta = motionScale(dataset);
  std::vector<DegradedPair> pairs;
  pairs.reserve(dataset.episodes.size() * kinds.size());
  for (size_t e = 0; e < dataset.episodes.size(); ++e)
    for (Degradation kind : kinds)
      pairs.push_back({e, kind,
                       degradeEpisode(dataset.episodes[e], kind, delta,
                                      degradationSeed(seed, e, kind), sizes)});
  return pairs;
}

std::vector<CandidateCriterion> evaluateCriterion(const Dataset& dataset,
                                                  const NormalizationStats& stats,
                                                  const std::vector<DegradedPair>& pairs,
                                                  const std::vector<Degradation>& kinds,
                                                  const std::vector<SynergyParams>& candidates) {
  if (stats.dims() != dataset.dims())
    throw InputError("synil_tune: the statistics have " + std::to_string(stats.dims()) +
                     " dimensions, the data " + std::to_string(dataset.dims()));
  std::vector<CandidateCriterion> result(candidates.size());
  for (const auto& [windowing, members] : byWindowing(candidates)) {
    const auto [horizon, stride] = windowing;
    SynergyScorer scorer(dataset.dims(), horizon, 0.0);
    std::vector<std::vector<WindowScore>> originals, copies;
    for (const Episode& e : dataset.episodes)
      originals.push_back(windowsOf(e, stats, scorer, stride));
    for (const DegradedPair& p : pairs)
      copies.push_back(windowsOf(p.degraded, stats, scorer, stride));
    long windows = 0, invalid = 0;
    for (const auto& w : originals) {
      windows += static_cast<long>(w.size());
      for (const WindowScore& s : w) invalid += s.valid ? 0 : 1;
    }
    for (size_t c : members) {
      CandidateCriterion& out = result[c];
      out.params = candidates[c];
      out.invalidFraction = windows > 0 ? static_cast<double>(invalid) / windows : kNaN;
      const double eta = candidates[c].eta;
      const double floor =
          std::min(lowestValidScore(originals, eta), lowestValidScore(copies, eta));
      std::vector<double> wins(kinds.size(), 0.0), counts(kinds.size(), 0.0);
      for (size_t i = 0; i < pairs.size(); ++i) {
        const double original = episodeValue(originals[pairs[i].original], eta, floor);
        const double degraded = episodeValue(copies[i], eta, floor);
        if (std::isnan(original) || std::isnan(degraded)) continue;
        const size_t k = static_cast<size_t>(std::find(kinds.begin(), kinds.end(), pairs[i].kind) -
                                             kinds.begin());
        if (k == kinds.size())
          throw std::invalid_argument("evaluateCriterion: a pair's kind is not among `kinds`");
        wins[k] += original > degraded ? 1.0 : original == degraded ? 0.5 : 0.0;
        counts[k] += 1.0;
      }
      double allWins = 0.0, allCounts = 0.0;
      for (size_t k = 0; k < kinds.size(); ++k) {
        out.aucByKind.push_back(counts[k] > 0 ? wins[k] / counts[k] : kNaN);
        allWins += wins[k];
        allCounts += counts[k];
      }
      out.pairs = static_cast<long>(allCounts);
      out.auc = !pairs.empty() && 2.0 * allCounts >= static_cast<double>(pairs.size())
                    ? allWins / allCounts
                    : kNaN;
    }
  }
  return result;
}

size_t bestCandidate(const std::vector<CandidateCriterion>& criteria) {
  size_t best = criteria.size();
  for (size_t i = 0; i < criteria.size(); ++i)
    if (!std::isnan(criteria[i].auc) &&
        (best == criteria.size() || criteria[i].auc > criteria[best].auc))
      best = i;
  if (best == criteria.size())
    throw InputError(
        "synil_tune: no candidate has a criterion: the episodes are shorter than every horizon");
  return best;
}

TrueSignal cumulativeRewardSignal(const Dataset& dataset) {
  TrueSignal truth;
  truth.name = "reward summed over the window";
  for (const Episode& e : dataset.episodes) {
    if (e.rewards.size() != e.steps())
      throw InputError("episode '" + e.name + "' has no per-step rewards (" +
                       std::to_string(e.rewards.size()) + " for " + std::to_string(e.steps()) +
                       " steps)");
    Eigen::VectorXd running(e.steps());
    double sum = 0.0;
    for (long t = 0; t < e.steps(); ++t) running[t] = sum += e.rewards[t];
    truth.afterStep.push_back(running);
    truth.before.push_back(0.0);
  }
  return truth;
}

std::vector<CandidateOracle> evaluateOracle(const Dataset& dataset, const NormalizationStats& stats,
                                            const TrueSignal& truth,
                                            const std::vector<SynergyParams>& candidates) {
  if (truth.afterStep.size() != dataset.episodes.size() ||
      truth.before.size() != dataset.episodes.size())
    throw std::invalid_argument("evaluateOracle: the true signal does not cover every episode");
  std::vector<CandidateOracle> result(candidates.size());
  for (const auto& [windowing, members] : byWindowing(candidates)) {
    const auto [horizon, stride] = windowing;
    SynergyScorer scorer(dataset.dims(), horizon, 0.0);
    std::vector<std::vector<WindowScore>> windows;
    for (const Episode& e : dataset.episodes)
      windows.push_back(windowsOf(e, stats, scorer, stride));
    for (size_t c : members) {
      const double eta = candidates[c].eta;
      std::vector<double> scores, made, episodeMeans, tiers;
      for (size_t e = 0; e < windows.size(); ++e) {
        const Eigen::VectorXd& level = truth.afterStep[e];
        if (level.size() != dataset.episodes[e].steps())
          throw std::invalid_argument("evaluateOracle: the true signal of episode '" +
                                      dataset.episodes[e].name + "' has the wrong length");
        double sum = 0.0;
        long valid = 0;
        for (const WindowScore& w : windows[e]) {
          if (!w.valid) continue;  // the reward model never trains on them (no movement)
          const double xi = synergyScore(w.synergyLevel, w.meanStd, eta);
          const long start = w.windowStart, end = start + horizon - 1;
          scores.push_back(xi);
          made.push_back(level[end] - (start > 0 ? level[start - 1] : truth.before[e]));
          sum += xi;
          ++valid;
        }
        const double tier = tierRank(dataset.episodes[e].info.tier);
        if (valid > 0 && !std::isnan(tier)) {
          episodeMeans.push_back(sum / valid);
          tiers.push_back(tier);
        }
      }
      CandidateOracle& out = result[c];
      out.params = candidates[c];
      out.windows = static_cast<long>(scores.size());
      out.spearman = spearman(scores, made);
      out.pearson = pearson(scores, made);
      out.tierSpearman = spearman(episodeMeans, tiers);
    }
  }
  return result;
}

size_t oracleCandidate(const std::vector<CandidateOracle>& oracle) {
  size_t best = oracle.size();
  for (size_t i = 0; i < oracle.size(); ++i)
    if (!std::isnan(oracle[i].spearman) &&
        (best == oracle.size() || oracle[i].spearman > oracle[best].spearman))
      best = i;
  if (best == oracle.size())
    throw InputError("synil_tune --oracle: no candidate has a correlation with the true signal");
  return best;
}

}  // namespace synil
