// The SynIL pipeline end to end as tasks (docs/method.md §7's Robomimic experiment, built-in arm):
// collect 6 operators x N demos -> score -> reward model -> BC, SynIL and IQL-sparse per seed
// -> evaluation rollouts -> correlation report -> table.md and plots, all under one run
// directory. Each task is a synil tool's command line, so every stage can be re-run by hand.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "synil/pipeline/pipeline_profile.h"
#include "synil/pipeline/plan_method.h"
#include "synil/pipeline/task_scheduler.h"

namespace synil {

// A row of the paper's Robomimic table (its own paper numbers: Can-MH, Square-MH, execution time).
using PipelineMethod = PlanMethod;
const std::vector<PipelineMethod>& pipelineMethods();
// The rows a profile runs (its pipeline.methods, else every row), in pipelineMethods()'s order.
std::vector<PipelineMethod> selectedMethods(const PipelineProfile& profile);

struct PipelineLayout {
  std::string runDir;     // results/<run-id>
  std::string binDir;     // where the synil tools are
  std::string sourceDir;  // the synil source tree (scripts/, config/)
  std::string python = "/usr/bin/python3";
  int rosPort = 0;  // master port of the collection launch (recorder mode)

  std::string config() const { return runDir + "/config.yaml"; }
  std::string demos() const { return runDir + "/demos"; }
  std::string stats() const { return runDir + "/stats.yaml"; }
  std::string reward() const { return runDir + "/reward.pt"; }
  std::string reportDir() const { return runDir + "/report"; }
  // synergy: {eta: auto, horizon: auto}: synil_tune's choice and every candidate's criterion.
  std::string tuned() const { return runDir + "/tuning/tuned.yaml"; }
  std::string tuningCsv() const { return runDir + "/tuning/tuned.csv"; }
  std::string stampDir() const { return runDir + "/stages"; }
  std::string logDir() const { return runDir + "/logs"; }
  std::string policy(const std::string& method, uint64_t seed) const;
  std::string curve(const std::string& method, uint64_t seed) const;
  // synil_train_policy --weights-out of an IQL method (final advantages and weights).
  std::string weights(const std::string& method, uint64_t seed) const;
  std::string evaluation(const std::string& method, uint64_t seed) const;  // .json
};

std::string trainTaskId(const std::string& method, uint64_t seed);

// The collect stage's check: DIR holds exactly `expected` bags, none still .active, each a whole
// demonstration (steps 0..T-1, metadata saying T steps, nothing dropped). Throws
// std::runtime_error naming the bags that are not.
void checkDemonstrations(const std::string& dir, long expected);

// Writes table.md when the "table" task runs (results_table.h's writeResultsTable). Passed in
// rather than called here: it reads the trained policies, which needs LibTorch, and the plan
// itself (profile, tasks, stamps) stays torch-free. Empty: the table task only waits for the
// others (a plan that is inspected, not run).
using ResultsTableWriter = std::function<void(const PipelineProfile&, const PipelineLayout&,
                                              const std::vector<std::string>& stageIds)>;

std::vector<PipelineTask> planPipeline(const PipelineProfile& profile, const PipelineLayout& layout,
                                       const ResultsTableWriter& writeTable = nullptr);

}  // namespace synil
