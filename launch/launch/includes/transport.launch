<launch>
  <!-- The factory's mock transport (one for all teams): carries lent robots between pit stops.
       team_launcher starts it on mock hardware. It is given no team's data: it finds a
       borrower's pit stop from the tf frame <team>/pit_stop the team's workspace_publisher
       publishes (docs/security.md). -->
  <arg name="delay" default="1.0"/>   <!-- [s] pit stop to pit stop -->
  <node pkg="factory_hardware_mocks" type="mock_transport" name="mock_transport"
        clear_params="true" output="screen">
    <param name="delay" value="$(arg delay)"/>
  </node>
</launch>
