// scoring: live synergy feedback. Subscribes arm/state_action (synil/StateAction), keeps one
// streaming window per episode (restarting at a new episode_id) and publishes, for every
// completed window, synergy_score (synil/SynergyScore) and synergy_score/value (std_msgs/Float64),
// an end-effector trail coloured by score, a text at a fixed place above the workspace
// (synergy_score/trail, visualization_msgs/Marker), a sparkline of the last windows and a colour
// legend (synergy_score/feedback, visualization_msgs/MarkerArray) and /diagnostics. Normalisation
// statistics come from `synil_score --stats-out` (~stats), or from running statistics with
// ~stats: online (said on every diagnostics message). With ~reference (a synil_score CSV of a
// trusted dataset) every valid window also gets its percentile among the reference's valid
// windows and a grade (low / middle / high), and the trail is coloured by percentile.
#pragma once

#include <ros/ros.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "synil/core/score_reference.h"
#include "synil/core/synergy.h"
#include "synil/io/tuned_params.h"
#include "synil/ros/score_markers.h"

namespace synil {

struct ScoringParams {
  std::string statsPath;  // "online" for running statistics
  SynergyParams synergy{20, 1, kPaperEta};
  std::vector<int> eefIndices{0, 1, 2};    // state entries drawn as the trail; empty: no trail
  double scoreMin = -0.6, scoreMax = 0.0;  // colour scale of the trail (red .. green)
  int trailLength = 2000;
  double markerRate = 10.0;
  double stallSeconds = 0.5;  // a longer pause of the input is counted as a stall
  std::string frameId = "world";
  // ~reference: a synil_score output CSV (with its .meta.yaml); "" for none (xi alone).
  std::string referencePath;
  GradeThresholds grades;  // ~grade_low/high_percent
  // ~text_position, ~history_origin (in ~frame_id), ~text_height [m], ~history_length (windows)
  std::vector<double> textPosition =
      std::vector<double>(kDefaultTextPosition.begin(), kDefaultTextPosition.end());
  std::vector<double> historyOrigin =
      std::vector<double>(kDefaultHistoryOrigin.begin(), kDefaultHistoryOrigin.end());
  double textHeight = kDefaultTextHeight;
  int historyLength = 60;
  // ~params: a synil_tune output; its H and eta replace ~horizon and ~eta, so that live scores
  // match what the reward model was trained on (the stride stays the node's: live feedback).
  std::string paramsPath;
  TunedParams tuned;
};

// Reads the node's private parameters once; throws InputError naming the first bad one
// (~stats is required: a file from `synil_score --stats-out`, or "online").
ScoringParams readScoringParams(const ros::NodeHandle& pnh);

class ScoringNode {
 public:
  // Called once on a fatal configuration error found while running (online statistics: an
  // ~eef_indices entry past the first message's state); the executable shuts down, a nodelet
  // only stops scoring. The error is logged (ROS_FATAL) before.
  using FatalHandler = std::function<void()>;

  // Subscribes arm/state_action and advertises the outputs on `nh`. Throws InputError on a
  // statistics file that cannot be read or does not fit the parameters.
  ScoringNode(ros::NodeHandle& nh, const ScoringParams& params, FatalHandler onFatal);
  ~ScoringNode();

  bool failed() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace synil
