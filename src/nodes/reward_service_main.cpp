// reward_service: r(s, a) for any list of transitions, as a service (synil::RewardServiceNode,
// reward_service_node.h).
#include <ros/ros.h>

#include "synil/ros/reward_service_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "reward_service");
  ros::NodeHandle nh, pnh("~");
  try {
    synil::RewardServiceNode node(nh, synil::readRewardServiceParams(pnh));
    ros::spin();
    return 0;
  } catch (const std::exception& e) {
    ROS_FATAL("reward_service: %s", e.what());
    return 1;
  }
}
