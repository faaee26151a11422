// The scoring node's rviz markers as messages (synil/ros/score_markers.h): the text sits at the
// configured world point whatever the trail does, shows percentile and grade with a reference
// (xi alone without), colours follow the percentile, and the sparkline holds the last N windows.
#include <gtest/gtest.h>

#include <cmath>

#include "synil/ros/score_markers.h"

namespace {

synil::FeedbackState graded(double score, double percentile, synil::Grade grade) {
  synil::FeedbackState s;
  s.hasReference = true;
  s.haveScore = true;
  s.score = score;
  s.percentile = percentile;
  s.grade = grade;
  s.lowScore = -0.42;
  s.highScore = -0.04;
  return s;
}

geometry_msgs::Point point(double x, double y, double z) {
  geometry_msgs::Point p;
  p.x = x, p.y = y, p.z = z;
  return p;
}

}  // namespace

TEST(ScoreMarkers, ColourRunsRedYellowGreenGreyForNone) {
  const auto red = synil::feedbackColor(0.0), yellow = synil::feedbackColor(0.5),
             green = synil::feedbackColor(1.0), grey = synil::feedbackColor(std::nan(""));
  EXPECT_FLOAT_EQ(red.r, 1.0f);
  EXPECT_FLOAT_EQ(red.g, 0.0f);
  EXPECT_FLOAT_EQ(yellow.r, 1.0f);
  EXPECT_FLOAT_EQ(yellow.g, 1.0f);
  EXPECT_FLOAT_EQ(green.r, 0.0f);
  EXPECT_FLOAT_EQ(green.g, 1.0f);
  EXPECT_FLOAT_EQ(grey.r, grey.g);
  EXPECT_FLOAT_EQ(synil::feedbackColor(-3.0).r, 1.0f);  // clamped
}

TEST(ScoreMarkers, TrailColourFollowsPercentileNotScore) {
  // A high raw score (green on the raw scale) that is only p20 of the reference: the colour is
  // the percentile's.
  const synil::FeedbackState s = graded(0.0, 20.0, synil::Grade::kMiddle);
  EXPECT_DOUBLE_EQ(synil::trailUnit(s, -0.6, 0.0), 0.2);
  synil::FeedbackState raw = s;
  raw.hasReference = false;
  EXPECT_DOUBLE_EQ(synil::trailUnit(raw, -0.6, 0.0), 1.0);
  raw.score = -0.3;
  EXPECT_DOUBLE_EQ(synil::trailUnit(raw, -0.6, 0.0), 0.5);
  synil::FeedbackState none;
  EXPECT_TRUE(std::isnan(synil::trailUnit(none, -0.6, 0.0)));

  const synil::FeedbackView view;
  const auto m = synil::trailMarker(view, {point(0, 0, 0), point(0.1, 0, 0)}, {0.2, 1.0});
  EXPECT_EQ(m.ns, "synergy_trail");
  EXPECT_EQ(m.type, visualization_msgs::Marker::LINE_STRIP);
  ASSERT_EQ(m.colors.size(), 2u);
  EXPECT_FLOAT_EQ(m.colors[0].g, 0.4f);
  EXPECT_FLOAT_EQ(m.colors[1].g, 1.0f);
}

TEST(ScoreMarkers, TextIsFixedInTheWorldAndShowsPercentileAndGrade) {
  synil::FeedbackView view;
  view.frameId = "table";
  view.textPosition = {0.5, -0.1, 0.8};
  const auto m = synil::textMarker(view, graded(-0.3, 40.0, synil::Grade::kMiddle), 0.4);
  EXPECT_EQ(m.ns, "synergy_score");
  EXPECT_EQ(m.type, visualization_msgs::Marker::TEXT_VIEW_FACING);
  EXPECT_EQ(m.header.frame_id, "table");
  EXPECT_DOUBLE_EQ(m.pose.position.x, 0.5);
  EXPECT_DOUBLE_EQ(m.pose.position.y, -0.1);
  EXPECT_DOUBLE_EQ(m.pose.position.z, 0.8);
  EXPECT_DOUBLE_EQ(m.scale.z, synil::kDefaultTextHeight);
  EXPECT_EQ(m.text, "p 40 middle\nxi -0.300");
  EXPECT_FLOAT_EQ(m.color.g, 0.6f * 0.8f + 0.4f);  // percentile 40 -> unit 0.4, lightened
  EXPECT_FLOAT_EQ(m.color.r, 1.0f);

  synil::FeedbackState raw = graded(-0.3, std::nan(""), synil::Grade::kNone);
  raw.hasReference = false;
  EXPECT_EQ(synil::textMarker(view, raw, 0.5).text, "xi -0.300\n(no reference)");
  EXPECT_EQ(synil::textMarker(view, synil::FeedbackState{}, std::nan("")).text, "synergy -");
  EXPECT_EQ(synil::feedbackText(graded(-0.9, 2.0, synil::Grade::kLow)), "p 2 low\nxi -0.900");
}

