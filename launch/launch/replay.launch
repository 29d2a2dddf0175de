<launch>
  <!-- Replays a factory bag for the operator:
         roslaunch factory_bringup replay.launch bag:=FILE.bag [rviz:=false] [rate:=2.0]
       With rviz (package rviz) the replay runs once and rviz stays open; headless (rviz:=false)
       the launch ends when the bag is played. Latched plans, statuses and static tf come back
       latched, so late subscribers see them. -->
  <arg name="bag"/>                     <!-- bag file recorded by record.launch -->
  <arg name="rviz" default="true"/>     <!-- false: play only, e.g. for `rostopic echo` -->
  <arg name="rate" default="1.0"/>      <!-- playback speed factor -->
  <arg name="loop" default="false"/>    <!-- play the bag again and again -->
  <arg name="loop_flag" value="$(eval '--loop' if arg('loop') else '')"/>
  <arg name="play_args" value="--clock --rate=$(arg rate) $(arg loop_flag) $(arg bag)"/>

  <param name="use_sim_time" value="true"/>
  <node if="$(arg rviz)" name="factory_player" clear_params="true" pkg="rosbag" type="play" output="screen"
        args="$(arg play_args)"/>
  <node unless="$(arg rviz)" name="factory_player" clear_params="true" pkg="rosbag" type="play" output="screen"
        required="true" args="$(arg play_args)"/>
  <node if="$(arg rviz)" name="rviz" clear_params="true" pkg="rviz" type="rviz"
        args="-d $(find factory_config)/rviz/factory.rviz"/>
</launch>
