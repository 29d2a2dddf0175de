<launch>
  <!-- The run's end (docs/reliability.md): the factory watchdog follows every team and the
       mediator and publishes how the run ended on /factory/run (factory_msgs/RunVerdict,
       latched: completed | stopped | fatal | aborted, with its cause, the team, step and robots
       concerned, and a line naming what failed, where and when). On a
       stall or a fatal fault it exits, and being the one `required` node it stops the launch,
       so the recorder closes the bag. The launch guard stops every process of the launch when
       roslaunch itself is killed (SIGKILL), so none is left behind. Both run where roslaunch
       runs. The watchdog also serves the operator's commands on /factory/command
       (factory_msgs/OperatorCommand: pause, resume, abort) and latches what was asked on
       /factory/operator (factory_msgs/OperatorState), which every executor follows. -->
  <arg name="stall_timeout" default="600.0" doc="[s] no progress of any team: stop"/>
  <arg name="coordination_timeout" default="1800.0" doc="[s] the mediator not done: stop"/>
  <arg name="failed_grace" default="30.0" doc="[s] a team failed and not recovered: stop"/>
  <arg name="stop_when_completed" default="false" doc="end the launch once every team is done"/>
  <node name="factory_watchdog" clear_params="true" pkg="factory_monitoring" type="factory_watchdog"
        output="screen" required="true">
    <param name="stall_timeout" value="$(arg stall_timeout)"/>
    <param name="coordination_timeout" value="$(arg coordination_timeout)"/>
    <param name="failed_grace" value="$(arg failed_grace)"/>
    <param name="stop_when_completed" value="$(arg stop_when_completed)"/>
    <remap from="run" to="/factory/run"/>
    <remap from="command" to="/factory/command"/>
    <remap from="operator" to="/factory/operator"/>
  </node>
  <node name="launch_guard" clear_params="true" pkg="factory_bringup" type="launch_guard"
        output="log"/>
</launch>
