// rostest client: state_action_pairing with three state topics (test/data/topics_state_list.yaml)
// publishes their values concatenated in the configured order (joints, gripper, wrench), and its
// diagnostics count each topic's staleness separately: when only the wrench stops, only the
// wrench's stale count grows.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/Twist.h>
#include <geometry_msgs/WrenchStamped.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>

#include <map>
#include <set>
#include <vector>

#include "test_common.h"

using synil_test::spinUntil;

namespace {

// The pairing node's diagnostics as key → value.
std::map<std::string, std::string> pairingValues(const diagnostic_msgs::DiagnosticArray& a) {
  std::map<std::string, std::string> out;
  for (const auto& status : a.status)
    if (status.name.find("state_action_pairing") != std::string::npos)
      for (const auto& kv : status.values) out[kv.key] = kv.value;
  return out;
}

}  // namespace

TEST(StateTopicsLive, ThreeStateTopicsAreConcatenatedAndCountedApart) {
  ros::NodeHandle nh;
  auto joints = nh.advertise<sensor_msgs::JointState>("/robot/joint_states", 100);
  auto gripper = nh.advertise<sensor_msgs::JointState>("/robot/gripper/joint_states", 100);
  auto wrench = nh.advertise<geometry_msgs::WrenchStamped>("/robot/wrench", 100);
  auto twist = nh.advertise<geometry_msgs::Twist>("/robot/cmd_vel", 100);
  synil_test::StateActionLog log(nh, "state_action");
  const std::vector<synil::StateAction>& received = log.received;
  std::map<std::string, std::string> diagnostics;
  auto diag = nh.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 10, [&](const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
        auto values = pairingValues(*m);
        if (!values.empty()) diagnostics = values;
      });
  ASSERT_TRUE(
      synil_test::waitForConnections({joints, gripper, wrench, twist}, {log.subscriber}, 20.0));

  // Sample k: joints (j2 = -k, j1 = k, published in the other order), finger 1000 + k,
  // force.x 2000 + k, torque.z -(2000 + k), cmd linear.x 3000 + k.
  std::set<double> sent;
  int k = 0;
  auto publish = [&](bool withWrench) {
    sensor_msgs::JointState js;
    js.name = {"j2", "j1"};
    js.position = {-double(k), double(k)};
    joints.publish(js);
    sensor_msgs::JointState g;
    g.name = {"finger"};
    g.position = {1000.0 + k};
    gripper.publish(g);
    if (withWrench) {
      geometry_msgs::WrenchStamped w;
      w.wrench.force.x = 2000.0 + k;
      w.wrench.torque.z = -(2000.0 + k);
      wrench.publish(w);
    }
    geometry_msgs::Twist tw;
    tw.linear.x = 3000.0 + k;
    twist.publish(tw);
    sent.insert(k);
    ++k;
    ros::WallDuration(0.02).sleep();
    ros::spinOnce();
  };
  for (int i = 0; i < 50; ++i) publish(true);  // 1 s, all four
  ASSERT_TRUE(spinUntil([&] { return received.size() >= 5; }, 5.0)) << received.size();
  const size_t whileAll = received.size();
  for (const synil::StateAction& s : received) {
    ASSERT_EQ(s.state.size(), 2u + 1u + 6u);
    const double j1 = s.state[0];
    EXPECT_TRUE(sent.count(j1)) << j1;
    EXPECT_EQ(s.state[1], -j1) << "joints in the configured order (j1, j2)";
    EXPECT_GE(s.state[2], 1000.0);  // the gripper's finger
    EXPECT_LT(s.state[2], 2000.0);
    EXPECT_GE(s.state[3], 2000.0);  // the wrench: force x y z, torque x y z
    EXPECT_EQ(s.state[8], -s.state[3]);
    EXPECT_EQ(s.state[4], 0.0);
    ASSERT_EQ(s.action.size(), 6u);
    EXPECT_GE(s.action[0], 3000.0);
  }

  // The wrench stops; the others go on until the diagnostics show the wrench stale.
  diagnostics.clear();
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(8.0);
  auto staleOf = [&](const std::string& topic) {
    auto it = diagnostics.find("stale " + topic);
    return it == diagnostics.end() ? -1L : std::stol(it->second);
  };
  while (ros::WallTime::now() < deadline && staleOf("/robot/wrench") < 3) publish(false);
  const size_t afterStop = received.size();
  EXPECT_GE(staleOf("/robot/wrench"), 3);
  EXPECT_EQ(staleOf("/robot/joint_states"), 0);
  EXPECT_EQ(staleOf("/robot/gripper/joint_states"), 0);
  EXPECT_EQ(staleOf("/robot/cmd_vel"), 0);
  // Within staleness_s (0.3 s, 6 ticks) of the wrench's last sample, pairs may still come; after
  // that none.
  EXPECT_LE(afterStop, whileAll + 25);
  spinUntil([] { return false; }, 0.5);
  for (int i = 0; i < 25; ++i) publish(false);
  EXPECT_EQ(received.size(), afterStop) << "a pair without a fresh wrench";
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_state_topics_live");
  return RUN_ALL_TESTS();
}
