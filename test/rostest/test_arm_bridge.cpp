// rostest client of arm_bridge (lockstep): reset + a scripted command sequence over ROS must give
// exactly the in-process simulation's observations; bad commands are dropped (or clamped),
// counted on /diagnostics, and the bridge keeps serving.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <ros/package.h>
#include <ros/ros.h>

#include <cmath>
#include <cstdlib>
#include <memory>

#include "synil/ArmCommand.h"
#include "synil/ArmObservation.h"
#include "synil/ResetArm.h"
#include "synil/StateAction.h"
#include "synil/sim/arm_task.h"

namespace {

class BridgeClient {
 public:
  BridgeClient() {
    commandPub_ = nh_.advertise<synil::ArmCommand>("arm/command", 10);
    observationSub_ = nh_.subscribe("arm/observation", 100, &BridgeClient::onObservation, this);
    stateActionSub_ = nh_.subscribe("arm/state_action", 100, &BridgeClient::onStateAction, this);
    diagnosticsSub_ = nh_.subscribe("/diagnostics", 10, &BridgeClient::onDiagnostics, this);
    reset_ = nh_.serviceClient<synil::ResetArm>("arm/reset");
  }

  bool connect() {
    if (!reset_.waitForExistence(ros::Duration(20.0))) return false;
    return spinUntil(
        [&] {
          return commandPub_.getNumSubscribers() > 0 && observationSub_.getNumPublishers() > 0 &&
                 stateActionSub_.getNumPublishers() > 0;
        },
        10.0);
  }

  template <typename Predicate>
  bool spinUntil(Predicate done, double seconds) {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(seconds);
    while (ros::ok() && ros::WallTime::now() < deadline) {
      ros::spinOnce();
      if (done()) return true;
      ros::WallDuration(0.001).sleep();
    }
    return false;
  }

  synil::ResetArm::Response reset(uint32_t seed) {
    synil::ResetArm srv;
    srv.request.seed = seed;
    EXPECT_TRUE(reset_.call(srv));
    episode_ = srv.response.episode_id;
    observations_.clear();
    stateActions_.clear();
    return srv.response;
  }

  void send(const std::vector<double>& action) {
    synil::ArmCommand command;
    command.action = action;
    commandPub_.publish(command);
  }

  // The observation after `step` control steps of the current episode.
  const synil::ArmObservation* waitStep(uint32_t step, double seconds = 5.0) {
    const synil::ArmObservation* found = nullptr;
    spinUntil(
        [&] {
          for (const auto& o : observations_)
            if (o.step == step) found = &o;
          return found != nullptr;
        },
        seconds);
    return found;
  }

  std::vector<synil::StateAction> stateActions_;
  std::vector<synil::ArmObservation> observations_;
  std::map<std::string, std::string> diagnostics_;

 private:
  void onObservation(const synil::ArmObservation& o) {
    if (o.episode_id == episode_) observations_.push_back(o);
  }
  void onStateAction(const synil::StateAction& s) {
    if (s.episode_id == episode_) stateActions_.push_back(s);
  }
  void onDiagnostics(const diagnostic_msgs::DiagnosticArray& array) {
    for (const auto& status : array.status)
      if (status.name.find("arm bridge") != std::string::npos)
        for (const auto& kv : status.values) diagnostics_[kv.key] = kv.value;
  }

  ros::NodeHandle nh_;
  ros::Publisher commandPub_;
  ros::Subscriber observationSub_, stateActionSub_, diagnosticsSub_;
  ros::ServiceClient reset_;
  uint32_t episode_ = 0;
};

// The task the bridge under test serves (~task of this test, as the bridge's): can or square.
std::string taskName() {
  std::string task = "can";
  ros::NodeHandle("~").param("task", task, task);
  return task;
}

std::unique_ptr<synil::ArmTask> inProcessTask() {
  return synil::makeTask(
      taskName(), ros::package::getPath("synil") + "/config/mujoco/arm_" + taskName() + ".xml");
}

synil::Action scriptedAction(int t) {
  synil::Action a{};
  a[0] = 0.6 * std::sin(0.2 * t);
  a[1] = 0.4 * std::cos(0.15 * t);
  a[2] = -0.3 + 0.1 * (t % 5);
  a[5] = 0.2 * std::sin(0.05 * t);
  a[6] = t < 15 ? -1.0 : 1.0;
  return a;
}

void expectObservationEq(const std::vector<double>& got, const synil::Observation& expected,
                         const std::string& where) {
  ASSERT_EQ(got.size(), expected.size()) << where;
  for (size_t i = 0; i < expected.size(); ++i)
    EXPECT_EQ(got[i], expected[i]) << where << " [" << i << "]";
}

}  // namespace

