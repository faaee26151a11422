// rostest client of pusht_bridge: a reset and a command sequence over real topics and the reset
// service must give exactly the in-process PushTTask's states and rewards; a malformed command
// is dropped without a step.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <std_msgs/Float64.h>

#include <cmath>
#include <vector>

#include "synil/ArmCommand.h"
#include "synil/ArmObservation.h"
#include "synil/ResetArm.h"
#include "synil/StateAction.h"
#include "synil/sim/pusht_task.h"
#include "synil/sim/pusht_task_reward.h"

namespace {

class Client {
 public:
  Client() {
    commandPub_ = nh_.advertise<synil::ArmCommand>("pusht/command", 10);
    observationSub_ = nh_.subscribe("pusht/observation", 100, &Client::onObservation, this);
    stateActionSub_ = nh_.subscribe("pusht/state_action", 100, &Client::onStateAction, this);
    rewardSub_ = nh_.subscribe("pusht/reward", 100, &Client::onReward, this);
    reset_ = nh_.serviceClient<synil::ResetArm>("pusht/reset");
  }
  bool connect() {
    if (!reset_.waitForExistence(ros::Duration(20.0))) return false;
    return spinUntil(
        [&] {
          return commandPub_.getNumSubscribers() > 0 && observationSub_.getNumPublishers() > 0 &&
                 stateActionSub_.getNumPublishers() > 0 && rewardSub_.getNumPublishers() > 0;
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
    rewards_.clear();
    return srv.response;
  }
  void send(const std::vector<double>& action) {
    synil::ArmCommand c;
    c.action = action;
    commandPub_.publish(c);
  }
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

  std::vector<synil::ArmObservation> observations_;
  std::vector<synil::StateAction> stateActions_;
  std::vector<double> rewards_;

 private:
  void onObservation(const synil::ArmObservation& o) {
    if (o.episode_id == episode_) observations_.push_back(o);
  }
  void onStateAction(const synil::StateAction& s) {
    if (s.episode_id == episode_) stateActions_.push_back(s);
  }
  void onReward(const std_msgs::Float64& r) { rewards_.push_back(r.data); }

  ros::NodeHandle nh_;
  ros::Publisher commandPub_;
  ros::Subscriber observationSub_, stateActionSub_, rewardSub_;
  ros::ServiceClient reset_;
  uint32_t episode_ = 0;
};

// The goal the .test gives the bridge.
const synil::PlanarPose kGoal{356.0, 356.0, synil::pusht::kGoalAngle};

void expectEq(const std::vector<double>& got, const std::array<double, 5>& expected,
              const std::string& where) {
  ASSERT_EQ(got.size(), expected.size()) << where;
  for (size_t i = 0; i < expected.size(); ++i) EXPECT_EQ(got[i], expected[i]) << where << i;
}

TEST(PushTBridge, ResetAndCommandsMatchTheInProcessTask) {
  Client client;
  ASSERT_TRUE(client.connect()) << "pusht_bridge did not come up";
  synil::PushTTask task;
  const auto start = task.reset(11);
  const synil::ResetArm::Response res = client.reset(11);
  ASSERT_TRUE(res.success);
  expectEq(res.observation, start, "reset ");

  // Towards the block, then through it: contacts happen on the way.
  auto previous = start;
  for (int t = 0; t < 12; ++t) {
    const std::vector<double> target{start[2] + 5.0 * t, start[3] + 3.0 * t};
    client.send(target);
    const auto expected = task.step({target[0], target[1]});
    const synil::ArmObservation* o = client.waitStep(static_cast<uint32_t>(t + 1));
    ASSERT_NE(o, nullptr) << "no observation after command " << t;
    expectEq(o->observation, expected, "step " + std::to_string(t + 1) + " ");
    EXPECT_EQ(o->success, synil::pushTOutcome(task.state(), kGoal).success);
    ASSERT_TRUE(client.spinUntil([&] { return client.stateActions_.size() > size_t(t); }, 5.0));
    expectEq(client.stateActions_[t].state, previous, "state_action " + std::to_string(t) + " ");
    EXPECT_EQ(client.stateActions_[t].action, target);
    ASSERT_TRUE(client.spinUntil([&] { return client.rewards_.size() > size_t(t); }, 5.0));
    EXPECT_DOUBLE_EQ(client.rewards_[t], synil::pushTOutcome(task.state(), kGoal).reward);
    previous = expected;
  }
}

TEST(PushTBridge, RewardUsesTheGoalParameter) {
  // A seed whose reset puts the block partly on the .test's goal and elsewhere than on
  // PushTEnv's; the agent is then held where it is.
  synil::PushTTask task;
  uint32_t seed = 0;
  for (; seed < 5000; ++seed) {
    task.reset(seed);
    const double onGoal = synil::pushTOutcome(task.state(), kGoal).coverage;
    const double onEnv = synil::pushTOutcome(task.state()).coverage;
    if (onGoal > 0.2 && std::abs(onGoal - onEnv) > 0.1) break;
  }
  ASSERT_LT(seed, 5000u) << "no reset overlaps the goal";
  Client client;
  ASSERT_TRUE(client.connect());
  const auto res = client.reset(seed);
  const std::vector<double> hold{res.observation[0], res.observation[1]};
  client.send(hold);
  task.step({hold[0], hold[1]});
  ASSERT_TRUE(client.spinUntil([&] { return !client.rewards_.empty(); }, 5.0));
  EXPECT_DOUBLE_EQ(client.rewards_[0], synil::pushTOutcome(task.state(), kGoal).reward);
  EXPECT_GT(std::abs(client.rewards_[0] - synil::pushTOutcome(task.state()).reward), 0.05);
}

TEST(PushTBridge, MalformedCommandsAreDroppedWithoutAStep) {
  Client client;
  ASSERT_TRUE(client.connect());
  client.reset(3);
  client.send({100.0, 200.0, 1.0});
  client.send({NAN, 200.0});
  client.send({100.0, 200.0});
  const synil::ArmObservation* o = client.waitStep(1);
  ASSERT_NE(o, nullptr);
  synil::PushTTask task;
  task.reset(3);
  expectEq(o->observation, task.step({100.0, 200.0}), "after the good command ");
  ros::WallDuration(0.3).sleep();
  ros::spinOnce();
  for (const auto& obs : client.observations_) EXPECT_LE(obs.step, 1u);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_pusht_bridge");
  return RUN_ALL_TESTS();
}
