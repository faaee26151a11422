#include "synil/pipeline/pipeline_plan.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "stage_key.h"
#include "synil/data/bag_io.h"

namespace synil {
namespace {

namespace fs = std::filesystem;

constexpr int kOperators = 6;  // two better, two okay, two worse (config/operators.yaml)
constexpr uint64_t kRewardSeed = 0;
constexpr uint32_t kEvaluationGroup = 0;  // every policy meets the same evaluation scenes

// Rough costs on one core of this 2-core machine, measured with the quick profile; the
// scheduler rescales them by the ratio of measured to estimated time of the finished tasks.
constexpr double kRecorderSecondsPerDemo = 0.4;
constexpr double kInProcessSecondsPerDemo = 0.12;
constexpr double kWindowsPerDemo = 11.0;
constexpr double kRewardSecondsPerWindowEpoch = 1.24e-4;  // hidden 256
constexpr double kIqlStepsPerSecond = 93.0;               // hidden 256, batch 256
constexpr double kBcStepsPerSecond = 240.0;
constexpr double kSecondsPerRollout = 0.09;
constexpr double kReportSecondsPerDemo = 0.05;
constexpr double kTuneSecondsPerDemo = 1.5;  // 40 candidates x 4 versions; the oracle replay

// synergy: {horizon: auto and/or eta: auto} (docs/tuning.md): synil_tune chooses them from the
// demonstrations; a fixed value in the profile stays fixed (one candidate). --oracle only adds
// evaluation columns to the CSV (the arm task's true progress), never changes the choice.
std::vector<PipelineTask> tuneTasks(const PipelineProfile& profile, const PipelineLayout& layout,
                                    long demos) {
  const LearningConfig& learning = profile.learning;
  PipelineTask tune;
  tune.id = "tune";
  tune.description = "label-free choice of the synergy parameters (synil_tune)";
  tune.command = {layout.binDir + "/synil_tune",
                  "--input",
                  layout.demos(),
                  "--out",
                  layout.tuned(),
                  "--csv",
                  layout.tuningCsv(),
                  "--oracle",
                  "--quiet"};
  if (!learning.tuneHorizon) {
    tune.command.insert(tune.command.end(), {"--horizons", std::to_string(learning.synergy.horizon),
                                             "--stride", std::to_string(learning.synergy.stride)});
  }
  if (!learning.tuneEta)
    tune.command.insert(tune.command.end(), {"--etas", exactNumber(learning.synergy.eta)});
  tune.outputs = {layout.tuned(), layout.tuningCsv()};
  tune.deps = {"collect"};
  tune.keyText = profile.synergyText;
  tune.estimatedSeconds = 2.0 + kTuneSecondsPerDemo * demos;
  const std::string dir = fs::path(layout.tuned()).parent_path().string();
  tune.prepare = [dir] { fs::create_directories(dir); };
  PipelineTask plot;
  plot.id = "plot_tuning";
  plot.description = "heat map of the tuning criterion";
  const std::string png = dir + "/tuning.png";
  plot.command = {layout.python, layout.sourceDir + "/scripts/plot_tuning.py", layout.tuningCsv(),
                  png};
  plot.outputs = {png};
  plot.deps = {"tune"};
  plot.estimatedSeconds = 3.0;
  return {tune, plot};
}

double widthFactor(int hidden) { return (hidden / 256.0) * (hidden / 256.0); }

// Collection never overwrites: an earlier (incomplete or differently configured) demos/ is kept
// as demos.previous/ until the next collection replaces it.
void moveAside(const std::string& dir) {
  if (!fs::exists(dir)) return;
  const std::string previous = dir + ".previous";
  fs::remove_all(previous);
  fs::rename(dir, previous);
  std::printf("[pipeline] kept the earlier %s as %s\n", dir.c_str(), previous.c_str());
}

// What makes a recorded demonstration incomplete (empty if it is whole): it must hold steps
// 0..T-1 with metadata saying T steps and nothing dropped.
std::string incompleteness(const std::string& path) {
  BagReadReport r;
  const Episode e = readSynilBag(path, &r);
  const std::string name = fs::path(path).filename().string();
  if (!r.hasMetadata) return name + ": no episode metadata";
  if (r.firstStep != 0) return name + ": starts at step " + std::to_string(r.firstStep) + ", not 0";
  if (r.stepGaps > 0) return name + ": " + std::to_string(r.stepGaps) + " steps missing";
  if (r.duplicateSteps > 0)
    return name + ": " + std::to_string(r.duplicateSteps) + " repeated steps";
  if (r.metadataSteps != e.steps())
    return name + ": metadata says " + std::to_string(r.metadataSteps) + " steps, the bag holds " +
           std::to_string(e.steps());
  if (e.info.dropped > 0) return name + ": " + std::to_string(e.info.dropped) + " steps dropped";
  return "";
}

}  // namespace

void checkDemonstrations(const std::string& dir, long expected) {
  long bags = 0, active = 0;
  std::vector<std::string> problems;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (entry.path().extension() == ".bag") {
      ++bags;
      const std::string problem = incompleteness(entry.path().string());
      if (!problem.empty()) problems.push_back(problem);
    }
    if (name.size() > 7 && name.substr(name.size() - 7) == ".active") ++active;
  }
  if (bags != expected || active != 0)
    throw std::runtime_error(dir + ": " + std::to_string(bags) + " bags (" +
                             std::to_string(active) + " still .active), expected " +
                             std::to_string(expected) + " kept demonstrations");
  if (!problems.empty()) {
    std::string text = dir + ": " + std::to_string(problems.size()) +
                       " incomplete demonstration(s), e.g. " + problems.front();
    for (size_t i = 1; i < problems.size() && i < 5; ++i) text += "; " + problems[i];
    throw std::runtime_error(text);
  }
}

