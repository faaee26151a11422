#include "synil/eval/episode_labels.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "synil/core/errors.h"

namespace synil {

namespace {

std::vector<std::string> splitCsvLine(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  std::string field;
  while (std::getline(in, field, ',')) {
    while (!field.empty() && (field.back() == '\r' || field.back() == ' ')) field.pop_back();
    while (!field.empty() && field.front() == ' ') field.erase(0, 1);
    fields.push_back(field);
  }
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

void requireVarying(const EpisodeLabels& labels, const std::string& where) {
  for (double v : labels.values)
    if (v != labels.values.front()) return;
  std::ostringstream value;
  value << (labels.values.empty() ? 0.0 : labels.values.front());
  throw InputError(where + ": every label is " + value.str() +
                   ": a constant label cannot rank episodes");
}

}  // namespace

EpisodeLabels readLabelsCsv(const std::string& path, const Dataset& data) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the labels file");
  std::map<std::string, std::size_t> indexOf;
  for (std::size_t i = 0; i < data.episodes.size(); ++i) indexOf[data.episodes[i].name] = i;
  std::string line;
  if (!std::getline(in, line))
    throw InputError(path + ": empty (expected 'episode,label[,group]')");
  const std::vector<std::string> header = splitCsvLine(line);
  const bool grouped = header.size() == 3 && header[2] == "group";
  if (header.size() < 2 || header[0] != "episode" || header[1] != "label" ||
      (header.size() == 3 && !grouped) || header.size() > 3)
    throw InputError(path + ":1: header '" + line + "', expected 'episode,label' or " +
                     "'episode,label,group'");
  EpisodeLabels labels;
  labels.source = path;
  labels.values.assign(data.episodes.size(), std::nan(""));
  if (grouped) labels.groups.assign(data.episodes.size(), "");
  std::vector<long> lineOf(data.episodes.size(), 0);
  long number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line == "\r") continue;
    const std::string at = path + ":" + std::to_string(number) + ": ";
    const std::vector<std::string> f = splitCsvLine(line);
    if (f.size() != header.size())
      throw InputError(at + std::to_string(f.size()) + " fields, the header has " +
                       std::to_string(header.size()));
    const auto it = indexOf.find(f[0]);
    if (it == indexOf.end()) throw InputError(at + "episode '" + f[0] + "' is not in the dataset");
    if (lineOf[it->second] != 0)
      throw InputError(at + "episode '" + f[0] + "' is labelled twice (first on line " +
                       std::to_string(lineOf[it->second]) + ")");
    char* end = nullptr;
    const double value = std::strtod(f[1].c_str(), &end);
    if (f[1].empty() || *end != '\0' || !std::isfinite(value))
      throw InputError(at + "label '" + f[1] + "' of episode '" + f[0] +
                       "' is not a finite number");
    lineOf[it->second] = number;
    labels.values[it->second] = value;
    if (grouped) {
      if (f[2].empty()) throw InputError(at + "episode '" + f[0] + "' has an empty group");
      labels.groups[it->second] = f[2];
    }
  }
  for (std::size_t i = 0; i < data.episodes.size(); ++i)
    if (lineOf[i] == 0)
      throw InputError(path + ": no line for episode '" + data.episodes[i].name +
                       "' of the dataset (every episode needs a label)");
  requireVarying(labels, path);
  return labels;
}

std::string defaultLabelKind(const Dataset& data) {
  bool rewards = !data.episodes.empty(), tiers = !data.episodes.empty();
  for (const Episode& e : data.episodes) {
    rewards = rewards && e.rewards.size() == e.steps() && e.steps() > 0;
    tiers = tiers && !e.info.tier.empty();
  }
  return rewards ? "return" : tiers ? "tier" : "";
}

EpisodeLabels labelsFromDataset(const Dataset& data, const std::string& kind,
                                const std::string& input) {
  EpisodeLabels labels;
  labels.source = "dataset: " + kind;
  const bool fromRewards = kind == "return" || kind == "max-reward" || kind == "final-reward";
  if (!fromRewards && kind != "success" && kind != "tier")
    throw InputError("--label-from: '" + kind +
                     "' is not one of return, max-reward, final-reward, success, tier");
  for (const Episode& e : data.episodes) {
    if (fromRewards && (e.rewards.size() != e.steps() || e.steps() == 0))
      throw InputError(input + ": episode '" + e.name + "' has no per-step rewards for the '" +
                       kind + "' label (give --labels FILE.csv instead)");
    if (kind == "return")
      labels.values.push_back(e.rewards.sum());
    else if (kind == "max-reward")
      labels.values.push_back(e.rewards.maxCoeff());
    else if (kind == "final-reward")
      labels.values.push_back(e.rewards(e.steps() - 1));
    else if (kind == "success")
      labels.values.push_back(e.info.success ? 1.0 : 0.0);
    else {
      const std::map<std::string, double> rank{{"worse", 1.0}, {"okay", 2.0}, {"better", 3.0}};
      const auto it = rank.find(e.info.tier);
      if (it == rank.end())
        throw InputError(input + ": episode '" + e.name + "' has tier '" + e.info.tier +
                         "' (the 'tier' label needs better, okay or worse)");
      labels.values.push_back(it->second);
    }
  }
  requireVarying(labels, input + " (" + labels.source + ")");
  return labels;
}

}  // namespace synil
