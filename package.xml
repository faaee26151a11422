<?xml version="1.0"?>
<package format="2">
  <name>synil</name>
  <version>0.1.0</version>
  <description>
    SynIL for ROS 1: label-free demonstration quality from motor synergy, a synergy-regressed
    reward model (SSRR) and Implicit Q-Learning from mixed-quality teleoperation data.
  </description>
  <maintainer email="synil@example.org">synil developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>roscpp</depend>
  <depend>roslib</depend>
  <depend>rosgraph_msgs</depend>
  <depend>topic_tools</depend>
  <depend>rospy</depend>
  <depend>rosbag</depend>
  <depend>rosbag_storage</depend>
  <depend>roscpp_serialization</depend>
  <depend>rostime</depend>
  <depend>cpp_common</depend>
  <depend>std_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>tf2</depend>
  <depend>tf2_msgs</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <build_depend>message_generation</build_depend>
  <build_export_depend>message_runtime</build_export_depend>
  <exec_depend>message_runtime</exec_depend>
  <!-- the launch files, the pipeline's private roscore, rosrun -->
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>rosbash</exec_depend>

  <!-- system libraries (Debian bookworm packages) -->
  <depend>eigen</depend>
  <build_depend>boost</build_depend>
  <depend>yaml-cpp</depend>
  <depend>hdf5</depend>
  <depend>libtorch-dev</depend>
  <depend>libmujoco-dev</depend>
  <build_depend>nlohmann-json3-dev</build_depend>

  <!-- the Python binding (cmake/python_binding.cmake, docs/python.md) -->
  <build_depend>pybind11-dev</build_depend>
  <exec_depend>python3-numpy</exec_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>gtest</test_depend>
  <test_depend>python3-numpy</test_depend>
  <test_depend>python3-sklearn</test_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <!-- the LeRobot reader runs scripts/lerobot/lerobot_to_synil.mjs (docs/lerobot.md) -->
  <exec_depend>nodejs</exec_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
