<launch>
  <!-- One youBot for the rostests: mock_youbot + the real driver. -->
  <arg name="robot"/>
  <arg name="faults" default="{}"/>
  <arg name="initial_pose" default="[0.25, 0.75, 0.0]"/>
  <arg name="rate" default="50.0"/>
  <group ns="$(arg robot)">
    <node pkg="factory_hardware_mocks" type="mock_youbot" name="mock_youbot" clear_params="true">
      <rosparam command="load" file="$(find factory_hardware_mocks)/config/mock_youbot.yaml"/>
      <param name="publish_tf" value="true"/>
      <param name="rate" value="$(arg rate)"/>
      <param name="joint_speed" value="3.0"/>
      <rosparam param="initial_pose" subst_value="true">$(arg initial_pose)</rosparam>
      <rosparam param="faults" subst_value="true">$(arg faults)</rosparam>
    </node>
    <node pkg="factory_drivers" type="driver_node" name="driver" clear_params="true">
      <rosparam command="load" file="$(find factory_drivers)/config/driver_common.yaml"/>
      <rosparam command="load" file="$(find factory_drivers)/config/workspaces.yaml"/>
      <rosparam command="load" file="$(find factory_drivers)/config/youbot.yaml"/>
      <param name="team" value="team1"/>
    </node>
  </group>
</launch>
