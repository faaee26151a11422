// demonstrator: scripted operators on the arm bridge, bracketed by the recorder
// (synil::DemonstratorNode, demonstrator_node.h).
#include <ros/ros.h>

#include "synil/ros/demonstrator_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "demonstrator");
  ros::NodeHandle nh, pnh("~");
  try {
    synil::DemonstratorNode node(nh, synil::readDemonstratorParams(pnh));
    return node.run();
  } catch (const std::exception& e) {
    ROS_FATAL("demonstrator: %s", e.what());
    return 1;
  }
}
