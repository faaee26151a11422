#include "synil/pipeline/pipeline_profile.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>

#include "synil/core/errors.h"
#include "synil/pipeline/pipeline_plan.h"

namespace synil {
namespace {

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

}  // namespace

const char* collectModeName(CollectMode mode) {
  return mode == CollectMode::kRecorder ? "recorder" : "in_process";
}

void checkPipelineMethods(const std::vector<std::string>& ids, const std::string& where) {
  std::string known;
  for (const PipelineMethod& m : pipelineMethods()) known += (known.empty() ? "" : ", ") + m.id;
  if (ids.empty())
    throw InputError(where + " must be a non-empty list of method ids (" + known + ")");
  for (size_t i = 0; i < ids.size(); ++i) {
    bool found = false;
    for (const PipelineMethod& m : pipelineMethods()) found = found || m.id == ids[i];
    if (!found)
      throw InputError(where + " holds '" + ids[i] + "', not a method id (" + known + ")");
    if (std::find(ids.begin(), ids.begin() + i, ids[i]) != ids.begin() + i)
      throw InputError(where + " lists '" + ids[i] + "' twice");
  }
}

PipelineProfile loadPipelineProfile(const std::string& path) {
  PipelineProfile p;
  p.path = path;
  p.learning = loadLearningConfig(path);  // names a missing file or a bad learning field
  const YAML::Node root = YAML::LoadFile(path);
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
  if (const YAML::Node methods = section["methods"]) {
    const std::string where = path + ": field 'pipeline.methods'";
    if (!methods.IsSequence()) checkPipelineMethods({}, where);  // says what is expected
    for (const YAML::Node& m : methods)
      p.methods.push_back(m.IsScalar() ? m.as<std::string>() : YAML::Dump(m));
    checkPipelineMethods(p.methods, where);
  }
  if (p.learning.policy.evalEvery <= 0)
    throw InputError(path + ": field 'policy.eval_every' must be > 0 (the learning curves)");
  p.synergyText = canonical(root["synergy"]);
  p.rewardText = canonical(root["reward"]);
  p.policyText = canonical(root["policy"]);
  return p;
}

}  // namespace synil
