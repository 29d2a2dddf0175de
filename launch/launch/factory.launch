<launch>
  <!-- The whole factory of a scenario, headless and on mock hardware by default:
         roslaunch factory_bringup factory.launch scenario:=FILE [machines:=FILE]
                   hardware:=mock|real rviz:=true|false record:=true|false bag:=FILE.bag
                   execute:=true|false perception:=true|false respawn:=true|false
                   output:=screen|log launch_prefix:=...
                   localization:=ground_truth|camera [cameras:=FILE]
       roslaunch has no loops, so while it parses this file `generate_launch` writes the
       scenario's own launch file (every team's nodes, every robot's driver and mock, the
       transport, the mediator; each on its computer when machines:=FILE says so) into
       launch_dir, named after the scenario and machines files, and it is included below with
       the options as its args. roslaunch's own listings of nodes and parameters and
       roslaunch-check therefore see every node. A bad scenario, machines file or option stops
       roslaunch with one line before anything starts. -->
  <arg name="scenario" default="$(find factory_config)/scenarios/toy_factory.yaml"/>
  <arg name="machines" default=""/>       <!-- YAML: team or mediator -> {host, user, env-loader}; empty: all local -->
  <arg name="hardware" default="mock"/>   <!-- mock | real: robot backends -->
  <arg name="rviz" default="false"/>      <!-- open rviz with the scenario's layout (config/rviz/factory.rviz for the toy factory) -->
  <arg name="record" default="true"/>     <!-- write a bag of everything the report and a replay need -->
  <arg name="bag" default=""/>            <!-- bag file; default ~/.ros/factory_<date>.bag -->
  <arg name="jobs" default="1"/>          <!-- planner worker processes per team -->
  <arg name="wait_for_teams" default="60.0"/>  <!-- [s] the mediator waits for every team -->
  <arg name="execute" default="true"/>    <!-- run the plan on the robots (false: plan only) -->
  <arg name="transport_delay" default="1.0"/>  <!-- [s] mock transport, pit stop to pit stop -->
  <arg name="perception" default="false"/>  <!-- Kinect obstacle detection per team (docs/perception.md) -->
  <arg name="respawn" default="true"/>    <!-- restart nodes that die (planners, executors, workspace publishers, markers, drivers, mediator, transport, kinect_node; not robot mocks) -->
  <arg name="output" default=""/>         <!-- screen | log for every node; empty: each node's own -->
  <arg name="launch_prefix" default=""/>  <!-- prefixed to every factory node, e.g. "nice -n 5" -->
  <!-- Who publishes tf map -> <robot>/base_link: ground_truth = the mocks (nothing on real
       hardware: the drivers run on odometry); camera = each team's overhead camera and
       ar_localization (the mocks' tf off, the executors on robot_poses; docs/perception.md).
       /factory/robot_tf says which. -->
  <arg name="localization" default="ground_truth"/>
  <arg name="cameras" default=""/>        <!-- YAML: team -> camera_pose, camera_info_url, device; empty: mock cameras placed above each workspace (required on real hardware) -->
  <arg name="stall_timeout" default="600.0"/>  <!-- [s] watchdog: no progress of any team, stop -->
  <arg name="failed_grace" default="30.0"/>    <!-- [s] watchdog: a team failed and stayed failed, stop -->
  <arg name="stop_when_completed" default="false"/>  <!-- end the launch once every team is done -->
  <!-- Where the generated launch file goes: in this package, so roslaunch-check finds it
       (launch/generated is ignored by git); a directory per scenario and machines file. -->
  <arg name="launch_dir" default="$(find factory_bringup)/launch/generated"/>
  <arg name="generated_name" value="$(eval 'factory' + (scenario + ('@' + machines if machines else '') + ('@' + cameras if cameras else '')).replace('/', '_').replace('.', '_')[-110:])"/>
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
                  --machines '$(arg machines)' --cameras '$(arg cameras)' --prune"/>
  <include file="$(arg generated)/generated.launch">
    <arg name="hardware" value="$(arg hardware)"/>
    <arg name="jobs" value="$(arg jobs)"/>
    <arg name="execute" value="$(arg execute)"/>
    <arg name="transport_delay" value="$(arg transport_delay)"/>
    <arg name="perception" value="$(arg perception)"/>
    <arg name="wait_for_teams" value="$(arg wait_for_teams)"/>
    <arg name="respawn" value="$(arg respawn)"/>
    <arg name="output" value="$(arg output)"/>
    <arg name="launch_prefix" value="$(arg launch_prefix)"/>
    <arg name="localization" value="$(arg localization)"/>
  </include>

  <node if="$(arg rviz)" name="rviz" clear_params="true" pkg="rviz" type="rviz"
        args="-d $(arg generated)/factory.rviz"/>
</launch>
