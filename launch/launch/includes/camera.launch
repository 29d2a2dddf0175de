<launch>
  <!-- One team's overhead camera and its AprilTag localisation, in namespace /<team>
       (team.launch includes it with localization:=camera):
         hardware:=mock  overhead_camera/mock_overhead_camera renders every robot's tag at its
                         ground truth through the team's calibrated camera
         hardware:=real  overhead_camera/camera_node reads the team's camera device
       Both publish overhead_camera/image_raw + camera_info; ar_localization publishes tf
       map -> <robot>/base_link (the only source of it: the mocks' tf is off), robot_poses,
       tag_detections, ar_view and ar_view_throttled, and the static tf of the camera. -->
  <arg name="scenario" doc="scenario YAML file"/>
  <arg name="share" default="" doc="the team's share of the scenario as a file (generate_launch writes it beside the generated launch file); empty: `cogfactory view` at parse time"/>
  <arg name="team" doc="team name, also the namespace"/>
  <arg name="camera" doc="the team's camera YAML: camera_pose, camera_info_url (+ device, width, height, fps)"/>
  <arg name="robot_tags" doc="YAML robot_tags: {robot: tag} of the robots this camera may see"/>
  <arg name="hardware" default="mock" doc="mock | real"/>
  <arg name="tags" default="$(find factory_config)/perception/tags.yaml" doc="tag sizes and mounts; factory.launch gives the run's own, generated from the scenario's tags and config/perception/tag_mounts.yaml"/>
  <arg name="params" default="$(find factory_config)/perception/ar_localization.yaml" doc="ar_localization's parameters, YAML"/>
  <arg name="mock_params" default="$(find factory_hardware_mocks)/config/mock_overhead_camera.yaml" doc="the mock camera's parameters, YAML"/>
  <arg name="seed" default="1" doc="mock camera: floor texture and noise"/>
  <arg name="camera_faults" default="{}" doc="mock camera fault injection, e.g. {publish_camera_info: false}"/>
  <arg name="mock_robot_tags" default="$(arg robot_tags)" doc="the robots the mock draws: every robot of the floor"/>
  <arg name="machine" default="" doc="roslaunch &lt;machine&gt; of the team; empty: local"/>
  <arg name="respawn" default="false" doc="restart the camera (camera_node, or the mock that stands for it and reads only its params) and ar_localization when they die (2 s later); ar_localization deletes its share of the scenario from the parameter server once read and keeps it in its run store, where the restarted node finds it (docs/reliability.md). No node here is `required`"/>
  <arg name="output" default="" doc="screen | log for every node; empty: each node's own"/>
  <arg name="launch_prefix" default="" doc="put before every node's command, e.g. nice -n 5"/>

  <group ns="$(arg team)">
    <group ns="overhead_camera">
      <node if="$(eval hardware == 'mock')" pkg="factory_hardware_mocks" type="mock_overhead_camera"
            name="mock_overhead_camera" clear_params="true" machine="$(arg machine)"
            output="$(eval output or 'log')" respawn="$(arg respawn)" respawn_delay="2.0">
        <rosparam command="load" file="$(arg mock_params)"/>
        <rosparam command="load" file="$(arg camera)"/>
        <rosparam command="load" file="$(arg mock_robot_tags)"/>
        <param name="tags_file" value="$(arg tags)"/>
        <param name="frame_id" value="$(arg team)/overhead_camera_optical"/>
        <param name="seed" value="$(arg seed)"/>
        <rosparam subst_value="true">$(arg camera_faults)</rosparam>
      </node>
      <node if="$(eval hardware == 'real')" pkg="factory_perception" type="camera_node"
            name="camera_node" clear_params="true" machine="$(arg machine)"
            output="$(eval output or 'log')" launch-prefix="$(arg launch_prefix)"
            respawn="$(arg respawn)" respawn_delay="2.0">
        <rosparam command="load" file="$(arg camera)"/>
        <param name="frame_id" value="$(arg team)/overhead_camera_optical"/>
      </node>
    </group>
    <node pkg="factory_perception" type="ar_localization" name="ar_localization" clear_params="true"
          machine="$(arg machine)" output="$(eval output or 'screen')" launch-prefix="$(arg launch_prefix)"
          respawn="$(arg respawn)" respawn_delay="2.0">
      <rosparam command="load" file="$(arg params)"/>
      <rosparam command="load" file="$(arg camera)"/>
      <rosparam command="load" file="$(arg robot_tags)"/>
      <param name="tags_file" value="$(arg tags)"/>
      <param if="$(eval share == '')" name="scenario_yaml"
             command="rosrun factory_planning cogfactory view $(arg scenario) --team $(arg team)"/>
      <param unless="$(eval share == '')" name="scenario_yaml" textfile="$(arg share)"/>
      <remap from="transfer_events" to="/transfer_events"/>
    </node>
  </group>
</launch>
