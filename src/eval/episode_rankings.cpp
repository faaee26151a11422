#include "synil/eval/episode_rankings.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace synil {

std::vector<double> EpisodeRanking::oriented() const {
  std::vector<double> out;
  double lowest = std::numeric_limits<double>::infinity();
  for (double v : values) {
    out.push_back(higherIsBetter ? v : -v);
    if (std::isfinite(out.back())) lowest = std::min(lowest, out.back());
  }
  if (!std::isfinite(lowest)) lowest = 0.0;
  for (double& v : out)
    if (!std::isfinite(v)) v = lowest - 1.0;  // all unscored episodes tie below every scored one
  return out;
}

long EpisodeRanking::unscored() const {
  return std::count_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); });
}

namespace {

double meanOfFinite(const std::vector<double>& values) {
  double sum = 0.0;
  long n = 0;
  for (double v : values)
    if (std::isfinite(v)) sum += v, ++n;
  return n > 0 ? sum / n : std::nan("");
}

}  // namespace

std::vector<EpisodeRanking> episodeRankings(const Dataset& data, const NormalizationStats& stats,
                                            const RankingParams& params) {
  std::vector<EpisodeRanking> out{{"mean_xi", true, {}},           {"mean_ln_zeta", true, {}},
                                  {"mean_ln_sigma", true, {}},     {"duration", false, {}},
                                  {"path_length", false, {}},      {"idle_share", false, {}},
                                  {"mean_squared_jerk", false, {}}};
  std::vector<int> dims = params.pathDims;
  if (dims.empty())
    for (int d = 0; d < data.stateDim; ++d) dims.push_back(d);
  SynergyScorer scorer(data.dims(), params.synergy.horizon, params.synergy.eta);
  for (const Episode& e : data.episodes) {
    RowMatrix normalized = stateActionRows(e);
    stats.normalizeRows(normalized);
    std::vector<double> xi, lnZeta, lnSigma;
    for (long start : windowStarts(e.steps(), params.synergy.horizon, params.synergy.stride)) {
      const WindowScoreParts p =
          scoreParts(scorer, normalized.middleRows(start, params.synergy.horizon));
      xi.push_back(p.xi);
      lnZeta.push_back(p.lnZeta);
      lnSigma.push_back(p.lnMeanStd);
    }
    out[0].values.push_back(meanOfFinite(xi));
    out[1].values.push_back(meanOfFinite(lnZeta));
    out[2].values.push_back(meanOfFinite(lnSigma));
    out[3].values.push_back(static_cast<double>(e.steps()));
    // The state's motion in the normalised columns of `dims`.
    const long T = e.steps();
    double path = 0.0, jerk = 0.0;
    long idle = 0, jerkTerms = 0;
    for (long t = 0; t + 1 < T; ++t) {
      double step2 = 0.0, stepMax = 0.0;
      for (int d : dims) {
        const double delta = (normalized(t + 1, d) - normalized(t, d));
        step2 += delta * delta;
        stepMax = std::max(stepMax, std::abs(delta));
      }
      path += std::sqrt(step2);
      idle += stepMax < params.idleMotion;
    }
    for (long t = 0; t + 3 < T; ++t, ++jerkTerms)
      for (int d : dims) {
        const double third = normalized(t + 3, d) - 3.0 * normalized(t + 2, d) +
                             3.0 * normalized(t + 1, d) - normalized(t, d);
        jerk += third * third;
      }
    out[4].values.push_back(path);
    out[5].values.push_back(T > 1 ? static_cast<double>(idle) / (T - 1) : std::nan(""));
    out[6].values.push_back(jerkTerms > 0 ? jerk / jerkTerms : std::nan(""));
  }
  return out;
}

std::vector<EpisodeRanking> rewardRankings(const std::vector<Eigen::VectorXd>& perStep) {
  std::vector<EpisodeRanking> out{{"ssrr_reward_sum", true, {}}, {"ssrr_reward_mean", true, {}}};
  for (const Eigen::VectorXd& r : perStep) {
    out[0].values.push_back(r.sum());
    out[1].values.push_back(r.size() > 0 ? r.mean() : std::nan(""));
  }
  return out;
}

WindowSums windowSums(const Dataset& data, const NormalizationStats& stats,
                      const SynergyParams& params, const std::vector<Eigen::VectorXd>& predicted) {
  WindowSums out;
  SynergyScorer scorer(data.dims(), params.horizon, params.eta);
  for (std::size_t i = 0; i < data.episodes.size(); ++i) {
    const Episode& e = data.episodes[i];
    if (e.rewards.size() != e.steps()) continue;
    RowMatrix normalized = stateActionRows(e);
    stats.normalizeRows(normalized);
    for (long start : windowStarts(e.steps(), params.horizon, params.stride)) {
      out.episode.push_back(static_cast<int>(i));
      out.start.push_back(start);
      out.truth.push_back(e.rewards.segment(start, params.horizon).sum());
      out.parts.push_back(scoreParts(scorer, normalized.middleRows(start, params.horizon)));
      out.xi.push_back(out.parts.back().xi);
      if (!predicted.empty())
        out.predicted.push_back(predicted[i].segment(start, params.horizon).sum());
    }
  }
  return out;
}

}  // namespace synil
