// Pairing state and action streams at a fixed rate; message conversions; config/topics.yaml.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "synil/core/errors.h"
#include "synil/core/topic_pairing.h"
#include "synil/data/ros_conversions.h"
#include "test_util.h"

namespace synil {
namespace {

const std::string kSource = SYNIL_SOURCE_DIR;

std::vector<TimedSample> stream(double start, double period, int n, double value0) {
  std::vector<TimedSample> s;
  for (int i = 0; i < n; ++i) s.push_back({start + period * i, {value0 + i}});
  return s;
}

TEST(Pairing, LatestBeforeEachTickAtTheRate) {
  // States at 100 Hz from t = 0, actions at 30 Hz from t = 0.005; pairs at 10 Hz.
  const auto states = stream(0.0, 0.01, 101, 0.0);
  const auto actions = stream(0.005, 1.0 / 30.0, 31, 100.0);
  PairingCounts c;
  const auto pairs = pairStreams(states, actions, {10.0, 0.05}, &c);
  // Ticks from the later first sample (0.005) to the last sample (action, 1.005): 11.
  ASSERT_EQ(pairs.size(), 11u);
  EXPECT_EQ(c.ticks, 11);
  EXPECT_EQ(c.paired, 11);
  EXPECT_EQ(c.skipped, 0);
  for (size_t k = 0; k < pairs.size(); ++k) {
    const double t = 0.005 + 0.1 * k;
    EXPECT_NEAR(pairs[k].time, t, 1e-12);
    EXPECT_EQ(pairs[k].tick, static_cast<long>(k));
    // Latest state at or before t: index floor(t / 0.01) (t = 0.005 + 0.1k → 10k).
    EXPECT_EQ(pairs[k].state[0], 10.0 * k) << k;
    EXPECT_LE(pairs[k].stateTime, t);
    EXPECT_LE(pairs[k].actionTime, t + 1e-9);
    EXPECT_EQ(pairs[k].action[0], 100.0 + 3 * k) << k;  // (t - 0.005) * 30 = 3k
  }
}

TEST(Pairing, StaleAndMissingInputsAreCountedNotInvented) {
  // Actions stop between 0.3 and 0.6 s; states stop after 0.8 s.
  std::vector<TimedSample> states = stream(0.0, 0.02, 41, 0.0);  // 0 .. 0.8
  std::vector<TimedSample> actions;
  for (int i = 0; i <= 50; ++i) {
    const double t = 0.02 * i;
    if (t > 0.3 + 1e-9 && t < 0.6 - 1e-9) continue;
    actions.push_back({t, {static_cast<double>(i)}});
  }
  PairingCounts c;
  const auto pairs = pairStreams(states, actions, {10.0, 0.05}, &c);
  // Ticks 0.0 .. 1.0 = 11. Action stale at 0.4, 0.5; state stale at 0.9, 1.0.
  EXPECT_EQ(c.ticks, 11);
  EXPECT_EQ(c.action.stale, 2);
  EXPECT_EQ(c.state.stale, 2);
  EXPECT_EQ(c.skipped, 4);
  EXPECT_EQ(c.paired, 7);
  EXPECT_EQ(pairs.size(), 7u);
  std::vector<long> ticks;
  for (const auto& p : pairs) ticks.push_back(p.tick);
  EXPECT_EQ(ticks, (std::vector<long>{0, 1, 2, 3, 6, 7, 8}));
  EXPECT_EQ(c.state.samples, 41);
  EXPECT_EQ(c.action.samples, static_cast<long>(actions.size()));
}

TEST(Pairing, StreamingPairerCountsMissingAndOutOfOrder) {
  TopicPairer p({20.0, 0.1});
  EXPECT_FALSE(p.tick(0, 0.0));  // nothing yet: both missing
  EXPECT_EQ(p.counts().state.missing, 1);
  EXPECT_EQ(p.counts().action.missing, 1);
  p.addState(0.01, {1.0});
  p.addAction(0.07, {2.0});  // a stamp in the future of the next tick waits
  EXPECT_FALSE(p.tick(1, 0.05));
  EXPECT_EQ(p.counts().action.missing, 2);
  auto pair = p.tick(2, 0.10);
  ASSERT_TRUE(pair);
  EXPECT_EQ(pair->state, std::vector<double>{1.0});
  EXPECT_EQ(pair->action, std::vector<double>{2.0});
  p.addState(0.005, {9.0});  // older than the one taken
  EXPECT_EQ(p.counts().state.outOfOrder, 1);
  p.addState(0.12, {3.0});
  EXPECT_FALSE(p.tick(3, 0.2 + 0.05));  // action from 0.07 is 0.18 s old
  EXPECT_EQ(p.counts().action.stale, 1);
  EXPECT_EQ(p.counts().ticks, 4);
  EXPECT_EQ(p.counts().paired, 1);
  EXPECT_EQ(p.counts().skipped, 3);
  EXPECT_THROW(TopicPairer({0.0, 0.1}), std::invalid_argument);
}

TEST(Pairing, OneEmptyStreamGivesNoPairs) {
  PairingCounts c;
  EXPECT_TRUE(pairStreams(stream(0, 0.1, 5, 0), {}, {10.0, 0.1}, &c).empty());
  EXPECT_EQ(c.state.samples, 5);
  EXPECT_EQ(c.paired, 0);
}

TEST(Conversions, JointState) {
  sensor_msgs::JointState js;
  js.name = {"j1", "j2", "j3"};
  js.position = {0.1, 0.2, 0.3};
  js.velocity = {1.0, 2.0, 3.0};
  StateTopicConfig c;
  EXPECT_EQ(jointStateToVector(js, c), (std::vector<double>{0.1, 0.2, 0.3}));
  c.velocities = true;
  EXPECT_EQ(jointStateToVector(js, c), (std::vector<double>{0.1, 0.2, 0.3, 1.0, 2.0, 3.0}));
  c.joints = {"j3", "j1"};
  EXPECT_EQ(jointStateToVector(js, c), (std::vector<double>{0.3, 0.1, 3.0, 1.0}));
  c.joints = {"j4"};
  try {
    jointStateToVector(js, c);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("joint 'j4' is not in the message (it has j1, j2, j3)"),
              std::string::npos);
  }
  js.velocity.clear();
  c.joints.clear();
  EXPECT_THROW(jointStateToVector(js, c), InputError);
}

TEST(Conversions, ArraysTwistsAndJoy) {
  std_msgs::Float64MultiArray a;
  a.data = {1.0, 2.0, 3.0};
  EXPECT_EQ(float64ArrayToVector(a), (std::vector<double>{1.0, 2.0, 3.0}));
  a.layout.data_offset = 1;
  EXPECT_EQ(float64ArrayToVector(a), (std::vector<double>{2.0, 3.0}));
  geometry_msgs::Twist t;
  t.linear.x = 1;
  t.linear.y = 2;
  t.linear.z = 3;
  t.angular.x = 4;
  t.angular.y = 5;
  t.angular.z = 6;
  EXPECT_EQ(twistToVector(t), (std::vector<double>{1, 2, 3, 4, 5, 6}));
  geometry_msgs::TwistStamped ts;
  ts.twist = t;
  EXPECT_EQ(twistToVector(ts.twist), twistToVector(t));
  sensor_msgs::Joy joy;
  joy.axes = {0.5f, -0.25f};
  joy.buttons = {1, 0, 1};
  EXPECT_EQ(joyToVector(joy, false), (std::vector<double>{0.5, -0.25}));
  EXPECT_EQ(joyToVector(joy, true), (std::vector<double>{0.5, -0.25, 1, 0, 1}));
}

// Loads a config given as text (through a file in a fresh directory, removed again).
TopicsConfig loadText(const std::string& text) {
  const synil_test::TempDir dir("synil_topics");
  synil_test::writeFile(dir.file("topics.yaml"), text);
  return loadTopicsConfig(dir.file("topics.yaml"));
}

// The error a config given as text is refused with, or "(no error)".
std::string error(const std::string& text) {
  try {
    loadText(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(TopicsConfig, TheRepositoryFileLoads) {
  const TopicsConfig c = loadTopicsConfig(kSource + "/config/topics.yaml");
  EXPECT_EQ(c.state.topic, "/joint_states");
  EXPECT_EQ(c.state.type, "sensor_msgs/JointState");
  EXPECT_EQ(c.action.type, "geometry_msgs/Twist");
  EXPECT_DOUBLE_EQ(c.pairing.rateHz, 20.0);
  EXPECT_DOUBLE_EQ(c.pairing.stalenessS, 0.1);
  EXPECT_EQ(c.stamp, StampSource::kReceipt);
}

TEST(TopicsConfig, BadConfigsNameFileAndKey) {
  const std::string ok_action = "action: {topic: /a, type: sensor_msgs/Joy, buttons: true}\n";
  EXPECT_NE(error("state: {topic: /s, type: std_msgs/String}\n" + ok_action + "rate_hz: 10")
                .find("state.type 'std_msgs/String' is not supported"),
            std::string::npos);
  EXPECT_NE(error("state: {type: std_msgs/Float64MultiArray}\n" + ok_action + "rate_hz: 10")
                .find("missing key 'topic'"),
            std::string::npos);
  EXPECT_NE(error("state: {topic: /s, type: std_msgs/Float64MultiArray}\n" + ok_action)
                .find("missing key 'rate_hz'"),
            std::string::npos);
  EXPECT_NE(error("state: {topic: /s, type: std_msgs/Float64MultiArray, velocities: true}\n" +
                  ok_action + "rate_hz: 10")
                .find("apply to sensor_msgs/JointState only"),
            std::string::npos);
  EXPECT_NE(error("state: {topic: /s, type: std_msgs/Float64MultiArray}\n" + ok_action +
                  "rate_hz: 10\nstamp: header")
                .find("std_msgs/Float64MultiArray has no header"),
            std::string::npos);
  EXPECT_NE(
      error("state: {topic: /s, type: std_msgs/Float64MultiArray}\n" + ok_action + "rate_hz: -1")
          .find("rate_hz must be > 0"),
      std::string::npos);
  const TopicsConfig c =
      loadText("state: {topic: /s, type: sensor_msgs/JointState, joints: [a, b]}\n" + ok_action +
               "rate_hz: 50\nstaleness_s: 0.02\nstamp: header\n");
  EXPECT_EQ(c.state.joints, (std::vector<std::string>{"a", "b"}));
  EXPECT_TRUE(c.action.buttons);
  EXPECT_EQ(c.stamp, StampSource::kHeader);
}

}  // namespace
TEST(PerMessage, OneStepPerStateInSourceOrderWithTheLatestActionBefore) {
  // Times are all zero (unusable); `order` is the bag position.
  std::vector<TimedSample> states = {{0, {1}, 2}, {0, {2}, 4}, {0, {3}, 5}, {0, {4}, 8}};
  std::vector<TimedSample> actions = {{0, {10}, 3}, {0, {20}, 6}, {0, {30}, 7}};
  PairingCounts counts;
  const std::vector<PairedSample> pairs = pairPerMessage(states, actions, &counts);
  // State at 2 precedes every action: skipped. 4 -> action 3; 5 -> action 3; 8 -> action 7.
  ASSERT_EQ(pairs.size(), 3u);
  EXPECT_EQ(pairs[0].state, std::vector<double>{2});
  EXPECT_EQ(pairs[0].action, std::vector<double>{10});
  EXPECT_EQ(pairs[1].action, std::vector<double>{10});
  EXPECT_EQ(pairs[2].action, std::vector<double>{30});
  EXPECT_EQ(pairs[2].tick, 3);
  EXPECT_EQ(counts.ticks, 4);
  EXPECT_EQ(counts.paired, 3);
  EXPECT_EQ(counts.skipped, 1);
  EXPECT_EQ(counts.action.missing, 1);
}

TEST(DeltaActions, NextStateMinusStateOnConsecutiveTicks) {
  auto pair = [](long tick, std::vector<double> s) {
    PairedSample p;
    p.tick = tick;
    p.state = std::move(s);
    p.action = p.state;
    return p;
  };
  // Ticks 0,1,2 then a gap, then 4,5.
  std::vector<PairedSample> pairs = {pair(0, {0, 1}), pair(1, {0.5, 3}), pair(2, {2, 2}),
                                     pair(4, {7, 7}), pair(5, {6, 9})};
  PairingCounts counts;
  counts.paired = 5;
  const std::vector<double> last = deriveDeltaActions(pairs, &counts);
  EXPECT_EQ(last, (std::vector<double>{6, 9}));
  ASSERT_EQ(pairs.size(), 3u);  // tick 2 has no tick 3; tick 5 is the final state
  EXPECT_EQ(pairs[0].action, (std::vector<double>{0.5, 2}));
  EXPECT_EQ(pairs[1].action, (std::vector<double>{1.5, -1}));
  EXPECT_EQ(pairs[2].tick, 4);
  EXPECT_EQ(pairs[2].action, (std::vector<double>{-1, 2}));
  EXPECT_EQ(counts.paired, 3);
  EXPECT_EQ(counts.skipped, 1);
}

TEST(TopicsConfig, DerivedActionsAndPerMessageMode) {
  const TopicsConfig delta = loadText(
      "state: {topic: /joint_states, type: sensor_msgs/JointState}\n"
      "action: {derive: delta, from: state}\nrate_hz: 0\nstamp: header\n");
  EXPECT_EQ(delta.action.derive, DerivedAction::kDelta);
  EXPECT_TRUE(delta.perMessage());
  EXPECT_EQ(loadText("state: {topic: /js, type: sensor_msgs/JointState}\n"
                     "action: {derive: velocity, from: state}\nrate_hz: 20\n")
                .action.derive,
            DerivedAction::kVelocity);
  const std::string js = "state: {topic: /js, type: sensor_msgs/JointState}\n";
  EXPECT_NE(error(js + "action: {derive: jerk, from: state}\nrate_hz: 0")
                .find("action.derive must be 'delta' or 'velocity', got 'jerk'"),
            std::string::npos);
  EXPECT_NE(error(js + "action: {derive: delta}\nrate_hz: 0").find("missing key 'from'"),
            std::string::npos);
  EXPECT_NE(error(js + "action: {derive: delta, from: state, topic: /a}\nrate_hz: 0")
                .find("'topic' does not apply to a derived action"),
            std::string::npos);
  EXPECT_NE(error("state: {topic: /s, type: std_msgs/Float64MultiArray}\n"
                  "action: {derive: velocity, from: state}\nrate_hz: 0")
                .find("derive: velocity needs a sensor_msgs/JointState state topic"),
            std::string::npos);
  EXPECT_NE(error(js + "action: {derive: delta, from: state}\nrate_hz: -1")
                .find("rate_hz must be > 0, or 0 for per-message mode"),
            std::string::npos);
}

TEST(Conversions, JointVelocitiesFollowTheSelectedJoints) {
  sensor_msgs::JointState js;
  js.name = {"a", "b", "c"};
  js.position = {1, 2, 3};
  js.velocity = {10, 20, 30};
  StateTopicConfig config;
  config.joints = {"c", "a"};
  EXPECT_EQ(jointVelocitiesToVector(js, config), (std::vector<double>{30, 10}));
  config.velocities = true;  // the state carries velocities too: the action is still just them
  EXPECT_EQ(jointVelocitiesToVector(js, config), (std::vector<double>{30, 10}));
  js.velocity.clear();
  EXPECT_THROW(jointVelocitiesToVector(js, config), InputError);
}

}  // namespace synil
