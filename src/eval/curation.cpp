#include "synil/eval/curation.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <numeric>
#include <random>
#include <sstream>

#include "synil/core/errors.h"
#include "synil/core/portable_random.h"
#include "synil/eval/kept_label_curve.h"

namespace synil {
namespace {

const std::vector<std::string>& episodeRankingNames() {
  static const std::vector<std::string> names{"mean_xi",          "mean_ln_zeta", "mean_ln_sigma",
                                              "duration",         "path_length",  "idle_share",
                                              "mean_squared_jerk"};
  return names;
}

bool startsWith(const std::string& text, const std::string& prefix) {
  return text.compare(0, prefix.size(), prefix) == 0;
}

std::vector<std::string> splitFields(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  std::string cell;
  while (std::getline(s, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

std::string trimmed(std::string text) {
  while (!text.empty() && (text.back() == '\r' || text.back() == ' ')) text.pop_back();
  while (!text.empty() && text.front() == ' ') text.erase(0, 1);
  return text;
}

}  // namespace

std::string knownRankingNames() {
  std::string out;
  for (const std::string& n : episodeRankingNames()) out += n + ", ";
  out += std::string(kDurationLongerFirst) +
         ", doctor_score, ssrr_reward_sum, ssrr_reward_mean (with --reward-model), ";
  for (const std::string& n : peerRankingNames()) out += n + ", ";
  return out +
         "random:SEED, file:CSV, label:KIND (the oracle: return, max-reward, final-reward, "
         "success, tier)";
}

const std::vector<std::string>& peerRankingNames() {
  static const std::vector<std::string> names{"mutual_information", "sparc", "compatibility",
                                              "bc_loss", "action_std"};
  return names;
}

bool isPeerRanking(const std::string& name) {
  const auto& names = peerRankingNames();
  return std::find(names.begin(), names.end(), name) != names.end();
}

RankingSpec parseRankingSpec(const std::string& text) {
  RankingSpec spec;
  spec.name = text;
  const auto& names = episodeRankingNames();
  if (std::find(names.begin(), names.end(), text) != names.end()) {
    spec.kind = RankingSpec::kEpisode;
  } else if (text == kDurationLongerFirst) {
    spec.kind = RankingSpec::kDurationLongerFirst;
  } else if (text == "doctor_score") {
    spec.kind = RankingSpec::kDoctor;
  } else if (text == "ssrr_reward_sum" || text == "ssrr_reward_mean") {
    spec.kind = RankingSpec::kReward;
  } else if (isPeerRanking(text)) {
    spec.kind = RankingSpec::kPeer;
  } else if (startsWith(text, "random:")) {
    const std::string digits = text.substr(7);
    if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos)
      throw InputError("--ranking " + text + ": the seed must be a non-negative integer");
    errno = 0;
    spec.seed = std::strtoull(digits.c_str(), nullptr, 10);
    if (errno == ERANGE) throw InputError("--ranking " + text + ": the seed is too large");
    spec.kind = RankingSpec::kRandom;
  } else if (startsWith(text, "file:")) {
    spec.path = text.substr(5);
    if (spec.path.empty()) throw InputError("--ranking file: needs a path (file:scores.csv)");
    spec.kind = RankingSpec::kFile;
  } else if (startsWith(text, "label:")) {
    spec.labelKind = text.substr(6);
    const std::vector<std::string> kinds{"return", "max-reward", "final-reward", "success", "tier"};
    if (std::find(kinds.begin(), kinds.end(), spec.labelKind) == kinds.end())
      throw InputError("--ranking " + text +
                       ": the label must be return, max-reward, final-reward, success or tier");
    spec.kind = RankingSpec::kLabel;
  } else {
    throw InputError("--ranking: unknown ranking '" + text + "' (known: " + knownRankingNames() +
                     ")");
  }
  return spec;
}

EpisodeRanking durationLongerFirstRanking(const Dataset& data) {
  EpisodeRanking out{kDurationLongerFirst, true, {}};
  for (const Episode& e : data.episodes) out.values.push_back(static_cast<double>(e.steps()));
  return out;
}

EpisodeRanking randomRanking(std::size_t episodes, uint64_t seed, const std::string& name) {
  EpisodeRanking out{name, true, {}};
  std::mt19937 generator(static_cast<std::mt19937::result_type>(seed));
  for (std::size_t i = 0; i < episodes; ++i) out.values.push_back(detail::uniform01(generator));
  return out;
}

EpisodeRanking rankingFromCsv(const std::string& path, const std::vector<std::string>& episodes,
                              const std::string& name) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the scores file");
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < episodes.size(); ++i) index[episodes[i]] = i;
  std::vector<double> values(episodes.size(), std::nan(""));
  std::vector<long> lineOf(episodes.size(), 0);
  std::string line;
  long number = 0;
  if (!std::getline(in, line))
    throw InputError(path + ": empty; expected the header 'episode,score'");
  ++number;
  if (trimmed(line) != "episode,score")
    throw InputError(path + ":1: expected the header 'episode,score', got '" + trimmed(line) + "'");
  while (std::getline(in, line)) {
    ++number;
    line = trimmed(line);
    if (line.empty()) continue;
    const std::string where = path + ":" + std::to_string(number) + ": ";
    const std::vector<std::string> fields = splitFields(line);
    if (fields.size() != 2)
      throw InputError(where + std::to_string(fields.size()) +
                       " fields; expected 2 (episode,score)");
    const std::string episode = trimmed(fields[0]), text = trimmed(fields[1]);
    const auto it = index.find(episode);
    if (it == index.end())
      throw InputError(where + "episode '" + episode + "' is not in the dataset");
    if (lineOf[it->second] != 0)
      throw InputError(where + "episode '" + episode + "' already has a score (line " +
                       std::to_string(lineOf[it->second]) + ")");
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !std::isfinite(v))
      throw InputError(where + "score '" + text + "' of episode '" + episode +
                       "' is not a finite number");
    values[it->second] = v;
    lineOf[it->second] = number;
  }
  std::vector<std::string> missing;
  for (std::size_t i = 0; i < episodes.size(); ++i)
    if (lineOf[i] == 0) missing.push_back(episodes[i]);
  if (!missing.empty()) {
    std::string list;
    for (std::size_t i = 0; i < missing.size() && i < 5; ++i) list += (i ? ", " : "") + missing[i];
    if (missing.size() > 5) list += ", ...";
    throw InputError(path + ": misses " + std::to_string(missing.size()) + " of the dataset's " +
                     std::to_string(episodes.size()) + " episodes (" + list +
                     "); every episode needs a score");
  }
  return {name, true, values};
}

