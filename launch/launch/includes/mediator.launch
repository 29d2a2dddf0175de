<launch>
  <!-- The mediator, given only the public part of the scenario (factory section, team names). -->
  <arg name="scenario" doc="scenario YAML file"/>
  <arg name="share" default="" doc="the public part of the scenario as a file (generate_launch writes it beside the generated launch file); empty: `cogfactory view --public` at parse time"/>
  <arg name="required" default="false" doc="stop the whole launch when the mediator ends"/>
  <arg name="wait_for_teams" default="30.0" doc="[s] wait for every team's services"/>
  <arg name="machine" default="" doc="roslaunch &lt;machine&gt; of the mediator; empty: local"/>
  <arg name="respawn" default="false" doc="restart it when it dies (2 s later; then not required). After the assignment a restarted mediator takes the global plan and the transfers it relayed back from its run store and does not coordinate again; before it, it coordinates (no team has started). An `error: ...` status ends the run through the factory watchdog."/>
  <arg name="output" default="" doc="screen | log; empty: screen"/>
  <arg name="launch_prefix" default="" doc="put before every node's command, e.g. nice -n 5"/>
  <node name="mediator" clear_params="true" pkg="factory_planning" type="mediator"
        machine="$(arg machine)" output="$(eval output or 'screen')" launch-prefix="$(arg launch_prefix)"
        required="$(eval required and not respawn)" respawn="$(arg respawn)" respawn_delay="2.0">
    <param if="$(eval share == '')" name="public_yaml"
           command="rosrun factory_planning cogfactory view $(arg scenario) --public"/>
    <param unless="$(eval share == '')" name="public_yaml" textfile="$(arg share)"/>
    <rosparam command="load" file="$(find factory_config)/planning/mediator.yaml"/>
    <param name="wait_for_teams" value="$(arg wait_for_teams)"/>
  </node>
</launch>
