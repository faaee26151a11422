// rostest client: the demonstrator node drives the bridge as a scripted operator until it has the
// requested number of successful episodes; this client watches arm/observation and counts them.
// The demonstrator reaches the bridge's reset service only through this client (remapped to
// test_gate/arm_reset), which offers it once its own subscriptions are connected: a short
// episode streamed before then would be missed.
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <map>
#include <set>

#include "synil/ArmObservation.h"
#include "synil/ResetArm.h"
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
  const ros::WallTime connectDeadline = ros::WallTime::now() + ros::WallDuration(30.0);
  while (ros::ok() && ros::WallTime::now() < connectDeadline &&
         (obsSub.getNumPublishers() == 0 || saSub.getNumPublishers() == 0)) {
    ros::spinOnce();
    ros::WallDuration(0.01).sleep();
  }
  ASSERT_GT(obsSub.getNumPublishers(), 0u) << "the bridge did not connect arm/observation";
  ASSERT_GT(saSub.getNumPublishers(), 0u) << "the bridge did not connect arm/state_action";
  ros::ServiceClient bridgeReset = nh.serviceClient<synil::ResetArm>("arm/reset");
  auto gate = nh.advertiseService<synil::ResetArm::Request, synil::ResetArm::Response>(
      "test_gate/arm_reset", [&](synil::ResetArm::Request& req, synil::ResetArm::Response& res) {
        synil::ResetArm call;
        call.request = req;
        if (!bridgeReset.call(call)) return false;
        res = call.response;
        return true;
      });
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
