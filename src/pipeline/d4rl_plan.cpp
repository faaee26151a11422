#include "synil/pipeline/d4rl_plan.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "curation_stages.h"
#include "d4rl_stages.h"
#include "stage_key.h"
#include "synil/core/errors.h"
#include "synil/pipeline/stage_builders.h"
#include "synil/sim/locomotion_spec.h"

namespace synil {
namespace {

// Rough costs on one core of the 2-core machine, for the ETA only (the scheduler rescales them
// by what the finished stages took).
constexpr double kScoreSecondsPerTransition = 1e-5;
constexpr double kRewardSecondsPerTransitionEpoch = 1.24e-5;  // hidden 256
constexpr double kSecondsPerEvaluationEpisode = 0.3;
constexpr double kStepsPerEpisode = 500.0;  // about, for the curation stages' estimates

// The oracle label of a D4RL dataset's episodes (synil_validate --label-from).
constexpr const char* kD4rlOracleLabel = "return";

// Transitions of a dataset file (medium-replay: at most the thinning target, else an estimate).
double datasetTransitions(const D4rlProfile& d, const std::string& kind) {
  if (kind == "medium-expert") return 2.0 * d.transitions;
  if (kind == "medium-replay")
    return d.replayTransitions > 0 ? d.replayTransitions : 4.0 * d.transitions;
  return static_cast<double>(d.transitions);
}

// One of a robot's datasets as the shared stages see them.
StageDataset d4rlDataset(const PipelineProfile& profile, const PipelineLayout& layout,
                         const std::string& robot, const std::string& kind) {
  const LearningConfig& learning = profile.learning;
  const D4rlPaths paths(layout);
  const double transitions = datasetTransitions(profile.d4rl, kind);
  StageDataset data;
  data.name = d4rlDatasetName(robot, kind);
  data.input = paths.dataset(robot, kind);
  data.sourceId = d4rlDataStageId(robot);
  data.synergyArgs = synergyArgs(learning.synergy);
  data.scores = paths.scores(data.name);
  data.stats = paths.stats(data.name);
  data.reward = paths.reward(data.name);
  data.rateHz = locomotionSpec(locomotionRobotFromName(robot)).controlRateHz();
  data.quiet = true;
  data.secondsPerEpisode = kSecondsPerEvaluationEpisode;
  data.scoreSeconds = 1.0 + kScoreSecondsPerTransition * transitions;
  data.rewardSeconds = 2.0 + learning.reward.epochs * transitions *
                                 kRewardSecondsPerTransitionEpoch *
                                 widthFactor(learning.reward.hidden);
  return data;
}

// A dataset's curation files (curation_stages.h): the kept rows go in a new D4RL file.
CurationLayout d4rlCuration(const PipelineLayout& layout, const StageDataset& data) {
  return {layout.runDir, data.name, ".hdf5"};
}

// A row's training run on a dataset (its learning curve on the robot itself when
// policy.eval_every > 0) and its evaluation on the robot; a curation row trains on what its
// curate stage kept.
RunStages d4rlRun(const PipelineProfile& profile, const PipelineLayout& layout,
                  const StageDataset& all, const std::string& robot, const PlanMethod& m,
                  uint64_t seed) {
  const D4rlPaths paths(layout);
  const IqlConfig& pol = profile.learning.policy;
  const StageDataset data = m.curated() ? curatedData(d4rlCuration(layout, all), all, m) : all;
  PipelineTask train =
      trainStage(profile, layout, data, m, seed, paths.policy(data.name, m.id, seed));
  train.command.push_back("--quiet");
  const std::string reward = m.rewardArgument(data.reward);
  if (!reward.empty()) append(train.command, {"--reward", reward});
  append(train.command, m.trainArgs);
  train.keyText += m.reward + " " + std::to_string(seed) + m.trainArgsText();
  if (m.curated())
    train.keyText += " curated " + m.curateRanking + " " + exactNumber(m.keepFraction);
  const std::vector<std::string> robotArgs{"--task", robot, "--reference", paths.reference(robot)};
  if (pol.evalEvery > 0) {
    const std::string curve = paths.curve(data.name, m.id, seed);
    append(train.command,
           {"--curve", curve, "--curve-episodes", std::to_string(profile.curveEpisodes)});
    append(train.command, robotArgs);
    train.outputs.push_back(curve);
    train.keyText += " curve " + std::to_string(profile.curveEpisodes);
    train.estimatedSeconds += static_cast<double>(pol.steps / pol.evalEvery) *
                              profile.curveEpisodes * kSecondsPerEvaluationEpisode;
  }
  createsOutputDirs(train);

  PipelineTask evaluate = evaluateStage(profile, layout, data, m, seed, train,
                                        paths.evaluation(data.name, m.id, seed), robotArgs);
  evaluate.deps.push_back(data.sourceId);  // the robot's reference returns
  return {train, evaluate};
}

}  // namespace

const std::vector<D4rlMethod>& d4rlMethods() {
  // SynIL first: it waits for the reward model, and takes the next free core once it exists.
  static const std::vector<D4rlMethod> methods{
      {"synil", "SynIL", "iql", "synergy"},
      {"bc", "BC", "bc", ""},
      {"iql_true", "IQL (true reward)", "iql", "dataset"},
      // The offset ablation (the D4RL profiles' default is shift_nonnegative: falls end their
      // episodes) and the controls (docs/reward_scale.md).
      {"synil_offset_none", "SynIL, offset none", "iql", "synergy", {"--reward-offset", "none"}},
      // clang-format off
      {"synil_shuffled", "SynIL, shuffled reward", "iql", "shuffled", {}, "", "", "", kShuffledControl},
      {"iql_time", "IQL, r = -1 (time penalty)", "iql", "constant:-1", {}, "", "", "", kConstantControl},
      {"iql_survival", "IQL, r = +1 (survival)", "iql", "constant:1", {}, "", "", "", kConstantControl},
      // clang-format on
  };
  return methods;
}

std::vector<D4rlMethod> selectedD4rlMethods(const PipelineProfile& profile) {
  return rowsNamed(d4rlMethods(), profile.methods);
}

std::vector<D4rlMethod> d4rlCurationMethods(const PipelineProfile& profile) {
  return curationMethods(profile.curation);
}

const std::vector<std::string>& d4rlRobotNames() {
  static const std::vector<std::string> names{"hopper", "half_cheetah", "walker2d"};
  return names;
}

const std::vector<std::string>& d4rlDatasetKinds() {
  static const std::vector<std::string> kinds{"random", "medium", "medium-replay", "expert",
                                              "medium-expert"};
  return kinds;
}

std::string d4rlDatasetName(const std::string& robot, const std::string& kind) {
  return robot + "-" + kind;
}

std::string D4rlPaths::policy(const std::string& name, const std::string& method,
                              uint64_t seed) const {
  return run + "/policies/" + name + "/" + method + "_seed" + std::to_string(seed) + ".pt";
}
std::string D4rlPaths::curve(const std::string& name, const std::string& method,
                             uint64_t seed) const {
  return run + "/curves/" + name + "/" + method + "_seed" + std::to_string(seed) + ".csv";
}
std::string D4rlPaths::evaluation(const std::string& name, const std::string& method,
                                  uint64_t seed) const {
  return run + "/eval/" + name + "/" + method + "_seed" + std::to_string(seed) + ".json";
}

long validScoredWindows(const std::string& scoresCsv) {
  std::ifstream in(scoresCsv);
  std::string line;
  if (!in || !std::getline(in, line) || line.rfind("episode,window_start,valid,", 0) != 0)
    throw std::runtime_error(scoresCsv + ": not a synil_score output");
  long valid = 0;
  while (std::getline(in, line)) {
    std::stringstream cells(line);
    std::string episode, start, flag;
    std::getline(cells, episode, ',');
    std::getline(cells, start, ',');
    std::getline(cells, flag, ',');
    valid += flag == "1";
  }
  return valid;
}

std::vector<PipelineTask> planD4rlPipeline(const PipelineProfile& profile,
                                           const PipelineLayout& layout,
                                           const ResultsTableWriter& writeTable) {
  if (profile.benchmark != Benchmark::kD4rl)
    throw InputError(profile.path + ": not a D4RL profile (pipeline.benchmark: d4rl)");
  if (profile.learning.tuneHorizon || profile.learning.tuneEta)
    throw InputError(profile.path +
                     ": synergy: auto is not supported on D4RL profiles yet (synil_tune's "
                     "oracle columns replay the arm task); give horizon, stride and eta");
  const D4rlProfile& d = profile.d4rl;
  const D4rlPaths paths(layout);
  std::vector<PipelineTask> tasks;
  for (const std::string& robot : d.robots) tasks.push_back(d4rlDataStage(profile, layout, robot));

  // The fixed rows, then pipeline.curation's (BC on what synil_curate keeps).
  std::vector<D4rlMethod> methods = selectedD4rlMethods(profile);
  const std::vector<D4rlMethod> curated = d4rlCurationMethods(profile);
  append(methods, curated);
  std::vector<std::string> evalIds, correlationIds, trainIds, curationIds, datasetNames;
  for (const std::string& robot : d.robots) {
    for (const std::string& kind : d.datasets) {
      const StageDataset data = d4rlDataset(profile, layout, robot, kind);
      datasetNames.push_back(data.name);
      tasks.push_back(scoreStage(profile, layout, data));
      PipelineTask reward = rewardStage(profile, layout, data);
      const int horizon = profile.learning.synergy.horizon;
      reward.notApplicable = [scores = data.scores, horizon]() -> std::string {
        if (validScoredWindows(scores) > 0) return "";
        return "no episode is " + std::to_string(horizon) +
               " steps long, so there is no synergy window (" + scores + ")";
      };
      tasks.push_back(reward);
      tasks.push_back(rewardReportStage(
          layout, data, "correlation", "SSRR reward vs true reward per window",
          "synil_reward_correlation", paths.reportDir(data.name),
          {"windows.csv", "correlation.json"}, 1.0 + 2e-5 * datasetTransitions(d, kind)));
      correlationIds.push_back(tasks.back().id);
      if (!curated.empty()) {
        const double episodes = datasetTransitions(d, kind) / kStepsPerEpisode;
        const CurationLayout files = d4rlCuration(layout, data);
        append(tasks, curationPeerStages(profile, layout, files, data, curated, episodes));
        for (const D4rlMethod& m : curated)
          tasks.push_back(curateStage(profile, layout, files, data, m, episodes));
        tasks.push_back(
            curationValidateStage(profile, layout, files, data, kD4rlOracleLabel, episodes));
        curationIds.push_back(tasks.back().id);
      }
      const PlannedRuns runs =
          addRuns(tasks, methods, profile.seeds, [&](const PlanMethod& m, uint64_t seed) {
            return d4rlRun(profile, layout, data, robot, m, seed);
          });
      append(trainIds, runs.trainIds);
      append(evalIds, runs.evalIds);
    }
  }

  // Also report/DATASET/scatter.png for every dataset with windows (not an output: a dataset
  // without any has none).
  const std::string report = layout.runDir + "/report";
  PipelineTask plot =
      plotStage(layout, "plot_correlation", "scatter of SSRR vs true window rewards per dataset",
                "plot_d4rl_correlation.py", {report}, {report + "/correlation_scatter.png"},
                correlationIds, 5.0);
  plot.acceptsNotApplicableDeps = true;
  tasks.push_back(plot);

  std::vector<std::string> tableDeps = evalIds;
  if (profile.learning.policy.evalEvery > 0) {
    PipelineTask curves = learningCurvesTask(
        layout, trainIds, "learning curves (normalised score vs steps) per dataset");
    curves.acceptsNotApplicableDeps = true;  // no SynIL row where a dataset has no window
    tasks.push_back(curves);
    tableDeps.push_back(curves.id);
  }
  append(tableDeps, correlationIds);
  tableDeps.push_back(plot.id);
  if (!curated.empty()) {
    append(tableDeps, curationIds);
    for (PipelineTask& gaps : curationGapStages(profile, layout, methods, datasetNames, evalIds)) {
      tableDeps.push_back(gaps.id);
      tasks.push_back(std::move(gaps));
    }
  }
  PipelineTask table = tableTask(tasks, tableDeps, profile, layout, writeTable);
  table.acceptsNotApplicableDeps = true;
  tasks.push_back(table);

  addCodeKeys(tasks, layout);
  return tasks;
}

}  // namespace synil
