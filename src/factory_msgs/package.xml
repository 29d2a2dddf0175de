<?xml version="1.0"?>
<package format="2">
  <name>factory_msgs</name>
  <version>0.1.0</version>
  <description>Messages, services and actions of the cognitive factory (DESIGN section 6).</description>
  <maintainer email="dev@cogfactory.example">Cognitive Factory developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>actionlib_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
</package>
