<launch>
  <!-- Replays a factory bag for the operator, with the bag's clock (/use_sim_time):
         roslaunch factory_bringup replay.launch bag:=FILE.bag [rate:=2.0] [start:=30] [rviz:=false]
       rviz opens with the layout of the bag's teams (generated from its workspace frames, as
       config/rviz/factory.rviz is for the toy factory) and stays open after the bag ends.
       Headless-safe: without a display (no DISPLAY) rviz is off by default, and the launch ends
       when the bag is played, which suits checks such as `rostopic echo /mediator/plan`.
       Latched plans, statuses, markers and static tf come back latched. A missing or corrupt
       bag stops the launch with one line before anything starts. -->
  <arg name="bag" doc="bag file recorded by record.launch"/>
  <arg name="rate" default="1.0" doc="playback speed factor"/>
  <arg name="start" default="0.0" doc="[s] into the bag"/>
  <arg name="loop" default="false" doc="play the bag again and again"/>
  <arg name="rviz" default="$(eval optenv('DISPLAY', '') != '')" doc="open rviz (default: if there is a display)"/>
  <arg name="config" default="generated" doc="rviz config file; generated: a layout generated for the bag's teams"/>
  <arg name="launch_dir" default="$(eval optenv('ROS_HOME', env('HOME') + '/.ros') + '/cogfactory')"
       doc="where the generated rviz layout is written (kept a day)"/>
  <arg name="generated" default="$(arg launch_dir)/$(anon replay).rviz" doc="the generated rviz layout's file"/>
  <arg name="layout" value="$(eval generated if config in ('', 'generated') else config)"/>
  <!-- not empty and without the bag: roslaunch's ros-args listing evaluates it -->
  <arg name="play_args" value="$(eval '--clock --rate=' + str(rate) + ' --start=' + str(start) + (' --loop' if loop else ''))"/>

  <param name="use_sim_time" value="true"/>
  <!-- checks the bag and writes the rviz layout of its teams (kept a day) -->
  <param name="factory/rviz_config"
         command="rosrun factory_monitoring rviz_config --bag '$(arg bag)' --out '$(arg generated)' --prune"/>
  <node if="$(arg rviz)" name="factory_player" clear_params="true" pkg="rosbag" type="play" output="screen"
        args="$(arg play_args) '$(arg bag)'"/>
  <node unless="$(arg rviz)" name="factory_player" clear_params="true" pkg="rosbag" type="play" output="screen"
        required="true" args="$(arg play_args) '$(arg bag)'"/>
  <!-- the bag keeps the AR views as JPEG; rviz shows raw images -->
  <node if="$(arg rviz)" name="ar_view_decompress" clear_params="true" pkg="factory_monitoring"
        type="ar_view_decompress"/>
  <node if="$(arg rviz)" name="rviz" clear_params="true" pkg="rviz" type="rviz"
        args="-d '$(arg layout)'"/>
</launch>
