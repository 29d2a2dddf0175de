<launch>
  <!-- Factory-wide rviz markers: /transfer_markers draws each robot transfer between the teams'
       pit stops on /factory/markers (namespace `transfers`) while it is under way, from the
       events on /transfer_events. It is given no team's data: the pit stops are the tf frames
       <team>/pit_stop. Each team's own markers come from its plan_markers (team.launch). -->
  <arg name="machine" default="" doc="roslaunch &lt;machine&gt;; empty: local"/>
  <arg name="respawn" default="false" doc="restart the node when it dies (2 s later)"/>
  <arg name="output" default="" doc="screen | log; empty: log"/>
  <arg name="launch_prefix" default="" doc="put before every node's command, e.g. nice -n 5"/>
  <node name="transfer_markers" clear_params="true" pkg="factory_monitoring" type="transfer_markers"
        machine="$(arg machine)" output="$(eval output or 'log')" launch-prefix="$(arg launch_prefix)"
        respawn="$(arg respawn)" respawn_delay="2.0">
    <remap from="markers" to="/factory/markers"/>
  </node>
</launch>
