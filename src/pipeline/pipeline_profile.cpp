#include "synil/pipeline/pipeline_profile.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "curation_stages.h"
#include "synil/core/config_keys.h"
#include "synil/core/errors.h"
#include "synil/eval/curation.h"
#include "synil/pipeline/d4rl_plan.h"
#include "synil/pipeline/pipeline_plan.h"
#include "synil/pipeline/pusht_plan.h"

namespace synil {

const std::vector<std::string>& curationProfileKeys() {
  static const std::vector<std::string> keys{"fractions", "rankings", "peer_seed", "peer_folds",
                                             "peer_bc_steps"};
  return keys;
}

std::string curationRankingFile(const CurationProfile& curation, const std::string& ranking) {
  const std::filesystem::path file = parseRankingSpec(ranking).path;
  return (file.is_absolute() || curation.baseDir.empty() ? file : curation.baseDir / file).string();
}

const std::vector<ConfigSection>& pipelineProfileSections() {
  static const std::vector<ConfigSection> sections = [] {
    std::vector<ConfigSection> all = learningConfigSections();
    all.push_back({"pipeline",
                   {"benchmark", "task", "collect", "demos_per_operator", "seeds", "methods",
                    "eval_episodes", "curve_episodes", "jobs", "curation"}});
    all.push_back({"d4rl",
                   {"robots", "datasets", "transitions", "replay_transitions", "behaviour",
                    "bundle_dir", "ars_iterations", "ars_eval_every"}});
    return all;
  }();
  return sections;
}

namespace {

const std::vector<std::string>& profileKeys(const std::string& section) {
  for (const ConfigSection& s : pipelineProfileSections())
    if (s.name == section) return s.keys;
  throw std::logic_error("pipeline_profile: no key list for section '" + section + "'");
}

std::vector<std::string> mapKeys(const YAML::Node& map) {
  std::vector<std::string> keys;
  if (map && map.IsMap())
    for (const auto& entry : map)
      keys.push_back(entry.first.IsScalar() ? entry.first.Scalar() : YAML::Dump(entry.first));
  return keys;
}

// Every top-level section and every key of pipeline: and d4rl: is one the loaders read (the
// learning sections' keys are checked by loadLearningConfig).
void requireKnownProfileKeys(const YAML::Node& root, const std::string& path) {
  std::vector<std::string> sections;
  for (const ConfigSection& s : pipelineProfileSections()) sections.push_back(s.name);
  requireKnownKeys(mapKeys(root), sections, path, "");
  requireKnownKeys(mapKeys(root["pipeline"]), profileKeys("pipeline"), path, "pipeline.");
  const YAML::Node d4rl = root["d4rl"];
  requireKnownKeys(mapKeys(d4rl), profileKeys("d4rl"), path, "d4rl.");
  if (d4rl && d4rl.IsMap())
    requireKnownKeys(mapKeys(d4rl["ars_iterations"]), d4rlRobotNames(), path,
                     "d4rl.ars_iterations.");
}

std::string canonical(const YAML::Node& node) {
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.c_str();
}

int intField(const YAML::Node& section, const std::string& key, int minimum, int fallback,
             const std::string& path) {
  const YAML::Node value = section[key];
  if (!value) return fallback;
  int parsed = 0;
  try {
    parsed = value.as<int>();
  } catch (const YAML::Exception&) {
    throw InputError(path + ": field 'pipeline." + key + "' is not an integer: '" +
                     YAML::Dump(value) + "'");
  }
  if (parsed < minimum)
    throw InputError(path + ": field 'pipeline." + key + "' must be >= " + std::to_string(minimum) +
                     ", got " + std::to_string(parsed));
  return parsed;
}

std::vector<std::string> nameList(const YAML::Node& section, const std::string& key,
                                  const std::vector<std::string>& allowed,
                                  const std::string& path) {
  std::string known;
  for (const std::string& a : allowed) known += (known.empty() ? "" : ", ") + a;
  const std::string where = path + ": field 'd4rl." + key + "'";
  const YAML::Node list = section[key];
  if (!list || !list.IsSequence() || list.size() == 0)
    throw InputError(where + " must be a non-empty list of " + known);
  std::vector<std::string> out;
  for (const YAML::Node& item : list) {
    const std::string name = item.IsScalar() ? item.as<std::string>() : YAML::Dump(item);
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end())
      throw InputError(where + " holds '" + name + "', not one of " + known);
    if (std::find(out.begin(), out.end(), name) != out.end())
      throw InputError(where + " lists '" + name + "' twice");
    out.push_back(name);
  }
  return out;
}

long longField(const YAML::Node& section, const std::string& key, long minimum, long fallback,
               const std::string& path) {
  const YAML::Node value = section[key];
  if (!value) return fallback;
  long parsed = 0;
  try {
    parsed = value.as<long>();
  } catch (const YAML::Exception&) {
    throw InputError(path + ": field 'd4rl." + key + "' is not an integer: '" + YAML::Dump(value) +
                     "'");
  }
  if (parsed < minimum)
    throw InputError(path + ": field 'd4rl." + key + "' must be >= " + std::to_string(minimum) +
                     ", got " + std::to_string(parsed));
  return parsed;
}

// The d4rl: section (pipeline_profile.h's D4rlProfile).
D4rlProfile loadD4rlSection(const YAML::Node& root, const std::string& path) {
  const YAML::Node section = root["d4rl"];
  if (!section || !section.IsMap())
    throw InputError(path +
                     ": 'pipeline.benchmark: d4rl' needs a section 'd4rl:' (robots, datasets, "
                     "transitions, ars_iterations or behaviour: sac_bundle)");
  D4rlProfile d;
  d.robots = nameList(section, "robots", d4rlRobotNames(), path);
  d.datasets = nameList(section, "datasets", d4rlDatasetKinds(), path);
  d.transitions = longField(section, "transitions", 1, d.transitions, path);
  d.replayTransitions = longField(section, "replay_transitions", 0, d.replayTransitions, path);
  d.arsEvalEvery = static_cast<int>(longField(section, "ars_eval_every", 1, d.arsEvalEvery, path));
  if (const YAML::Node b = section["behaviour"]) {
    d.behaviour = b.IsScalar() ? b.as<std::string>() : YAML::Dump(b);
    if (d.behaviour != "ars" && d.behaviour != "sac_bundle")
      throw InputError(path + ": field 'd4rl.behaviour' is '" + d.behaviour +
                       "', not ars or sac_bundle");
  }
  if (const YAML::Node b = section["bundle_dir"]) d.bundleDir = b.as<std::string>();
  if (d.behaviour == "sac_bundle") return d;  // no learner to configure
  const YAML::Node iterations = section["ars_iterations"];
  if (!iterations || !iterations.IsMap())
    throw InputError(path +
                     ": field 'd4rl.ars_iterations' must map every robot to its ARS "
                     "iterations, e.g. {hopper: 300}");
  for (const std::string& robot : d.robots) {
    if (!iterations[robot])
      throw InputError(path + ": field 'd4rl.ars_iterations' has no entry for robot '" + robot +
                       "'");
    d.arsIterations[robot] =
        static_cast<int>(longField(iterations, robot, 1, 0, path + " (ars_iterations)"));
  }
  return d;
}

}  // namespace

