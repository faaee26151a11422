// The SAC snapshot bundle (docs/formats.md "SAC snapshot bundle"): what a finished
// `synil_make_d4rl --behaviour sac` run leaves so that its five datasets can be rebuilt in
// minutes without training: the medium and expert actors (the snapshot files as they are), and
// medium-replay as each episode's reset seed and length plus its actions and their log
// densities (float64, exact), re-simulated in the deterministic robot.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "synil/d4rl/d4rl_sac.h"

namespace synil {

constexpr int kSacBundleVersion = 1;

struct SacBundle {
  std::string robot;
  uint32_t seed = 0;     // the run's --seed: every recording seed derives from it
  long transitions = 0;  // the run's --transitions (random, medium, expert)
  // reference_returns.json of the run without its measured returns: behaviour, sac settings,
  // the chosen snapshots, training env steps, medium_replay counts.
  nlohmann::json meta;
  SacSnapshot medium, expert;
  struct ReplayEpisode {
    uint32_t seed = 0;
    long steps = 0;
  };
  std::vector<ReplayEpisode> replayEpisodes;  // medium-replay's episodes after thinning, in order
  RowMatrix replayActions;                    // their actions, all episodes' rows in order
  Eigen::VectorXd replayLogProbs;             // the actions' log densities
};

// From a finished run directory (reference_returns.json, policies/sac_*.json,
// sac_checkpoint.pt). replayTransitions: the run's --replay-transitions when its
// reference_returns.json predates recording it (0: no thinning); the thinned count must match
// the run's medium_replay transitions. InputError naming the file and field otherwise.
SacBundle exportSacBundle(const std::string& runDir, long replayTransitions = 0);

// DIR/bundle.json, DIR/medium.json, DIR/expert.json (snapshots), DIR/replay_actions.f64 and
// DIR/replay_log_probs.f64 (raw little-endian float64, row-major).
void writeSacBundle(const std::string& dir, const SacBundle& bundle);
// InputError naming the file (and field) on a missing file, another format or version, another
// robot than expectedRobot (if not empty), or binary files of the wrong size.
SacBundle readSacBundle(const std::string& dir, const std::string& expectedRobot = "");

// medium-replay again: each episode reset from its seed and stepped with its stored actions
// (log densities attached). InputError if the robot ends an episode before its stored length.
Dataset resimulateSacReplay(LocomotionTask& task, const SacBundle& bundle);

}  // namespace synil
