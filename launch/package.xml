<?xml version="1.0"?>
<package format="2">
  <name>factory_bringup</name>
  <version>0.1.0</version>
  <description>Launch files of the cognitive factory: the whole factory (its launch file generated from the scenario, teams placed on their computers by a machines file), one include per node group, recording, replay; generate_launch, wait_for_factory and the demo script.</description>
  <maintainer email="dev@cogfactory.example">Cognitive Factory developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>rosgraph</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>factory_msgs</exec_depend>
  <exec_depend>factory_planning</exec_depend>
  <exec_depend>factory_config</exec_depend>
  <exec_depend>factory_monitoring</exec_depend>
  <exec_depend>factory_execution</exec_depend>
  <exec_depend>factory_drivers</exec_depend>
  <exec_depend>factory_hardware_mocks</exec_depend>
  <exec_depend>factory_perception</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>rviz</exec_depend>  <!-- optional at run time: rviz:=true -->
  <test_depend>python3-pytest</test_depend>
</package>