const char* collectModeName(CollectMode mode) {
  return mode == CollectMode::kRecorder ? "recorder" : "in_process";
}

namespace {

void checkMethodIds(const std::vector<std::string>& ids, const std::vector<std::string>& known_ids,
                    const std::string& where) {
  std::string known;
  for (const std::string& id : known_ids) known += (known.empty() ? "" : ", ") + id;
  if (ids.empty())
    throw InputError(where + " must be a non-empty list of method ids (" + known + ")");
  for (size_t i = 0; i < ids.size(); ++i) {
    if (std::find(known_ids.begin(), known_ids.end(), ids[i]) == known_ids.end())
      throw InputError(where + " holds '" + ids[i] + "', not a method id (" + known + ")");
    if (std::find(ids.begin(), ids.begin() + i, ids[i]) != ids.begin() + i)
      throw InputError(where + " lists '" + ids[i] + "' twice");
  }
}

// pipeline.curation: {fractions: [F, ...], rankings: [NAME, ...], peer_seed: N, ...}
// (pipeline_profile.h).
CurationProfile loadCurationSection(const YAML::Node& node, const std::string& path) {
  const std::string where = path + ": field 'pipeline.curation";
  if (!node.IsMap()) throw InputError(where + "' must be a map {fractions: [..], rankings: [..]}");
  const std::vector<std::string>& known = curationProfileKeys();
  std::string knownText;
  for (const std::string& k : known) knownText += (knownText.empty() ? "" : ", ") + k;
  for (const auto& entry : node) {
    const std::string key = entry.first.as<std::string>();
    if (std::find(known.begin(), known.end(), key) == known.end())
      throw InputError(where + "' has an unknown key '" + key + "' (" + knownText + ")");
  }
  CurationProfile c;
  c.baseDir = std::filesystem::absolute(path).parent_path().string();
  auto integer = [&](const char* key, long minimum, long maximum, long fallback) {
    const YAML::Node value = node[key];
    if (!value) return fallback;
    long parsed = 0;
    try {
      parsed = value.as<long>();
    } catch (const YAML::Exception&) {
      throw InputError(where + "." + key + "' is not an integer: '" + YAML::Dump(value) + "'");
    }
    if (parsed < minimum || parsed > maximum)
      throw InputError(where + "." + key + "' must be in [" + std::to_string(minimum) + ", " +
                       std::to_string(maximum) + "], got " + std::to_string(parsed));
    return parsed;
  };
  c.peerSeed = static_cast<std::uint32_t>(
      integer("peer_seed", 0, std::numeric_limits<std::uint32_t>::max(), c.peerSeed));
  c.peerFolds =
      static_cast<int>(integer("peer_folds", 2, std::numeric_limits<int>::max(), c.peerFolds));
  c.peerBcSteps = integer("peer_bc_steps", 1, std::numeric_limits<long>::max(), c.peerBcSteps);
  const YAML::Node fractions = node["fractions"], rankings = node["rankings"];
  if (!fractions || !fractions.IsSequence() || fractions.size() == 0)
    throw InputError(where + ".fractions' must be a non-empty list of numbers in (0, 1)");
  for (const YAML::Node& f : fractions) {
    double v = 0.0;
    try {
      v = f.as<double>();
    } catch (const YAML::Exception&) {
      v = -1.0;
    }
    // Two fractions that name the same row id (kept<percent>) would be one row twice.
    if (!(v > 0.0 && v < 1.0))
      throw InputError(where + ".fractions' holds '" + YAML::Dump(f) +
                       "', not a number in (0, 1) (1 is the BC row)");
    for (double earlier : c.fractions)
      if (std::lround(100.0 * earlier) == std::lround(100.0 * v))
        throw InputError(where +
                         ".fractions' holds two fractions of the same percent: " + YAML::Dump(f));
    c.fractions.push_back(v);
  }
  if (!rankings || !rankings.IsSequence() || rankings.size() == 0)
    throw InputError(where + ".rankings' must be a non-empty list of synil_curate rankings");
  for (const YAML::Node& r : rankings) {
    const std::string name = r.IsScalar() ? r.as<std::string>() : YAML::Dump(r);
    try {
      // A file is read when the plan is made (its bytes key the curate stage); the peers that
      // train a model get one synil_peer_scores stage per dataset (curation_stages.h).
      if (parseRankingSpec(name).kind == RankingSpec::kFile) {
        const std::string file = curationRankingFile(c, name);
        if (!std::filesystem::is_regular_file(file))
          throw InputError("no scores file " + file +
                           " (a relative path is read from the profile's directory)");
      }
    } catch (const InputError& error) {
      throw InputError(where + ".rankings' holds '" + name + "': " + error.what());
    }
    if (std::find(c.rankings.begin(), c.rankings.end(), name) != c.rankings.end())
      throw InputError(where + ".rankings' lists '" + name + "' twice");
    // Two files of one name (in two directories) would be one row id twice.
    for (const std::string& earlier : c.rankings)
      if (curationRankingId(earlier) == curationRankingId(name))
        throw InputError(where + ".rankings' holds '" + earlier + "' and '" + name +
                         "', which name the same row (" + curationRankingId(name) + ")");
    c.rankings.push_back(name);
  }
  return c;
}

}  // namespace

