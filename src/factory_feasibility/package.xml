<?xml version="1.0"?>
<package format="2">
  <name>factory_feasibility</name>
  <version>0.1.0</version>
  <description>Motion feasibility for hybrid reasoning: exact swept-disc checks, OMPL RRT-Connect path existence, trapezoidal time estimates and concurrent-move collision checks (ROS-free C++ core), its Python module (pybind11) and the feasibility service node.</description>
  <maintainer email="dev@cogfactory.example">Cognitive Factory developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <build_depend>pybind11-dev</build_depend>
  <build_depend>python3-dev</build_depend>
  <depend>ompl</depend>  <!-- Debian: libompl-dev -->
  <depend>roscpp</depend>
  <depend>factory_geometry</depend>
  <depend>factory_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>gtest</test_depend>
  <test_depend>python3-pytest</test_depend>
</package>