long keptCount(const CurationRule& rule, long episodes) {
  if (rule.byFraction == rule.byDrop)
    throw InputError("give exactly one of --keep-fraction F and --drop K");
  if (rule.byFraction) {
    if (!(rule.keepFraction > 0.0 && rule.keepFraction <= 1.0)) {
      char given[32];
      std::snprintf(given, sizeof given, "%g", rule.keepFraction);
      throw InputError(std::string("--keep-fraction: must be in (0, 1], got ") + given);
    }
    return keptCountForFraction(rule.keepFraction, episodes);
  }
  if (rule.drop < 0) throw InputError("--drop: must be >= 0, got " + std::to_string(rule.drop));
  if (rule.drop >= episodes)
    throw InputError("--drop " + std::to_string(rule.drop) + ": the dataset has only " +
                     std::to_string(episodes) + " episodes (at least one must be kept)");
  return episodes - rule.drop;
}

std::vector<int> EpisodeSelection::keptIndices() const {
  std::vector<int> out;
  for (std::size_t i = 0; i < episodes.size(); ++i)
    if (episodes[i].kept) out.push_back(static_cast<int>(i));
  return out;
}

EpisodeSelection selectEpisodes(const EpisodeRanking& ranking,
                                const std::vector<std::string>& episodes,
                                const CurationRule& rule) {
  if (ranking.values.size() != episodes.size())
    throw std::invalid_argument("selectEpisodes: " + std::to_string(ranking.values.size()) +
                                " values for " + std::to_string(episodes.size()) + " episodes");
  EpisodeSelection out;
  out.ranking = ranking.name;
  out.direction = ranking.direction();
  const long n = static_cast<long>(episodes.size());
  out.kept = keptCount(rule, n);
  const std::vector<double> oriented = ranking.oriented();
  std::vector<std::size_t> order(episodes.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return oriented[a] > oriented[b]; });
  out.episodes.resize(episodes.size());
  for (std::size_t p = 0; p < order.size(); ++p) {
    RankedEpisode& e = out.episodes[order[p]];
    e.name = episodes[order[p]];
    e.value = ranking.values[order[p]];
    e.rank = static_cast<long>(p) + 1;
    e.kept = e.rank <= out.kept;
  }
  return out;
}

std::string selectionCsv(const EpisodeSelection& selection) {
  std::ostringstream out;
  out << "episode,value,rank,status\n";
  for (const RankedEpisode& e : selection.episodes) {
    char value[40] = "";
    if (std::isfinite(e.value)) std::snprintf(value, sizeof value, "%.17g", e.value);
    out << e.name << ',' << value << ',' << e.rank << ',' << (e.kept ? "kept" : "dropped") << '\n';
  }
  return out.str();
}

}  // namespace synil
