// rostest client of the scoring node with ~stats: online and ~eef_indices [0, 1, 5]: the first
// sample has only 3 state values, so the node must log a fatal error naming ~eef_indices, the
// index and the state size, publish no score and leave the ROS graph.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>

#include <functional>

#include "synil/StateAction.h"
#include "synil/SynergyScore.h"
#include "synil/ros/ros_node_pid.h"
#include "test_common.h"  // spinUntil

using synil_test::spinUntil;

TEST(ScoringNodeOnline, EefIndexPastTheStateIsAFatalNamedError) {
  ros::NodeHandle nh;
  std::vector<rosgraph_msgs::Log> fatal;
  long scores = 0;
  auto logSub =
      nh.subscribe<rosgraph_msgs::Log>("/rosout", 100, [&](const rosgraph_msgs::Log::ConstPtr& m) {
        if (m->name == "/scoring" && m->level == rosgraph_msgs::Log::FATAL) fatal.push_back(*m);
      });
  auto scoreSub = nh.subscribe<synil::SynergyScore>(
      "synergy_score", 100, [&](const synil::SynergyScore::ConstPtr&) { ++scores; });
  ros::Publisher pub = nh.advertise<synil::StateAction>("arm/state_action", 100);
  spinUntil([&] { return pub.getNumSubscribers() > 0; }, 20.0);
  ASSERT_GT(pub.getNumSubscribers(), 0u) << "scoring node not connected";
  // Every node publishes /rosout (rostest starts no rosout aggregator): this node and /scoring.
  spinUntil([&] { return logSub.getNumPublishers() >= 2; }, 10.0);

  for (uint32_t t = 0; t < 12; ++t) {  // more than a window (horizon 5), had the node gone on
    synil::StateAction msg;
    msg.header.stamp = ros::Time::now();
    msg.episode_id = 1;
    msg.step = t;
    msg.state = {0.1 * t, 0.2 * t * t, -0.3 * t};
    msg.action = {std::sin(0.5 * t), std::cos(0.7 * t)};
    pub.publish(msg);
    ros::WallDuration(0.01).sleep();
    ros::spinOnce();
  }
  spinUntil([&] { return !fatal.empty(); }, 10.0);
  ASSERT_EQ(fatal.size(), 1u) << "no fatal error from /scoring";
  const std::string& text = fatal.front().msg;
  EXPECT_NE(text.find("~eef_indices"), std::string::npos) << text;
  EXPECT_NE(text.find("index 5"), std::string::npos) << text;
  EXPECT_NE(text.find("state dimension 3"), std::string::npos) << text;
  EXPECT_NE(text.find("episode 1, step 0"), std::string::npos) << text;

  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(10.0);
  while (synil::pidOfNode("/scoring") > 0 && ros::WallTime::now() < end)
    ros::WallDuration(0.1).sleep();
  EXPECT_LT(synil::pidOfNode("/scoring"), 0) << "the scoring node is still running";
  EXPECT_EQ(scores, 0);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_scoring_online_eef");
  return RUN_ALL_TESTS();
}