TEST(ArmBridge, ScriptedSequenceMatchesInProcessSimExactly) {
  BridgeClient client;
  ASSERT_TRUE(client.connect()) << "arm_bridge did not come up";
  const auto simPtr = inProcessTask();
  synil::ArmTask& sim = *simPtr;
  const uint32_t seed = 7;
  const synil::ResetArm::Response reset = client.reset(seed);
  ASSERT_TRUE(reset.success) << reset.message;
  synil::Observation expected = sim.reset(seed);
  expectObservationEq(reset.observation, expected, "reset");
  const int steps = 40;
  for (int t = 0; t < steps; ++t) {
    const synil::Action action = scriptedAction(t);
    client.send(std::vector<double>(action.begin(), action.end()));
    const synil::ArmObservation* obs = client.waitStep(t + 1);
    ASSERT_NE(obs, nullptr) << "no observation for step " << t + 1;
    expected = sim.step(action);
    expectObservationEq(obs->observation, expected, "step " + std::to_string(t + 1));
    EXPECT_EQ(obs->sim_warnings, static_cast<uint32_t>(sim.simulationWarnings())) << t + 1;
  }
  // arm/state_action pairs each command with the observation it was applied to.
  ASSERT_TRUE(client.spinUntil([&] { return client.stateActions_.size() >= steps; }, 5.0));
  for (int t = 0; t < steps; ++t) {
    EXPECT_EQ(client.stateActions_[t].step, static_cast<uint32_t>(t));
    const synil::Action action = scriptedAction(t);
    EXPECT_EQ(client.stateActions_[t].action, std::vector<double>(action.begin(), action.end()));
  }
  EXPECT_EQ(client.stateActions_[0].state, reset.observation);
}

TEST(ArmBridge, BadCommandsAreCountedAndTheBridgeKeepsServing) {
  ros::NodeHandle pnh("~");
  bool clamp = false;
  pnh.param("expect_clamp", clamp, false);
  BridgeClient client;
  ASSERT_TRUE(client.connect());
  const auto simPtr = inProcessTask();
  synil::ArmTask& sim = *simPtr;
  client.reset(3);
  sim.reset(3);
  client.send({0.1, 0.2, 0.3});                                // wrong length
  client.send({0.0, std::nan(""), 0.0, 0.0, 0.0, 0.0, -1.0});  // NaN
  client.send({1.5, 0.0, 0.0, 0.0, 0.0, 0.0, -1.0});           // out of range
  uint32_t step = 0;
  if (clamp) {
    const synil::ArmObservation* obs = client.waitStep(1);
    ASSERT_NE(obs, nullptr) << "a clamped command must still be applied";
    expectObservationEq(obs->observation, sim.step({1.0, 0.0, 0.0, 0.0, 0.0, 0.0, -1.0}),
                        "clamped");
    step = 1;
  } else {
    EXPECT_EQ(client.waitStep(1, 0.5), nullptr) << "a rejected command must not step the sim";
  }
  // A good command after the bad ones is served normally, from an uncorrupted simulation.
  const synil::Action good{0.0, 0.5, 0.0, 0.0, 0.0, 0.0, -1.0};
  client.send(std::vector<double>(good.begin(), good.end()));
  const synil::ArmObservation* obs = client.waitStep(step + 1);
  ASSERT_NE(obs, nullptr);
  expectObservationEq(obs->observation, sim.step(good), "after bad commands");
  // /diagnostics counts them (published about once a second). A snapshot can fall between two
  // of the three bad commands, so wait for one that has counted all three, then check which.
  const char* counters[] = {"commands_dropped_wrong_length", "commands_dropped_non_finite",
                            "commands_dropped_out_of_range", "commands_clamped"};
  ASSERT_TRUE(client.spinUntil(
      [&] {
        int counted = 0;
        for (const char* name : counters) {
          const auto it = client.diagnostics_.find(name);
          if (it == client.diagnostics_.end()) return false;
          counted += std::atoi(it->second.c_str());
        }
        return counted == 3;
      },
      5.0))
      << "no /diagnostics message counted the three bad commands";
  EXPECT_EQ(client.diagnostics_["commands_dropped_wrong_length"], "1");
  EXPECT_EQ(client.diagnostics_["commands_dropped_non_finite"], "1");
  EXPECT_EQ(client.diagnostics_["commands_dropped_out_of_range"], clamp ? "0" : "1");
  EXPECT_EQ(client.diagnostics_["commands_clamped"], clamp ? "1" : "0");
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_arm_bridge");
  return RUN_ALL_TESTS();
}
