<launch>
  <!-- One team: its workspace (static tf, static obstacles) and its planner, in namespace
       /<team>. Every node gets only the team's share of the scenario. -->
  <arg name="scenario"/>                 <!-- scenario YAML file -->
  <arg name="team"/>                     <!-- team name, also the namespace -->
  <arg name="jobs" default="1"/>         <!-- planner worker processes for query batches -->
  <arg name="launch_prefix" default=""/> <!-- e.g. "gdb -ex run -args" or "nice" -->
  <arg name="markers" default="true"/>   <!-- rviz markers of the workspace on /factory/markers -->

  <include file="$(find factory_bringup)/launch/includes/workspace.launch">
    <arg name="scenario" value="$(arg scenario)"/>
    <arg name="team" value="$(arg team)"/>
  </include>

  <group ns="$(arg team)">
    <node name="team_planner" pkg="factory_planning" type="team_planner" output="screen"
          required="true" launch-prefix="$(arg launch_prefix)">
      <param name="scenario_yaml"
             command="rosrun factory_planning cogfactory view $(arg scenario) --team $(arg team)"/>
      <param name="jobs" value="$(arg jobs)"/>
      <rosparam command="load" file="$(find factory_config)/planning/team_planner.yaml"/>
    </node>
    <!-- One latched topic for every team's markers, so rviz needs one display. -->
    <node if="$(arg markers)" name="plan_markers" pkg="factory_monitoring" type="plan_markers"
          output="log">
      <param name="scenario_yaml"
             command="rosrun factory_planning cogfactory view $(arg scenario) --team $(arg team)"/>
      <remap from="markers" to="/factory/markers"/>
    </node>
  </group>
</launch>
