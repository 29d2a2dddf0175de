<launch>
  <!-- One robot of a team: its driver (<robot>/driver serving <robot>/execute) and, on mock
       hardware, the mock it drives. The generated factory launch file includes this once per
       robot of the scenario, on its team's machine.
         kind:     the robot's `hardware:` in the scenario: youbot | nxt | mock
         hardware: mock (hardware mocks: mock_youbot for youbot and mock robots, mock_nxt_brick
                   on a pty for nxt robots; the real driver code talks to them) | real
                   (the real robot's interface; a `mock` robot gets the in-process MockDriver) -->
  <arg name="robot" doc="robot name, also the namespace"/>
  <arg name="team" doc="the team it starts in"/>
  <arg name="kind" default="mock" doc="youbot | nxt | mock"/>
  <arg name="mock_as" default="youbot" doc="youbot | nxt: the hardware mock a mock robot drives on hardware:=mock, one that can do its type's actions (a charger: nxt)"/>
  <arg name="hardware" default="mock" doc="mock | real"/>
  <arg name="initial_pose" doc="[x, y, yaw] in map: the centre of its start cell"/>
  <arg name="workspaces" doc="generated workspaces.yaml (every team's geometry)"/>
  <arg name="link" default="/tmp/cogfactory_$(arg robot)_nxt" doc="mock NXT: pty symlink"/>
  <arg name="machine" default="" doc="roslaunch &lt;machine&gt; of the team; empty: local"/>
  <arg name="respawn" default="false" doc="restart the driver when it dies (mocks stand for hardware: never)"/>
  <arg name="output" default="" doc="screen | log for every node; empty: log"/>
  <arg name="launch_prefix" default="" doc="prefixed to the driver"/>
  <arg name="localization" default="ground_truth" doc="ground_truth: the mock publishes tf map -&gt; &lt;robot&gt;/base_link; camera: ar_localization does (the mock's tf is off, so there is one source of it)"/>
  <arg name="mock_tf" value="$(eval localization == 'ground_truth')"/>
  <arg name="pit_stop_slot" default="[0.0, 0.0]" doc="[m] its own spot in a shared pit stop (pit stop frame)"/>

  <!-- driver backend: on mock hardware youbot or nxt (a mock robot drives the mock mock_as) -->
  <arg name="backend" value="$(eval ((mock_as if kind == 'mock' else kind) if hardware == 'mock' else kind))"/>

  <group ns="$(arg robot)">
    <node if="$(eval hardware == 'mock' and backend == 'youbot')" pkg="factory_hardware_mocks" type="mock_youbot"
          name="mock_youbot" clear_params="true" machine="$(arg machine)" output="$(eval output or 'log')">
      <rosparam command="load" file="$(find factory_hardware_mocks)/config/mock_youbot.yaml"/>
      <param name="publish_tf" value="$(arg mock_tf)"/>   <!-- ground truth stands in for localisation -->
      <param name="rate" value="25.0"/>
      <param name="joint_speed" value="3.0"/>
      <rosparam param="initial_pose" subst_value="true">$(arg initial_pose)</rosparam>
    </node>
    <node if="$(eval hardware == 'mock' and backend == 'nxt')" pkg="factory_hardware_mocks" type="mock_nxt_brick"
          name="mock_nxt_brick" clear_params="true" machine="$(arg machine)" output="$(eval output or 'log')">
      <rosparam command="load" file="$(find factory_hardware_mocks)/config/mock_nxt_brick.yaml"/>
      <param name="link" value="$(arg link)"/>
      <param name="publish_tf" value="$(arg mock_tf)"/>
      <param name="rate" value="25.0"/>
      <rosparam param="initial_pose" subst_value="true">$(arg initial_pose)</rosparam>
    </node>
    <node pkg="factory_drivers" type="driver_node" name="driver" clear_params="true"
          machine="$(arg machine)" output="$(eval output or 'log')" launch-prefix="$(arg launch_prefix)"
          respawn="$(arg respawn)" respawn_delay="2.0">
      <rosparam command="load" file="$(find factory_drivers)/config/driver_common.yaml"/>
      <rosparam command="load" file="$(arg workspaces)"/>
      <rosparam command="load" file="$(find factory_drivers)/config/$(arg backend).yaml"/>
      <param name="hardware" value="$(arg backend)"/>
      <param name="team" value="$(arg team)"/>
      <rosparam param="pit_stop_slot" subst_value="true">$(arg pit_stop_slot)</rosparam>
      <rosparam param="initial_pose" subst_value="true">$(arg initial_pose)</rosparam>
      <param if="$(eval hardware == 'mock' and backend == 'nxt')" name="nxt/device" value="$(arg link)"/>
    </node>
  </group>
</launch>
