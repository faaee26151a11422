// The label-free rankings synil_validate compares with labels and synil_curate selects by, beyond
// episodeRankings (episode_rankings.h): the SSRR reward model's and synil_doctor's score, and the
// --path-dims option both tools read. Header-only: the two tools share it, no library needs it.
#pragma once

#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "synil/cli/command_line.h"
#include "synil/core/errors.h"
#include "synil/eval/doctor.h"
#include "synil/eval/doctor_input.h"
#include "synil/eval/episode_rankings.h"
#include "synil/eval/peer_rankings.h"
#include "synil/learning/reward_model.h"

namespace synil {

// --path-dims (or `option`): state columns by name (the dataset's state names, or s_N) or index.
inline std::vector<int> parsePathDims(const std::string& list, const Dataset& data,
                                      const std::string& option = "--path-dims") {
  std::vector<int> dims;
  for (const std::string& item : commaList(list)) {
    int found = -1;
    for (int d = 0; d < data.stateDim; ++d)
      if ((d < static_cast<int>(data.stateNames.size()) && data.stateNames[d] == item) ||
          item == "s_" + std::to_string(d) || item == std::to_string(d))
        found = d;
    if (found < 0) {
      std::string names;
      for (const std::string& n : data.stateNames) names += (names.empty() ? "" : ", ") + n;
      throw InputError(option + ": '" + item + "' is not a state column (" + names + ")");
    }
    dims.push_back(found);
  }
  return dims;
}

// The SSRR model's per-step rewards of every episode (checked against the data first).
inline std::vector<Eigen::VectorXd> predictedRewards(const std::string& rewardPath,
                                                     const Dataset& data,
                                                     const std::string& input) {
  const RewardModel reward = RewardModel::load(rewardPath);
  reward.checkCompatible(data, input);
  std::vector<Eigen::VectorXd> predicted;
  for (const Episode& e : data.episodes) predicted.push_back(reward.predictEpisode(e));
  return predicted;
}

// synil_doctor's 0-100 score per episode at the given synergy parameters (higher = better; NaN
// for an episode the report does not score). `stats` null: the input's own statistics.
inline EpisodeRanking doctorScoreRanking(const DoctorInput& in, const NormalizationStats* stats,
                                         const std::string& statsPath, const SynergyParams& synergy,
                                         const std::string& input) {
  DoctorParams doctorParams;
  doctorParams.synergy = synergy;
  const DoctorReport doctor =
      runDoctor(in.data, in.evidence, in.unreadable, stats, statsPath, doctorParams, input);
  std::map<std::string, double> score;
  for (const EpisodeReport& e : doctor.episodes) score[e.name] = e.score;
  EpisodeRanking ranking{"doctor_score", true, {}};
  for (const Episode& e : in.data.episodes)
    ranking.values.push_back(score.count(e.name) ? score[e.name] : std::nan(""));
  return ranking;
}

// The peer scorers' options synil_validate and synil_curate share (docs/peer_scorers.md):
// --rate HZ, --sparc-dims LIST, --peer-seed N, and the BC ensemble's --peer-folds K and
// --peer-bc-steps N (synil_peer_scores' --folds and --bc-steps, the same defaults). The dims stay
// text until the dataset is read.
struct PeerRankingOptions {
  PeerRankingParams params;
  std::string sparcDims;
};
inline bool parsePeerRankingOption(CommandLine& args, PeerRankingOptions& peer) {
  if (args.is("--rate")) {
    peer.params.rateHz = args.number();
    if (!(peer.params.rateHz > 0.0)) throw InputError("--rate: must be > 0 (Hz)");
  } else if (args.is("--sparc-dims")) {
    peer.sparcDims = args.value();
  } else if (args.is("--peer-seed")) {
    const auto seed = static_cast<std::uint32_t>(args.unsignedInteger());
    peer.params.deminf.ksg.seed = seed;
    peer.params.deminf.vae.seed = seed;
    peer.params.ensemble.ensemble.seed = seed;
    peer.params.ensemble.foldSeed = seed;
  } else if (args.is("--peer-folds")) {
    peer.params.ensemble.folds = args.integer(2);
  } else if (args.is("--peer-bc-steps")) {
    peer.params.ensemble.ensemble.steps = args.integer(1);
  } else {
    return false;
  }
  return true;
}
// The peer rankings named, the dims resolved against the dataset.
inline std::vector<EpisodeRanking> namedPeerRankings(const Dataset& data,
                                                     const std::vector<std::string>& names,
                                                     PeerRankingOptions peer,
                                                     const std::string& input) {
  peer.params.sparcDims = parsePathDims(peer.sparcDims, data, "--sparc-dims");
  return peerRankings(data, names, peer.params, input);
}

// --ranking-file NAME=SCORES.csv: a ranking read from a file (rankingFromCsv's format).
inline std::pair<std::string, std::string> parseRankingFileOption(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw InputError("--ranking-file: '" + text + "' is not NAME=SCORES.csv");
  return {text.substr(0, eq), text.substr(eq + 1)};
}

}  // namespace synil
