// rostest client: state_action_pairing pairs a sensor_msgs/JointState stream (50 Hz) and a
// geometry_msgs/Twist stream (25 Hz) at the configured 20 Hz (test/data/topics_test.yaml) into
// synil/StateAction on state_action: the values are ones that were published, in the
// configured joint order, steps count the pairing ticks, and nothing is published once the
// action stream stops (stale after 0.1 s).
#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>

#include <set>
#include <vector>

#include "test_common.h"

using synil_test::spinUntil;

TEST(StateActionPairing, JointStateAndTwistBecomePairedStateActions) {
  ros::NodeHandle nh;
  ros::Publisher joints = nh.advertise<sensor_msgs::JointState>("/robot/joint_states", 100);
  ros::Publisher twist = nh.advertise<geometry_msgs::Twist>("/robot/cmd_vel", 100);
  synil_test::StateActionLog log(nh, "state_action");
  const std::vector<synil::StateAction>& received = log.received;
  ASSERT_TRUE(synil_test::waitForConnections({joints, twist}, {log.subscriber}, 20.0));

  // The 50 Hz joint and 25 Hz twist streams (test_common.h): actions for the first second only.
  std::set<double> stateValues, actionValues;
  synil_test::publishJointAndTwistStreams(joints, twist, &stateValues, &actionValues);
  spinUntil([] { return false; }, 0.3);  // the last pairs in flight
  // About 20 Hz while both streams run (~1 s); the 0.6 s without actions add nothing.
  ASSERT_GE(received.size(), 14u);
  EXPECT_LE(received.size(), 26u);
  for (size_t i = 0; i < received.size(); ++i) {
    const synil::StateAction& s = received[i];
    ASSERT_EQ(s.state.size(), 4u);  // j2, j1 positions then velocities
    ASSERT_EQ(s.action.size(), 6u);
    const double kk = s.state[1];
    EXPECT_TRUE(stateValues.count(kk)) << kk;
    EXPECT_EQ(s.state[0], -kk) << "joint order follows the config (j2, j1)";
    EXPECT_EQ(s.state[2], -0.5 * kk);
    EXPECT_EQ(s.state[3], 0.5 * kk);
    EXPECT_TRUE(actionValues.count(s.action[0])) << s.action[0];
    EXPECT_EQ(s.action[5], -s.action[0]);
    if (i > 0) {
      EXPECT_GT(s.step, received[i - 1].step) << "steps count ticks";
      EXPECT_GE(s.state[1], received[i - 1].state[1]) << "latest-before, in time order";
      EXPECT_GE(s.header.stamp, received[i - 1].header.stamp);
    }
  }
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_state_action_pairing");
  return RUN_ALL_TESTS();
}
