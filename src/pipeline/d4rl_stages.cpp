#include "d4rl_stages.h"

#include <algorithm>
#include <filesystem>

#include "stage_key.h"
#include "synil/core/errors.h"
#include "synil/pipeline/d4rl_plan.h"
#include "synil/pipeline/stage_builders.h"

namespace synil {
namespace {

namespace fs = std::filesystem;

constexpr uint32_t kBehaviourSeed = 0;  // synil_make_d4rl --seed: one behaviour learner per robot

// Rough costs on one core of the 2-core machine, for the ETA only.
constexpr double kArsSecondsPerIteration[] = {1.0, 3.0, 6.0};  // hopper, half_cheetah, walker2d
constexpr double kDatasetSecondsPerTransition = 1.0 / 15000.0;

int robotIndex(const std::string& robot) {
  const auto& names = d4rlRobotNames();
  return static_cast<int>(std::find(names.begin(), names.end(), robot) - names.begin());
}

// What both ways of making the data share: the datasets and reference returns they write.
PipelineTask dataStage(const PipelineLayout& layout, const std::string& robot) {
  const D4rlPaths paths(layout);
  PipelineTask make;
  make.id = d4rlDataStageId(robot);
  for (const std::string& kind : d4rlDatasetKinds())
    make.outputs.push_back(paths.dataset(robot, kind));
  make.outputs.push_back(paths.reference(robot));
  const std::string dir = paths.robotDir(robot);
  make.prepare = [dir] { fs::create_directories(dir); };
  return make;
}

// A robot's datasets rebuilt from its committed SAC bundle (synil_make_d4rl --from-bundle).
PipelineTask bundleStage(const D4rlProfile& d, const std::string& robot,
                         const PipelineLayout& layout) {
  const std::string bundle =
      (fs::path(d.bundleDir).is_absolute() ? d.bundleDir : layout.sourceDir + "/" + d.bundleDir) +
      "/" + robot;
  if (!fs::exists(bundle + "/bundle.json"))
    throw InputError("d4rl.behaviour sac_bundle: no SAC bundle for " + robot + " at " + bundle +
                     "/bundle.json (export one from a finished SAC run with synil_make_d4rl "
                     "--robot " +
                     robot + " --out-dir RUN --export-bundle " + bundle + ")");
  PipelineTask make = dataStage(layout, robot);
  make.description = robot + ": datasets rebuilt from the SAC bundle " + bundle;
  make.command = {layout.binDir + "/synil_make_d4rl", "--robot",       robot,  "--out-dir",
                  D4rlPaths(layout).robotDir(robot),  "--from-bundle", bundle, "--quiet"};
  make.keyText = make.description + "\n" + fileText(bundle + "/bundle.json") +
                 fileText(layout.sourceDir + "/config/mujoco/" + robot + ".xml");
  make.estimatedSeconds = kDatasetSecondsPerTransition * 4.0 * d.transitions;
  return make;
}

// An ARS behaviour learner per robot; its snapshots make the graded datasets.
PipelineTask arsStage(const D4rlProfile& d, const std::string& robot,
                      const PipelineLayout& layout) {
  const std::string dir = D4rlPaths(layout).robotDir(robot);
  const int iterations = d.arsIterations.at(robot);
  PipelineTask make = dataStage(layout, robot);
  make.description = robot + ": ARS behaviour learner (" + std::to_string(iterations) +
                     " iterations) and its datasets (synil_make_d4rl)";
  make.command = {layout.binDir + "/synil_make_d4rl",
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
    append(make.command, {"--replay-transitions", std::to_string(d.replayTransitions)});
  make.outputs.push_back(dir + "/training.csv");
  make.keyText =
      make.description + "\n" + fileText(layout.sourceDir + "/config/mujoco/" + robot + ".xml");
  make.estimatedSeconds = kArsSecondsPerIteration[robotIndex(robot)] * iterations +
                          kDatasetSecondsPerTransition * 4.0 * d.transitions;
  return make;
}

}  // namespace

std::string d4rlDataStageId(const std::string& robot) { return "d4rl_" + robot; }

PipelineTask d4rlDataStage(const PipelineProfile& profile, const PipelineLayout& layout,
                           const std::string& robot) {
  return profile.d4rl.behaviour == "sac_bundle" ? bundleStage(profile.d4rl, robot, layout)
                                                : arsStage(profile.d4rl, robot, layout);
}

}  // namespace synil
