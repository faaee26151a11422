// A pipeline profile: one YAML file with the learning sections (`synergy:`, `reward:`,
// `policy:`, read by loadLearningConfig) and a `pipeline:` section that says how much data to
// collect, how many seeds to train and how many rollouts to evaluate (config/quick.yaml,
// config/paper_robomimic.yaml, test/data/tiny_pipeline.yaml).
#pragma once

#include <algorithm>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "synil/learning/learning_config.h"

namespace synil {

enum class CollectMode {
  kRecorder,   // roslaunch collect_mh.launch record:=true: the demonstrator, bridge and recorder
  kInProcess,  // synil_collect: the same operators and sim, bags written without ROS nodes
};

// What the run reproduces: the paper's Robomimic table on the built-in arm task (pipeline_plan.h),
// or its two D4RL tables on the locomotion robots (d4rl_plan.h), or policies trained on the human
// Push-T demonstrations (pusht_plan.h).
enum class Benchmark { kArm, kD4rl, kPushT };

// The `d4rl:` section of a D4RL profile (config/d4rl_quick.yaml): which behaviour data
// synil_make_d4rl makes (docs/d4rl.md) and which of its datasets the tables cover.
struct D4rlProfile {
  std::vector<std::string> robots;    // hopper, half_cheetah, walker2d (table order)
  std::vector<std::string> datasets;  // of random, medium, medium-replay, expert, medium-expert
  long transitions = 100000;          // per random / medium / expert dataset
  long replayTransitions = 0;         // medium-replay thinned to about this many (0: all)
  std::map<std::string, int> arsIterations;  // per robot (behaviour ars)
  int arsEvalEvery = 10;
  // ars: an ARS learner per robot makes the datasets; sac_bundle: they are rebuilt from the
  // committed SAC snapshot bundle bundleDir/ROBOT (docs/formats.md), no training.
  std::string behaviour = "ars";
  std::string bundleDir = "data/d4rl_sac";  // relative to the source tree unless absolute
};

// pipeline.curation (config/quick_curation.yaml, docs/curation.md): BC rows on the demos that
// synil_curate keeps, one per ranking and keep fraction. Empty rankings: no curation rows.
// The peer scorers that train a model (mutual_information, compatibility, bc_loss, action_std) get
// one synil_peer_scores stage per dataset, with these settings; file:PATH reads a relative PATH
// from the profile's directory.
struct CurationProfile {
  std::vector<double> fractions;      // each in (0, 1), in the rows' order
  std::vector<std::string> rankings;  // synil_curate --ranking names, as the profile writes them
  std::string baseDir;                // the profile's directory: where a relative file: path is
  std::uint32_t peerSeed = 0;         // synil_peer_scores --seed (synil_curate --peer-seed)
  // synil_peer_scores' own defaults (BcEnsembleScoreParams) for the BC-ensemble scorers.
  int peerFolds = 5;
  long peerBcSteps = 1000;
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
  Benchmark benchmark = Benchmark::kArm;  // pipeline.benchmark: arm (default), d4rl or pusht
  D4rlProfile d4rl;                       // the d4rl: section (benchmark d4rl only)
  CurationProfile curation;               // pipeline.curation (arm, D4RL, pusht; off by default)
  // Canonical YAML text of each section: what a stage's config hash is computed from, so that
  // editing `policy:` re-runs training but not collection or reward learning.
  std::string synergyText, rewardText, policyText;
};

// Throws InputError naming the file and the field on a missing, mistyped, nonsensical or unknown
// value (an unknown section or key names its nearest known one).
PipelineProfile loadPipelineProfile(const std::string& path);

// Every section a profile may hold and the keys its reader knows: loadLearningConfig's three,
// then pipeline: and d4rl: (config/reference.yaml holds each with its default).
const std::vector<ConfigSection>& pipelineProfileSections();
// The file a `file:PATH` ranking reads: PATH, or PATH under curation.baseDir when relative.
std::string curationRankingFile(const CurationProfile& curation, const std::string& ranking);
// The keys of the map pipeline.curation (config/reference.yaml describes each in its comment).
const std::vector<std::string>& curationProfileKeys();

const char* collectModeName(CollectMode mode);

// Throws InputError starting with `where` (e.g. "FILE: field 'pipeline.methods'") unless `ids`
// is a non-empty list of distinct method ids of pipeline_plan.h's pipelineMethods().
void checkPipelineMethods(const std::vector<std::string>& ids, const std::string& where);
// The rows of `all` (methods with an `id`) that `ids` names, in all's order; every row when `ids`
// is empty (a profile without pipeline.methods).
template <class Row>
std::vector<Row> rowsNamed(const std::vector<Row>& all, const std::vector<std::string>& ids) {
  std::vector<Row> out;
  for (const Row& row : all)
    if (ids.empty() || std::find(ids.begin(), ids.end(), row.id) != ids.end()) out.push_back(row);
  return out;
}
// The same check for the D4RL plan's rows (d4rl_plan.h's d4rlMethods()).
void checkD4rlMethods(const std::vector<std::string>& ids, const std::string& where);
// Narrows a D4RL profile's d4rl.datasets to `kinds` (kept in the profile's order), so a long
// profile can be run one dataset at a time; InputError naming `where` and the kind if the profile
// is not a D4RL one or a kind is not among its datasets.
void selectD4rlDatasets(PipelineProfile& profile, const std::vector<std::string>& kinds,
                        const std::string& where);

}  // namespace synil
