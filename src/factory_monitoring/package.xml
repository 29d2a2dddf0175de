<?xml version="1.0"?>
<package format="2">
  <name>factory_monitoring</name>
  <version>0.1.0</version>
  <description>Monitoring of the cognitive factory: factory_report (bag to summary and Gantt chart) and the plan_markers rviz marker publisher.</description>
  <maintainer email="dev@cogfactory.example">Cognitive Factory developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>factory_msgs</exec_depend>
  <exec_depend>factory_planning</exec_depend>
  <test_depend>python3-pytest</test_depend>
</package>
