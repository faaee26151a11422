// pusht_bridge: Push-T as a ROS node (synil::PushTBridgeNode, pusht_bridge_node.h).
#include <ros/ros.h>

#include "synil/ros/pusht_bridge_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "pusht_bridge");
  ros::NodeHandle nh, pnh("~");
  try {
    synil::PushTBridgeNode node(nh, synil::readPushTBridgeParams(pnh));
    ros::spin();
    return 0;
  } catch (const std::exception& e) {
    ROS_FATAL("pusht_bridge: %s", e.what());
    return 1;
  }
}
