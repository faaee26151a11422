// The SAC snapshot bundle (d4rl_sac_bundle.h).
#include "synil/d4rl/d4rl_sac_bundle.h"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "synil/core/atomic_file.h"
#include "synil/core/errors.h"
#include "synil/core/version.h"
#include "synil/io/json_io.h"

namespace synil {
namespace {

nlohmann::json readJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot be read");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": not JSON (" + e.what() + ")");
  }
}

template <typename T>
T field(const nlohmann::json& j, const std::string& path, const std::string& where) {
  const nlohmann::json* node = &j;
  std::string rest = where;
  for (size_t dot; !rest.empty(); rest = dot == std::string::npos ? "" : rest.substr(dot + 1)) {
    dot = rest.find('.');
    const std::string key = rest.substr(0, dot);
    if (!node->is_object() || !node->contains(key))
      throw InputError(path + ": missing field '" + where + "'");
    node = &(*node)[key];
  }
  try {
    return node->get<T>();
  } catch (const nlohmann::json::exception&) {
    throw InputError(path + ": field '" + where + "' has the wrong type");
  }
}

std::string snapshotPath(const std::string& runDir, long envSteps) {
  char name[64];
  std::snprintf(name, sizeof(name), "/policies/sac_%09ld.json", envSteps);
  return runDir + name;
}

void writeDoubles(const std::string& path, const double* data, long count) {
  writeFileAtomically(path, [&](std::ostream& out) {
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(count * 8));
  });
}

std::vector<double> readDoubles(const std::string& path, long count) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw InputError(path + ": cannot be read");
  if (size != static_cast<uintmax_t>(count) * 8)
    throw InputError(path + ": " + std::to_string(size) + " bytes, expected " +
                     std::to_string(count * 8) + " (" + std::to_string(count) + " float64)");
  std::vector<double> v(count);
  std::ifstream in(path, std::ios::binary);
  in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(count * 8));
  if (!in) throw InputError(path + ": short read");
  return v;
}

}  // namespace

SacBundle exportSacBundle(const std::string& runDir, long replayTransitions) {
  const std::string refPath = runDir + "/reference_returns.json";
  const nlohmann::json ref = readJson(refPath);
  if (field<std::string>(ref, refPath, "behaviour") != "sac")
    throw InputError(refPath + ": field 'behaviour' is not sac (only SAC runs make bundles)");
  SacBundle b;
  b.robot = field<std::string>(ref, refPath, "robot");
  b.seed = field<uint32_t>(ref, refPath, "sac.seed");
  b.transitions = field<long>(ref, refPath, "transitions");
  b.meta = ref;
  for (const char* measured : {"random_return", "medium_return", "expert_return", "d4rl_published",
                               "training_seconds", "synil_version"})
    b.meta.erase(measured);
  const long mediumSteps = field<long>(ref, refPath, "medium_snapshot.env_steps");
  const long expertSteps = field<long>(ref, refPath, "expert_snapshot.env_steps");
  b.medium = loadSacSnapshot(snapshotPath(runDir, mediumSteps), b.robot);
  b.expert = loadSacSnapshot(snapshotPath(runDir, expertSteps), b.robot);
  if (ref["medium_replay"].contains("replay_transitions"))
    replayTransitions = field<long>(ref, refPath, "medium_replay.replay_transitions");

  SacConfig config = b.medium.config;
  config.steps = field<long>(ref, refPath, "training_env_steps");
  SacLearner learner(b.medium.policy.observationDim(), b.medium.policy.actionDim(), config);
  learner.loadCheckpoint(runDir + "/sac_checkpoint.pt");
  const Dataset replay =
      thinEpisodes(sacReplayEpisodes(learner.replay(), mediumSteps, config), replayTransitions);
  const long expected = field<long>(ref, refPath, "medium_replay.transitions");
  if (replay.totalSteps() != expected)
    throw InputError(refPath + ": medium_replay.transitions is " + std::to_string(expected) +
                     " but the checkpoint's replay thinned to --replay-transitions " +
                     std::to_string(replayTransitions) + " gives " +
                     std::to_string(replay.totalSteps()) +
                     " (pass the run's --replay-transitions)");
  b.replayActions.resize(replay.totalSteps(), replay.actionDim);
  b.replayLogProbs.resize(replay.totalSteps());
  long row = 0;
  for (const Episode& e : replay.episodes) {
    b.replayEpisodes.push_back({e.info.seed, e.steps()});
    b.replayActions.middleRows(row, e.steps()) = e.actions;
    b.replayLogProbs.segment(row, e.steps()) = e.actionLogProbs;
    row += e.steps();
  }
  return b;
}

void writeSacBundle(const std::string& dir, const SacBundle& b) {
  std::filesystem::create_directories(dir);
  saveSacSnapshot(dir + "/medium.json", b.medium);
  saveSacSnapshot(dir + "/expert.json", b.expert);
  writeDoubles(dir + "/replay_actions.f64", b.replayActions.data(), b.replayActions.size());
  writeDoubles(dir + "/replay_log_probs.f64", b.replayLogProbs.data(), b.replayLogProbs.size());
  nlohmann::json episodes = nlohmann::json::array();
  for (const SacBundle::ReplayEpisode& e : b.replayEpisodes) episodes.push_back({e.seed, e.steps});
  nlohmann::json j = {{"format", "synil_sac_bundle"},
                      {"version", kSacBundleVersion},
                      {"synil_version", kSynilVersion},
                      {"robot", b.robot},
                      {"seed", b.seed},
                      {"transitions", b.transitions},
                      {"run", b.meta},
                      {"replay_rows", b.replayActions.rows()},
                      {"replay_action_dim", b.replayActions.cols()},
                      {"replay_episodes", episodes}};
  writeJsonAtomically(dir + "/bundle.json", j);  // last: a bundle without it is incomplete
}

