#include "synil/pipeline/pipeline_plan.h"

#include <string>
#include <vector>

#include "arm_stages.h"
#include "curation_stages.h"
#include "stage_key.h"
#include "synil/pipeline/stage_builders.h"
#include "synil/sim/arm_task.h"

namespace synil {
namespace {

// Rough costs on one core of this 2-core machine, measured with the quick profile; the
// scheduler rescales them by the ratio of measured to estimated time of the finished tasks.
constexpr double kWindowsPerDemo = 11.0;
constexpr double kRewardSecondsPerWindowEpoch = 1.24e-4;  // hidden 256
constexpr double kSecondsPerRollout = 0.09;
constexpr double kReportSecondsPerDemo = 0.05;

// The demonstrations as the shared stages see them: one dataset, so its stage ids carry no name.
StageDataset demonstrations(const PipelineProfile& profile, const PipelineLayout& layout,
                            long demos) {
  const LearningConfig& learning = profile.learning;
  const bool tuned = learning.tuneHorizon || learning.tuneEta;
  StageDataset data;
  data.input = layout.demos();
  data.sourceId = "collect";
  // With a tune stage, score and reward take its file (and re-run when its key changes).
  if (tuned) {
    data.paramDeps = {"tune"};
    data.synergyArgs = data.rewardArgs = {"--params", layout.tuned()};
  } else {
    data.synergyArgs = synergyArgs(learning.synergy);
  }
  data.scores = layout.runDir + "/scores.csv";
  data.stats = layout.stats();
  data.reward = layout.reward();
  data.rateHz = kControlHz;  // can and square alike: the arm's action rate
  data.episodeWord = "rollouts";
  data.secondsPerEpisode = kSecondsPerRollout;
  data.scoreSeconds = 1.0 + 0.01 * demos;
  data.rewardSeconds = 2.0 + learning.reward.epochs * kWindowsPerDemo * demos *
                                 kRewardSecondsPerWindowEpoch * widthFactor(learning.reward.hidden);
  return data;
}

// A row's training run on the demonstrations: a learning curve on the arm task, and an IQL row's
// reward and final advantage weights.
RunStages armRun(const PipelineProfile& profile, const PipelineLayout& layout,
                 const StageDataset& all, const PlanMethod& m, uint64_t seed) {
  const IqlConfig& pol = profile.learning.policy;
  const StageDataset data = m.curated() ? curatedData(CurationLayout{layout.runDir}, all, m) : all;
  PipelineTask train = trainStage(profile, layout, data, m, seed, layout.policy(m.id, seed));
  append(train.command, {"--curve", layout.curve(m.id, seed), "--curve-episodes",
                         std::to_string(profile.curveEpisodes)});
  append(train.command, m.trainArgs);
  append(train.command, armTaskArgs(profile));
  train.outputs.push_back(layout.curve(m.id, seed));
  const std::string rewardArg = m.algo == "bc" ? "none" : m.rewardArgument(layout.reward());
  if (m.algo == "iql") {
    append(train.command, {"--reward", rewardArg, "--weights-out", layout.weights(m.id, seed)});
    train.outputs.push_back(layout.weights(m.id, seed));
  }
  // The key's reward word is its first seven characters; a control row (shuffled, constant)
  // is named in full after it, so the arm's keys stay what they were.
  const bool control = m.algo != "bc" && m.reward != "synergy" && m.reward != "sparse";
  train.keyText +=
      rewardArg.substr(0, 7) + " " + std::to_string(seed) + " " +
      std::to_string(profile.curveEpisodes) + m.trainArgsText() + armTaskKey(profile) +
      (control ? " reward " + m.reward : "") +
      (m.curated() ? " curated " + m.curateRanking + " " + exactNumber(m.keepFraction) : "");
  train.estimatedSeconds +=
      static_cast<double>(pol.steps / pol.evalEvery) * profile.curveEpisodes * kSecondsPerRollout;
  createsOutputDirs(train);

  PipelineTask evaluate =
      evaluateStage(profile, layout, data, m, seed, train, layout.evaluation(m.id, seed));
  append(evaluate.command, armTaskArgs(profile));
  evaluate.keyText += armTaskKey(profile);
  return {train, evaluate};
}

}  // namespace

const std::vector<PipelineMethod>& pipelineMethods() {
  // Order matters to the scheduler: SynIL waits for the reward model, so it is listed first
  // and takes the next free core as soon as the reward model exists.
  // clang-format off
  static const std::vector<PipelineMethod> methods{
      {"synil", "SynIL (IQL + SSRR reward)", "iql", "synergy", {}, "94.0 ± 3.3", "1.3 ± 0.0", "49.3"},
      // Reward-normalisation ablation (docs/reward_scale.md); the other IQL rows use the
      // profile's policy.reward_normalization.
      {"synil_none", "SynIL, reward normalisation none", "iql", "synergy", {"--reward-normalization", "none"}},
      {"synil_standardize", "SynIL, reward normalisation standardize", "iql", "synergy", {"--reward-normalization", "standardize"}},
      {"iql_sparse", "IQL (sparse reward)", "iql", "sparse", {}, "67.3 ± 5.0", "2.2 ± 0.2", "16.7"},
      {"bc", "BC", "bc", "", {}, "56.7 ± 10.0", "2.1 ± 0.2", "24.0"},
      // Does the data's quality matter? BC on one operator tier (the tier is metadata).
      {"bc_better", "BC, better operators only", "bc", "", {"--tiers", "better"}},
      {"bc_worse", "BC, worse operators only", "bc", "", {"--tiers", "worse"}},
      // The offset ablation (the arm's default is none: success ends its episodes) and the
      // controls: what the synergy signal adds beyond "be quick" (docs/reward_scale.md).
      {"synil_shift", "SynIL, reward offset shift_nonnegative", "iql", "synergy", {"--reward-offset", "shift_nonnegative"}},
      {"synil_shuffled", "SynIL, shuffled reward (null control)", "iql", "shuffled", {}, "", "", "", kShuffledControl},
      {"iql_time", "IQL, time penalty only (r = -1)", "iql", "constant:-1", {}, "", "", "", kConstantControl},
      {"iql_survival", "IQL, survival only (r = +1)", "iql", "constant:1", {}, "", "", "", kConstantControl},
  };
  // clang-format on
  return methods;
}

// pipeline.methods names the table's fixed rows; pipeline.curation adds its rows after them.
std::vector<PipelineMethod> selectedMethods(const PipelineProfile& profile) {
  std::vector<PipelineMethod> rows = rowsNamed(pipelineMethods(), profile.methods);
  append(rows, curationMethods(profile.curation));
  return rows;
}

std::string PipelineLayout::policy(const std::string& method, uint64_t seed) const {
  return runDir + "/policies/" + method + "_seed" + std::to_string(seed) + ".pt";
}
std::string PipelineLayout::curve(const std::string& method, uint64_t seed) const {
  return runDir + "/curves/" + method + "_seed" + std::to_string(seed) + ".csv";
}
std::string PipelineLayout::weights(const std::string& method, uint64_t seed) const {
  return runDir + "/curves/" + method + "_seed" + std::to_string(seed) + "_weights.csv";
}
std::string PipelineLayout::evaluation(const std::string& method, uint64_t seed) const {
  return runDir + "/eval/" + method + "_seed" + std::to_string(seed) + ".json";
}
std::string trainTaskId(const std::string& method, uint64_t seed) {
  return "train_" + method + "_seed" + std::to_string(seed);
}

std::vector<PipelineTask> planPipeline(const PipelineProfile& profile, const PipelineLayout& layout,
                                       const ResultsTableWriter& writeTable) {
  const long demos = static_cast<long>(kArmOperators) * profile.demosPerOperator;
  std::vector<PipelineTask> tasks{collectStage(profile, layout)};
  if (profile.learning.tuneHorizon || profile.learning.tuneEta)
    append(tasks, tuneStages(profile, layout));
  const StageDataset data = demonstrations(profile, layout, demos);
  tasks.push_back(scoreStage(profile, layout, data));
  tasks.push_back(rewardStage(profile, layout, data));

  const std::vector<PipelineMethod> methods = selectedMethods(profile);
  const CurationLayout curation{layout.runDir};
  append(tasks, curationPeerStages(profile, layout, curation, data, methods, demos));
  for (const PipelineMethod& m : methods)
    if (m.curated()) tasks.push_back(curateStage(profile, layout, curation, data, m, demos));

  std::vector<std::string> iqlTrainIds;
  const PlannedRuns runs =
      addRuns(tasks, methods, profile.seeds, [&](const PlanMethod& m, uint64_t seed) {
        if (m.algo == "iql") iqlTrainIds.push_back(trainTaskId(m.id, seed));
        return armRun(profile, layout, data, m, seed);
      });

  const std::string reportDir = layout.reportDir();
  tasks.push_back(rewardReportStage(
      layout, data, "report", "SSRR reward vs dense progress, per-tier synergy (synil_report)",
      "synil_report", reportDir, {"windows.csv", "correlation.md"},
      1.0 + kReportSecondsPerDemo * demos));

  // The demonstrations' motion statistics, beside the MH figures.
  const std::string statsDir = reportDir + "/dataset";
  PipelineTask datasetStats;
  datasetStats.id = "dataset_stats";
  datasetStats.description = "per-operator / per-tier demonstration statistics";
  datasetStats.command = {layout.binDir + "/synil_dataset_stats", "--input", data.input,
                          "--out-dir", statsDir};
  datasetStats.outputs = {statsDir + "/dataset_stats.md", statsDir + "/dataset_stats.csv"};
  datasetStats.deps = {"collect"};
  datasetStats.estimatedSeconds = 2.0 + 0.01 * demos;
  tasks.push_back(datasetStats);
  tasks.push_back(plotStage(layout, "plot_dataset_stats", "demonstration statistics plot",
                            "plot_dataset_stats.py", {statsDir}, {statsDir + "/dataset_stats.png"},
                            {"dataset_stats"}));
  tasks.push_back(plotStage(layout, "plot_report", "reward scatter and per-tier score plots",
                            "plot_report.py", {reportDir},
                            {reportDir + "/reward_scatter.png", reportDir + "/tier_scores.png"},
                            {"report"}));
  tasks.push_back(learningCurvesTask(layout, runs.trainIds, "learning curves (success vs steps)"));
  std::vector<std::string> tableDeps = runs.evalIds;
  append(tableDeps, {"report", "plot_report", "plot_curves"});
  // Advantage weights exist only where an IQL row trains (not under --methods bc, say).
  if (!iqlTrainIds.empty()) {
    tasks.push_back(plotStage(layout, "plot_weights",
                              "distributions of the final advantage weights per IQL method",
                              "plot_weights.py", {layout.runDir},
                              {layout.runDir + "/weight_distributions.png"}, iqlTrainIds));
    tableDeps.push_back(tasks.back().id);
  }
  if (!profile.curation.rankings.empty()) {
    tasks.push_back(curationValidateStage(profile, layout, curation, data, kArmOracleLabel, demos));
    tableDeps.push_back(tasks.back().id);
    for (PipelineTask& gaps : curationGapStages(profile, layout, methods, {""}, runs.evalIds)) {
      tableDeps.push_back(gaps.id);
      tasks.push_back(std::move(gaps));
    }
  }
  tasks.push_back(tableTask(tasks, tableDeps, profile, layout, writeTable));

  addCodeKeys(tasks, layout, [&profile](const PipelineTask& t) {
    return t.id == "collect" && profile.collect == CollectMode::kRecorder
               ? recorderPrograms()
               : std::vector<std::string>{};
  });
  return tasks;
}

}  // namespace synil
