// rostest client of the scoring node with ~reference (test/data/scoring_reference.csv, nine valid
// windows and one invalid, hand-chosen across the live scores' range) and grades 20 / 20: every
// valid window's percentile is the mid-rank among the nine, counted here by hand, its grade follows
// the 20 / 80 boundaries, an invalid window has NaN and GRADE_NONE; the text marker stays at the
// fixed world point and shows that percentile and grade, the trail's newest colour is the
// percentile's, the sparkline and legend arrive on synergy_score/feedback. A reference of another
// H or dimension is a named error at start.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <visualization_msgs/Marker.h>
#include <visualization_msgs/MarkerArray.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "../unit/test_util.h"
#include "synil/StateAction.h"
#include "synil/SynergyScore.h"
#include "synil/core/errors.h"
#include "synil/io/csv_io.h"
#include "synil/ros/scoring_node.h"
#include "test_common.h"  // spinUntil

using synil_test::spinUntil;

namespace {

const std::string kData = std::string(SYNIL_SOURCE_DIR) + "/test/data/";

// The reference's valid scores, read from the file as plain text (not through synil's reader).
std::vector<double> referenceScores() {
  std::ifstream in(kData + "scoring_reference.csv");
  std::string line;
  std::getline(in, line);  // header
  std::vector<double> scores;
  while (std::getline(in, line)) {
    // episode,window_start,valid,synergy_level,mean_std,score
    std::vector<std::string> cells;
    size_t start = 0;
    for (size_t comma; (comma = line.find(',', start)) != std::string::npos; start = comma + 1)
      cells.push_back(line.substr(start, comma - start));
    cells.push_back(line.substr(start));
    if (cells.size() == 6 && cells[2] == "1") scores.push_back(std::stod(cells[5]));
  }
  return scores;
}

// By hand: 100 * (#below + #equal / 2) / n.
double handPercentile(const std::vector<double>& ref, double score) {
  double below = 0, equal = 0;
  for (double r : ref) below += r < score, equal += r == score;
  return 100.0 * (below + 0.5 * equal) / ref.size();
}

int8_t handGrade(double p) {
  if (p < 20.0) return synil::SynergyScore::GRADE_LOW;
  if (p > 80.0) return synil::SynergyScore::GRADE_HIGH;
  return synil::SynergyScore::GRADE_MIDDLE;
}

const char* gradeText(int8_t g) {
  return g == synil::SynergyScore::GRADE_LOW    ? "low"
         : g == synil::SynergyScore::GRADE_HIGH ? "high"
                                                : "middle";
}

}  // namespace

