<launch>
  <!-- One team's workspace: static tf map -> <team>/workspace and the latched static obstacles.
       The node gets only its team's share of the scenario (cogfactory view with the team name). -->
  <arg name="scenario"/>                 <!-- scenario YAML file -->
  <arg name="team"/>                     <!-- team name, also the namespace -->
  <!-- with perception the obstacle detector publishes `obstacles` (scenario + perceived cells):
       the static ones move aside so the topic has one latched publisher -->
  <arg name="perception" default="false"/>
  <group ns="$(arg team)">
    <node name="workspace_publisher" clear_params="true" pkg="factory_planning" type="workspace_publisher"
          output="screen" required="true">
      <param name="scenario_yaml"
             command="rosrun factory_planning cogfactory view $(arg scenario) --team $(arg team)"/>
      <remap if="$(arg perception)" from="obstacles" to="static_obstacles"/>
      <remap if="$(arg perception)" from="obstacle_grid" to="static_obstacle_grid"/>
    </node>
  </group>
</launch>