SacBundle readSacBundle(const std::string& dir, const std::string& expectedRobot) {
  const std::string path = dir + "/bundle.json";
  if (!std::filesystem::exists(path))
    throw InputError(path + ": no SAC bundle here (make one with synil_make_d4rl --export-bundle)");
  const nlohmann::json j = readJson(path);
  if (field<std::string>(j, path, "format") != "synil_sac_bundle")
    throw InputError(path + ": field 'format' is not synil_sac_bundle");
  if (field<int>(j, path, "version") != kSacBundleVersion)
    throw InputError(path + ": field 'version' is " +
                     std::to_string(field<int>(j, path, "version")) +
                     ", this synil reads version " + std::to_string(kSacBundleVersion));
  SacBundle b;
  b.robot = field<std::string>(j, path, "robot");
  if (!expectedRobot.empty() && b.robot != expectedRobot)
    throw InputError(path + ": field 'robot' is " + b.robot + ", expected " + expectedRobot);
  b.seed = field<uint32_t>(j, path, "seed");
  b.transitions = field<long>(j, path, "transitions");
  b.meta = field<nlohmann::json>(j, path, "run");
  b.medium = loadSacSnapshot(dir + "/medium.json", b.robot);
  b.expert = loadSacSnapshot(dir + "/expert.json", b.robot);
  const long rows = field<long>(j, path, "replay_rows");
  const long m = field<long>(j, path, "replay_action_dim");
  if (m != b.medium.policy.actionDim())
    throw InputError(path + ": field 'replay_action_dim' is " + std::to_string(m) +
                     ", the actors act in " + std::to_string(b.medium.policy.actionDim()));
  long total = 0;
  for (const nlohmann::json& e : field<nlohmann::json>(j, path, "replay_episodes")) {
    if (!e.is_array() || e.size() != 2 || e[1].get<long>() <= 0)
      throw InputError(path + ": replay_episodes entry " + std::to_string(b.replayEpisodes.size()) +
                       " is not [seed, steps > 0]");
    b.replayEpisodes.push_back({e[0].get<uint32_t>(), e[1].get<long>()});
    total += b.replayEpisodes.back().steps;
  }
  if (total != rows)
    throw InputError(path + ": replay_episodes cover " + std::to_string(total) +
                     " steps, replay_rows is " + std::to_string(rows));
  const std::vector<double> actions = readDoubles(dir + "/replay_actions.f64", rows * m);
  const std::vector<double> logProbs = readDoubles(dir + "/replay_log_probs.f64", rows);
  b.replayActions = Eigen::Map<const RowMatrix>(actions.data(), rows, m);
  b.replayLogProbs = Eigen::Map<const Eigen::VectorXd>(logProbs.data(), rows);
  return b;
}

Dataset resimulateSacReplay(LocomotionTask& task, const SacBundle& b) {
  Dataset d;
  d.stateDim = task.spec().observation_dim;
  d.actionDim = task.spec().action_dim;
  for (int i = 0; i < d.stateDim; ++i) d.stateNames.push_back("s_" + std::to_string(i));
  for (int i = 0; i < d.actionDim; ++i) d.actionNames.push_back("a_" + std::to_string(i));
  long row = 0;
  for (const SacBundle::ReplayEpisode& re : b.replayEpisodes) {
    Episode e;
    e.name = "replay_" + std::to_string(d.episodes.size());
    e.info.seed = re.seed;
    e.states.resize(re.steps, d.stateDim);
    e.actions = b.replayActions.middleRows(row, re.steps);
    e.actionLogProbs = b.replayLogProbs.segment(row, re.steps);
    e.rewards.resize(re.steps);
    std::vector<double> obs = task.reset(re.seed);
    for (long t = 0; t < re.steps; ++t) {
      e.states.row(t) = Eigen::Map<const Eigen::RowVectorXd>(obs.data(), d.stateDim);
      const Eigen::RowVectorXd a = e.actions.row(t);
      const LocomotionStep s = task.step(std::vector<double>(a.data(), a.data() + a.size()));
      e.rewards(t) = s.reward;
      obs = s.observation;
      if ((s.terminal || s.timeout) && t + 1 < re.steps)
        throw InputError("bundle replay episode " + std::to_string(d.episodes.size()) + " (seed " +
                         std::to_string(re.seed) + ") ends at step " + std::to_string(t) + " of " +
                         std::to_string(re.steps) +
                         ": another robot model or simulator than the run's");
      if (t + 1 == re.steps) e.info.success = s.terminal;
    }
    e.finalState = Eigen::Map<const Eigen::RowVectorXd>(obs.data(), d.stateDim);
    d.episodes.push_back(std::move(e));
    row += re.steps;
  }
  return d;
}

}  // namespace synil
