// rostest client: the policy node driving the lockstep arm bridge reaches, for the same task
// seeds, the same outcome, the same step count and the same final observation (bit for bit) as
// the in-process evaluator running the same policy file on the same sim code.
#include <gtest/gtest.h>
#include <ros/package.h>
#include <ros/ros.h>

#include "synil/ArmCommand.h"
#include "synil/ArmObservation.h"
#include "synil/ResetArm.h"
#include "synil/eval/policy_rollout.h"
#include "synil/sim/can_task.h"

TEST(PolicyNode, RosPathEqualsInProcessEvaluator) {
  ros::NodeHandle nh, pnh("~");
  std::string policyPath;
  int horizon = 60;
  ASSERT_TRUE(pnh.getParam("policy", policyPath));
  pnh.param("horizon", horizon, horizon);
  synil::ArmObservation::ConstPtr latest;
  auto sub = nh.subscribe<synil::ArmObservation>(
      "arm/observation", 100, [&](const synil::ArmObservation::ConstPtr& o) { latest = o; });
  auto reset = nh.serviceClient<synil::ResetArm>("arm/reset");
  ASSERT_TRUE(reset.waitForExistence(ros::Duration(20.0)));
  // The policy node advertises arm/command once its policy is loaded, and subscribes to the
  // bridge right after: an observation it misses would stall the lockstep bridge.
  auto commands = nh.subscribe<synil::ArmCommand>("arm/command", 10,
                                                  [&](const synil::ArmCommand::ConstPtr&) {});
  const ros::WallTime upDeadline = ros::WallTime::now() + ros::WallDuration(60.0);
  while (ros::ok() && ros::WallTime::now() < upDeadline && commands.getNumPublishers() == 0)
    ros::WallDuration(0.01).sleep();
  ASSERT_GT(commands.getNumPublishers(), 0u) << "the policy node did not come up";
  ros::WallDuration(1.0).sleep();  // let its arm/observation subscription connect to the bridge

  synil::Policy policy = synil::Policy::load(policyPath);
  synil::CanTask sim(ros::package::getPath("synil") + "/config/mujoco/arm_can.xml");
  for (int k = 0; k < 3; ++k) {
    const uint32_t seed = synil::evaluationTaskSeed(0, k);
    const synil::RolloutResult expected = synil::rolloutPolicy(sim, policy, seed, horizon);
    const synil::Observation expectedFinal = sim.observation();
    synil::ResetArm srv;
    srv.request.seed = seed;
    ASSERT_TRUE(reset.call(srv));
    const uint32_t episode = srv.response.episode_id;
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(60.0);
    auto done = [&] {
      return latest && latest->episode_id == episode &&
             (latest->success || static_cast<int>(latest->step) >= horizon);
    };
    while (ros::ok() && ros::WallTime::now() < end && !done()) {
      ros::spinOnce();
      ros::WallDuration(0.001).sleep();
    }
    ASSERT_TRUE(done()) << "seed " << seed << ": the ROS rollout did not finish";
    EXPECT_EQ(latest->success, expected.success) << "seed " << seed;
    EXPECT_EQ(static_cast<int>(latest->step), expected.length) << "seed " << seed;
    ASSERT_EQ(latest->observation.size(), expectedFinal.size());
    for (size_t i = 0; i < expectedFinal.size(); ++i)
      EXPECT_EQ(latest->observation[i], expectedFinal[i]) << "seed " << seed << " [" << i << "]";
  }
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_policy_node");
  return RUN_ALL_TESTS();
}
