// arm_bridge: the simulated arm as a ROS node (synil::ArmBridgeNode, arm_bridge_node.h).
#include <ros/ros.h>

#include <memory>

#include "synil/ros/arm_bridge_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "arm_bridge");
  ros::NodeHandle nh, pnh("~");
  try {
    synil::ArmBridgeNode node(nh, synil::readArmBridgeParams(pnh));
    ros::spin();
    return 0;
  } catch (const std::exception& e) {
    ROS_FATAL("arm_bridge: %s", e.what());
    return 1;
  }
}
