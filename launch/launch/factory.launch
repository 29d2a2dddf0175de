<launch>
  <!-- The whole factory: every team of the scenario (team_launcher starts includes/team.launch
       once per team), the mediator, optionally a bag and rviz. Headless and on mock hardware by
       default:
         roslaunch factory_bringup factory.launch scenario:=FILE hardware:=mock|real
                   rviz:=true|false record:=true|false bag:=FILE.bag execute:=true|false
                   perception:=true|false -->
  <arg name="scenario" default="$(find factory_config)/scenarios/toy_factory.yaml"/>
  <arg name="hardware" default="mock"/>   <!-- mock | real: robot backends -->
  <arg name="rviz" default="false"/>      <!-- open rviz with config/rviz/factory.rviz -->
  <arg name="record" default="true"/>     <!-- write a bag of plans, statuses, tf, obstacles -->
  <arg name="bag" default=""/>            <!-- bag file; default ~/.ros/factory_<date>.bag -->
  <arg name="jobs" default="1"/>          <!-- planner worker processes per team -->
  <arg name="wait_for_teams" default="60.0"/>  <!-- [s] the mediator waits for every team -->
  <arg name="execute" default="true"/>    <!-- run the plan on the robots (false: plan only) -->
  <arg name="transport_delay" default="1.0"/>  <!-- [s] mock transport, pit stop to pit stop -->
  <arg name="perception" default="false"/>  <!-- Kinect obstacle detection per team (docs/perception.md) -->

  <!-- Record first, so the latched plans and statuses are all in the bag. -->
  <include if="$(arg record)" file="$(find factory_bringup)/launch/record.launch">
    <arg name="bag" value="$(arg bag)"/>
  </include>

  <!-- The scenario path is a command-line argument, not a parameter: no parameter holds the
       path of the full scenario (docs/security.md). -->
  <node name="team_launcher" clear_params="true" pkg="factory_bringup" type="team_launcher"
        output="screen" required="true" args="$(arg scenario)">
    <param name="hardware" value="$(arg hardware)"/>
    <param name="jobs" value="$(arg jobs)"/>
    <param name="execute" value="$(arg execute)"/>
    <param name="transport_delay" value="$(arg transport_delay)"/>
    <param name="perception" value="$(arg perception)"/>
  </node>

  <include file="$(find factory_bringup)/launch/includes/mediator.launch">
    <arg name="scenario" value="$(arg scenario)"/>
    <arg name="wait_for_teams" value="$(arg wait_for_teams)"/>
  </include>

  <node if="$(arg rviz)" name="rviz" clear_params="true" pkg="rviz" type="rviz"
        args="-d $(find factory_config)/rviz/factory.rviz"/>
</launch>
