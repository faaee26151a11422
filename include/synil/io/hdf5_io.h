// Robomimic and D4RL HDF5 files (HDF5 C API behind this header; no HDF5 include here).
//
// Robomimic layout written and read:
//   data/                    attrs total (sum of num_samples), env_args (JSON string)
//   data/demo_<i>/           i = 0, 1, …; attrs num_samples, and synil_* (below)
//     obs/<key>, next_obs/<key>   T x k float64 (next_obs row t = s_{t+1}; last row = final state)
//     actions T x m, rewards T, dones T (int64), states T x dim(s) (the flat synil state, not a
//     MuJoCo sim state)
//   mask/<filter_key>        fixed-length strings naming demos: better, okay, worse (tiers),
//                            each operator id, train, valid (only non-empty ones are written)
// The arm task's 23-dim observation is split into robomimic's Can low-dim keys robot0_eef_pos (3),
// robot0_eef_quat (4), robot0_gripper_qpos (2), object (14); any other state is one key `state`.
// synil attrs on each demo (synil_name, synil_operator_id, synil_tier, synil_task, synil_seed,
// synil_success, synil_dropped, synil_has_final_state, synil_has_rewards) and data/synil_obs_keys
// make bag → HDF5 → bag lossless (bit-exact doubles).
#pragma once

#include <string>
#include <vector>

#include "synil/core/dataset.h"

namespace synil {

// ---- robomimic ----
struct RobomimicReadOptions {
  // obs/<key> concatenated in this order. Default: data/synil_obs_keys if the file has it (files
  // synil wrote), else every obs key of the first demo in sorted (name) order.
  std::vector<std::string> obsKeys;
  // Only the demos listed in mask/<filterKey>; an unknown key is an InputError listing the keys.
  std::string filterKey;
};

// Demos are read in numeric order of their suffix (demo_2 before demo_10). Episode::name is
// synil_name if present, else the demo name. Files not written by synil: tier and operator come
// from the masks (better/okay/worse, *_operator_*), success = dones[T-1] != 0, rewards are kept,
// finalState = next_obs[T-1] when next_obs has the keys. InputError naming the file, the dataset
// and the lengths for a missing key or mismatched lengths.
Dataset readRobomimicHdf5(const std::string& path, const RobomimicReadOptions& options = {});

// The obs keys (with sizes) the file offers, from its first demo: "key (k)" strings.
std::vector<std::string> robomimicObsKeys(const std::string& path);

struct RobomimicWriteOptions {
  std::string envName;  // env_args env_name; default: the first episode's task, else "synil"
};

// rewards: the episode's rewards if present, else sparse (1 on the last step of a successful
// episode). dones: 1 on the last step of a successful episode. train/valid: within each operator
// (episodes in dataset order), every 10th demo (positions 9, 19, …) is valid, the rest train; if
// that makes no valid demo and there are >= 2 demos, the last demo is valid. Written to
// PATH.partial and renamed on success.
void writeRobomimicHdf5(const std::string& path, const Dataset& dataset,
                        const RobomimicWriteOptions& options = {});

// The filter keys writeRobomimicHdf5 would write, with their demo names (for tests and summaries).
struct FilterKey {
  std::string name;
  std::vector<std::string> demos;
};
std::vector<FilterKey> robomimicFilterKeys(const Dataset& dataset);

// ---- D4RL ----
// observations N x k, actions N x m, rewards N, terminals N, timeouts N (bool, integer or float),
// optional next_observations N x k. An episode ends after a step with terminals|timeouts set; a
// final run of steps without either (a partial episode at the end of the file) is KEPT as the
// last episode (info.success = false): dropping real transitions silently is worse than a short
// episode (docs/method.md §3 names episodes too short for a window). Episodes are "episode_<i>";
// rewards go to Episode::rewards; info.success = terminals on the last step (D4RL's
// done = 1); finalState = next_observations of the last step if present. InputError naming the
// file, the dataset and the lengths for a missing key or mismatched lengths. Optional
// infos/action_log_probs N (D4RL's stochastic behaviours) goes to Episode::actionLogProbs.
Dataset readD4rlHdf5(const std::string& path);

// Writes the D4RL schema (float64): terminals = success on each episode's last step, timeouts =
// !success there; rewards = the episode's rewards, else sparse; next_observations from
// nextState(); infos/action_log_probs when every episode has actionLogProbs. Written to
// PATH.partial and renamed on success.
void writeD4rlHdf5(const std::string& path, const Dataset& dataset);

// ---- detection ----
enum class Hdf5Layout { kNotHdf5, kRobomimic, kD4rl, kUnknown };
// By content: the HDF5 signature, then `data` group (robomimic) or `observations` (D4RL).
Hdf5Layout detectHdf5Layout(const std::string& path);
// True if the file starts with the HDF5 signature (at offset 0, 512, 1024 or 2048).
bool hasHdf5Signature(const std::string& path);

}  // namespace synil
