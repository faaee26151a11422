// The pusht plan (pusht_plan.h): its data stage, its rows' training and evaluation, its table.
#include <filesystem>

#include "curation_stages.h"
#include "stage_key.h"
#include "synil/core/errors.h"
#include "synil/pipeline/pusht_plan.h"
#include "synil/pipeline/stage_builders.h"
#include "synil/sim/pusht_task.h"

namespace synil {
namespace {

namespace fs = std::filesystem;

// The goal the recorded demonstrations end at (docs/pusht.md: PushTEnv's done holds at the last
// step of all 151 for it); synil_evaluate --task pusht and the learning curve use the same one.
constexpr const char* kDemoGoal = "356,356,0.7853981633974483";
// The curation rows' oracle (docs/pusht.md): an episode's largest coverage reward toward the
// environment's goal, the Push-T label fixed before docs/peer_scorers.md measured anything. At
// the demos' own goal every one of the 151 reaches coverage > 0.95, so that label is 1 for all.
constexpr const char* kOracleLabel = "max-reward";
constexpr long kDemos = 151;
constexpr long kWindowsPerDemo = 8;  // 24 644 steps, H = S = 20
// Rough costs on one core of the shared 2-core machine, for the ETA only.
constexpr double kSecondsPerEpisode = 0.2;
constexpr double kRewardSecondsPerWindowEpoch = 1.24e-4;
constexpr double kCurateSeconds = 4.0;
constexpr double kValidateSeconds = 30.0;

// synil_pusht_reward on the 151 human demos into `output`, with `options` after the paths.
PipelineTask pushTRewardStage(const PipelineLayout& layout, const std::string& id,
                              const std::string& description, const std::string& output,
                              const std::vector<std::string>& options) {
  const std::string demos = layout.sourceDir + "/" + kPushTHumanDemos;
  PipelineTask data;
  data.id = id;
  data.description = description;
  data.command = {layout.binDir + "/synil_pusht_reward", "--input", demos, "--output", output};
  append(data.command, options);
  data.outputs = {output};
  data.keyText = fileText(demos);
  data.estimatedSeconds = 3.0;
  createsOutputDirs(data);
  return data;
}

PipelineTask dataStage(const PipelineLayout& layout) {
  return pushTRewardStage(
      layout, "pusht_data",
      "the 151 human demos with the coverage reward toward the goal they end at (356, 356, pi/4) "
      "and actions on [-1, 1] (synil_pusht_reward)",
      pushTDataset(layout), {"--goal", kDemoGoal, "--unit-actions", "--successor-rewards"});
}

// The same demonstrations, states and unit actions as pusht_data's, with the reward toward the
// environment's goal (256, 256, pi/4, synil_pusht_reward's default) as PushTEnv's own rewards
// are: the oracle label's source. Rewards of the recorded states, as the peer scorers' label.
PipelineTask labelDataStage(const PipelineLayout& layout) {
  return pushTRewardStage(
      layout, "pusht_label_data",
      "the 151 human demos with the coverage reward toward the environment's goal (256, 256, "
      "pi/4): the curation oracle's label (synil_pusht_reward)",
      pushTLabelDataset(layout), {"--unit-actions"});
}

StageDataset demonstrations(const PipelineProfile& profile, const PipelineLayout& layout) {
  StageDataset data;
  data.input = pushTDataset(layout);
  data.sourceId = "pusht_data";
  data.synergyArgs = synergyArgs(profile.learning.synergy);
  data.scores = layout.runDir + "/scores.csv";
  data.stats = layout.stats();
  data.reward = layout.reward();
  data.rateHz = pusht::kControlHz;  // the human demos were recorded at the env's control rate
  data.quiet = true;
  data.episodeWord = "episodes";
  data.secondsPerEpisode = kSecondsPerEpisode;
  data.scoreSeconds = 3.0;
  data.rewardSeconds = 2.0 + profile.learning.reward.epochs * kWindowsPerDemo * kDemos *
                                 kRewardSecondsPerWindowEpoch *
                                 widthFactor(profile.learning.reward.hidden);
  return data;
}

RunStages pushTRun(const PipelineProfile& profile, const PipelineLayout& layout,
                   const StageDataset& data, const PlanMethod& m, uint64_t seed) {
  const IqlConfig& pol = profile.learning.policy;
  PipelineTask train = trainStage(profile, layout, data, m, seed, layout.policy(m.id, seed));
  append(train.command, {"--curve", layout.curve(m.id, seed), "--curve-episodes",
                         std::to_string(profile.curveEpisodes), "--task", "pusht", "--quiet"});
  append(train.command, m.trainArgs);
  train.outputs.push_back(layout.curve(m.id, seed));
  // A curated row's data is a copy of the dataset with the kept demos under mask/curated.
  if (m.curated()) append(train.command, {"--filter-key", "curated"});
  const std::string reward = m.algo == "bc" ? "none" : m.rewardArgument(layout.reward());
  if (m.algo == "iql") {
    append(train.command, {"--reward", reward, "--weights-out", layout.weights(m.id, seed)});
    train.outputs.push_back(layout.weights(m.id, seed));
  }
  train.keyText += "pusht " + m.reward + " " + std::to_string(seed) + " " +
                   std::to_string(profile.curveEpisodes) + m.trainArgsText();
  train.estimatedSeconds +=
      static_cast<double>(pol.steps / pol.evalEvery) * profile.curveEpisodes * kSecondsPerEpisode;
  createsOutputDirs(train);

  PipelineTask evaluate = evaluateStage(profile, layout, data, m, seed, train,
                                        layout.evaluation(m.id, seed), {"--task", "pusht"});
  evaluate.keyText += " pusht";
  return {train, evaluate};
}

}  // namespace

const std::vector<PlanMethod>& pushTMethods() {
  // SynIL first: it waits for the reward model and takes the next free core once it exists.
  static const std::vector<PlanMethod> methods{
      {"synil", "SynIL (IQL + SSRR reward)", "iql", "synergy"},
      {"iql_true", "IQL (true coverage reward)", "iql", "dataset"},
      {"iql_sparse", "IQL (sparse success reward, coverage > 0.95)", "iql", "sparse"},
      {"bc", "BC", "bc", ""},
  };
  return methods;
}

void checkPushTMethods(const std::vector<std::string>& ids, const std::string& where) {
  std::string known;
  for (const PlanMethod& m : pushTMethods()) known += (known.empty() ? "" : ", ") + m.id;
  if (ids.empty())
    throw InputError(where + " must be a non-empty list of method ids (" + known + ")");
  for (size_t i = 0; i < ids.size(); ++i) {
    bool found = false;
    for (const PlanMethod& m : pushTMethods()) found = found || m.id == ids[i];
    if (!found)
      throw InputError(where + " holds '" + ids[i] + "', not a method id (" + known + ")");
    for (size_t j = 0; j < i; ++j)
      if (ids[j] == ids[i]) throw InputError(where + " lists '" + ids[i] + "' twice");
  }
}

std::string pushTDataset(const PipelineLayout& layout) {
  return layout.runDir + "/pusht/pusht-demos.hdf5";
}

std::string pushTLabelDataset(const PipelineLayout& layout) {
  return layout.runDir + "/pusht/pusht-demos-env-goal.hdf5";
}

std::vector<PipelineTask> planPushTPipeline(const PipelineProfile& profile,
                                            const PipelineLayout& layout) {
  if (profile.benchmark != Benchmark::kPushT)
    throw InputError(profile.path + ": not a Push-T profile (pipeline.benchmark: pusht)");
  const bool curation = !profile.curation.rankings.empty();
  std::vector<PipelineTask> tasks{dataStage(layout)};
  if (curation) tasks.push_back(labelDataStage(layout));
  const StageDataset data = demonstrations(profile, layout);
  // The oracle's rankings read the label dataset; BC trains on its states and actions, which are
  // pusht_data's (only the rewards differ, and BC reads none).
  StageDataset labelled = data;
  labelled.input = pushTLabelDataset(layout);
  labelled.sourceId = "pusht_label_data";
  tasks.push_back(scoreStage(profile, layout, data));
  tasks.push_back(rewardStage(profile, layout, data));

  std::vector<PlanMethod> methods = rowsNamed(pushTMethods(), profile.methods);
  append(methods, curationMethods(profile.curation));
  // The arm's file layout (curated/<row>, curated/<row>.csv, curation/): one dataset.
  const CurationLayout files{layout.runDir};
  append(tasks, curationPeerStages(profile, layout, files, data, methods, kDemos));
  for (const PlanMethod& m : methods)
    if (m.curated()) {
      const bool oracle = m.curateRanking.rfind("label:", 0) == 0;
      tasks.push_back(curateStage(profile, layout, files, oracle ? labelled : data, m, kDemos));
      tasks.back().estimatedSeconds = kCurateSeconds;
    }
  const PlannedRuns runs =
      addRuns(tasks, methods, profile.seeds, [&](const PlanMethod& m, uint64_t seed) {
        return pushTRun(profile, layout, m.curated() ? curatedData(files, data, m) : data, m, seed);
      });
  PipelineTask table = plotStage(
      layout, "table", "table.md and the learning curves (scripts/pusht_table.py)",
      "pusht_table.py", {layout.runDir},
      {layout.runDir + "/table.md", layout.runDir + "/learning_curves.png"}, runs.evalIds);
  append(table.deps, runs.trainIds);
  if (curation) {
    tasks.push_back(curationValidateStage(profile, layout, files, labelled, kOracleLabel, kDemos));
    tasks.back().estimatedSeconds = kValidateSeconds;
    table.deps.push_back(tasks.back().id);
    for (PipelineTask& gaps : curationGapStages(profile, layout, methods, {""}, runs.evalIds)) {
      table.deps.push_back(gaps.id);
      tasks.push_back(std::move(gaps));
    }
  }
  tasks.push_back(table);
  addCodeKeys(tasks, layout);
  return tasks;
}

}  // namespace synil
