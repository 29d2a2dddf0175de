<?xml version="1.0"?>
<package format="2">
  <name>factory_config</name>
  <version>0.1.0</version>
  <description>Factory scenarios, rviz layouts, perception and driver parameters.</description>
  <maintainer email="dev@cogfactory.example">Cognitive Factory developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
</package>
