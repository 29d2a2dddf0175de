<?xml version="1.0"?>
<package format="2">
  <name>factory_tests</name>
  <version>0.1.0</version>
  <description>Integration suites (rostest) of the cognitive factory with mocked hardware, bad-input fixtures and the test runner.</description>
  <maintainer email="dev@cogfactory.example">Cognitive Factory developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>tf2_ros</test_depend>
  <test_depend>factory_msgs</test_depend>
  <test_depend>factory_planning</test_depend>
  <test_depend>factory_bringup</test_depend>
  <test_depend>factory_monitoring</test_depend>
  <test_depend>factory_execution</test_depend>
  <test_depend>factory_drivers</test_depend>
  <test_depend>factory_hardware_mocks</test_depend>
  <test_depend>factory_perception</test_depend>
  <test_depend>geometry_msgs</test_depend>
  <test_depend>sensor_msgs</test_depend>
  <test_depend>nav_msgs</test_depend>
  <test_depend>factory_perception</test_depend>
  <test_depend>sensor_msgs</test_depend>
  <test_depend>tf2_msgs</test_depend>
  <test_depend>rosgraph_msgs</test_depend>
  <test_depend>rosnode</test_depend>
  <test_depend>rosgraph</test_depend>
  <test_depend>std_msgs</test_depend>
  <test_depend>visualization_msgs</test_depend>
  <test_depend>rosbag</test_depend>
  <test_depend>python3-yaml</test_depend>
  <test_depend>python3-pil</test_depend>
  <test_depend>xvfb</test_depend>
  <test_depend>rviz</test_depend>
</package>
