// A pipeline profile: one YAML file with the learning sections (`synergy:`, `reward:`,
// `policy:`, read by loadLearningConfig) and a `pipeline:` section that says how much data to
// collect, how many seeds to train and how many rollouts to evaluate (config/quick.yaml,
// config/paper_robomimic.yaml, test/data/tiny_pipeline.yaml).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "synil/learning/learning_config.h"

namespace synil {

enum class CollectMode {
  kRecorder,   // roslaunch collect_mh.launch record:=true: the demonstrator, bridge and recorder
  kInProcess,  // synil_collect: the same operators and sim, bags written without ROS nodes
};

struct PipelineProfile {
  std::string path;  // the YAML file it was read from
  LearningConfig learning;
  int demosPerOperator = 50;  // kept (successful) demonstrations per scripted operator
  CollectMode collect = CollectMode::kRecorder;
  std::vector<uint64_t> seeds{0, 1, 2};  // training seeds of every method
  int evalEpisodes = 50;                 // final rollouts per trained policy
  int curveEpisodes = 10;                // rollouts per learning-curve point
  int jobs = 2;                          // stages run side by side (one core each)
  std::string task = "can";              // the built-in task: can (default) or square
  // The rows to train and evaluate, by method id (pipeline_plan.h's pipelineMethods(), e.g.
  // [synil, iql_sparse, bc]); empty: every row.
  std::vector<std::string> methods;
  // Canonical YAML text of each section: what a stage's config hash is computed from, so that
  // editing `policy:` re-runs training but not collection or reward learning.
  std::string synergyText, rewardText, policyText;
};

// Throws InputError naming the file and the field on a missing, mistyped or nonsensical value.
PipelineProfile loadPipelineProfile(const std::string& path);

const char* collectModeName(CollectMode mode);

// Throws InputError starting with `where` (e.g. "FILE: field 'pipeline.methods'") unless `ids`
// is a non-empty list of distinct method ids of pipeline_plan.h's pipelineMethods().
void checkPipelineMethods(const std::vector<std::string>& ids, const std::string& where);

}  // namespace synil
