<?xml version="1.0"?>
<package format="2">
  <name>factory_encodings</name>
  <version>0.1.0</version>
  <description>ASP programs (clingo 5.8) of the team planner and of the mediator's collaboration problem.</description>
  <maintainer email="dev@cogfactory.example">Cognitive Factory developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
</package>
