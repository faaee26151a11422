#include "synil/pipeline/d4rl_plan.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "stage_key.h"
#include "synil/core/errors.h"

namespace synil {
namespace {

namespace fs = std::filesystem;

constexpr uint64_t kRewardSeed = 0;
constexpr uint32_t kBehaviourSeed = 0;    // synil_make_d4rl --seed: one behaviour learner per robot
constexpr uint32_t kEvaluationGroup = 0;  // every policy meets the same evaluation starts

// Rough costs on one core of the 2-core machine, for the ETA only (the scheduler rescales them
// by what the finished stages took).
constexpr double kArsSecondsPerIteration[] = {1.0, 3.0, 6.0};  // hopper, half_cheetah, walker2d
constexpr double kDatasetSecondsPerTransition = 1.0 / 15000.0;
constexpr double kScoreSecondsPerTransition = 1e-5;
constexpr double kRewardSecondsPerTransitionEpoch = 1.24e-5;  // hidden 256
constexpr double kIqlStepsPerSecond = 93.0;                   // hidden 256, batch 256
constexpr double kBcStepsPerSecond = 240.0;
constexpr double kSecondsPerEvaluationEpisode = 0.3;

double widthFactor(int hidden) { return (hidden / 256.0) * (hidden / 256.0); }

int robotIndex(const std::string& robot) {
  const auto& names = d4rlRobotNames();
  return static_cast<int>(std::find(names.begin(), names.end(), robot) - names.begin());
}

// Transitions of a dataset file (medium-replay: at most the thinning target, else an estimate).
double datasetTransitions(const D4rlProfile& d, const std::string& kind) {
  if (kind == "medium-expert") return 2.0 * d.transitions;
  if (kind == "medium-replay")
    return d.replayTransitions > 0 ? d.replayTransitions : 4.0 * d.transitions;
  return static_cast<double>(d.transitions);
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
      {"synil_shuffled", "SynIL, shuffled reward", "iql", "shuffled"},
      {"iql_time", "IQL, r = -1 (time penalty)", "iql", "constant:-1"},
      {"iql_survival", "IQL, r = +1 (survival)", "iql", "constant:1"},
  };
  return methods;
}

std::vector<D4rlMethod> selectedD4rlMethods(const PipelineProfile& profile) {
  return rowsNamed(d4rlMethods(), profile.methods);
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

namespace {

// A robot's datasets rebuilt from its committed SAC bundle (synil_make_d4rl --from-bundle).
PipelineTask bundleTask(const D4rlProfile& d, const std::string& robot,
                        const PipelineLayout& layout, const std::string& dir,
                        const std::string& bin) {
  const std::string bundle =
      (fs::path(d.bundleDir).is_absolute() ? d.bundleDir : layout.sourceDir + "/" + d.bundleDir) +
      "/" + robot;
  if (!fs::exists(bundle + "/bundle.json"))
    throw InputError("d4rl.behaviour sac_bundle: no SAC bundle for " + robot + " at " + bundle +
                     "/bundle.json (export one from a finished SAC run with synil_make_d4rl "
                     "--robot " +
                     robot + " --out-dir RUN --export-bundle " + bundle + ")");
  const D4rlPaths paths(layout);
  PipelineTask make;
  make.id = "d4rl_" + robot;
  make.description = robot + ": datasets rebuilt from the SAC bundle " + bundle;
  make.command = {bin + "synil_make_d4rl", "--robot", robot,    "--out-dir", dir,
                  "--from-bundle",         bundle,    "--quiet"};
  for (const std::string& kind : d4rlDatasetKinds())
    make.outputs.push_back(paths.dataset(robot, kind));
  make.outputs.push_back(paths.reference(robot));
  make.keyText = make.description + "\n" + fileText(bundle + "/bundle.json") +
                 fileText(layout.sourceDir + "/config/mujoco/" + robot + ".xml");
  make.estimatedSeconds = kDatasetSecondsPerTransition * 4.0 * d.transitions;
  make.prepare = [dir] { fs::create_directories(dir); };
  return make;
}

}  // namespace

std::vector<PipelineTask> planD4rlPipeline(const PipelineProfile& profile,
                                           const PipelineLayout& layout,
                                           const ResultsTableWriter& writeTable) {
  if (profile.benchmark != Benchmark::kD4rl)
    throw InputError(profile.path + ": not a D4RL profile (pipeline.benchmark: d4rl)");
  const LearningConfig& learning = profile.learning;
  if (learning.tuneHorizon || learning.tuneEta)
    throw InputError(profile.path +
                     ": synergy: auto is not supported on D4RL profiles yet (synil_tune's "
                     "oracle columns replay the arm task); give horizon, stride and eta");
  const D4rlProfile& d = profile.d4rl;
  const D4rlPaths paths(layout);
  const std::string bin = layout.binDir + "/";
  const SynergyParams& syn = learning.synergy;
  std::vector<PipelineTask> tasks;

  for (const std::string& robot : d.robots) {
    PipelineTask make;
    make.id = "d4rl_" + robot;
    const std::string dir = paths.robotDir(robot);
    if (d.behaviour == "sac_bundle") {
      tasks.push_back(bundleTask(d, robot, layout, dir, bin));
      continue;
    }
    const int iterations = d.arsIterations.at(robot);
    make.description = robot + ": ARS behaviour learner (" + std::to_string(iterations) +
                       " iterations) and its datasets (synil_make_d4rl)";
    make.command = {bin + "synil_make_d4rl",
                    "--robot",
                    robot,
                    "--out-dir",
                    dir,
                    "--iterations",
                    std::to_string(iterations),
                    "--eval-every",
                    std::to_string(d.arsEvalEvery),
                    "--transitions",
                    std::to_string(d.transitions),
                    "--seed",
                    std::to_string(kBehaviourSeed)};
    if (d.replayTransitions > 0)
      make.command.insert(make.command.end(),
                          {"--replay-transitions", std::to_string(d.replayTransitions)});
    for (const std::string& kind : d4rlDatasetKinds())
      make.outputs.push_back(paths.dataset(robot, kind));
    make.outputs.insert(make.outputs.end(), {paths.reference(robot), dir + "/training.csv"});
    make.keyText =
        make.description + "\n" + fileText(layout.sourceDir + "/config/mujoco/" + robot + ".xml");
    make.estimatedSeconds = kArsSecondsPerIteration[robotIndex(robot)] * iterations +
                            kDatasetSecondsPerTransition * 4.0 * d.transitions;
    make.prepare = [dir] { fs::create_directories(dir); };
    tasks.push_back(make);
  }

  std::vector<std::string> tableDeps, plotDeps, trainIds;
  for (const std::string& robot : d.robots) {
    for (const std::string& kind : d.datasets) {
      const std::string name = d4rlDatasetName(robot, kind);
      const std::string data = paths.dataset(robot, kind);
      const std::string makeId = "d4rl_" + robot;
      const double transitions = datasetTransitions(d, kind);

      PipelineTask score;
      score.id = "score_" + name;
      score.description = name + ": synergy scores of every window (synil_score)";
      score.command = {bin + "synil_score",
                       "--input",
                       data,
                       "--horizon",
                       std::to_string(syn.horizon),
                       "--stride",
                       std::to_string(syn.stride),
                       "--eta",
                       exactNumber(syn.eta),
                       "--output",
                       paths.scores(name),
                       "--stats-out",
                       paths.stats(name),
                       "--quiet"};
      score.outputs = {paths.scores(name), paths.stats(name)};
      score.deps = {makeId};
      score.keyText = profile.synergyText;
      score.estimatedSeconds = 1.0 + kScoreSecondsPerTransition * transitions;
      score.prepare = [paths, name] {
        fs::create_directories(fs::path(paths.scores(name)).parent_path());
        fs::create_directories(fs::path(paths.stats(name)).parent_path());
      };
      tasks.push_back(score);

      PipelineTask reward;
      reward.id = "reward_" + name;
      reward.description = name + ": SSRR reward model (synil_train_reward)";
      reward.command = {bin + "synil_train_reward",
                        "--input",
                        data,
                        "--config",
                        layout.config(),
                        "--stats-in",
                        paths.stats(name),
                        "--seed",
                        std::to_string(kRewardSeed),
                        "--out",
                        paths.reward(name)};
      reward.outputs = {paths.reward(name)};
      reward.deps = {makeId, score.id};
      reward.keyText = profile.synergyText + profile.rewardText;
      reward.estimatedSeconds = 2.0 + learning.reward.epochs * transitions *
                                          kRewardSecondsPerTransitionEpoch *
                                          widthFactor(learning.reward.hidden);
      reward.prepare = [paths, name] {
        fs::create_directories(fs::path(paths.reward(name)).parent_path());
      };
      reward.notApplicable = [scores = paths.scores(name), horizon = syn.horizon]() -> std::string {
        if (validScoredWindows(scores) > 0) return "";
        return "no episode is " + std::to_string(horizon) +
               " steps long, so there is no synergy window (" + scores + ")";
      };
      tasks.push_back(reward);

      PipelineTask correlation;
      correlation.id = "correlation_" + name;
      correlation.description = name + ": SSRR reward vs true reward per window";
      const std::string reportDir = paths.reportDir(name);
      correlation.command = {bin + "synil_reward_correlation",
                             "--input",
                             data,
                             "--reward-model",
                             paths.reward(name),
                             "--out-dir",
                             reportDir};
      correlation.outputs = {reportDir + "/windows.csv", reportDir + "/correlation.json"};
      correlation.deps = {makeId, reward.id};
      correlation.estimatedSeconds = 1.0 + 2e-5 * transitions;
      tasks.push_back(correlation);
      plotDeps.push_back(correlation.id);

      const IqlConfig& pol = learning.policy;
      for (const D4rlMethod& m : selectedD4rlMethods(profile)) {
        for (uint64_t seed : profile.seeds) {
          PipelineTask train;
          const std::string suffix = m.id + "_" + name + "_seed" + std::to_string(seed);
          train.id = "train_" + suffix;
          train.description = name + ": " + m.label + ", seed " + std::to_string(seed);
          const std::string policy = paths.policy(name, m.id, seed);
          train.command = {bin + "synil_train_policy",
                           "--input",
                           data,
                           "--algo",
                           m.algo,
                           "--config",
                           layout.config(),
                           "--stats-in",
                           paths.stats(name),
                           "--seed",
                           std::to_string(seed),
                           "--out",
                           policy,
                           "--quiet"};
          train.deps = {makeId, score.id};
          if (m.usesRewardModel()) {
            train.command.insert(train.command.end(),
                                 {"--reward", m.reward + ":" + paths.reward(name)});
            train.deps.push_back(reward.id);
          } else if (!m.reward.empty()) {
            train.command.insert(train.command.end(), {"--reward", m.reward});
          }
          train.command.insert(train.command.end(), m.trainArgs.begin(), m.trainArgs.end());
          std::string trainArgsText;
          for (const std::string& arg : m.trainArgs) trainArgsText += " " + arg;
          train.outputs = {policy};
          train.keyText = profile.policyText + m.algo + " " + m.reward + " " +
                          std::to_string(seed) + trainArgsText;
          train.estimatedSeconds = pol.steps /
                                   (m.algo == "bc" ? kBcStepsPerSecond : kIqlStepsPerSecond) *
                                   widthFactor(pol.hidden);
          if (pol.evalEvery > 0) {  // a learning curve on the robot itself
            const std::string curve = paths.curve(name, m.id, seed);
            train.command.insert(
                train.command.end(),
                {"--curve", curve, "--curve-episodes", std::to_string(profile.curveEpisodes),
                 "--task", robot, "--reference", paths.reference(robot)});
            train.outputs.push_back(curve);
            train.keyText += " curve " + std::to_string(profile.curveEpisodes);
            train.estimatedSeconds += static_cast<double>(pol.steps / pol.evalEvery) *
                                      profile.curveEpisodes * kSecondsPerEvaluationEpisode;
          }
          train.prepare = [policy, curves = pol.evalEvery > 0,
                           dir = fs::path(paths.curve(name, m.id, seed)).parent_path()] {
            fs::create_directories(fs::path(policy).parent_path());
            if (curves) fs::create_directories(dir);
          };
          tasks.push_back(train);
          trainIds.push_back(train.id);

          PipelineTask evaluate;
          evaluate.id = "eval_" + suffix;
          evaluate.description = name + ": " + std::to_string(profile.evalEpisodes) +
                                 " episodes of " + m.label + ", seed " + std::to_string(seed);
          const std::string json = paths.evaluation(name, m.id, seed);
          evaluate.command = {bin + "synil_evaluate",
                              "--policy",
                              policy,
                              "--task",
                              robot,
                              "--reference",
                              paths.reference(robot),
                              "--episodes",
                              std::to_string(profile.evalEpisodes),
                              "--seeds",
                              std::to_string(kEvaluationGroup),
                              "--json",
                              json};
          evaluate.outputs = {json};
          evaluate.deps = {train.id, makeId};
          evaluate.keyText = std::to_string(profile.evalEpisodes);
          evaluate.estimatedSeconds = 1.0 + profile.evalEpisodes * kSecondsPerEvaluationEpisode;
          evaluate.prepare = [json] { fs::create_directories(fs::path(json).parent_path()); };
          tasks.push_back(evaluate);
          tableDeps.push_back(evaluate.id);
        }
      }
    }
  }

  PipelineTask plot;
  plot.id = "plot_correlation";
  plot.description = "scatter of SSRR vs true window rewards per dataset";
  const std::string report = layout.runDir + "/report";
  plot.command = {layout.python, layout.sourceDir + "/scripts/plot_d4rl_correlation.py", report};
  // Also report/DATASET/scatter.png for every dataset with windows (not an output: a dataset
  // without any has none).
  plot.outputs = {report + "/correlation_scatter.png"};
  plot.deps = plotDeps;
  plot.acceptsNotApplicableDeps = true;
  plot.estimatedSeconds = 5.0;
  tasks.push_back(plot);

  std::vector<std::string> tableDepsAll = tableDeps;
  if (profile.learning.policy.evalEvery > 0) {
    PipelineTask curves = learningCurvesTask(
        layout, trainIds, "learning curves (normalised score vs steps) per dataset");
    curves.acceptsNotApplicableDeps = true;  // no SynIL row where a dataset has no window
    tasks.push_back(curves);
    tableDepsAll.push_back(curves.id);
  }
  tableDepsAll.insert(tableDepsAll.end(), plotDeps.begin(), plotDeps.end());
  tableDepsAll.push_back(plot.id);
  PipelineTask table = tableTask(tasks, tableDepsAll, profile, layout, writeTable);
  table.acceptsNotApplicableDeps = true;
  tasks.push_back(table);

  const CodeKey code(layout);
  for (PipelineTask& t : tasks) t.keyText += code(t.command);
  return tasks;
}

}  // namespace synil
