// Helpers shared by the rostest clients: waiting for connections, the recorder's episode start,
// and the sample streams the recorder and pairing tests publish.
#pragma once

#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>

#include <boost/filesystem.hpp>
#include <cmath>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "synil/StartEpisode.h"
#include "synil/StateAction.h"

namespace synil_test {

inline bool spinUntil(const std::function<bool()>& done, double seconds) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(seconds);
  while (ros::ok() && ros::WallTime::now() < end) {
    ros::spinOnce();
    if (done()) return true;
    ros::WallDuration(0.002).sleep();
  }
  return done();
}

// True once every publisher has a subscriber and every subscriber a publisher.
inline bool waitForConnections(const std::vector<ros::Publisher>& publishers,
                               const std::vector<ros::Subscriber>& subscribers, double seconds) {
  return spinUntil(
      [&] {
        for (const ros::Publisher& p : publishers)
          if (p.getNumSubscribers() == 0) return false;
        for (const ros::Subscriber& s : subscribers)
          if (s.getNumPublishers() == 0) return false;
        return true;
      },
      seconds);
}

// Every StateAction on a topic, in the order they arrived (kept in place: the callback holds
// `this`).
class StateActionLog {
 public:
  StateActionLog(ros::NodeHandle& nh, const std::string& topic)
      : subscriber(nh.subscribe<synil::StateAction>(
            topic, 1000,
            [this](const synil::StateAction::ConstPtr& m) { received.push_back(*m); })) {}
  StateActionLog(const StateActionLog&) = delete;
  StateActionLog& operator=(const StateActionLog&) = delete;
  std::vector<synil::StateAction> received;
  ros::Subscriber subscriber;
};

// Waits for the recorder's start service and for `pub` (its StateAction input) to reach it,
// then starts an episode; *bag: the path being written (ending in ".active").
inline ::testing::AssertionResult startRecorderEpisode(ros::NodeHandle& nh,
                                                       const ros::Publisher& pub,
                                                       const std::string& operatorId, uint32_t seed,
                                                       std::string* bag) {
  auto start = nh.serviceClient<synil::StartEpisode>("recorder/start_episode");
  if (!start.waitForExistence(ros::Duration(20.0)))
    return ::testing::AssertionFailure() << "recorder/start_episode did not appear";
  if (!waitForConnections({pub}, {}, 10.0))
    return ::testing::AssertionFailure() << pub.getTopic() << " found no subscriber";
  synil::StartEpisode srv;
  srv.request.operator_id = operatorId;
  srv.request.seed = seed;
  if (!start.call(srv)) return ::testing::AssertionFailure() << "start_episode call failed";
  if (!srv.response.success) return ::testing::AssertionFailure() << srv.response.message;
  *bag = srv.response.bag_path;
  return ::testing::AssertionSuccess();
}

// The pairing tests' robot: 1.6 s of JointState at 50 Hz (state k: positions j1 = k, j2 = -k,
// velocities 0.5 k, -0.5 k, published in the order j1, j2) and, for the first second only, Twist
// at 25 Hz (action m: linear.x = m, angular.z = -m). The values sent: k in *states, m in *actions.
inline void publishJointAndTwistStreams(const ros::Publisher& joints, const ros::Publisher& twist,
                                        std::set<double>* states, std::set<double>* actions) {
  int k = 0, m = 0;
  for (int tick = 0; tick < 80; ++tick) {
    sensor_msgs::JointState js;
    js.header.stamp = ros::Time::now();
    js.name = {"j1", "j2"};
    js.position = {double(k), -double(k)};
    js.velocity = {0.5 * k, -0.5 * k};
    joints.publish(js);
    states->insert(k);
    ++k;
    if (tick % 2 == 0 && tick < 50) {
      geometry_msgs::Twist tw;
      tw.linear.x = m;
      tw.angular.z = -m;
      twist.publish(tw);
      actions->insert(m);
      ++m;
    }
    ros::WallDuration(0.02).sleep();
    ros::spinOnce();
  }
}

inline synil::StateAction sample(uint32_t episode, uint32_t step) {
  synil::StateAction m;
  m.header.stamp = ros::Time::now();
  m.episode_id = episode;
  m.step = step;
  m.state = {0.1 * step, -0.2 * step, 3.0 + step, 1e-3 * step * step};
  m.action = {std::sin(0.1 * step), std::cos(0.1 * step)};
  return m;
}

// Runs the tests, then removes the recorders' bag directories, named by their ~directory
// parameters (each launch file gives its recorders a fresh directory under the temp dir).
inline int runTestsThenRemoveDirectories(const std::vector<std::string>& directoryParams) {
  const int result = RUN_ALL_TESTS();
  for (const std::string& param : directoryParams) {
    std::string dir;
    if (ros::param::get(param, dir) && !dir.empty()) boost::filesystem::remove_all(dir);
  }
  return result;
}

}  // namespace synil_test
