<launch>
  <!-- Records everything the factory report and a replay need: the record list of
       factory_monitoring (topics.py, one list in one place: the global plan and the mediator's
       status, transfer events, each team's plans, obstacles, execution status and
       localisation, the rviz markers, tf, the static tf, warnings and diagnostics). Topics are
       matched by regex, so new teams are covered without edits. The recorder is rosbag's own
       (factory_recorder execs `rosbag record`): stopping the launch with Ctrl-C closes the bag. -->
  <arg name="bag" default=""/>      <!-- bag file (overwritten); empty: ~/.ros/factory_<date>.bag -->
  <arg name="topics" default=""/>   <!-- a regex instead of the record list -->
  <node name="factory_recorder" clear_params="true" pkg="factory_monitoring" type="factory_recorder"
        output="log" args="--bag '$(arg bag)' --topics '$(arg topics)'"/>
</launch>
