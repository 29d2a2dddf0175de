<?xml version="1.0"?>
<package format="2">
  <name>brics_actuator</name>
  <version>0.7.0</version>
  <description>
    Wire-compatible re-declaration of the BRICS actuator messages used by the
    KUKA youBot ROS interface (JointPositions, JointVelocities, JointValue,
    Poison). Field names, types and order follow the upstream package so that
    md5sums match and a real youBot driver accepts our commands unchanged.
    Debian ships no brics_actuator package, hence this one.
  </description>
  <maintainer email="dev@cogfactory.example">Cognitive Factory developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
</package>
