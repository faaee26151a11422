// synil_curate's selection (docs/curation.md): rank a dataset's episodes by a named ranking and
// keep the top fraction or drop the bottom k. Which rankings exist, the seeded random ranking, a
// user's own scores from a CSV, the keep count, the tie rule and the per-episode list. Pure
// computation, no ROS, no file format of the dataset.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "synil/eval/episode_rankings.h"

namespace synil {

// What --ranking names. InputError for an unknown name (listing the known ones), a seed that is
// not a non-negative integer, or file: without a path.
struct RankingSpec {
  enum Kind {
    kEpisode,
    kDoctor,
    kReward,
    kRandom,
    kFile,
    kLabel,
    kPeer,
    kDurationLongerFirst
  } kind = kEpisode;
  std::string name;   // as given, e.g. "mean_xi", "random:3", "file:scores.csv"
  uint64_t seed = 0;  // kRandom
  std::string path;   // kFile
  // kLabel ("label:tier"): the dataset's own label (episode_labels.h's kinds), the oracle a
  // label-free ranking is measured against; it needs what the label needs (tiers, rewards).
  std::string labelKind;
};
RankingSpec parseRankingSpec(const std::string& text);
// The names --ranking accepts, for --help and errors.
std::string knownRankingNames();

// The peer scorers' rankings (docs/peer_scorers.md; computed by peer_rankings.h, only when
// named): mutual_information, sparc, compatibility, bc_loss, action_std.
const std::vector<std::string>& peerRankingNames();
bool isPeerRanking(const std::string& name);

// "duration_longer_first": the episode's steps, longer = better; duration's opposite direction,
// for data where short episodes are the failed ones (D4RL's falls). A curation-only ranking:
// synil_validate leaves it out, since its Spearman is minus duration's and its partial Spearman
// given duration is 0 by construction.
inline constexpr const char* kDurationLongerFirst = "duration_longer_first";
EpisodeRanking durationLongerFirstRanking(const Dataset& data);

// A uniform [0, 1) value per episode from std::mt19937(seed) (portable draws): higher = better.
EpisodeRanking randomRanking(std::size_t episodes, uint64_t seed, const std::string& name);

// A CSV with the header 'episode,score' (higher = better), one line per episode. InputError
// naming the file and line: a bad header or field count, a non-finite score, an episode not in
// the dataset, an episode twice; and naming the episodes the file misses (all of them counted).
EpisodeRanking rankingFromCsv(const std::string& path, const std::vector<std::string>& episodes,
                              const std::string& name);

// Exactly one of the two is set: keep the top fraction (in (0, 1]) or drop the bottom k.
struct CurationRule {
  bool byFraction = false;
  double keepFraction = 0.0;  // byFraction: keep keptCountForFraction(F, n) (round half up, >= 1)
  bool byDrop = false;
  long drop = 0;  // byDrop: keep n - drop
};
// The number kept. InputError: neither or both set, a fraction outside (0, 1], drop < 0 or
// drop >= n (nothing would be left).
long keptCount(const CurationRule& rule, long episodes);

struct RankedEpisode {
  std::string name;
  double value = 0.0;  // the ranking's raw value (NaN: unscored)
  long rank = 0;       // 1 = best
  bool kept = false;
};

struct EpisodeSelection {
  std::string ranking, direction;
  long kept = 0;
  std::vector<RankedEpisode> episodes;   // in dataset order
  std::vector<int> keptIndices() const;  // dataset order
};

// Ranks by the oriented values (higher = better, unscored episodes last); ties keep dataset order
// (the earlier episode ranks better). The `kept` best-ranked are kept.
EpisodeSelection selectEpisodes(const EpisodeRanking& ranking,
                                const std::vector<std::string>& episodes, const CurationRule& rule);

// 'episode,value,rank,status' (status kept | dropped), one line per episode in dataset order,
// values with 17 significant digits (empty when unscored).
std::string selectionCsv(const EpisodeSelection& selection);

}  // namespace synil
