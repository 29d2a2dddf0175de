cmake_minimum_required(VERSION 3.10)
project(factory_perception)

set(CMAKE_CXX_STANDARD 14)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS
  camera_info_manager cv_bridge diagnostic_msgs factory_geometry factory_msgs geometry_msgs
  image_transport nav_msgs pcl_conversions roscpp sensor_msgs std_msgs tf2 tf2_ros
  visualization_msgs)

catkin_package(
  INCLUDE_DIRS include
  CATKIN_DEPENDS factory_geometry factory_msgs geometry_msgs nav_msgs roscpp sensor_msgs std_msgs
)

include_directories(include ${catkin_INCLUDE_DIRS})

# =========================================================== obstacle detection (Kinect, PCL)
# PCL headers compile slowly: PCL stays in few translation units.

# =========================================================== AprilTag localisation (OpenCV)

install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
