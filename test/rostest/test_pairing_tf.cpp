// rostest client: state_action_pairing with state.tf (test/data/topics_live_tf.yaml) appends the
// pose of tool0 in base_link, looked up through tf2 at the state message's time, to the state.
// base_link → mount is static (z 0.2 m, 90° about z, on /tf_static); mount → tool0 moves along
// mount's x (0.1 k m at sample k, on /tf). By hand: tool0 in base_link is (0, 0.1 k, 0.2) with
// the 90° rotation, so every paired state is [k, 0, 0.1 k, 0.2, 0, 0, √½, √½].
#include <geometry_msgs/TwistStamped.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <tf2_msgs/TFMessage.h>

#include <cmath>
#include <vector>

#include "test_common.h"

using synil_test::spinUntil;

namespace {

geometry_msgs::TransformStamped transform(const std::string& parent, const std::string& child,
                                          const ros::Time& stamp, double x, double y, double z,
                                          double qz, double qw) {
  geometry_msgs::TransformStamped t;
  t.header.stamp = stamp;
  t.header.frame_id = parent;
  t.child_frame_id = child;
  t.transform.translation.x = x;
  t.transform.translation.y = y;
  t.transform.translation.z = z;
  t.transform.rotation.z = qz;
  t.transform.rotation.w = qw;
  return t;
}

}  // namespace

TEST(PairingTf, TheToolPoseFromTfJoinsTheState) {
  ros::NodeHandle nh;
  auto joints = nh.advertise<sensor_msgs::JointState>("/robot/joint_states", 100);
  auto cmd = nh.advertise<geometry_msgs::TwistStamped>("/robot/cmd_vel", 100);
  auto tf = nh.advertise<tf2_msgs::TFMessage>("/tf", 100);
  auto tfStatic = nh.advertise<tf2_msgs::TFMessage>("/tf_static", 1, true);  // latched, as tf2
  synil_test::StateActionLog log(nh, "state_action");
  const std::vector<synil::StateAction>& received = log.received;
  ASSERT_TRUE(synil_test::waitForConnections({joints, cmd, tf, tfStatic}, {log.subscriber}, 20.0));
  const double half = std::sqrt(0.5);
  tf2_msgs::TFMessage statics;
  statics.transforms.push_back(
      transform("base_link", "mount", ros::Time(0), 0.0, 0.0, 0.2, half, half));
  tfStatic.publish(statics);

  for (int k = 0; k < 60; ++k) {  // 1.2 s at 50 Hz
    const ros::Time now = ros::Time::now();
    tf2_msgs::TFMessage moving;
    moving.transforms.push_back(transform("mount", "tool0", now, 0.1 * k, 0.0, 0.0, 0.0, 1.0));
    tf.publish(moving);
    sensor_msgs::JointState js;
    js.header.stamp = now;
    js.name = {"j1"};
    js.position = {double(k)};
    joints.publish(js);
    geometry_msgs::TwistStamped tw;
    tw.header.stamp = now;
    tw.twist.linear.x = k;
    cmd.publish(tw);
    ros::WallDuration(0.02).sleep();
    ros::spinOnce();
  }
  spinUntil([] { return false; }, 0.3);
  // About 20 Hz for 1.2 s; a tick whose state has no pose yet (its /tf not yet in) is skipped,
  // which on a loaded machine is many of them (9 of ~24 arrived in one CI run). What is checked
  // is the pose in each paired state, so a few suffice.
  ASSERT_GE(received.size(), 3u);
  for (const synil::StateAction& s : received) {
    ASSERT_EQ(s.state.size(), 1u + 7u);
    const double k = s.state[0];
    EXPECT_NEAR(s.state[1], 0.0, 1e-12) << "x at k = " << k;
    // Sample times travel as double seconds (~0.2 µs resolution at today's epoch) and tool0 moves
    // at 5 m/s, so tf2 interpolates up to ~1e-6 m away from the published sample.
    EXPECT_NEAR(s.state[2], 0.1 * k, 1e-5) << "y at k = " << k;
    EXPECT_NEAR(s.state[3], 0.2, 1e-12);
    EXPECT_NEAR(s.state[4], 0.0, 1e-12);
    EXPECT_NEAR(s.state[5], 0.0, 1e-12);
    EXPECT_NEAR(s.state[6], half, 1e-9);  // qz
    EXPECT_NEAR(s.state[7], half, 1e-9);  // qw
  }
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_pairing_tf");
  return RUN_ALL_TESTS();
}
