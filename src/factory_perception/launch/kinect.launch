<launch>
  <!-- A real Kinect v1 alone: kinect_node (libfreenect) publishing the registered depth as an
       organised PointCloud2 on /<team>/kinect/depth/points, its camera_info, and the static tf
       <team>/workspace -> <team>/kinect_link -> <team>/kinect_optical_frame from the mounting
       calibration.
         roslaunch factory_perception kinect.launch team:=team1 kinect_pose:=FILE.yaml -->
  <arg name="team" doc="team name, also the namespace"/>
  <arg name="kinect_pose"
       doc="the Kinect's mounting calibration, YAML (config/perception/kinect_pose_example.yaml); kinect_node refuses to start without one"/>
  <arg name="camera_info" default="$(find factory_config)/perception/kinect_depth.yaml"
       doc="the depth camera's intrinsics, YAML"/>
  <arg name="device" default="0" doc="libfreenect device index"/>
  <arg name="rate" default="30.0" doc="[Hz] publish at most this often"/>
  <arg name="machine" default="local" doc="roslaunch machine to run on; local (or empty): this computer"/>
  <arg name="respawn" default="false" doc="restart kinect_node when it dies"/>
  <arg name="output" default="screen" doc="screen | log (empty: screen)"/>
  <group ns="$(arg team)">
    <node name="kinect_node" pkg="factory_perception" type="kinect_node" clear_params="true"
          machine="$(eval '' if machine == 'local' else machine)" output="$(eval output or 'screen')" respawn="$(arg respawn)"
          respawn_delay="2.0">
      <param name="team" value="$(arg team)"/>
      <param name="device" value="$(arg device)"/>
      <param name="rate" value="$(arg rate)"/>
      <rosparam if="$(eval kinect_pose != '')" command="load" file="$(arg kinect_pose)"/>
      <rosparam command="load" file="$(arg camera_info)" ns="camera_info"/>
    </node>
  </group>
</launch>
