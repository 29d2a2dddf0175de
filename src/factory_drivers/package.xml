<?xml version="1.0"?>
<package format="2">
  <name>factory_drivers</name>
  <version>0.1.0</version>
  <description>
    Robot drivers of the cognitive factory: a ROS-free RobotDriver core with
    youBot (standard youBot ROS interface), LEGO NXT (direct-command protocol
    over serial/RFCOMM/pty or USB) and mock backends, and driver_node, which
    serves the RobotTask action per robot.
  </description>
  <maintainer email="dev@cogfactory.example">Cognitive Factory developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>roscpp</depend>
  <depend>actionlib</depend>
  <depend>diagnostic_msgs</depend>
  <depend>factory_geometry</depend>
  <depend>factory_msgs</depend>
  <depend>brics_actuator</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>std_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>libusb-1.0-dev</depend>
  <depend>yaml-cpp</depend>
  <build_depend>pkg-config</build_depend>

  <test_depend>rostest</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>actionlib_msgs</test_depend>
  <test_depend>factory_hardware_mocks</test_depend>
  <test_depend>factory_planning</test_depend>
  <test_depend>tf2_msgs</test_depend>
</package>