const std::vector<PipelineMethod>& pipelineMethods() {
  // Order matters to the scheduler: SynIL waits for the reward model, so it is listed first
  // and takes the next free core as soon as the reward model exists.
  static const std::vector<PipelineMethod> methods{
      {"synil", "SynIL (IQL + SSRR reward)", "iql", true, "94.0 ± 3.3", "1.3 ± 0.0", {}, "49.3"},
      // Reward-normalisation ablation (docs/reward_scale.md); the other IQL rows use the
      // profile's policy.reward_normalization.
      // clang-format off
      {"synil_none", "SynIL, reward normalisation none", "iql", true, "", "", {"--reward-normalization", "none"}},
      {"synil_standardize", "SynIL, reward normalisation standardize", "iql", true, "", "", {"--reward-normalization", "standardize"}},
      // clang-format on
      {"iql_sparse", "IQL (sparse reward)", "iql", false, "67.3 ± 5.0", "2.2 ± 0.2", {}, "16.7"},
      {"bc", "BC", "bc", false, "56.7 ± 10.0", "2.1 ± 0.2", {}, "24.0"},
      // Does the data's quality matter? BC on one operator tier (the tier is metadata).
      {"bc_better", "BC, better operators only", "bc", false, "", "", {"--tiers", "better"}},
      {"bc_worse", "BC, worse operators only", "bc", false, "", "", {"--tiers", "worse"}},
      // The offset ablation (the arm's default is none: success ends its episodes) and the
      // controls: what the synergy signal adds beyond "be quick" (docs/reward_scale.md).
      // clang-format off
      {"synil_shift", "SynIL, reward offset shift_nonnegative", "iql", true, "", "", {"--reward-offset", "shift_nonnegative"}},
      {"synil_shuffled", "SynIL, shuffled reward (null control)", "iql", true, "", "", {}, "", "shuffled"},
      {"iql_time", "IQL, time penalty only (r = -1)", "iql", false, "", "", {}, "", "constant:-1"},
      {"iql_survival", "IQL, survival only (r = +1)", "iql", false, "", "", {}, "", "constant:1"},
      // clang-format on
  };
  return methods;
}

