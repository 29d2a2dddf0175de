<launch>
  <!-- Records what the factory report and a replay need. Topics are matched by a regex so new
       teams (and, later, execution status and robot poses) are covered without editing this:
       mediator plan/status, each team's plan, obstacles (grid and markers), execution status and robot poses, the
       rviz markers, tf and the static tf. -->
  <arg name="bag" default=""/>   <!-- bag file; empty: ~/.ros/factory_<date>.bag -->
  <arg name="topics" default="/mediator/(plan|status)|/[a-z][a-z0-9_]*/(plan|obstacles|obstacle_grid|obstacle_markers|execution/status|robot_poses)|/factory/markers|/tf|/tf_static|/rosout_agg"/>
  <!-- -O FILE, or -o factory: rosbag adds the date; relative paths are in ~/.ros. -->
  <arg name="output" value="$(eval ('-O ' + arg('bag')) if arg('bag') else '-o factory')"/>
  <node name="factory_recorder" clear_params="true" pkg="rosbag" type="record" output="log"
        args="$(arg output) --regex '$(arg topics)'"/>
</launch>
