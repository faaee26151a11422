#include "arm_stages.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "stage_key.h"
#include "synil/data/bag_io.h"
#include "synil/pipeline/stage_builders.h"

namespace synil {
namespace {

namespace fs = std::filesystem;

// Rough costs on one core of this 2-core machine, measured with the quick profile; the
// scheduler rescales them by the ratio of measured to estimated time of the finished tasks.
constexpr double kRecorderSecondsPerDemo = 0.4;
constexpr double kInProcessSecondsPerDemo = 0.12;
constexpr double kTuneSecondsPerDemo = 1.5;  // 40 candidates x 4 versions; the oracle replay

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

std::vector<std::string> armTaskArgs(const PipelineProfile& profile) {
  if (profile.task == "can") return {};
  return {"--task", profile.task};
}

std::string armTaskKey(const PipelineProfile& profile) {
  return profile.task == "can" ? "" : " task " + profile.task;
}

const std::vector<std::string>& recorderPrograms() {
  static const std::vector<std::string> programs{"demonstrator", "arm_bridge", "recorder"};
  return programs;
}

PipelineTask collectStage(const PipelineProfile& profile, const PipelineLayout& layout) {
  const long demos = static_cast<long>(kArmOperators) * profile.demosPerOperator;
  PipelineTask collect;
  collect.id = "collect";
  collect.description = std::to_string(kArmOperators) + " scripted operators x " +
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
    if (profile.task != "can") collect.command.push_back("task:=" + profile.task);
    collect.estimatedSeconds = kRecorderSecondsPerDemo * demos;
  } else {
    collect.command = {layout.binDir + "/synil_collect", "--output", demosDir, "--episodes",
                       std::to_string(profile.demosPerOperator)};
    append(collect.command, armTaskArgs(profile));
    collect.estimatedSeconds = kInProcessSecondsPerDemo * demos;
  }
  collect.outputs = {demosDir};
  collect.keyText = std::string(collectModeName(profile.collect)) + " " +
                    std::to_string(profile.demosPerOperator) + "\n" +
                    fileText(layout.sourceDir + "/config/operators.yaml") +
                    fileText(layout.sourceDir + "/config/mujoco/arm_" + profile.task + ".xml") +
                    armTaskKey(profile);
  collect.prepare = [demosDir, mode = profile.collect] {
    if (mode == CollectMode::kRecorder && !std::getenv("ROS_PACKAGE_PATH"))
      throw std::runtime_error(
          "collect: ROS is not set up (source build/ws/devel/setup.bash; make demo does)");
    moveAside(demosDir);
  };
  collect.finish = [demosDir, demos] { checkDemonstrations(demosDir, demos); };
  return collect;
}

// --oracle only adds evaluation columns to the CSV (the arm task's true progress), never
// changes the choice.
std::vector<PipelineTask> tuneStages(const PipelineProfile& profile, const PipelineLayout& layout) {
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
  if (!learning.tuneHorizon)
    append(tune.command, {"--horizons", std::to_string(learning.synergy.horizon), "--stride",
                          std::to_string(learning.synergy.stride)});
  if (!learning.tuneEta) append(tune.command, {"--etas", exactNumber(learning.synergy.eta)});
  tune.outputs = {layout.tuned(), layout.tuningCsv()};
  tune.deps = {"collect"};
  tune.keyText = profile.synergyText;
  const long demos = static_cast<long>(kArmOperators) * profile.demosPerOperator;
  tune.estimatedSeconds = 2.0 + kTuneSecondsPerDemo * demos;
  createsOutputDirs(tune);
  const std::string png = fs::path(layout.tuned()).parent_path().string() + "/tuning.png";
  return {tune, plotStage(layout, "plot_tuning", "heat map of the tuning criterion",
                          "plot_tuning.py", {layout.tuningCsv(), png}, {png}, {"tune"})};
}

}  // namespace synil
