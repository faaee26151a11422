// Helpers shared by the recorder's rostest clients.
#pragma once

#include <ros/ros.h>

#include <functional>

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

inline synil::StateAction sample(uint32_t episode, uint32_t step) {
  synil::StateAction m;
  m.header.stamp = ros::Time::now();
  m.episode_id = episode;
  m.step = step;
  m.state = {0.1 * step, -0.2 * step, 3.0 + step, 1e-3 * step * step};
  m.action = {std::sin(0.1 * step), std::cos(0.1 * step)};
  return m;
}

}  // namespace synil_test
