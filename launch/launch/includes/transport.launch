<launch>
  <!-- The factory's mock transport (one for all teams): carries lent robots between pit stops.
       The generated factory launch file starts it on mock hardware. It is given no team's data:
       it finds a borrower's pit stop from the tf frame <team>/pit_stop the team's
       workspace_publisher publishes (docs/security.md). It stands for hardware, so it is never
       respawned (a restart would lose the robots in transit). -->
  <arg name="delay" default="1.0"/>   <!-- [s] pit stop to pit stop -->
  <arg name="slots" default=""/>      <!-- YAML slots: {robot: [x, y]}: [m] its spot in a shared pit stop; empty: the centre -->
  <arg name="machine" default=""/>    <!-- roslaunch <machine>; empty: local -->
  <arg name="respawn" default="false"/>  <!-- taken for symmetry with the other includes; unused -->
  <arg name="output" default=""/>     <!-- screen | log; empty: screen -->
  <arg name="launch_prefix" default=""/>
  <node pkg="factory_hardware_mocks" type="mock_transport" name="mock_transport" clear_params="true"
        machine="$(arg machine)" output="$(eval output or 'screen')" launch-prefix="$(arg launch_prefix)">
    <param name="delay" value="$(arg delay)"/>
    <rosparam if="$(eval slots != '')" command="load" file="$(arg slots)"/>
  </node>
</launch>
