<launch>
  <!-- The mediator, given only the public part of the scenario (factory section, team names). -->
  <arg name="scenario"/>                 <!-- scenario YAML file -->
  <arg name="required" default="true"/>  <!-- stop the whole launch when the mediator ends -->
  <arg name="wait_for_teams" default="30.0"/>  <!-- [s] wait for every team's services -->
  <node name="mediator" clear_params="true" pkg="factory_planning" type="mediator" output="screen"
        required="$(arg required)">
    <param name="public_yaml"
           command="rosrun factory_planning cogfactory view $(arg scenario) --public"/>
    <rosparam command="load" file="$(find factory_config)/planning/mediator.yaml"/>
    <param name="wait_for_teams" value="$(arg wait_for_teams)"/>
  </node>
</launch>
