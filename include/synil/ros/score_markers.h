// The scoring node's rviz markers as messages, built from plain values (no node, no master), so
// their content and placement are unit-tested: the end-effector trail coloured by percentile (or
// by raw score without a reference), a score/grade text at a fixed place in the world frame above
// the workspace (never attached to the gripper, which would hide it), a colour legend and a
// sparkline of the last windows beside the workspace. Namespaces: docs/nodes.md (scoring).
#pragma once

#include <geometry_msgs/Point.h>
#include <std_msgs/ColorRGBA.h>
#include <visualization_msgs/Marker.h>
#include <visualization_msgs/MarkerArray.h>

#include <array>
#include <deque>
#include <string>
#include <vector>

#include "synil/core/score_reference.h"

namespace synil {

// Default placement for the arm task (config/mujoco/arm_can.xml, table plane z = 0, bins around
// x = 0.45) seen from rviz/synil.rviz's camera: the text above the bins, behind the arm's reach
// along the view ray (test/unit/test_feedback_view.cpp checks it for whole demonstrations), the
// legend and sparkline behind the bins towards the screen's right (world -y).
constexpr std::array<double, 3> kDefaultTextPosition{0.45, 0.0, 0.9};
constexpr double kDefaultTextHeight = 0.07;  // [m] per line; ~30 px at rviz's default view
// The legend's labels, its colour bar and the sparkline side by side in a vertical plane, from the
// origin (lower left as seen in rviz/synil.rviz) towards world -y (the screen's right).
constexpr std::array<double, 3> kDefaultHistoryOrigin{0.9, -0.06, 0.05};
constexpr double kLegendLabelWidth = 0.22;  // [m] labels end here, right-aligned
constexpr double kLegendBarStart = 0.24;    // [m] the colour bar, kLegendBarWidth wide
constexpr double kLegendBarWidth = 0.03;
constexpr double kHistoryPlotStart = 0.29;  // [m] the sparkline's left edge
constexpr double kHistoryWidth = 0.25;      // [m] along world -y (screen right)
constexpr double kHistoryHeight = 0.30;     // [m] along z
constexpr double kFeedbackPanelWidth = kHistoryPlotStart + kHistoryWidth;

struct FeedbackView {
  std::string frameId = "world";
  std::array<double, 3> textPosition = kDefaultTextPosition;
  double textHeight = kDefaultTextHeight;
  std::array<double, 3> historyOrigin = kDefaultHistoryOrigin;
  int historyLength = 60;  // windows in the sparkline
};

// What the text and colours show; percentile NaN when there is no reference or no valid window.
struct FeedbackState {
  bool hasReference = false;
  bool haveScore = false;  // a valid window has been scored in this episode
  double score = 0.0;      // ξ of the latest valid window
  double percentile = 0.0;
  Grade grade = Grade::kNone;
  GradeThresholds thresholds;
  double lowScore = 0.0, highScore = 0.0;  // ξ at the grade boundaries (reference only)
};

// Colour of a value in [0, 1] (clamped): red (0) through yellow (0.5) to green (1); grey for NaN.
std_msgs::ColorRGBA feedbackColor(double unit);

// The trail colour value of a score: percentile / 100 with a reference, else the score on the
// [scoreMin, scoreMax] scale; NaN before the first valid window.
double trailUnit(const FeedbackState& s, double scoreMin, double scoreMax);

// The text's lines: "p 73 middle" and "xi -0.123" with a reference; "xi -0.123" and
// "(no reference)" without; "synergy -" before the first window.
std::string feedbackText(const FeedbackState& s);

// ns "synergy_trail", id 0: LINE_STRIP of `points`, each coloured feedbackColor(units[i]).
visualization_msgs::Marker trailMarker(const FeedbackView& v,
                                       const std::vector<geometry_msgs::Point>& points,
                                       const std::vector<double>& units);

// ns "synergy_score", id 1: TEXT_VIEW_FACING at v.textPosition, scale.z = textHeight (a line),
// in the trail's colour of `unit` lightened 40 % towards white (white without a reference).
visualization_msgs::Marker textMarker(const FeedbackView& v, const FeedbackState& s, double unit);

// ns "synergy_history", id 0: LINE_STRIP of the last units (oldest left) from kHistoryPlotStart
// along the screen's right (world -y), height = unit; id 1: LINE_LIST frame (0, the grade
// boundaries, 1).
visualization_msgs::MarkerArray historyMarkers(const FeedbackView& v,
                                               const std::deque<double>& units,
                                               const FeedbackState& s);

// ns "synergy_legend": id 0 CUBE_LIST colour bar from 0 to 1 left of the history plot, ids 1..4
// TEXT labels left of the bar: "p0" below it, "p100" above it and the grade boundaries "p10 low"
// / "p90 high" beside it with a reference; the ξ scale without (ids 3 and 4 deleted).
visualization_msgs::MarkerArray legendMarkers(const FeedbackView& v, const FeedbackState& s,
                                              double scoreMin, double scoreMax);

}  // namespace synil
