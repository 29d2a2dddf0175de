<launch>
  <!-- Records everything the factory report and a replay need: the record list of
       factory_monitoring (topics.py, one list in one place: the global plan and the mediator's
       status, transfer events, each team's plans, obstacles, execution status and
       localisation, the rviz markers, tf, the static tf, warnings and diagnostics). Topics are
       matched by regex, so new teams are covered without edits. The recorder is rosbag's own
       (factory_recorder execs `rosbag record`): stopping the launch with Ctrl-C closes the bag. -->
  <arg name="bag" default="$(eval optenv('ROS_HOME', env('HOME') + '/.ros'))"
       doc="bag file (overwritten), or a directory for a new factory_DATE.bag in it"/>
  <arg name="topics" default="list"
       doc="a regex of the topics to record; list: the factory's record list (factory_monitoring topics.py)"/>
  <arg name="topics_option" value="$(eval '--topics=' + ('' if topics == 'list' else topics))"/>
  <node name="factory_recorder" clear_params="true" pkg="factory_monitoring" type="factory_recorder"
        output="log" args="--bag '$(arg bag)' '$(arg topics_option)'"/>
</launch>
