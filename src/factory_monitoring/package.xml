<?xml version="1.0"?>
<package format="2">
  <name>factory_monitoring</name>
  <version>0.1.0</version>
  <description>Monitoring of the cognitive factory: the record list and factory_recorder, factory_report (bag to a report folder: planned against executed, trajectories, summary, HTML page), the rviz layout generator, and the plan_markers and transfer_markers rviz marker publishers.</description>
  <maintainer email="dev@cogfactory.example">Cognitive Factory developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>rosgraph</exec_depend>
  <exec_depend>rosnode</exec_depend>          <!-- factory_watchdog: the nodes on the master -->
  <exec_depend>roslib</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>tf2_ros</exec_depend>          <!-- transfer_markers: the teams' pit stop frames -->
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>factory_msgs</exec_depend>
  <exec_depend>factory_planning</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-pil</exec_depend>      <!-- rviz_snapshot: the screenshot -->
  <exec_depend>xvfb</exec_depend>             <!-- rviz_snapshot: the virtual display -->
  <exec_depend>rviz</exec_depend>
  <test_depend>python3-pytest</test_depend>
</package>
