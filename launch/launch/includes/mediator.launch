<launch>
  <!-- The mediator, given only the public part of the scenario (factory section, team names). -->
  <arg name="scenario"/>                 <!-- scenario YAML file -->
  <arg name="required" default="true"/>  <!-- stop the whole launch when the mediator ends -->
  <arg name="wait_for_teams" default="30.0"/>  <!-- [s] wait for every team's services -->
  <arg name="machine" default=""/>       <!-- roslaunch <machine> of the mediator; empty: local -->
  <!-- taken like every include's, unused: a restarted mediator would coordinate again while
       the teams execute, so it is not restarted -->
  <arg name="respawn" default="false"/>
  <arg name="output" default=""/>        <!-- screen | log; empty: screen -->
  <arg name="launch_prefix" default=""/>
  <node name="mediator" clear_params="true" pkg="factory_planning" type="mediator"
        machine="$(arg machine)" output="$(eval output or 'screen')" launch-prefix="$(arg launch_prefix)"
        required="$(arg required)">
    <param name="public_yaml"
           command="rosrun factory_planning cogfactory view $(arg scenario) --public"/>
    <rosparam command="load" file="$(find factory_config)/planning/mediator.yaml"/>
    <param name="wait_for_teams" value="$(arg wait_for_teams)"/>
  </node>
</launch>
