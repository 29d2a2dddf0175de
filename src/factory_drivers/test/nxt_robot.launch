<launch>
  <!-- One NXT robot for the rostests: mock brick on a pty + the real driver. -->
  <arg name="robot"/>
  <arg name="faults" default="{}"/>
  <arg name="initial_pose" default="[0.25, 0.25, 0.0]"/>
  <arg name="driver_params" default="{}"/>  <!-- extra driver params, e.g. {nxt: {min_battery_v: 8.5}} -->
  <arg name="link" default="/tmp/$(anon factory_drivers_test)_$(arg robot)_nxt"/>  <!-- anon: concurrent test runs do not share a pty link -->
  <group ns="$(arg robot)">
    <node pkg="factory_hardware_mocks" type="mock_nxt_brick" name="mock_nxt_brick" clear_params="true">
      <rosparam command="load" file="$(find factory_hardware_mocks)/config/mock_nxt_brick.yaml"/>
      <param name="link" value="$(arg link)"/>
      <param name="publish_tf" value="true"/>
      <param name="rate" value="25.0"/>
      <rosparam param="initial_pose" subst_value="true">$(arg initial_pose)</rosparam>
      <rosparam param="faults" subst_value="true">$(arg faults)</rosparam>
    </node>
    <node pkg="factory_drivers" type="driver_node" name="driver" clear_params="true">
      <rosparam command="load" file="$(find factory_drivers)/config/driver_common.yaml"/>
      <rosparam command="load" file="$(find factory_drivers)/config/workspaces.yaml"/>
      <rosparam command="load" file="$(find factory_drivers)/config/nxt.yaml"/>
      <param name="team" value="team1"/>
      <param name="nxt/device" value="$(arg link)"/>
      <param name="nxt/charge_duration" value="1.0"/>
      <rosparam subst_value="true">$(arg driver_params)</rosparam>
    </node>
  </group>
</launch>
