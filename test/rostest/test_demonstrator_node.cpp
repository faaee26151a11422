// rostest client: the demonstrator node drives the bridge as a scripted operator until it has the
// requested number of successful episodes; this client watches arm/observation and counts them.
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <set>

#include "synil/ArmObservation.h"
#include "synil/StateAction.h"

TEST(Demonstrator, DrivesTheBridgeToSuccessfulEpisodes) {
  ros::NodeHandle nh, pnh("~");
  int expected = 2;
  pnh.param("expected_successes", expected, 2);
  std::set<uint32_t> successful;
  std::map<uint32_t, uint32_t> stepsOfEpisode;
  long stateActions = 0;
  auto obsSub = nh.subscribe<synil::ArmObservation>(
      "arm/observation", 100, [&](const synil::ArmObservation::ConstPtr& o) {
        stepsOfEpisode[o->episode_id] = std::max(stepsOfEpisode[o->episode_id], o->step);
        if (o->success) successful.insert(o->episode_id);
      });
  auto saSub = nh.subscribe<synil::StateAction>(
      "arm/state_action", 1000, [&](const synil::StateAction::ConstPtr&) { ++stateActions; });
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(150.0);
  while (ros::ok() && ros::WallTime::now() < deadline &&
         static_cast<int>(successful.size()) < expected) {
    ros::spinOnce();
    ros::WallDuration(0.005).sleep();
  }
  EXPECT_GE(static_cast<int>(successful.size()), expected);
  EXPECT_GT(stateActions, 20);  // real motion was streamed, not just resets
  for (uint32_t episode : successful) EXPECT_GT(stepsOfEpisode[episode], 10u) << episode;
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_demonstrator_node");
  return RUN_ALL_TESTS();
}