void checkPipelineMethods(const std::vector<std::string>& ids, const std::string& where) {
  std::vector<std::string> known;
  for (const PipelineMethod& m : pipelineMethods()) known.push_back(m.id);
  checkMethodIds(ids, known, where);
}

void checkD4rlMethods(const std::vector<std::string>& ids, const std::string& where) {
  std::vector<std::string> known;
  for (const D4rlMethod& m : d4rlMethods()) known.push_back(m.id);
  checkMethodIds(ids, known, where);
}

void selectD4rlDatasets(PipelineProfile& profile, const std::vector<std::string>& kinds,
                        const std::string& where) {
  if (profile.benchmark != Benchmark::kD4rl)
    throw InputError(where + ": " + profile.path + " is not a D4RL profile");
  std::vector<std::string>& datasets = profile.d4rl.datasets;
  std::string listed;
  for (const std::string& d : datasets) listed += (listed.empty() ? "" : ", ") + d;
  for (const std::string& kind : kinds)
    if (std::find(datasets.begin(), datasets.end(), kind) == datasets.end())
      throw InputError(where + ": '" + kind + "' is not among " + profile.path + "'s datasets (" +
                       listed + ")");
  std::vector<std::string> kept;
  for (const std::string& d : datasets)
    if (std::find(kinds.begin(), kinds.end(), d) != kinds.end()) kept.push_back(d);
  datasets = kept;
}

