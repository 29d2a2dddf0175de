<launch>
  <!-- One team: its workspace (static tf, static obstacles), its planner, its rviz markers,
       (execute:=true) its executor, (perception:=true) its Kinect obstacle detection and
       (localization:=camera) its overhead camera and AprilTag localisation, in namespace /<team>. Every node gets only the team's share
       of the scenario. The generated factory launch file includes this once per team and
       includes/robot.launch once per robot of the team, on the team's machine. -->
  <arg name="scenario" doc="scenario YAML file"/>
  <arg name="share" default="" doc="the team's share of the scenario as a file (generate_launch writes it beside the generated launch file); empty: `cogfactory view` at parse time"/>
  <arg name="team" doc="team name, also the namespace"/>
  <arg name="jobs" default="1" doc="planner worker processes for query batches"/>
  <arg name="markers" default="true" doc="rviz markers of the workspace on /factory/markers"/>
  <arg name="hardware" default="mock" doc="mock | real: robot backends (robot.launch)"/>
  <arg name="execute" default="true" doc="run the executor (false: plan only)"/>
  <arg name="step_duration" default="2.0" doc="[s] scenario factory.step_duration"/>
  <arg name="workspaces" default="" doc="generated workspaces.yaml; empty: no deviation checks"/>
  <arg name="machine" default="" doc="roslaunch &lt;machine&gt; of the team; empty: local"/>
  <arg name="respawn" default="false" doc="restart the planner, the markers and the executor when they die (2 s later): they keep their share of the scenario, the planner its commitments and plan, the executor its progress (step, tracked state, bindings, lends, replans, the plan it runs) in their run store (docs/reliability.md); a restarted executor resumes at the step in flight"/>
  <arg name="output" default="" doc="screen | log for every node; empty: each node's own"/>
  <arg name="launch_prefix" default="" doc="e.g. &quot;nice -n 5&quot; or &quot;valgrind&quot;"/>
  <arg name="perception" default="false" doc="Kinect obstacle detection (includes/obstacle_detection.launch)"/>
  <arg name="localization" default="ground_truth" doc="ground_truth (the mocks' tf) | camera (includes/camera.launch)"/>
  <arg name="camera" default="" doc="localization:=camera: the team's camera YAML"/>
  <arg name="robot_tags" default="" doc="localization:=camera: robot_tags this team's camera may see"/>
  <arg name="mock_robot_tags" default="" doc="localization:=camera, mock: robot_tags of every robot"/>
  <arg name="tags" default="" doc="localization:=camera: the run's tag list (tag sizes and mounts, generated from the scenario); empty: camera.launch's default"/>
  <arg name="kinect_pose" default="" doc="perception:=true: YAML with the team's kinect_pose (its calibration); empty: none given"/>
  <arg name="placed_kinect_pose" default="" doc="perception:=true, mock: YAML with the mounting generate_launch placed the mock Kinect at; empty: the mock mounts itself"/>

  <include file="$(find factory_bringup)/launch/includes/workspace.launch">
    <arg name="scenario" value="$(arg scenario)"/>
    <arg name="share" value="$(arg share)"/>
    <arg name="team" value="$(arg team)"/>
    <arg name="perception" value="$(arg perception)"/>
    <arg name="machine" value="$(arg machine)"/>
    <arg name="respawn" value="$(arg respawn)"/>
    <arg name="output" value="$(arg output)"/>
    <arg name="launch_prefix" value="$(arg launch_prefix)"/>
  </include>
  <include if="$(arg perception)" file="$(find factory_bringup)/launch/includes/obstacle_detection.launch">
    <arg name="scenario" value="$(arg scenario)"/>
    <arg name="share" value="$(arg share)"/>
    <arg name="team" value="$(arg team)"/>
    <arg name="hardware" value="$(arg hardware)"/>
    <arg name="kinect_pose" value="$(arg kinect_pose)"/>
    <arg name="placed_kinect_pose" value="$(arg placed_kinect_pose)"/>
    <arg name="machine" value="$(arg machine)"/>
    <arg name="respawn" value="$(arg respawn)"/>
    <arg name="output" value="$(arg output)"/>
    <arg name="launch_prefix" value="$(arg launch_prefix)"/>
  </include>

  <include if="$(eval localization == 'camera')" file="$(find factory_bringup)/launch/includes/camera.launch">
    <arg name="scenario" value="$(arg scenario)"/>
    <arg name="share" value="$(arg share)"/>
    <arg name="team" value="$(arg team)"/>
    <arg name="hardware" value="$(arg hardware)"/>
    <arg name="camera" value="$(arg camera)"/>
    <arg name="robot_tags" value="$(arg robot_tags)"/>
    <arg name="mock_robot_tags" value="$(eval mock_robot_tags or robot_tags)"/>
    <arg if="$(eval tags != '')" name="tags" value="$(arg tags)"/>
    <arg name="machine" value="$(arg machine)"/>
    <arg name="respawn" value="$(arg respawn)"/>
    <arg name="output" value="$(arg output)"/>
    <arg name="launch_prefix" value="$(arg launch_prefix)"/>
  </include>

  <group ns="$(arg team)">
    <node name="team_planner" clear_params="true" pkg="factory_planning" type="team_planner"
          machine="$(arg machine)" output="$(eval output or 'screen')" launch-prefix="$(arg launch_prefix)"
          respawn="$(arg respawn)" respawn_delay="2.0">
      <param if="$(eval share == '')" name="scenario_yaml"
             command="rosrun factory_planning cogfactory view $(arg scenario) --team $(arg team)"/>
      <param unless="$(eval share == '')" name="scenario_yaml" textfile="$(arg share)"/>
      <param name="jobs" value="$(arg jobs)"/>
      <rosparam command="load" file="$(find factory_config)/planning/team_planner.yaml"/>
    </node>
    <!-- One latched topic for every team's markers, so rviz needs one display. -->
    <node if="$(arg markers)" name="plan_markers" clear_params="true" pkg="factory_monitoring" type="plan_markers"
          machine="$(arg machine)" output="$(eval output or 'log')" launch-prefix="$(arg launch_prefix)"
          respawn="$(arg respawn)" respawn_delay="2.0">
      <param if="$(eval share == '')" name="scenario_yaml"
             command="rosrun factory_planning cogfactory view $(arg scenario) --team $(arg team)"/>
      <param unless="$(eval share == '')" name="scenario_yaml" textfile="$(arg share)"/>
      <remap from="markers" to="/factory/markers"/>
    </node>
    <node if="$(arg execute)" name="executor" clear_params="true" pkg="factory_execution" type="executor"
          machine="$(arg machine)" output="$(eval output or 'screen')" launch-prefix="$(arg launch_prefix)"
          respawn="$(arg respawn)" respawn_delay="2.0">
      <rosparam command="load" file="$(find factory_execution)/config/executor.yaml"/>
      <rosparam if="$(eval workspaces != '')" command="load" file="$(arg workspaces)"/>
      <param name="step_duration" value="$(arg step_duration)"/>
      <param name="team" value="$(arg team)"/>
      <!-- with cameras, the plan is checked against ar_localization's robot_poses -->
      <param if="$(eval localization == 'camera')" name="pose_source" value="robot_poses"/>
      <remap from="transfer_events" to="/transfer_events"/>
      <remap from="mediator_status" to="/mediator/status"/>
      <remap from="operator" to="/factory/operator"/>
      <remap from="report_broken" to="/mediator/report_broken"/>
    </node>
  </group>
</launch>
