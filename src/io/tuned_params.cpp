#include "synil/io/tuned_params.h"
#include "synil/core/atomic_file.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "synil/core/errors.h"
#include "synil/core/version.h"

namespace synil {
namespace {

constexpr int kTunedFormatVersion = 1;

template <typename T>
T field(const YAML::Node& node, const std::string& key, const std::string& where,
        const std::string& path) {
  const YAML::Node value = node[key];
  if (!value) throw InputError(path + ": missing field '" + where + key + "'");
  try {
    return value.as<T>();
  } catch (const YAML::Exception&) {
    throw InputError(path + ": field '" + where + key + "' has a bad value '" + YAML::Dump(value) +
                     "'");
  }
}

}  // namespace

void saveTunedParams(const std::string& path, const TunedParams& p) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::Comment(
      "synil_tune: synergy parameters chosen from the data alone (docs/tuning.md)");
  out << YAML::BeginMap;
  out << YAML::Key << "synil_tuned_format" << YAML::Value << kTunedFormatVersion;
  out << YAML::Key << "synil_version" << YAML::Value << kSynilVersion;
  out << YAML::Key << "git_hash" << YAML::Value << kSynilGitHash;
  out << YAML::Key << "synergy" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "horizon" << YAML::Value << p.synergy.horizon;
  out << YAML::Key << "stride" << YAML::Value << p.synergy.stride;
  out << YAML::Key << "eta" << YAML::Value << p.synergy.eta;
  out << YAML::EndMap;
  out << YAML::Key << "data" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "state_dim" << YAML::Value << p.stateDim;
  out << YAML::Key << "action_dim" << YAML::Value << p.actionDim;
  out << YAML::Key << "input" << YAML::Value << p.input;
  out << YAML::Key << "episodes" << YAML::Value << p.episodes;
  out << YAML::EndMap;
  out << YAML::Key << "tuning" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "criterion" << YAML::Value << p.criterion;
  out << YAML::Key << "criterion_value" << YAML::Value << p.criterionValue;
  out << YAML::Key << "candidates" << YAML::Value << p.candidates;
  out << YAML::Key << "seed" << YAML::Value << p.seed;
  out << YAML::Key << "degradations" << YAML::Value << YAML::Flow << p.degradations;
  out << YAML::EndMap << YAML::EndMap;
  writeFileAtomically(path, [&](std::ostream& file) { file << out.c_str() << "\n"; });
}

TunedParams loadTunedParams(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw InputError(path + ": cannot open the tuned parameters file");
  } catch (const YAML::Exception& e) {
    throw InputError(path + ": not valid YAML (" + e.what() + ")");
  }
  if (!root.IsMap() || !root["synil_tuned_format"])
    throw InputError(path + ": not a synil_tune output (no field 'synil_tuned_format')");
  const int format = field<int>(root, "synil_tuned_format", "", path);
  if (format != kTunedFormatVersion)
    throw InputError(path + ": tuned-parameters format " + std::to_string(format) +
                     ", this synil reads " + std::to_string(kTunedFormatVersion));
  TunedParams p;
  const YAML::Node synergy = root["synergy"], data = root["data"], tuning = root["tuning"];
  if (!synergy.IsMap()) throw InputError(path + ": missing section 'synergy'");
  if (!data.IsMap()) throw InputError(path + ": missing section 'data'");
  p.synergy.horizon = field<int>(synergy, "horizon", "synergy.", path);
  p.synergy.stride = field<int>(synergy, "stride", "synergy.", path);
  p.synergy.eta = field<double>(synergy, "eta", "synergy.", path);
  if (p.synergy.horizon < 2)
    throw InputError(path + ": field 'synergy.horizon' must be >= 2, got " +
                     std::to_string(p.synergy.horizon));
  if (p.synergy.stride < 1)
    throw InputError(path + ": field 'synergy.stride' must be >= 1, got " +
                     std::to_string(p.synergy.stride));
  if (!(p.synergy.eta >= 0.0) || !std::isfinite(p.synergy.eta))
    throw InputError(path + ": field 'synergy.eta' must be a finite number >= 0");
  p.stateDim = field<int>(data, "state_dim", "data.", path);
  p.actionDim = field<int>(data, "action_dim", "data.", path);
  if (p.stateDim < 0 || p.actionDim < 0 || p.stateDim + p.actionDim < 1)
    throw InputError(path +
                     ": fields 'data.state_dim' and 'data.action_dim' must be >= 0, sum >= 1");
  p.input = field<std::string>(data, "input", "data.", path);
  p.episodes = field<long>(data, "episodes", "data.", path);
  if (tuning.IsMap()) {
    p.criterion = field<std::string>(tuning, "criterion", "tuning.", path);
    p.criterionValue = field<double>(tuning, "criterion_value", "tuning.", path);
    p.candidates = field<long>(tuning, "candidates", "tuning.", path);
    p.seed = field<unsigned long long>(tuning, "seed", "tuning.", path);
    p.degradations = field<std::vector<std::string>>(tuning, "degradations", "tuning.", path);
  }
  return p;
}

void checkTunedParamsMatch(const TunedParams& params, int stateDim, int actionDim,
                           const std::string& paramsPath, const std::string& dataPath) {
  if (params.stateDim != stateDim || params.actionDim != actionDim)
    throw InputError(paramsPath + ": chosen on data with state dim " +
                     std::to_string(params.stateDim) + " and action dim " +
                     std::to_string(params.actionDim) + ", but " + dataPath + " has " +
                     std::to_string(stateDim) + " and " + std::to_string(actionDim));
}

}  // namespace synil
