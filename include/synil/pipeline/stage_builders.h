// The stages every benchmark's plan is built from (pipeline_plan.h's arm, d4rl_plan.h's D4RL):
// score a dataset, learn its SSRR reward, train a method-table row on it and evaluate the
// policy, a report over the reward model, a plot script, the learning curves and the table. A
// benchmark supplies its data stage (collect, make the datasets), a StageDataset per dataset and
// what its training and evaluation runs add; the builders write the rest once.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "synil/pipeline/pipeline_plan.h"
#include "synil/pipeline/pipeline_profile.h"
#include "synil/pipeline/plan_method.h"
#include "synil/pipeline/task_scheduler.h"

namespace synil {

// One dataset of a plan: what its stages read, where score and reward write, and its costs.
struct StageDataset {
  // Suffix of its stage ids and prefix of their descriptions ("hopper-medium"); "": a plan of one
  // dataset, whose stages are plain "score", "reward", "train_bc_seed0".
  std::string name;
  std::string input;     // every stage's --input: a demonstration directory or an HDF5 file
  std::string sourceId;  // the stage that makes it (collect, d4rl_hopper)
  // Stages whose file sets the synergy parameters (tune): score and reward wait for them.
  std::vector<std::string> paramDeps;
  std::vector<std::string> synergyArgs;  // synil_score's synergy parameters
  std::vector<std::string> rewardArgs;   // further synil_train_reward arguments
  std::string scores, stats, reward;     // what score and reward write
  // The data's sampling rate [Hz], the benchmark's own control rate: synil_curate's --rate for
  // the sparc ranking (0: not known, and a plan with sparc is refused).
  double rateHz = 0.0;
  bool quiet = false;                    // the tools' --quiet (long runs, short logs)
  std::string episodeWord = "episodes";  // what an evaluation counts: rollouts, episodes
  double secondsPerEpisode = 0.3;        // ETA of the evaluation
  double scoreSeconds = 1.0, rewardSeconds = 2.0;

  std::string id(const std::string& stem) const { return name.empty() ? stem : stem + "_" + name; }
  std::string describe(const std::string& what) const {
    return name.empty() ? what : name + ": " + what;
  }
  // "train_bc_seed0", "train_bc_hopper-medium_seed0".
  std::string runId(const std::string& stem, const std::string& method, uint64_t seed) const {
    return id(stem + "_" + method) + "_seed" + std::to_string(seed);
  }
};

template <class T>
void append(std::vector<T>& to, const std::vector<T>& more) {
  to.insert(to.end(), more.begin(), more.end());
}
// synil_score's --horizon H --stride S --eta E.
std::vector<std::string> synergyArgs(const SynergyParams& synergy);
// The square of the hidden width relative to 256: the training costs' scale.
double widthFactor(int hidden);
// Its prepare creates the directories its outputs go in.
void createsOutputDirs(PipelineTask& task);

// synil_score over the dataset: scores and normalisation statistics.
PipelineTask scoreStage(const PipelineProfile& profile, const PipelineLayout& layout,
                        const StageDataset& data);
// synil_train_reward: the dataset's SSRR reward model.
PipelineTask rewardStage(const PipelineProfile& profile, const PipelineLayout& layout,
                         const StageDataset& data);
// TOOL --input DATA --reward-model REWARD --out-dir DIR: the reward model against what the
// dataset knows (the arm's dense progress, D4RL's true reward), into DIR/outputNames.
PipelineTask rewardReportStage(const PipelineLayout& layout, const StageDataset& data,
                               const std::string& stem, const std::string& description,
                               const std::string& tool, const std::string& dir,
                               const std::vector<std::string>& outputNames, double seconds);

// synil_train_policy of one row and seed into `policy`: the command's shared head (each
// benchmark appends its own arguments, outputs and key after it), deps, and the estimate of its
// training steps. Its key starts with the profile's policy: section and the algorithm.
PipelineTask trainStage(const PipelineProfile& profile, const PipelineLayout& layout,
                        const StageDataset& data, const PlanMethod& method, uint64_t seed,
                        const std::string& policy);
// synil_evaluate of a trained policy: profile.evalEpisodes episodes of evaluation group 0, with
// the benchmark's `simArgs` (the robot to run) after the policy.
PipelineTask evaluateStage(const PipelineProfile& profile, const PipelineLayout& layout,
                           const StageDataset& data, const PlanMethod& method, uint64_t seed,
                           const PipelineTask& train, const std::string& json,
                           const std::vector<std::string>& simArgs = {});

// A training run and its evaluation, as a benchmark builds them for one row and seed.
struct RunStages {
  PipelineTask train, evaluate;
};
struct PlannedRuns {
  std::vector<std::string> trainIds, evalIds;
};
// Appends build(row, seed) for every row and seed, rows first (the table's order is the
// scheduler's: a row that waits for the reward model takes the next free core once it exists).
PlannedRuns addRuns(std::vector<PipelineTask>& tasks, const std::vector<PlanMethod>& methods,
                    const std::vector<uint64_t>& seeds,
                    const std::function<RunStages(const PlanMethod&, uint64_t)>& build);

// python scripts/SCRIPT ARGS...: a plot of what its deps wrote.
PipelineTask plotStage(const PipelineLayout& layout, const std::string& id,
                       const std::string& description, const std::string& script,
                       const std::vector<std::string>& args, std::vector<std::string> outputs,
                       std::vector<std::string> deps, double seconds = 3.0);
// "plot_curves": scripts/plot_learning_curves.py over the run directory's curves, into
// learning_curves.png; it waits for every training run in `trainIds`.
PipelineTask learningCurvesTask(const PipelineLayout& layout, std::vector<std::string> trainIds,
                                const std::string& description);
// The plan's last task, "table": table.md, written in-process by `writeTable` (when given) from
// the profile, the layout and the ids of every task in `earlier`; it waits for `deps`.
PipelineTask tableTask(const std::vector<PipelineTask>& earlier, std::vector<std::string> deps,
                       const PipelineProfile& profile, const PipelineLayout& layout,
                       const ResultsTableWriter& writeTable);

// Ends every stage's key with the fingerprint of the code it runs (stage_key.h's CodeKey);
// `extraPrograms(task)` names programs a stage starts that are not on its command line.
void addCodeKeys(
    std::vector<PipelineTask>& tasks, const PipelineLayout& layout,
    const std::function<std::vector<std::string>(const PipelineTask&)>& extraPrograms = nullptr);

}  // namespace synil
