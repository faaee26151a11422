// rostest client of the scoring node: streaming a demonstration over arm/state_action gives, window
// for window, the scores synil_score computes offline on the same data with the same statistics
// (to 1e-9); bad samples are dropped, counted on /diagnostics, and scoring goes on.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <std_msgs/Float64.h>
#include <sys/wait.h>

#include <cmath>

#include "../unit/test_util.h"
#include "synil/StateAction.h"
#include "synil/SynergyScore.h"
#include "synil/io/csv_io.h"
#include "test_common.h"  // spinUntil

using synil_test::spinUntil;

TEST(ScoringNode, LiveScoresEqualOfflineScores) {
  ros::NodeHandle nh;
  const std::string data = std::string(SYNIL_SOURCE_DIR) + "/test/data/scoring_demo.csv";
  const std::string stats = std::string(SYNIL_SOURCE_DIR) + "/test/data/scoring_stats.yaml";
  const synil_test::TempDir dir("synil_scoring");
  const std::string offline = dir.file("offline.csv");
  const std::string command = std::string(SYNIL_SCORE_BIN) + " --quiet --input " + data +
                              " --horizon 10 --stride 1 --stats-in " + stats + " --output " +
                              offline + " > /dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const auto expected = synil::readWindowScoresCsv(offline);
  const synil::Dataset dataset = synil::readDemonstrationCsv(data);

  std::vector<synil::SynergyScore> live;
  long values = 0;
  std::map<std::string, std::string> diagnostics;
  auto scoreSub = nh.subscribe<synil::SynergyScore>(
      "synergy_score", 1000, [&](const synil::SynergyScore::ConstPtr& s) { live.push_back(*s); });
  auto valueSub = nh.subscribe<std_msgs::Float64>(
      "synergy_score/value", 1000, [&](const std_msgs::Float64::ConstPtr&) { ++values; });
  auto diagSub = nh.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 10, [&](const diagnostic_msgs::DiagnosticArray::ConstPtr& a) {
        for (const auto& st : a->status)
          if (st.name.find("synergy scoring") != std::string::npos)
            for (const auto& kv : st.values) diagnostics[kv.key] = kv.value;
      });
  ros::Publisher pub = nh.advertise<synil::StateAction>("arm/state_action", 1000);
  spinUntil([&] { return pub.getNumSubscribers() > 0 && scoreSub.getNumPublishers() > 0; }, 20.0);
  ASSERT_GT(pub.getNumSubscribers(), 0u) << "scoring node not connected";

  long expectedWindows = 0, expectedValid = 0;
  for (const auto& e : expected)
    for (const auto& w : e.windows) ++expectedWindows, expectedValid += w.valid;
  for (size_t e = 0; e < dataset.episodes.size(); ++e) {
    const synil::Episode& ep = dataset.episodes[e];
    for (long t = 0; t < ep.steps(); ++t) {
      synil::StateAction msg;
      msg.header.stamp = ros::Time::now();
      msg.episode_id = static_cast<uint32_t>(e + 1);
      msg.step = static_cast<uint32_t>(t);
      msg.state.assign(ep.states.row(t).data(), ep.states.row(t).data() + ep.states.cols());
      msg.action.assign(ep.actions.row(t).data(), ep.actions.row(t).data() + ep.actions.cols());
      pub.publish(msg);
      if (t == 20 && e == 0) {  // bad samples in the middle: dropped, the window goes on
        synil::StateAction bad = msg;
        bad.state.pop_back();
        pub.publish(bad);
        bad = msg;
        bad.action[0] = std::nan("");
        pub.publish(bad);
      }
      ros::WallDuration(0.0005).sleep();
      ros::spinOnce();
    }
  }
  spinUntil([&] { return static_cast<long>(live.size()) >= expectedWindows; }, 20.0);
  ASSERT_EQ(static_cast<long>(live.size()), expectedWindows);
  size_t i = 0;
  for (size_t e = 0; e < expected.size(); ++e) {
    for (const synil::WindowScore& w : expected[e].windows) {
      const synil::SynergyScore& s = live[i++];
      ASSERT_EQ(s.episode_id, e + 1);
      ASSERT_EQ(s.window_start, static_cast<uint32_t>(w.windowStart));
      ASSERT_EQ(s.valid, w.valid) << "episode " << e << " window " << w.windowStart;
      EXPECT_EQ(s.horizon, 10u);
      EXPECT_EQ(s.r2.size(), 6u);
      if (!w.valid) continue;
      EXPECT_NEAR(s.score, w.score, 1e-9 * std::abs(w.score)) << w.windowStart;
      EXPECT_NEAR(s.synergy_level, w.synergyLevel, 1e-9 * w.synergyLevel);
      EXPECT_NEAR(s.mean_std, w.meanStd, 1e-9 * w.meanStd);
    }
  }
  spinUntil([&] { return values >= expectedValid; }, 5.0);
  EXPECT_EQ(values, expectedValid);
  spinUntil([&] { return diagnostics["dropped_non_finite"] == "1"; }, 5.0);
  EXPECT_EQ(diagnostics["dropped_wrong_dimensions"], "1");
  EXPECT_EQ(diagnostics["dropped_non_finite"], "1");
  EXPECT_EQ(diagnostics["episodes"], "2");
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_scoring_node");
  return RUN_ALL_TESTS();
}
