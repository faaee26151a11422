// The paper's D4RL experiment as pipeline tasks (docs/d4rl.md): per robot, synil_make_d4rl
// trains the ARS behaviour learner and writes the graded datasets; per dataset, synergy scores,
// the SSRR reward model, its windowed correlation with the true reward, and BC / SynIL /
// IQL-with-the-true-reward per seed, each evaluated on the robot; then the scatter plots and
// table.md. Every task is a synil tool's command line, like the arm plan's (pipeline_plan.h).
#pragma once

#include <string>
#include <vector>

#include "synil/pipeline/pipeline_plan.h"
#include "synil/pipeline/pipeline_profile.h"
#include "synil/pipeline/plan_method.h"
#include "synil/pipeline/task_scheduler.h"

namespace synil {

// A row of the paper's D4RL table (the paper's numbers are per dataset: d4rlPaperRow).
using D4rlMethod = PlanMethod;
const std::vector<D4rlMethod>& d4rlMethods();
// The rows a D4RL profile runs (its pipeline.methods, else all), in d4rlMethods()'s order.
std::vector<D4rlMethod> selectedD4rlMethods(const PipelineProfile& profile);
// pipeline.curation's rows (curation_stages.h): BC on the episodes synil_curate keeps of each
// dataset, after the fixed rows; their oracle ranking is "label:return", the episode return.
std::vector<D4rlMethod> d4rlCurationMethods(const PipelineProfile& profile);

const std::vector<std::string>& d4rlRobotNames();    // hopper, half_cheetah, walker2d
const std::vector<std::string>& d4rlDatasetKinds();  // random, medium, medium-replay, expert,
                                                     // medium-expert (synil_make_d4rl's files)

// "hopper-medium-replay": the file stem synil_make_d4rl writes and the dataset's name in stage
// ids and tables.
std::string d4rlDatasetName(const std::string& robot, const std::string& kind);

// The paper's numbers for one of its nine datasets (its D4RL tables); nullptr for another
// dataset (random, expert).
struct D4rlPaperRow {
  std::string d4rlName;            // D4RL's own name, e.g. halfcheetah-medium-v2
  double correlation;              // SSRR vs true reward, 200-step windows
  std::string bc, synil, iqlTrue;  // normalised return, mean ± std over 3 seeds
};
const D4rlPaperRow* d4rlPaperRow(const std::string& robot, const std::string& kind);

// Where a D4RL run keeps things, under layout.runDir.
struct D4rlPaths {
  explicit D4rlPaths(const PipelineLayout& layout) : run(layout.runDir) {}
  std::string run;
  std::string robotDir(const std::string& robot) const { return run + "/d4rl/" + robot; }
  std::string dataset(const std::string& robot, const std::string& kind) const {
    return robotDir(robot) + "/" + d4rlDatasetName(robot, kind) + ".hdf5";
  }
  std::string reference(const std::string& robot) const {
    return robotDir(robot) + "/reference_returns.json";
  }
  std::string stats(const std::string& name) const { return run + "/stats/" + name + ".yaml"; }
  std::string scores(const std::string& name) const { return run + "/scores/" + name + ".csv"; }
  std::string reward(const std::string& name) const { return run + "/rewards/" + name + ".pt"; }
  std::string reportDir(const std::string& name) const { return run + "/report/" + name; }
  std::string policy(const std::string& name, const std::string& method, uint64_t seed) const;
  std::string evaluation(const std::string& name, const std::string& method, uint64_t seed) const;
  // The learning curve of a training run (policy.eval_every > 0).
  std::string curve(const std::string& name, const std::string& method, uint64_t seed) const;
};

// The windows marked valid in a synil_score output (its 'valid' column); std::runtime_error
// naming the file if it cannot be read. 0 makes a dataset's reward model, correlation and SynIL
// rows not applicable (every episode shorter than H: e.g. a walker that falls early).
long validScoredWindows(const std::string& scoresCsv);

// Throws InputError if the profile is not a D4RL one or asks for what the plan cannot do
// (synergy: auto).
std::vector<PipelineTask> planD4rlPipeline(const PipelineProfile& profile,
                                           const PipelineLayout& layout,
                                           const ResultsTableWriter& writeTable = nullptr);

// table.md of a D4RL run: the correlation table and the normalised-return table next to the
// paper's numbers, the behaviour data's reference returns, the stage times. Throws
// std::runtime_error naming a missing or malformed result file.
void writeD4rlTable(const PipelineProfile& profile, const PipelineLayout& layout,
                    const std::vector<std::string>& stageIds);

}  // namespace synil
