<?xml version="1.0"?>
<package format="2">
  <name>factory_hardware_mocks</name>
  <version>0.1.0</version>
  <description>
    Hardware mocks of the cognitive factory that sit at the hardware boundary:
    mock_youbot (the standard youBot topics), mock_nxt_brick (a LEGO NXT
    answering direct commands on a pseudo-terminal; also runs without a
    roscore), mock_transport (carries lent robots between pit stops),
    mock_kinect (a Kinect v1's organised depth cloud of a team's floor,
    obstacles and robots, with its noise) and mock_overhead_camera (renders the
    robots' AprilTags like a team's overhead camera), each with fault injection
    from params.
  </description>
  <maintainer email="dev@cogfactory.example">Cognitive Factory developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <buildtool_depend>python3-setuptools</buildtool_depend>

  <depend>roscpp</depend>
  <depend>factory_perception</depend>
  <depend>camera_info_manager</depend>
  <depend>image_transport</depend>
  <depend>tf2</depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <depend>nav_msgs</depend>
  <depend>sensor_msgs</depend>
  <exec_depend>brics_actuator</exec_depend>
  <exec_depend>factory_msgs</exec_depend>
  <exec_depend>factory_planning</exec_depend>   <!-- Workspace (cell <-> map), plan_schema names -->
  <exec_depend>python3-numpy</exec_depend>
  <test_depend>python3-pytest</test_depend>
</package>
