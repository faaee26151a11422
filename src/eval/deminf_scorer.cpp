#include "synil/eval/deminf_scorer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <numeric>
#include <random>

#include "synil/core/errors.h"
#include "synil/core/portable_random.h"

namespace synil {

namespace {

RowMatrix stacked(const Dataset& data, const std::vector<int>& episodes, bool states) {
  long rows = 0;
  for (int e : episodes) rows += data.episodes[e].steps();
  RowMatrix out(rows, states ? data.stateDim : data.actionDim);
  long at = 0;
  for (int e : episodes) {
    const Episode& ep = data.episodes[e];
    out.middleRows(at, ep.steps()) = states ? ep.states : ep.actions;
    at += ep.steps();
  }
  return out;
}

// Times the phases of one call: each lap() returns the seconds since the previous one.
class PhaseClock {
 public:
  PhaseSeconds lap() {
    const auto wall = std::chrono::steady_clock::now();
    const std::clock_t cpu = std::clock();
    const PhaseSeconds s{std::chrono::duration<double>(wall - wall_).count(),
                         static_cast<double>(cpu - cpu_) / CLOCKS_PER_SEC};
    wall_ = wall;
    cpu_ = cpu;
    return s;
  }

 private:
  std::chrono::steady_clock::time_point wall_ = std::chrono::steady_clock::now();
  std::clock_t cpu_ = std::clock();
};

}  // namespace

DemInfScorerResult demInfScoreDataset(const Dataset& data, const DemInfScorerParams& params) {
  const int episodes = static_cast<int>(data.episodes.size());
  if (episodes < 2)
    throw InputError("mutual_information: needs at least 2 episodes (one held out), got " +
                     std::to_string(episodes));
  // The held-out episodes: the first round(f n) (at least 1, at most n − 1) of a seeded shuffle.
  std::vector<int> order(episodes);
  std::iota(order.begin(), order.end(), 0);
  std::mt19937 g(params.vae.seed);
  for (int i = episodes - 1; i > 0; --i) std::swap(order[i], order[detail::uniformInt(g, 0, i)]);
  const int held =
      std::clamp(static_cast<int>(std::lround(params.heldOutFraction * episodes)), 1, episodes - 1);
  DemInfScorerResult result;
  result.heldOutEpisodes.assign(order.begin(), order.begin() + held);
  std::sort(result.heldOutEpisodes.begin(), result.heldOutEpisodes.end());
  std::vector<int> trainEpisodes(order.begin() + held, order.end());
  std::sort(trainEpisodes.begin(), trainEpisodes.end());
  std::vector<int> all(episodes);
  std::iota(all.begin(), all.end(), 0);

  VaeParams stateParams = params.vae, actionParams = params.vae;
  if (stateParams.latentDim == 0) stateParams.latentDim = std::max(1, data.stateDim - 1);
  if (actionParams.latentDim == 0) actionParams.latentDim = std::max(1, data.actionDim - 1);
  actionParams.seed = params.vae.seed + 1;
  PhaseClock clock;
  const Vae stateVae =
      Vae::train(stacked(data, trainEpisodes, true), stacked(data, result.heldOutEpisodes, true),
                 stateParams, &result.stateFit);
  result.timings.stateVae = clock.lap();
  const Vae actionVae =
      Vae::train(stacked(data, trainEpisodes, false), stacked(data, result.heldOutEpisodes, false),
                 actionParams, &result.actionFit);
  result.timings.actionVae = clock.lap();

  std::vector<int> episodeOf;
  for (int e = 0; e < episodes; ++e) episodeOf.insert(episodeOf.end(), data.episodes[e].steps(), e);
  const RowMatrix zs = stateVae.encodeMean(stacked(data, all, true));
  const RowMatrix za = actionVae.encodeMean(stacked(data, all, false));
  result.timings.encode = clock.lap();
  result.scores = demInfEpisodeScores(zs, za, episodeOf, episodes, params.ksg);
  result.timings.ksg = clock.lap();
  return result;
}

}  // namespace synil
