<launch>
  <!-- One team's Kinect obstacle detection (issue 11, docs/perception.md): the Kinect
       (hardware:=mock: mock_kinect renders the floor, obstacles and robots; hardware:=real:
       kinect_node via libfreenect) and <team>/obstacle_detector, which publishes the latched
       `obstacles` the team's planner and executor take (scenario + perceived cells),
       `obstacle_grid` and `obstacle_markers`. With it, workspace_publisher's static obstacles
       move to `static_obstacles` (team.launch), so `obstacles` has one publisher. -->
  <arg name="scenario" doc="scenario YAML file"/>
  <arg name="share" default="" doc="the team's share of the scenario as a file (generate_launch writes it beside the generated launch file); empty: `cogfactory view` at parse time"/>
  <arg name="team" doc="team name, also the namespace"/>
  <arg name="hardware" default="mock" doc="mock | real"/>
  <arg name="kinect_pose" default="" doc="mounting calibration of this team's Kinect; empty: mock_kinect mounts itself where it sees the whole grid (a real Kinect needs one)"/>
  <arg name="placed_kinect_pose" default="" doc="hardware:=mock without kinect_pose: the mounting generate_launch placed the mock at; empty: mock_kinect mounts itself where it sees the whole grid"/>
  <arg name="camera_info" default="$(find factory_config)/perception/kinect_depth.yaml" doc="the depth camera's intrinsics, YAML"/>
  <arg name="robot_pose_source" default="tf" doc="tf | robot_poses | ground_truth | none"/>
  <arg name="rate" default="10.0" doc="[Hz] mock Kinect frames"/>
  <arg name="seed" default="1" doc="mock Kinect noise seed"/>
  <arg name="machine" default="" doc="roslaunch &lt;machine&gt; of the team; empty: local"/>
  <arg name="respawn" default="false" doc="restart kinect_node and the obstacle detector when they die (2 s later): the detector deletes its share of the scenario from the parameter server once read and keeps it in its run store, where the restarted detector finds it (docs/reliability.md); its perceived map is rebuilt from the next clouds. mock_kinect too: it keeps nothing but the obstacles added at run time through its services"/>
  <arg name="output" default="" doc="screen | log for every node; empty: each node's own"/>
  <arg name="launch_prefix" default="" doc="put before every node's command, e.g. nice -n 5"/>

  <group ns="$(arg team)">
    <!-- niced: the mock renders what a real Kinect computes on its own hardware, so on a shared
         computer it must not take CPU from the planners (docs/benchmarks.md) -->
    <node if="$(eval hardware == 'mock')" name="mock_kinect" pkg="factory_hardware_mocks" type="mock_kinect"
          clear_params="true" machine="$(arg machine)" output="$(eval output or 'log')"
          launch-prefix="nice -n 10 $(arg launch_prefix)" respawn="$(arg respawn)" respawn_delay="2.0">
      <rosparam command="load" file="$(find factory_hardware_mocks)/config/mock_kinect.yaml"/>
      <rosparam command="load" file="$(arg camera_info)" ns="camera_info"/>
      <rosparam if="$(eval kinect_pose != '')" command="load" file="$(arg kinect_pose)"/>
      <rosparam if="$(eval kinect_pose == '' and placed_kinect_pose != '')" command="load"
                file="$(arg placed_kinect_pose)"/>
      <param if="$(eval share == '')" name="scenario_yaml"
             command="rosrun factory_planning cogfactory view $(arg scenario) --team $(arg team)"/>
      <param unless="$(eval share == '')" name="scenario_yaml" textfile="$(arg share)"/>
      <param name="rate" value="$(arg rate)"/>
      <param name="seed" value="$(arg seed)"/>
    </node>
  </group>
  <include if="$(eval hardware == 'real')" file="$(find factory_perception)/launch/kinect.launch">
    <arg name="team" value="$(arg team)"/>
    <arg name="kinect_pose" value="$(arg kinect_pose)"/>
    <arg name="camera_info" value="$(arg camera_info)"/>
    <arg name="machine" value="$(arg machine)"/>
    <arg name="respawn" value="$(arg respawn)"/>
    <arg name="output" value="$(arg output)"/>
  </include>

  <group ns="$(arg team)">
    <node name="obstacle_detector" pkg="factory_perception" type="obstacle_detector" clear_params="true"
          machine="$(arg machine)" output="$(eval output or 'screen')" launch-prefix="$(arg launch_prefix)"
          respawn="$(arg respawn)" respawn_delay="2.0">
      <rosparam command="load" file="$(find factory_perception)/config/obstacle_detector.yaml"/>
      <param if="$(eval share == '')" name="scenario_yaml"
             command="rosrun factory_planning cogfactory view $(arg scenario) --team $(arg team)"/>
      <param unless="$(eval share == '')" name="scenario_yaml" textfile="$(arg share)"/>
      <param name="robot_pose_source" value="$(arg robot_pose_source)"/>
      <remap from="diagnostics" to="/diagnostics"/>
      <remap from="transfer_events" to="/transfer_events"/>
    </node>
  </group>
</launch>