TEST(ScoreMarkers, SparklineHoldsTheLastWindowsOldestLeft) {
  synil::FeedbackView view;
  view.historyLength = 3;
  view.historyOrigin = {1.0, 2.0, 3.0};
  const std::deque<double> units{0.9, 0.0, 0.5, std::nan(""), 1.0};
  const auto array = synil::historyMarkers(view, units, graded(0, 50, synil::Grade::kMiddle));
  ASSERT_EQ(array.markers.size(), 2u);
  const auto& line = array.markers[0];
  EXPECT_EQ(line.ns, "synergy_history");
  EXPECT_EQ(line.action, visualization_msgs::Marker::ADD);
  ASSERT_EQ(line.points.size(), 2u);  // the last 3 are 0.5, NaN (skipped), 1.0
  EXPECT_DOUBLE_EQ(line.points[0].x, 1.0);
  EXPECT_DOUBLE_EQ(line.points[0].y, 2.0 - synil::kHistoryPlotStart);  // oldest: the left edge
  EXPECT_DOUBLE_EQ(line.points[0].z, 3.0 + 0.5 * synil::kHistoryHeight);
  EXPECT_DOUBLE_EQ(line.points[1].y, 2.0 - synil::kFeedbackPanelWidth);  // newest: right (-y)
  EXPECT_DOUBLE_EQ(line.points[1].z, 3.0 + synil::kHistoryHeight);
  // The frame: 0, 1 and both grade boundaries (p10, p90) as horizontal lines.
  EXPECT_EQ(array.markers[1].points.size(), 8u);
  EXPECT_EQ(synil::historyMarkers(view, {0.5}, {}).markers[0].action,
            visualization_msgs::Marker::DELETE);
}

TEST(ScoreMarkers, LegendNamesGradeBoundaries) {
  const synil::FeedbackView view;
  const auto withRef = synil::legendMarkers(view, graded(0, 50, synil::Grade::kMiddle), -0.6, 0.0);
  ASSERT_EQ(withRef.markers.size(), 5u);
  EXPECT_EQ(withRef.markers[0].type, visualization_msgs::Marker::CUBE_LIST);
  EXPECT_EQ(withRef.markers[0].points.size(), withRef.markers[0].colors.size());
  EXPECT_LT(withRef.markers[0].colors.front().g, withRef.markers[0].colors.back().g);
  EXPECT_EQ(withRef.markers[3].text, "p10 low");
  EXPECT_EQ(withRef.markers[4].text, "p90 high");
  EXPECT_NEAR(withRef.markers[3].pose.position.z,
              view.historyOrigin[2] + 0.1 * synil::kHistoryHeight, 1e-12);  // at the boundary
  // Labels left of the colour bar, which is left of the sparkline (towards world -y).
  for (int id = 1; id <= 4; ++id)
    EXPECT_GT(withRef.markers[id].pose.position.y, view.historyOrigin[1] - synil::kLegendBarStart);
  EXPECT_LT(withRef.markers[0].points[0].y, view.historyOrigin[1] - synil::kLegendBarStart);
  EXPECT_GT(withRef.markers[0].points[0].y, view.historyOrigin[1] - synil::kHistoryPlotStart);
  for (const auto& m : withRef.markers) EXPECT_EQ(m.ns, "synergy_legend");
  const auto raw = synil::legendMarkers(view, synil::FeedbackState{}, -0.6, 0.0);
  EXPECT_EQ(raw.markers[1].text, "xi -0.60");
  EXPECT_EQ(raw.markers[3].action, visualization_msgs::Marker::DELETE);
}