TEST(ScoringReference, PercentileGradeAndMarkersInReferenceTerms) {
  ros::NodeHandle nh;
  const std::vector<double> ref = referenceScores();
  ASSERT_EQ(ref.size(), 9u);
  const synil::Dataset dataset = synil::readDemonstrationCsv(kData + "scoring_demo.csv");

  std::vector<synil::SynergyScore> live;
  std::vector<visualization_msgs::Marker> texts, trails;
  visualization_msgs::MarkerArray feedback;
  auto scoreSub = nh.subscribe<synil::SynergyScore>(
      "synergy_score", 1000, [&](const synil::SynergyScore::ConstPtr& s) { live.push_back(*s); });
  auto markerSub = nh.subscribe<visualization_msgs::Marker>(
      "synergy_score/trail", 100, [&](const visualization_msgs::Marker::ConstPtr& m) {
        (m->ns == "synergy_score" ? texts : trails).push_back(*m);
      });
  auto feedbackSub = nh.subscribe<visualization_msgs::MarkerArray>(
      "synergy_score/feedback", 10,
      [&](const visualization_msgs::MarkerArray::ConstPtr& a) { feedback = *a; });
  ros::Publisher pub = nh.advertise<synil::StateAction>("arm/state_action", 1000);
  spinUntil([&] { return pub.getNumSubscribers() > 0 && scoreSub.getNumPublishers() > 0; }, 20.0);
  ASSERT_GT(pub.getNumSubscribers(), 0u) << "scoring node not connected";
  spinUntil([&] { return markerSub.getNumPublishers() > 0 && feedbackSub.getNumPublishers() > 0; },
            10.0);

  // The first episode only: the markers then show its last window.
  const synil::Episode& ep = dataset.episodes[0];
  for (long t = 0; t < ep.steps(); ++t) {
    synil::StateAction msg;
    msg.header.stamp = ros::Time::now();
    msg.episode_id = 1;
    msg.step = static_cast<uint32_t>(t);
    msg.state.assign(ep.states.row(t).data(), ep.states.row(t).data() + ep.states.cols());
    msg.action.assign(ep.actions.row(t).data(), ep.actions.row(t).data() + ep.actions.cols());
    pub.publish(msg);
    ros::WallDuration(0.0005).sleep();
    ros::spinOnce();
  }
  const long windows = ep.steps() - 10 + 1;  // H = 10, S = 1
  spinUntil([&] { return static_cast<long>(live.size()) >= windows; }, 20.0);
  ASSERT_EQ(static_cast<long>(live.size()), windows);

  long valid = 0;
  int grades[3] = {0, 0, 0};
  const synil::SynergyScore* last = nullptr;
  for (const synil::SynergyScore& s : live) {
    EXPECT_TRUE(s.has_reference);
    if (!s.valid) {
      EXPECT_TRUE(std::isnan(s.percentile));
      EXPECT_EQ(s.grade, synil::SynergyScore::GRADE_NONE);
      continue;
    }
    ++valid;
    last = &s;
    const double p = handPercentile(ref, s.score);
    EXPECT_NEAR(s.percentile, p, 1e-9) << "window " << s.window_start << " xi " << s.score;
    EXPECT_EQ(s.grade, handGrade(p)) << "window " << s.window_start << " p " << p;
    ++grades[s.grade];
  }
  ASSERT_NE(last, nullptr);
  // The reference spans the live scores: all three grades occur.
  EXPECT_GT(grades[0], 0);
  EXPECT_GT(grades[1], 0);
  EXPECT_GT(grades[2], 0);

  char expected[64];
  std::snprintf(expected, sizeof(expected), "p %.0f %s\nxi %.3f", last->percentile,
                gradeText(last->grade), last->score);
  texts.clear();
  trails.clear();
  spinUntil([&] { return !texts.empty() && !trails.empty() && !feedback.markers.empty(); }, 10.0);
  ASSERT_FALSE(texts.empty());
  const visualization_msgs::Marker& text = texts.back();
  EXPECT_EQ(text.text, expected);
  EXPECT_EQ(text.type, visualization_msgs::Marker::TEXT_VIEW_FACING);
  EXPECT_EQ(text.header.frame_id, "world");
  // At ~text_position (the launch file's), not at the end effector.
  EXPECT_DOUBLE_EQ(text.pose.position.x, 0.4);
  EXPECT_DOUBLE_EQ(text.pose.position.y, 0.1);
  EXPECT_DOUBLE_EQ(text.pose.position.z, 0.7);
  ASSERT_FALSE(trails.empty());
  const visualization_msgs::Marker& trail = trails.back();
  ASSERT_FALSE(trail.colors.empty());
  // The newest trail point: its colour is the last window's percentile (red 0 .. green 1).
  const double unit = last->percentile / 100.0;
  EXPECT_NEAR(trail.colors.back().g, std::min(1.0, 2.0 * unit), 1e-6);
  EXPECT_NEAR(trail.colors.back().r, std::min(1.0, 2.0 * (1.0 - unit)), 1e-6);

  const visualization_msgs::Marker* history = nullptr;
  std::vector<std::string> legendTexts;
  for (const auto& m : feedback.markers) {
    if (m.ns == "synergy_history" && m.id == 0) history = &m;
    if (m.ns == "synergy_legend" && m.type == visualization_msgs::Marker::TEXT_VIEW_FACING)
      legendTexts.push_back(m.text);
  }
  ASSERT_NE(history, nullptr);
  EXPECT_EQ(static_cast<long>(history->points.size()),
            std::min<long>(valid, 30));  // ~history_length
  ASSERT_EQ(legendTexts.size(), 4u);
  EXPECT_EQ(legendTexts[0], "p0");
  EXPECT_EQ(legendTexts[2], "p20 low");
  EXPECT_EQ(legendTexts[3], "p80 high");
}

TEST(ScoringReference, MismatchedReferenceIsANamedErrorAtStart) {
  const synil_test::TempDir dir("synil_reference");
  const std::string csv = dir.file("ref.csv");
  synil_test::writeFile(csv, synil_test::readAll(kData + "scoring_reference.csv"));
  const std::string meta = synil_test::readAll(kData + "scoring_reference.csv.meta.yaml");
  ros::NodeHandle nh("mismatch");  // constructed here: the error is thrown before any topic
  synil::ScoringParams params;
  params.statsPath = kData + "scoring_stats.yaml";
  params.synergy.horizon = 10;
  params.synergy.eta = 0.05;
  params.referencePath = csv;
  using Edits = std::vector<std::pair<std::string, std::string>>;
  const auto errorWith = [&](const Edits& edits) {
    std::string changed = meta;
    for (const auto& [from, to] : edits) {
      const size_t at = changed.find(from);
      EXPECT_NE(at, std::string::npos) << from;
      if (at != std::string::npos) changed.replace(at, from.size(), to);
    }
    synil_test::writeFile(csv + ".meta.yaml", changed);
    try {
      synil::ScoringNode node(nh, params, {});
    } catch (const synil::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string horizon = errorWith({{"horizon: 10", "horizon: 20"}});
  EXPECT_NE(horizon.find(csv + ".meta.yaml"), std::string::npos) << horizon;
  EXPECT_NE(horizon.find("'horizon'"), std::string::npos) << horizon;
  const std::string dims = errorWith({{"state_dim: 4", "state_dim: 3"}, {"s_3, ", ""}});
  EXPECT_NE(dims.find("'stats.state_dim'"), std::string::npos) << dims;
  EXPECT_NE(errorWith({{"eta: 0.05", "eta: 0.1"}}).find("'eta'"), std::string::npos);
  const std::string names = errorWith({{"s_1", "x_1"}});
  EXPECT_NE(names.find("'stats.names'"), std::string::npos) << names;
  EXPECT_EQ(errorWith({{"eta: 0.05", "eta: 0.05"}}), "");  // the unchanged file is accepted
  // Online statistics: H and eta are checked at start already (the dimensions at the first
  // message).
  params.statsPath = "online";
  params.synergy.horizon = 20;
  const std::string online = errorWith({});
  EXPECT_NE(online.find("'horizon'"), std::string::npos) << online;
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_scoring_reference");
  return RUN_ALL_TESTS();
}
