<?xml version="1.0"?>
<package format="2">
  <name>factory_execution</name>
  <version>0.1.0</version>
  <description>
    Per-team plan executor of the cognitive factory: a ROS-free core (the
    Executor control loop behind an ExecutorIo interface: step schedule and
    barrier, borrowed robots, deviations, lost drivers, obstacles, replanning)
    and the executor node, which wires it to actionlib, tf, topics and the
    team planner's replan service and reports on execution/status.
  </description>
  <maintainer email="dev@cogfactory.example">Cognitive Factory developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>actionlib</depend>
  <depend>actionlib_msgs</depend>
  <depend>factory_geometry</depend>
  <depend>factory_msgs</depend>
  <depend>roscpp</depend>
  <depend>std_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>yaml-cpp</depend>

  <test_depend>rosunit</test_depend>
</package>
