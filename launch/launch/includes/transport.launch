<launch>
  <!-- The factory's mock transport (one for all teams): carries lent robots between pit stops.
       team_launcher starts it on mock hardware with the pit stops generated from the scenario. -->
  <arg name="teams"/>                 <!-- generated YAML: teams: {<team>: {pit_stop, cell_size, origin}} -->
  <arg name="delay" default="1.0"/>   <!-- [s] pit stop to pit stop -->
  <node pkg="factory_hardware_mocks" type="mock_transport" name="mock_transport"
        clear_params="true" output="screen">
    <rosparam command="load" file="$(arg teams)"/>
    <param name="delay" value="$(arg delay)"/>
  </node>
</launch>
