#include "synil/io/score_reference_io.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "synil/core/errors.h"
#include "synil/io/csv_io.h"

namespace synil {
namespace {

template <typename T>
T field(const YAML::Node& node, const std::string& key, const std::string& path) {
  const YAML::Node value = node[key];
  if (!value) throw InputError(path + ": missing field '" + key + "'");
  try {
    return value.as<T>();
  } catch (const YAML::Exception& e) {
    throw InputError(path + ": field '" + key + "' has the wrong type (" + e.what() + ")");
  }
}

std::string text(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

}  // namespace

ScoreReferenceFile loadScoreReference(const std::string& csvPath) {
  ScoreReferenceFile ref;
  ref.path = csvPath;
  ref.metaPath = csvPath + ".meta.yaml";
  YAML::Node meta;
  try {
    meta = YAML::LoadFile(ref.metaPath);
  } catch (const YAML::BadFile&) {
    throw InputError(ref.metaPath +
                     ": cannot open the reference's metadata (synil_score writes "
                     "it beside the scores CSV)");
  } catch (const YAML::Exception& e) {
    throw InputError(ref.metaPath + ": not valid YAML (" + e.what() + ")");
  }
  if (!meta.IsMap()) throw InputError(ref.metaPath + ": not a synil_score metadata file");
  ref.horizon = field<int>(meta, "horizon", ref.metaPath);
  ref.stride = field<int>(meta, "stride", ref.metaPath);
  ref.eta = field<double>(meta, "eta", ref.metaPath);
  const YAML::Node stats = meta["stats"];
  if (!stats || !stats.IsMap()) throw InputError(ref.metaPath + ": missing field 'stats'");
  const std::string statsWhere = ref.metaPath + " (stats)";
  ref.stateDim = field<int>(stats, "state_dim", statsWhere);
  ref.actionDim = field<int>(stats, "action_dim", statsWhere);
  ref.names = field<std::vector<std::string>>(stats, "names", statsWhere);
  if (static_cast<int>(ref.names.size()) != ref.stateDim + ref.actionDim)
    throw InputError(statsWhere + ": field 'names' has " + std::to_string(ref.names.size()) +
                     " entries, expected state_dim + action_dim = " +
                     std::to_string(ref.stateDim + ref.actionDim));

  std::vector<double> valid;
  for (const EpisodeWindowScores& e : readWindowScoresCsv(csvPath))  // InputError names the file
    for (const WindowScore& w : e.windows) {
      ++ref.windows;
      if (w.valid && std::isfinite(w.score)) valid.push_back(w.score);
    }
  if (valid.empty())
    throw InputError(csvPath + ": the reference has no valid window (" +
                     std::to_string(ref.windows) + " windows)");
  ref.reference = ScoreReference(std::move(valid));
  return ref;
}

std::string scoreReferenceMismatch(const ScoreReferenceFile& ref, int horizon, double eta,
                                   int stateDim, int actionDim,
                                   const std::vector<std::string>* names,
                                   const std::string& liveSource) {
  const std::string head = "~reference " + ref.metaPath + ": field '";
  if (ref.horizon != horizon)
    return head + "horizon' is " + std::to_string(ref.horizon) + " but the live H is " +
           std::to_string(horizon) + " (" + liveSource + ")";
  if (std::abs(ref.eta - eta) > 1e-12 * std::max(1.0, std::abs(eta)))
    return head + "eta' is " + text(ref.eta) + " but the live eta is " + text(eta) + " (" +
           liveSource + ")";
  if (stateDim < 0) return "";  // dimensions not known yet
  if (ref.stateDim != stateDim)
    return head + "stats.state_dim' is " + std::to_string(ref.stateDim) + " but " + liveSource +
           " has " + std::to_string(stateDim);
  if (ref.actionDim != actionDim)
    return head + "stats.action_dim' is " + std::to_string(ref.actionDim) + " but " + liveSource +
           " has " + std::to_string(actionDim);
  if (names) {
    for (size_t d = 0; d < ref.names.size() && d < names->size(); ++d)
      if (ref.names[d] != (*names)[d])
        return head + "stats.names' entry " + std::to_string(d) + " is '" + ref.names[d] +
               "' but " + liveSource + " calls it '" + (*names)[d] + "'";
  }
  return "";
}

}  // namespace synil
