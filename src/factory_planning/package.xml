<?xml version="1.0"?>
<package format="2">
  <name>factory_planning</name>
  <version>0.1.0</version>
  <description>Scenario model, team planner (clingo ASP), mediator, collaboration solver, plan validator, benchmarks and the cogfactory CLI.</description>
  <maintainer email="dev@cogfactory.example">Cognitive Factory developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>factory_msgs</exec_depend>
  <exec_depend>factory_encodings</exec_depend>
  <exec_depend>python3-rospkg</exec_depend>   <!-- ROS_HOME: the nodes' run store -->
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>factory_feasibility</test_depend>
</package>