std::vector<PipelineMethod> selectedMethods(const PipelineProfile& profile) {
  return rowsNamed(pipelineMethods(), profile.methods);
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
  const std::string bin = layout.binDir + "/";
  const long demos = static_cast<long>(kOperators) * profile.demosPerOperator;
  const LearningConfig& learning = profile.learning;
  std::vector<PipelineTask> tasks;
  // The can task is the default and its commands and stage keys stay as they were; another
  // task adds its name to the commands that run the sim and to their keys.
  const bool otherTask = profile.task != "can";
  const std::vector<std::string> taskArgs =
      otherTask ? std::vector<std::string>{"--task", profile.task} : std::vector<std::string>{};
  const std::string taskKey = otherTask ? " task " + profile.task : "";

  PipelineTask collect;
  collect.id = "collect";
  collect.description = std::to_string(kOperators) + " scripted operators x " +
                        std::to_string(profile.demosPerOperator) + " kept demos (" +
                        collectModeName(profile.collect) + ")";
  const std::string demosDir = layout.demos();
  if (profile.collect == CollectMode::kRecorder) {
    // roslaunch starts a private master on its own port, so a running roscore is not disturbed;
    // private_graph.sh keeps the whole graph unreachable from the network (docs/nodes.md).
    collect.command = {layout.sourceDir + "/scripts/private_graph.sh",
                       std::to_string(layout.rosPort),
                       "roslaunch",
                       "-p",
                       std::to_string(layout.rosPort),
                       "synil",
                       "collect_mh.launch",
                       "record:=true",
                       "dir:=" + demosDir,
                       "episodes:=" + std::to_string(profile.demosPerOperator)};
    if (otherTask) collect.command.push_back("task:=" + profile.task);
    collect.estimatedSeconds = kRecorderSecondsPerDemo * demos;
  } else {
    collect.command = {bin + "synil_collect", "--output", demosDir, "--episodes",
                       std::to_string(profile.demosPerOperator)};
    collect.command.insert(collect.command.end(), taskArgs.begin(), taskArgs.end());
    collect.estimatedSeconds = kInProcessSecondsPerDemo * demos;
  }
  collect.outputs = {demosDir};
  collect.keyText = std::string(collectModeName(profile.collect)) + " " +
                    std::to_string(profile.demosPerOperator) + "\n" +
                    fileText(layout.sourceDir + "/config/operators.yaml") +
                    fileText(layout.sourceDir + "/config/mujoco/arm_" + profile.task + ".xml") +
                    taskKey;
  collect.prepare = [demosDir, mode = profile.collect] {
    if (mode == CollectMode::kRecorder && !std::getenv("ROS_PACKAGE_PATH"))
      throw std::runtime_error(
          "collect: ROS is not set up (source build/ws/devel/setup.bash; make demo does)");
    moveAside(demosDir);
  };
  collect.finish = [demosDir, demos] { checkDemonstrations(demosDir, demos); };
  tasks.push_back(collect);

  const SynergyParams& syn = learning.synergy;
  const bool tuned = learning.tuneHorizon || learning.tuneEta;
  if (tuned)
    for (const PipelineTask& t : tuneTasks(profile, layout, demos)) tasks.push_back(t);
  // With a tune stage, score and reward take its file (and re-run when its key changes).
  const std::vector<std::string> synergyArgs =
      tuned ? std::vector<std::string>{"--params", layout.tuned()}
            : std::vector<std::string>{"--horizon", std::to_string(syn.horizon),
                                       "--stride",  std::to_string(syn.stride),
                                       "--eta",     exactNumber(syn.eta)};
  PipelineTask score;
  score.id = "score";
  score.description = "synergy scores of every window (synil_score)";
  score.command = {bin + "synil_score", "--input", demosDir};
  score.command.insert(score.command.end(), synergyArgs.begin(), synergyArgs.end());
  score.command.insert(score.command.end(),
                       {"--output", layout.runDir + "/scores.csv", "--stats-out", layout.stats()});
  score.outputs = {layout.runDir + "/scores.csv", layout.stats()};
  score.deps = {"collect"};
  if (tuned) score.deps.push_back("tune");
  score.keyText = profile.synergyText;
  score.estimatedSeconds = 1.0 + 0.01 * demos;
  tasks.push_back(score);

  PipelineTask reward;
  reward.id = "reward";
  reward.description = "SSRR reward model (synil_train_reward)";
  reward.command = {bin + "synil_train_reward",
                    "--input",
                    demosDir,
                    "--config",
                    layout.config(),
                    "--stats-in",
                    layout.stats(),
                    "--seed",
                    std::to_string(kRewardSeed),
                    "--out",
                    layout.reward()};
  if (tuned) reward.command.insert(reward.command.end(), {"--params", layout.tuned()});
  reward.outputs = {layout.reward()};
  reward.deps = {"collect", "score"};
  if (tuned) reward.deps.push_back("tune");
  reward.keyText = profile.synergyText + profile.rewardText;
  reward.estimatedSeconds = 2.0 + learning.reward.epochs * kWindowsPerDemo * demos *
                                      kRewardSecondsPerWindowEpoch *
                                      widthFactor(learning.reward.hidden);
  tasks.push_back(reward);

  const IqlConfig& pol = learning.policy;
  const double curveSeconds =
      static_cast<double>(pol.steps / pol.evalEvery) * profile.curveEpisodes * kSecondsPerRollout;
  std::vector<std::string> evalIds, trainIds, iqlTrainIds;
  for (const PipelineMethod& m : selectedMethods(profile)) {
    for (uint64_t seed : profile.seeds) {
      PipelineTask train;
      train.id = trainTaskId(m.id, seed);
      train.description = m.label + ", seed " + std::to_string(seed);
      const std::string rewardArg = m.algo == "bc"           ? "none"
                                    : m.reward == "shuffled" ? "shuffled:" + layout.reward()
                                    : !m.reward.empty()      ? m.reward
                                    : m.synergyReward        ? "synergy:" + layout.reward()
                                                             : "sparse";
      train.command = {bin + "synil_train_policy",
                       "--input",
                       demosDir,
                       "--algo",
                       m.algo,
                       "--config",
                       layout.config(),
                       "--stats-in",
                       layout.stats(),
                       "--seed",
                       std::to_string(seed),
                       "--out",
                       layout.policy(m.id, seed),
                       "--curve",
                       layout.curve(m.id, seed),
                       "--curve-episodes",
                       std::to_string(profile.curveEpisodes)};
      train.command.insert(train.command.end(), m.trainArgs.begin(), m.trainArgs.end());
      train.command.insert(train.command.end(), taskArgs.begin(), taskArgs.end());
      std::string trainArgsText;
      for (const std::string& arg : m.trainArgs) trainArgsText += " " + arg;
      train.outputs = {layout.policy(m.id, seed), layout.curve(m.id, seed)};
      if (m.algo == "iql") {
        train.command.insert(train.command.end(),
                             {"--reward", rewardArg, "--weights-out", layout.weights(m.id, seed)});
        train.outputs.push_back(layout.weights(m.id, seed));
        iqlTrainIds.push_back(train.id);
      }
      train.deps = {"collect", "score"};
      if (m.synergyReward) train.deps.push_back("reward");
      train.keyText = profile.policyText + m.algo + " " + rewardArg.substr(0, 7) + " " +
                      std::to_string(seed) + " " + std::to_string(profile.curveEpisodes) +
                      trainArgsText + taskKey + (m.reward.empty() ? "" : " reward " + m.reward);
      train.estimatedSeconds = pol.steps /
                                   (m.algo == "bc" ? kBcStepsPerSecond : kIqlStepsPerSecond) *
                                   widthFactor(pol.hidden) +
                               curveSeconds;
      const std::string policyDir = layout.runDir + "/policies",
                        curveDir = layout.runDir + "/curves";
      train.prepare = [policyDir, curveDir] {
        fs::create_directories(policyDir);
        fs::create_directories(curveDir);
      };
      tasks.push_back(train);
      trainIds.push_back(train.id);

      PipelineTask evaluate;
      evaluate.id = "eval_" + m.id + "_seed" + std::to_string(seed);
      evaluate.description = std::to_string(profile.evalEpisodes) + " rollouts of " + m.label +
                             ", seed " + std::to_string(seed);
      const std::string json = layout.evaluation(m.id, seed);
      evaluate.command = {bin + "synil_evaluate",
                          "--policy",
                          layout.policy(m.id, seed),
                          "--episodes",
                          std::to_string(profile.evalEpisodes),
                          "--seeds",
                          std::to_string(kEvaluationGroup),
                          "--json",
                          json};
      evaluate.command.insert(evaluate.command.end(), taskArgs.begin(), taskArgs.end());
      evaluate.outputs = {json};
      evaluate.deps = {train.id};
      evaluate.keyText = std::to_string(profile.evalEpisodes) + taskKey;
      evaluate.estimatedSeconds = 1.0 + profile.evalEpisodes * kSecondsPerRollout;
      const std::string evalDir = layout.runDir + "/eval";
      evaluate.prepare = [evalDir] { fs::create_directories(evalDir); };
      tasks.push_back(evaluate);
      evalIds.push_back(evaluate.id);
    }
  }

  PipelineTask report;
  report.id = "report";
  report.description = "SSRR reward vs dense progress, per-tier synergy (synil_report)";
  report.command = {bin + "synil_report", "--input",   demosDir,          "--reward-model",
                    layout.reward(),      "--out-dir", layout.reportDir()};
  report.outputs = {layout.reportDir() + "/windows.csv", layout.reportDir() + "/correlation.md"};
  report.deps = {"collect", "reward"};
  report.estimatedSeconds = 1.0 + kReportSecondsPerDemo * demos;
  report.prepare = [dir = layout.reportDir()] { fs::create_directories(dir); };
  tasks.push_back(report);

  PipelineTask datasetStats;  // the demonstrations' motion statistics, beside the MH figures
  const std::string statsDir = layout.reportDir() + "/dataset";
  datasetStats.id = "dataset_stats";
  datasetStats.description = "per-operator / per-tier demonstration statistics";
  datasetStats.command = {bin + "synil_dataset_stats", "--input", demosDir, "--out-dir", statsDir};
  datasetStats.outputs = {statsDir + "/dataset_stats.md", statsDir + "/dataset_stats.csv"};
  datasetStats.deps = {"collect"};
  datasetStats.estimatedSeconds = 2.0 + 0.01 * demos;
  tasks.push_back(datasetStats);
  PipelineTask statsPlot;
  statsPlot.id = "plot_dataset_stats";
  statsPlot.description = "demonstration statistics plot";
  statsPlot.command = {layout.python, layout.sourceDir + "/scripts/plot_dataset_stats.py",
                       statsDir};
  statsPlot.outputs = {statsDir + "/dataset_stats.png"};
  statsPlot.deps = {"dataset_stats"};
  statsPlot.estimatedSeconds = 3.0;
  tasks.push_back(statsPlot);

  PipelineTask reportPlots;
  reportPlots.id = "plot_report";
  reportPlots.description = "reward scatter and per-tier score plots";
  reportPlots.command = {layout.python, layout.sourceDir + "/scripts/plot_report.py",
                         layout.reportDir()};
  reportPlots.outputs = {layout.reportDir() + "/reward_scatter.png",
                         layout.reportDir() + "/tier_scores.png"};
  reportPlots.deps = {"report"};
  reportPlots.estimatedSeconds = 3.0;
  tasks.push_back(reportPlots);

  tasks.push_back(learningCurvesTask(layout, trainIds, "learning curves (success vs steps)"));

  PipelineTask weights;
  weights.id = "plot_weights";
  weights.description = "distributions of the final advantage weights per IQL method";
  weights.command = {layout.python, layout.sourceDir + "/scripts/plot_weights.py", layout.runDir};
  weights.outputs = {layout.runDir + "/weight_distributions.png"};
  weights.deps = iqlTrainIds;
  weights.estimatedSeconds = 3.0;
  tasks.push_back(weights);

  std::vector<std::string> tableDeps = evalIds;
  tableDeps.insert(tableDeps.end(), {"report", "plot_report", "plot_curves", "plot_weights"});
  tasks.push_back(tableTask(tasks, tableDeps, profile, layout, writeTable));

  const CodeKey code(layout);
  for (PipelineTask& t : tasks)
    t.keyText += t.id == "collect" && profile.collect == CollectMode::kRecorder
                     ? code(t.command, {"demonstrator", "arm_bridge", "recorder"})
                     : code(t.command);
  return tasks;
}

}  // namespace synil
