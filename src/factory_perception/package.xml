<?xml version="1.0"?>
<package format="2">
  <name>factory_perception</name>
  <version>0.1.0</version>
  <description>
    Perception of the cognitive factory: the Kinect/PCL obstacle detector that feeds the
    team planners (PRE), AprilTag localisation of the robots from an overhead camera with
    the operator's augmented view, the real sensor nodes (kinect_node via libfreenect,
    camera_node via OpenCV) and offline tools (detect_obstacles, detect_tags,
    calibrate_camera). The logic lives in ROS-free libraries under thin nodes.
  </description>
  <maintainer email="dev@cogfactory.example">Cognitive Factory developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>roscpp</depend>
  <depend>factory_msgs</depend>
  <depend>factory_geometry</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>std_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <!-- obstacle detection -->
  <depend>pcl_conversions</depend>
  <depend>libpcl-all-dev</depend>
  <depend>libfreenect</depend>
  <depend>yaml-cpp</depend>
  <!-- AprilTag localisation -->
  <depend>apriltag</depend>
  <depend>cv_bridge</depend>
  <depend>image_transport</depend>
  <depend>camera_info_manager</depend>
  <depend>camera_calibration_parsers</depend>
  <depend>libopencv-dev</depend>

  <exec_depend>factory_config</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-opencv</test_depend>
</package>
