<launch>
  <!-- The whole factory of a scenario, headless and on mock hardware by default:
         roslaunch factory_bringup factory.launch scenario:=FILE [ARG:=VALUE ...]
       roslaunch's ros-args option lists the args with their defaults and docs (docs/operator.md).
       roslaunch has no loops, so while it parses this file `generate_launch` writes the
       scenario's own launch file (every team's nodes, every robot's driver and mock, the
       transport, the mediator; each on its computer when machines:=FILE says so) into
       launch_dir, named after the scenario and machines files, and it is included below with
       the options as its args. roslaunch's own listings of nodes and parameters and
       roslaunch-check therefore see every node. A bad scenario, machines file or option stops
       roslaunch with one line before anything starts. -->
  <arg name="scenario" default="$(find factory_config)/scenarios/toy_factory.yaml"
       doc="scenario YAML file (docs/scenario.md); give an absolute path"/>
  <arg name="machines" default="local"
       doc="machines file, YAML: team or mediator -&gt; {host, user, env-loader} (docs/operator.md section 3); local: everything on this computer"/>
  <arg name="hardware" default="mock" doc="mock | real: robot backends"/>
  <arg name="rviz" default="false" doc="open rviz with the scenario's layout"/>
  <arg name="record" default="true" doc="write a bag of everything the report and a replay need"/>
  <arg name="bag" default="$(eval optenv('ROS_HOME', env('HOME') + '/.ros'))"
       doc="bag file (overwritten), or a directory for a new factory_DATE.bag in it"/>
  <arg name="jobs" default="1" doc="planner worker processes per team"/>
  <arg name="wait_for_teams" default="60.0" doc="[s] the mediator waits this long for every team"/>
  <arg name="execute" default="true" doc="run the plan on the robots (false: plan only)"/>
  <arg name="transport_delay" default="1.0" doc="[s] mock transport, pit stop to pit stop"/>
  <arg name="perception" default="false"
       doc="Kinect obstacle detection per team, a mock Kinect on mock hardware (docs/perception.md)"/>
  <arg name="respawn" default="true"
       doc="restart nodes that die (planners, executors, workspace publishers, markers, drivers, mediator, transport, perception nodes, cameras; not the robot mocks)"/>
  <arg name="output" default="own" doc="screen | log for every node; own: each node's own"/>
  <arg name="launch_prefix" default="none"
       doc="put before every factory node's command, e.g. nice -n 5; none: nothing"/>
  <arg name="localization" default="ground_truth"
       doc="who publishes tf map -&gt; ROBOT/base_link: ground_truth (the mocks; nothing on real hardware, the drivers run on odometry) | camera (each team's overhead camera and ar_localization; docs/perception.md); /factory/robot_tf says which"/>
  <arg name="cameras" default="placed"
       doc="with localization:=camera, the cameras file, YAML: team -&gt; camera_pose, camera_info_url, device (config/perception/cameras_example.yaml); placed: a mock camera above each workspace (refused on real hardware)"/>
  <arg name="stall_timeout" default="600.0" doc="[s] watchdog: no progress of any team this long, stop the factory"/>
  <arg name="failed_grace" default="30.0" doc="[s] watchdog: a team failed and stayed failed this long, stop the factory"/>
  <arg name="stop_when_completed" default="false" doc="end the launch once every team is done"/>
  <!-- Where the generated launch file goes: outside the source tree, a directory per
       scenario, machines and cameras file (docs/decisions.md); roslaunch-check finds it
       there again. -->
  <arg name="launch_dir" default="$(eval optenv('ROS_HOME', env('HOME') + '/.ros') + '/cogfactory/launch')"
       doc="where the generated launch file of the scenario is written (default: ROS_HOME/cogfactory/launch)"/>
  <!-- local and placed (or empty) as generate_launch takes them: no file -->
  <arg name="machines_option" value="$(eval '--machines=' + ('' if machines == 'local' else machines))"/>
  <arg name="cameras_option" value="$(eval '--cameras=' + ('' if cameras == 'placed' else cameras))"/>
  <arg name="generated_name" value="$(eval 'factory' + (scenario + ('@' + machines if machines not in ('', 'local') else '') + ('@' + cameras if cameras not in ('', 'placed') else '')).replace('/', '_').replace('.', '_')[-110:])"/>
  <arg name="generated" value="$(arg launch_dir)/$(arg generated_name)"/>

  <!-- Record first, so early statuses are in the bag as well as the latched plans. -->
  <include if="$(arg record)" file="$(find factory_bringup)/launch/record.launch">
    <arg name="bag" value="$(arg bag)"/>
  </include>

  <include file="$(find factory_bringup)/launch/includes/watchdog.launch">
    <arg name="stall_timeout" value="$(arg stall_timeout)"/>
    <arg name="failed_grace" value="$(arg failed_grace)"/>
    <arg name="stop_when_completed" value="$(arg stop_when_completed)"/>
  </include>

  <!-- the value is the factory's name and teams; the scenario's path is in the command only -->
  <param name="factory/generated"
         command="rosrun factory_bringup generate_launch '$(arg scenario)' --out '$(arg generated)'
                  '$(arg machines_option)' '$(arg cameras_option)' --prune"/>
  <include file="$(arg generated)/generated.launch">
    <arg name="hardware" value="$(arg hardware)"/>
    <arg name="jobs" value="$(arg jobs)"/>
    <arg name="execute" value="$(arg execute)"/>
    <arg name="transport_delay" value="$(arg transport_delay)"/>
    <arg name="perception" value="$(arg perception)"/>
    <arg name="wait_for_teams" value="$(arg wait_for_teams)"/>
    <arg name="respawn" value="$(arg respawn)"/>
    <arg name="output" value="$(eval '' if output == 'own' else output)"/>
    <arg name="launch_prefix" value="$(eval '' if launch_prefix == 'none' else launch_prefix)"/>
    <arg name="localization" value="$(arg localization)"/>
  </include>

  <node if="$(arg rviz)" name="rviz" clear_params="true" pkg="rviz" type="rviz"
        args="-d $(arg generated)/factory.rviz"/>
</launch>
