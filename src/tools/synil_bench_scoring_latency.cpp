// synil_bench_scoring_latency: a benchmark client for the scoring node (not a test). Publishes
// StateAction at a fixed rate (default 100 Hz, 23 state + 7 action values) stamped with the
// publication time, and measures, for every SynergyScore that comes back, the time from the
// sample that completed the window to the score's arrival. Prints p50 / p99 / max.
#include <ros/ros.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <random>

#include "synil/StateAction.h"
#include "synil/SynergyScore.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "synil_bench_scoring_latency");
  ros::NodeHandle nh, pnh("~");
  double rate = 100.0, seconds = 20.0;
  int stateDim = 23, actionDim = 7;
  pnh.param("rate", rate, rate);
  pnh.param("seconds", seconds, seconds);
  pnh.param("state_dim", stateDim, stateDim);
  pnh.param("action_dim", actionDim, actionDim);
  if (!(rate > 0) || !(seconds > 0) || stateDim < 1 || actionDim < 0) {
    ROS_FATAL("synil_bench_scoring_latency: ~rate, ~seconds > 0, ~state_dim >= 1");
    return 1;
  }
  // Scores are timed on arrival by a spinner thread, not when the publishing loop gets round to it.
  std::vector<double> latencies;
  std::mutex mutex;
  auto sub = nh.subscribe<synil::SynergyScore>(
      "synergy_score", 10000,
      [&](const synil::SynergyScore::ConstPtr& s) {
        const double latency = (ros::Time::now() - s->header.stamp).toSec();
        std::lock_guard<std::mutex> lock(mutex);
        latencies.push_back(latency);
      },
      ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  ros::Publisher pub = nh.advertise<synil::StateAction>("arm/state_action", 1000);
  ros::AsyncSpinner spinner(1);
  spinner.start();
  const ros::WallTime connectDeadline = ros::WallTime::now() + ros::WallDuration(20.0);
  while (ros::ok() && (pub.getNumSubscribers() == 0 || sub.getNumPublishers() == 0)) {
    if (ros::WallTime::now() > connectDeadline) {
      ROS_FATAL("synil_bench_scoring_latency: no scoring node on arm/state_action");
      return 1;
    }
    ros::WallDuration(0.01).sleep();
  }
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 0.05);
  synil::StateAction msg;
  msg.episode_id = 1;
  msg.state.resize(stateDim);
  msg.action.resize(actionDim);
  ros::Rate loop(rate);
  const long samples = static_cast<long>(rate * seconds);
  for (long t = 0; t < samples && ros::ok(); ++t) {
    for (int i = 0; i < stateDim; ++i) msg.state[i] = std::sin(0.02 * t + i) + noise(rng);
    for (int i = 0; i < actionDim; ++i) msg.action[i] = std::cos(0.03 * t + i) + noise(rng);
    msg.step = static_cast<uint32_t>(t);
    msg.header.stamp = ros::Time::now();
    pub.publish(msg);
    loop.sleep();
  }
  ros::WallDuration(0.5).sleep();
  spinner.stop();
  std::lock_guard<std::mutex> lock(mutex);
  if (latencies.empty()) {
    ROS_FATAL("synil_bench_scoring_latency: no score came back");
    return 1;
  }
  std::sort(latencies.begin(), latencies.end());
  auto pct = [&](double p) {
    return latencies[std::min(latencies.size() - 1, static_cast<size_t>(p * latencies.size()))];
  };
  std::printf(
      "scoring latency, %ld samples at %.0f Hz x %d dims, %zu scores: p50 %.3f ms, "
      "p99 %.3f ms, max %.3f ms\n",
      samples, rate, stateDim + actionDim, latencies.size(), 1e3 * pct(0.50), 1e3 * pct(0.99),
      1e3 * latencies.back());
  return 0;
}
