<launch>
  <!-- One team's workspace: static tf map -> <team>/workspace and the latched static obstacles.
       The node gets only its team's share of the scenario (cogfactory view with the team name). -->
  <arg name="scenario" doc="scenario YAML file"/>
  <arg name="share" default="" doc="the team's share of the scenario as a file (generate_launch writes it beside the generated launch file); empty: `cogfactory view` at parse time"/>
  <arg name="team" doc="team name, also the namespace"/>
  <arg name="perception" default="false" doc="with perception the obstacle detector publishes `obstacles` (scenario + perceived cells): the static ones move aside so the topic has one latched publisher"/>
  <arg name="machine" default="" doc="roslaunch &lt;machine&gt; of the team; empty: local"/>
  <arg name="respawn" default="false" doc="restart the publisher when it dies (2 s later; its share is in its run store)"/>
  <arg name="output" default="" doc="screen | log; empty: screen"/>
  <arg name="launch_prefix" default="" doc="e.g. &quot;nice -n 5&quot;"/>
  <group ns="$(arg team)">
    <node name="workspace_publisher" clear_params="true" pkg="factory_planning" type="workspace_publisher"
          machine="$(arg machine)" output="$(eval output or 'screen')" launch-prefix="$(arg launch_prefix)"
          respawn="$(arg respawn)" respawn_delay="2.0">
      <param if="$(eval share == '')" name="scenario_yaml"
             command="rosrun factory_planning cogfactory view $(arg scenario) --team $(arg team)"/>
      <param unless="$(eval share == '')" name="scenario_yaml" textfile="$(arg share)"/>
      <remap if="$(arg perception)" from="obstacles" to="static_obstacles"/>
      <remap if="$(arg perception)" from="obstacle_grid" to="static_obstacle_grid"/>
    </node>
  </group>
</launch>
