#include "synil/pipeline/stage_builders.h"

#include <filesystem>
#include <set>

#include "stage_key.h"

namespace synil {

namespace fs = std::filesystem;

namespace {

constexpr uint64_t kRewardSeed = 0;
constexpr uint32_t kEvaluationGroup = 0;  // every policy meets the same evaluation scenes
// Rough training rates on one core of the 2-core machine at hidden 256 (IQL: batch 256), for the
// ETA only (the scheduler rescales estimates by what the finished stages took).
constexpr double kIqlStepsPerSecond = 93.0;
constexpr double kBcStepsPerSecond = 240.0;

}  // namespace

std::vector<std::string> synergyArgs(const SynergyParams& synergy) {
  return {"--horizon", std::to_string(synergy.horizon), "--stride", std::to_string(synergy.stride),
          "--eta",     exactNumber(synergy.eta)};
}

double widthFactor(int hidden) { return (hidden / 256.0) * (hidden / 256.0); }

void createsOutputDirs(PipelineTask& task) {
  std::set<std::string> dirs;
  for (const std::string& output : task.outputs)
    dirs.insert(fs::path(output).parent_path().string());
  task.prepare = [dirs] {
    for (const std::string& dir : dirs) fs::create_directories(dir);
  };
}

PipelineTask scoreStage(const PipelineProfile& profile, const PipelineLayout& layout,
                        const StageDataset& data) {
  PipelineTask score;
  score.id = data.id("score");
  score.description = data.describe("synergy scores of every window (synil_score)");
  score.command = {layout.binDir + "/synil_score", "--input", data.input};
  append(score.command, data.synergyArgs);
  append(score.command, {"--output", data.scores, "--stats-out", data.stats});
  if (data.quiet) score.command.push_back("--quiet");
  score.outputs = {data.scores, data.stats};
  score.deps = {data.sourceId};
  append(score.deps, data.paramDeps);
  score.keyText = profile.synergyText;
  score.estimatedSeconds = data.scoreSeconds;
  createsOutputDirs(score);
  return score;
}

PipelineTask rewardStage(const PipelineProfile& profile, const PipelineLayout& layout,
                         const StageDataset& data) {
  PipelineTask reward;
  reward.id = data.id("reward");
  reward.description = data.describe("SSRR reward model (synil_train_reward)");
  reward.command = {layout.binDir + "/synil_train_reward",
                    "--input",
                    data.input,
                    "--config",
                    layout.config(),
                    "--stats-in",
                    data.stats,
                    "--seed",
                    std::to_string(kRewardSeed),
                    "--out",
                    data.reward};
  append(reward.command, data.rewardArgs);
  reward.outputs = {data.reward};
  reward.deps = {data.sourceId, data.id("score")};
  append(reward.deps, data.paramDeps);
  reward.keyText = profile.synergyText + profile.rewardText;
  reward.estimatedSeconds = data.rewardSeconds;
  createsOutputDirs(reward);
  return reward;
}

PipelineTask rewardReportStage(const PipelineLayout& layout, const StageDataset& data,
                               const std::string& stem, const std::string& description,
                               const std::string& tool, const std::string& dir,
                               const std::vector<std::string>& outputNames, double seconds) {
  PipelineTask report;
  report.id = data.id(stem);
  report.description = data.describe(description);
  report.command = {layout.binDir + "/" + tool,
                    "--input",
                    data.input,
                    "--reward-model",
                    data.reward,
                    "--out-dir",
                    dir};
  for (const std::string& name : outputNames) report.outputs.push_back(dir + "/" + name);
  report.deps = {data.sourceId, data.id("reward")};
  report.estimatedSeconds = seconds;
  createsOutputDirs(report);
  return report;
}

PipelineTask trainStage(const PipelineProfile& profile, const PipelineLayout& layout,
                        const StageDataset& data, const PlanMethod& method, uint64_t seed,
                        const std::string& policy) {
  PipelineTask train;
  train.id = data.runId("train", method.id, seed);
  train.description = data.describe(method.label + ", seed " + std::to_string(seed));
  train.command = {layout.binDir + "/synil_train_policy",
                   "--input",
                   data.input,
                   "--algo",
                   method.algo,
                   "--config",
                   layout.config(),
                   "--stats-in",
                   data.stats,
                   "--seed",
                   std::to_string(seed),
                   "--out",
                   policy};
  train.outputs = {policy};
  train.deps = {data.sourceId, data.id("score")};
  if (method.usesRewardModel()) train.deps.push_back(data.id("reward"));
  train.keyText = profile.policyText + method.algo + " ";
  const IqlConfig& pol = profile.learning.policy;
  train.estimatedSeconds = pol.steps /
                           (method.algo == "bc" ? kBcStepsPerSecond : kIqlStepsPerSecond) *
                           widthFactor(pol.hidden);
  return train;
}

PipelineTask evaluateStage(const PipelineProfile& profile, const PipelineLayout& layout,
                           const StageDataset& data, const PlanMethod& method, uint64_t seed,
                           const PipelineTask& train, const std::string& json,
                           const std::vector<std::string>& simArgs) {
  PipelineTask evaluate;
  evaluate.id = data.runId("eval", method.id, seed);
  const std::string episodes = std::to_string(profile.evalEpisodes);
  evaluate.description = data.describe(episodes + " " + data.episodeWord + " of " + method.label +
                                       ", seed " + std::to_string(seed));
  evaluate.command = {layout.binDir + "/synil_evaluate", "--policy", train.outputs.front()};
  append(evaluate.command, simArgs);
  append(evaluate.command,
         {"--episodes", episodes, "--seeds", std::to_string(kEvaluationGroup), "--json", json});
  evaluate.outputs = {json};
  evaluate.deps = {train.id};
  evaluate.keyText = episodes;
  evaluate.estimatedSeconds = 1.0 + profile.evalEpisodes * data.secondsPerEpisode;
  createsOutputDirs(evaluate);
  return evaluate;
}

PlannedRuns addRuns(std::vector<PipelineTask>& tasks, const std::vector<PlanMethod>& methods,
                    const std::vector<uint64_t>& seeds,
                    const std::function<RunStages(const PlanMethod&, uint64_t)>& build) {
  PlannedRuns ids;
  for (const PlanMethod& method : methods)
    for (uint64_t seed : seeds) {
      RunStages run = build(method, seed);
      ids.trainIds.push_back(run.train.id);
      ids.evalIds.push_back(run.evaluate.id);
      tasks.push_back(std::move(run.train));
      tasks.push_back(std::move(run.evaluate));
    }
  return ids;
}

PipelineTask plotStage(const PipelineLayout& layout, const std::string& id,
                       const std::string& description, const std::string& script,
                       const std::vector<std::string>& args, std::vector<std::string> outputs,
                       std::vector<std::string> deps, double seconds) {
  PipelineTask plot;
  plot.id = id;
  plot.description = description;
  plot.command = {layout.python, layout.sourceDir + "/scripts/" + script};
  append(plot.command, args);
  plot.outputs = std::move(outputs);
  plot.deps = std::move(deps);
  plot.estimatedSeconds = seconds;
  return plot;
}

PipelineTask learningCurvesTask(const PipelineLayout& layout, std::vector<std::string> trainIds,
                                const std::string& description) {
  return plotStage(layout, "plot_curves", description, "plot_learning_curves.py", {layout.runDir},
                   {layout.runDir + "/learning_curves.png"}, std::move(trainIds), 5.0);
}

PipelineTask tableTask(const std::vector<PipelineTask>& earlier, std::vector<std::string> deps,
                       const PipelineProfile& profile, const PipelineLayout& layout,
                       const ResultsTableWriter& writeTable) {
  PipelineTask table;
  table.id = "table";
  table.description = "table.md";
  table.outputs = {layout.runDir + "/table.md"};
  table.deps = std::move(deps);
  table.estimatedSeconds = 0.1;
  std::vector<std::string> stageIds;
  for (const PipelineTask& t : earlier) stageIds.push_back(t.id);
  if (writeTable)
    table.finish = [writeTable, profile, layout, stageIds] {
      writeTable(profile, layout, stageIds);
    };
  return table;
}

void addCodeKeys(
    std::vector<PipelineTask>& tasks, const PipelineLayout& layout,
    const std::function<std::vector<std::string>(const PipelineTask&)>& extraPrograms) {
  const CodeKey code(layout);
  for (PipelineTask& t : tasks)
    t.keyText += code(t.command, extraPrograms ? extraPrograms(t) : std::vector<std::string>{});
}

}  // namespace synil