PipelineProfile loadPipelineProfile(const std::string& path) {
  PipelineProfile p;
  p.path = path;
  p.learning = loadLearningConfig(path);  // names a missing file or a bad learning field
  const YAML::Node root = YAML::LoadFile(path);
  requireKnownProfileKeys(root, path);
  const YAML::Node section = root["pipeline"];
  if (!section || !section.IsMap())
    throw InputError(path +
                     ": missing section 'pipeline:' (demos_per_operator, collect, seeds, "
                     "eval_episodes, curve_episodes, jobs)");
  p.demosPerOperator = intField(section, "demos_per_operator", 1, p.demosPerOperator, path);
  p.evalEpisodes = intField(section, "eval_episodes", 1, p.evalEpisodes, path);
  p.curveEpisodes = intField(section, "curve_episodes", 1, p.curveEpisodes, path);
  p.jobs = intField(section, "jobs", 1, p.jobs, path);
  if (const YAML::Node collect = section["collect"]) {
    const std::string mode = collect.IsScalar() ? collect.as<std::string>() : "";
    if (mode == "recorder")
      p.collect = CollectMode::kRecorder;
    else if (mode == "in_process")
      p.collect = CollectMode::kInProcess;
    else
      throw InputError(path + ": field 'pipeline.collect' must be recorder or in_process, got '" +
                       YAML::Dump(collect) + "'");
  }
  if (const YAML::Node task = section["task"]) {
    p.task = task.IsScalar() ? task.as<std::string>() : "";
    if (p.task != "can" && p.task != "square")
      throw InputError(path + ": field 'pipeline.task' must be can or square, got '" +
                       YAML::Dump(task) + "'");
  }
  if (const YAML::Node seeds = section["seeds"]) {
    if (!seeds.IsSequence() || seeds.size() == 0)
      throw InputError(path + ": field 'pipeline.seeds' must be a non-empty list of integers");
    p.seeds.clear();
    for (const YAML::Node& s : seeds) {
      try {
        const long long v = s.as<long long>();
        if (v < 0) throw YAML::Exception(YAML::Mark::null_mark(), "negative");
        p.seeds.push_back(static_cast<uint64_t>(v));
      } catch (const YAML::Exception&) {
        throw InputError(path + ": field 'pipeline.seeds' holds '" + YAML::Dump(s) +
                         "', not a non-negative integer");
      }
    }
  }
  if (const YAML::Node benchmark = section["benchmark"]) {
    const std::string name = benchmark.IsScalar() ? benchmark.as<std::string>() : "";
    if (name == "d4rl")
      p.benchmark = Benchmark::kD4rl;
    else if (name == "pusht")
      p.benchmark = Benchmark::kPushT;
    else if (name != "arm")
      throw InputError(path + ": field 'pipeline.benchmark' must be arm, d4rl or pusht, got '" +
                       YAML::Dump(benchmark) + "'");
  }
  const bool d4rl = p.benchmark == Benchmark::kD4rl;
  if (d4rl) p.d4rl = loadD4rlSection(root, path);
  if (const YAML::Node methods = section["methods"]) {
    const std::string where = path + ": field 'pipeline.methods'";
    const auto check = d4rl                               ? checkD4rlMethods
                       : p.benchmark == Benchmark::kPushT ? checkPushTMethods
                                                          : checkPipelineMethods;
    if (!methods.IsSequence()) check({}, where);  // says what is expected
    for (const YAML::Node& m : methods)
      p.methods.push_back(m.IsScalar() ? m.as<std::string>() : YAML::Dump(m));
    check(p.methods, where);
  }
  // `curation: ~` (config/reference.yaml) is the default: no curation rows.
  if (const YAML::Node curation = section["curation"]; curation && !curation.IsNull()) {
    p.curation = loadCurationSection(curation, path);
  }
  if (!d4rl && p.learning.policy.evalEvery <= 0)
    throw InputError(path + ": field 'policy.eval_every' must be > 0 (the learning curves)");
  p.synergyText = canonical(root["synergy"]);
  p.rewardText = canonical(root["reward"]);
  p.policyText = canonical(root["policy"]);
  return p;
}

}  // namespace synil
