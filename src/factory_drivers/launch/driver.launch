<launch>
  <!-- One robot driver: <robot>/driver serving <robot>/execute.
       hardware: mock | youbot | nxt; config: the backend YAML (youbot.yaml,
       nxt.yaml) or empty for mock; workspaces: team geometry YAML. -->
  <arg name="robot"/>
  <arg name="team" default=""/>
  <arg name="hardware" default="mock"/>
  <arg name="config" default="$(find factory_drivers)/config/$(arg hardware).yaml"/>
  <arg name="workspaces" default="$(find factory_drivers)/config/workspaces.yaml"/>
  <arg name="launch_prefix" default=""/>
  <group ns="$(arg robot)">
    <node pkg="factory_drivers" type="driver_node" name="driver" clear_params="true"
          launch-prefix="$(arg launch_prefix)" output="screen">
      <rosparam command="load" file="$(find factory_drivers)/config/driver_common.yaml"/>
      <rosparam command="load" file="$(arg workspaces)"/>
      <rosparam command="load" file="$(arg config)"/>
      <param name="hardware" value="$(arg hardware)"/>
      <param name="team" value="$(arg team)"/>
    </node>
  </group>
</launch>
