// policy: a trained actor on the arm (synil::PolicyNode, policy_node.h).
#include <ros/ros.h>

#include "synil/ros/policy_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "policy");
  ros::NodeHandle nh, pnh("~");
  try {
    synil::PolicyNode node(nh, synil::readPolicyNodeParams(pnh), [] { ros::shutdown(); });
    ros::spin();
    return 0;
  } catch (const std::exception& e) {
    ROS_FATAL("policy: %s", e.what());
    return 1;
  }
}
