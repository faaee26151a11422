// rostest client: the recorder pairs a real robot's sensor_msgs/JointState (50 Hz) and
// geometry_msgs/Twist (25 Hz) at the configured 20 Hz into StateAction; ticks while the action
// stream pauses are skipped and counted as dropped, never invented.
#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>

#include <set>

#include "synil/StopEpisode.h"
#include "synil/data/bag_io.h"
#include "test_common.h"

using synil_test::spinUntil;

TEST(RecorderPaired, JointStateAndTwistArePairedAtTheConfiguredRate) {
  ros::NodeHandle nh;
  auto stop = nh.serviceClient<synil::StopEpisode>("recorder/stop_episode");
  ros::Publisher joints = nh.advertise<sensor_msgs::JointState>("/robot/joint_states", 100);
  ros::Publisher twist = nh.advertise<geometry_msgs::Twist>("/robot/cmd_vel", 100);
  synil_test::StateActionLog paired(nh, "arm/state_action");
  ASSERT_TRUE(synil_test::waitForConnections({twist}, {paired.subscriber}, 20.0));
  std::string active;  // the recorder pairs the robot's topics itself: `joints` is its input
  ASSERT_TRUE(synil_test::startRecorderEpisode(nh, joints, "lab_operator", 0, &active));

  // The 50 Hz joint and 25 Hz twist streams (test_common.h), then 0.6 s with state only.
  std::set<double> stateValues, actionValues;
  const ros::WallTime t0 = ros::WallTime::now();
  synil_test::publishJointAndTwistStreams(joints, twist, &stateValues, &actionValues);
  const double seconds = (ros::WallTime::now() - t0).toSec();
  synil::StopEpisode end;
  ASSERT_TRUE(stop.call(end));
  ASSERT_TRUE(end.response.success) << end.response.message;
  const synil::Episode e = synil::readSynilBag(end.response.bag_path);
  ASSERT_EQ(e.states.cols(), 4);  // j2, j1 positions then velocities
  ASSERT_EQ(e.actions.cols(), 6);
  // About 20 Hz while both streams run (~1 s), nothing while the action is stale.
  EXPECT_GE(e.steps(), 14) << seconds << " s";
  EXPECT_LE(e.steps(), 26) << seconds << " s";
  EXPECT_GE(end.response.dropped, 6u) << "ticks with a stale action must be counted";
  for (long t = 0; t < e.steps(); ++t) {
    const double kk = e.states(t, 1);  // j1 position
    EXPECT_TRUE(stateValues.count(kk)) << kk;
    EXPECT_EQ(e.states(t, 0), -kk) << "joint order follows the config (j2, j1)";
    EXPECT_EQ(e.states(t, 2), -0.5 * kk);
    EXPECT_EQ(e.states(t, 3), 0.5 * kk);
    EXPECT_TRUE(actionValues.count(e.actions(t, 0))) << e.actions(t, 0);
    EXPECT_EQ(e.actions(t, 5), -e.actions(t, 0));
    if (t > 0) {
      EXPECT_GE(e.states(t, 1), e.states(t - 1, 1)) << "latest-before, in time order";
    }
  }
  const auto republished = [&] { return static_cast<long>(paired.received.size()); };
  spinUntil([&] { return republished() >= e.steps(); }, 2.0);
  EXPECT_GE(republished(), e.steps()) << "the paired stream is republished for the scoring node";
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_recorder_paired");
  return synil_test::runTestsThenRemoveDirectories({"/recorder/directory"});
}
