<launch>
  <!-- One robot driver: <robot>/driver serving <robot>/execute.
       hardware: mock | youbot | nxt; config: the backend YAML (youbot.yaml,
       nxt.yaml) or empty for mock; workspaces: team geometry YAML. -->
  <arg name="robot" doc="robot name, also the namespace"/>
  <arg name="team" default="team1" doc="the team whose workspace a goal without a team means (a team of workspaces)"/>
  <arg name="hardware" default="mock" doc="driver backend: mock | youbot | nxt"/>
  <arg name="config" default="$(find factory_drivers)/config/$(arg hardware).yaml"
       doc="the backend's YAML (docs/drivers.md)"/>
  <arg name="workspaces" default="$(find factory_drivers)/config/workspaces.yaml"
       doc="every team's workspace geometry, YAML: workspaces: {TEAM: {cell_size, origin, size}}"/>
  <arg name="launch_prefix" default="none" doc="put before the driver's command, e.g. gdb -ex run --args; none: nothing"/>
  <group ns="$(arg robot)">
    <node pkg="factory_drivers" type="driver_node" name="driver" clear_params="true"
          launch-prefix="$(eval '' if launch_prefix == 'none' else launch_prefix)" output="screen">
      <rosparam command="load" file="$(find factory_drivers)/config/driver_common.yaml"/>
      <rosparam command="load" file="$(arg workspaces)"/>
      <rosparam command="load" file="$(arg config)"/>
      <param name="hardware" value="$(arg hardware)"/>
      <param name="team" value="$(arg team)"/>
    </node>
  </group>
</launch>
