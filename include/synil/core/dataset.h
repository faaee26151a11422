// Episodes of (state, action) samples in memory: the one representation every file format reads
// into and every algorithm reads from.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace synil {

// Row-major so that one step (one row) is contiguous: windows are blocks of consecutive rows.
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Who made an episode and how it ended. Labels (tier, success) are for evaluation only: SynIL
// itself never reads them (docs/method.md §1).
struct EpisodeInfo {
  std::string operatorId;  // e.g. "better_operator_1"; empty if unknown
  std::string tier;        // "better" | "okay" | "worse" | "" (unknown)
  std::string task;        // e.g. "arm_can"
  uint32_t seed = 0;       // the arm task's reset seed (lets evaluation replay the episode)
  bool success = false;    // task succeeded (done = 1 on the last transition, docs/method.md §6)
  long dropped = 0;        // messages the recorder saw lost in this episode
};

struct Episode {
  std::string name;    // episode id as given by the source (CSV value, bag name, demo_N)
  RowMatrix states;    // T x dim(s), row t = s_t
  RowMatrix actions;   // T x dim(a), row t = a_t
  long firstLine = 0;  // where the episode starts in its source file (CSV line), 0 if unknown
  EpisodeInfo info;
  // s_T, the state after the last action, when the source has it (size 0 otherwise; then the
  // next state of the last transition is taken as s_{T-1}).
  Eigen::RowVectorXd finalState;
  // The dataset's own per-step rewards (D4RL, robomimic "rewards"): size T, or 0 if none.
  Eigen::VectorXd rewards;
  // log density of each action under the stochastic behaviour that took it (D4RL's
  // infos/action_log_probs): size T, or 0 if the source has none.
  Eigen::VectorXd actionLogProbs;
  // The simulator model the episode was recorded with, when the source keeps one (robosuite's
  // per-demo `model_file` attribute); written back to robomimic files, not carried by bags.
  std::string modelXml;

  long steps() const { return static_cast<long>(states.rows()); }
  // s_{t+1} (finalState for the last step).
  Eigen::RowVectorXd nextState(long t) const;
};

struct Dataset {
  int stateDim = 0;
  int actionDim = 0;
  std::vector<Episode> episodes;
  // Names of the state and action columns (s_0.., a_0.. for CSV); used in messages and artefacts.
  std::vector<std::string> stateNames;
  std::vector<std::string> actionNames;

  int dims() const { return stateDim + actionDim; }
  long totalSteps() const;
  std::string dimensionName(int d) const;  // "s_3" / "a_1" style, for error messages
};

// An episode's first non-finite value, if any (docs/method.md §4: the episode is rejected with an
// error naming episode, step and dimension).
struct NonFiniteValue {
  bool found = false;
  long step = 0;
  int dimension = 0;  // index into [s; a]
  double value = 0.0;
};
NonFiniteValue findNonFinite(const Episode& episode);

// [s_t; a_t] rows of one episode, T x (dim(s) + dim(a)).
RowMatrix stateActionRows(const Episode& episode);

}  // namespace synil
