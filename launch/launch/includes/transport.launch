<launch>
  <!-- The factory's mock transport (one for all teams): carries lent robots between pit stops.
       The generated factory launch file starts it on mock hardware. It is given no team's data:
       it finds a borrower's pit stop from the tf frame <team>/pit_stop the team's
       workspace_publisher publishes (docs/security.md). A restarted transport (respawn) finishes
       the transfers under way, kept in its run store. -->
  <arg name="delay" default="1.0" doc="[s] pit stop to pit stop"/>
  <arg name="slots" default="" doc="YAML slots: {robot: [x, y]}: [m] its spot in a shared pit stop; empty: the centre"/>
  <arg name="machine" default="" doc="roslaunch &lt;machine&gt;; empty: local"/>
  <arg name="respawn" default="false" doc="restart it when it dies (2 s later)"/>
  <arg name="output" default="" doc="screen | log; empty: screen"/>
  <arg name="launch_prefix" default="" doc="put before every node's command, e.g. nice -n 5"/>
  <node pkg="factory_hardware_mocks" type="mock_transport" name="mock_transport" clear_params="true"
        machine="$(arg machine)" output="$(eval output or 'screen')" launch-prefix="$(arg launch_prefix)"
        respawn="$(arg respawn)" respawn_delay="2.0">
    <param name="delay" value="$(arg delay)"/>
    <rosparam if="$(eval slots != '')" command="load" file="$(arg slots)"/>
  </node>
</launch>
