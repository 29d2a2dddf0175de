<?xml version="1.0"?>
<package format="2">
  <name>factory_geometry</name>
  <version>0.1.0</version>
  <description>
    ROS-free geometry of the cognitive factory's team workspaces (DESIGN section 3):
    grid cells, the workspace frame in map, planar poses. The one home of the cell
    to workspace-frame to map conversions that drivers, execution, feasibility and
    perception share; and RunStore, the C++ run store of a node's state for a
    restart (the twin of factory_planning.run_store), which every C++ node links
    from here.
  </description>
  <maintainer email="dev@cogfactory.example">Cognitive Factory developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
</package>
