cmake_minimum_required(VERSION 3.10)
project(factory_drivers)

set(CMAKE_CXX_STANDARD 14)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS
  actionlib brics_actuator diagnostic_msgs factory_geometry factory_msgs geometry_msgs nav_msgs roscpp sensor_msgs
  std_msgs tf2 tf2_ros)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBUSB REQUIRED libusb-1.0)
find_package(yaml-cpp REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core
  CATKIN_DEPENDS actionlib brics_actuator diagnostic_msgs factory_geometry factory_msgs geometry_msgs nav_msgs
                 roscpp sensor_msgs std_msgs tf2 tf2_ros
  DEPENDS YAML_CPP
)
# libusb stays private to ${PROJECT_NAME}_core (transport.h hides it).

include_directories(include ${catkin_INCLUDE_DIRS} ${LIBUSB_INCLUDE_DIRS} ${YAML_CPP_INCLUDE_DIR})

# ROS-free core: task vocabulary, parameters, protocol, transports, kinematics, RobotDriver
# and backends. Links factory_geometry and yaml-cpp, no ROS library.
add_library(${PROJECT_NAME}_core
  src/driver_factory.cpp
  src/driver_io.cpp
  src/driver_settings.cpp
  src/mock_driver.cpp
  src/motion_controller.cpp
  src/nxt_brick.cpp
  src/nxt_driver.cpp
  src/nxt_protocol.cpp
  src/omni_kinematics.cpp
  src/params.cpp
  src/pose_estimator.cpp
  src/robot_driver.cpp
  src/serial_transport.cpp
  src/task.cpp
  src/usb_transport.cpp
  src/youbot_driver.cpp
)
target_link_libraries(${PROJECT_NAME}_core ${factory_geometry_LIBRARIES} ${YAML_CPP_LIBRARIES} ${LIBUSB_LIBRARIES})
target_compile_options(${PROJECT_NAME}_core PRIVATE -Wall -Wextra)

add_executable(driver_node src/driver_node.cpp)
add_dependencies(driver_node ${catkin_EXPORTED_TARGETS})
target_link_libraries(driver_node ${PROJECT_NAME}_core ${catkin_LIBRARIES})
target_compile_options(driver_node PRIVATE -Wall -Wextra)

install(TARGETS ${PROJECT_NAME}_core
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS driver_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  # Unit tests: no roscore.
  catkin_add_gtest(test_nxt_protocol test/test_nxt_protocol.cpp)
  target_link_libraries(test_nxt_protocol ${PROJECT_NAME}_core)
  catkin_add_gtest(test_kinematics test/test_kinematics.cpp)
  target_link_libraries(test_kinematics ${PROJECT_NAME}_core)
  catkin_add_gtest(test_transport test/test_transport.cpp)
  target_link_libraries(test_transport ${PROJECT_NAME}_core util)
  catkin_add_gtest(test_params test/test_params.cpp)
  target_link_libraries(test_params ${PROJECT_NAME}_core)
  catkin_add_gtest(test_drivers test/test_drivers.cpp)
  target_link_libraries(test_drivers ${PROJECT_NAME}_core util)

  # Integration: driver_node against the hardware mocks.
  catkin_install_python(PROGRAMS
    test/driver_params_test.py
    test/driver_task_test.py
    DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  add_rostest(test/youbot_driver.test DEPENDENCIES driver_node)
  add_rostest(test/nxt_driver.test DEPENDENCIES driver_node)
  add_rostest(test/nxt_faults.test DEPENDENCIES driver_node)
  add_rostest(test/youbot_faults.test DEPENDENCIES driver_node)
  add_rostest(test/driver_params.test DEPENDENCIES driver_node)
endif()
