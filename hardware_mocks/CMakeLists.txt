cmake_minimum_required(VERSION 3.10)
project(factory_hardware_mocks)

set(CMAKE_CXX_STANDARD 14)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS
  camera_info_manager factory_perception image_transport nav_msgs roscpp sensor_msgs tf2)
catkin_python_setup()
catkin_package(CATKIN_DEPENDS nav_msgs roscpp sensor_msgs)

include_directories(${catkin_INCLUDE_DIRS})

# The overhead camera mock renders with factory_perception's synthetic camera (real tag
# bitmaps from libapriltag's family data), so it is C++.
add_executable(mock_overhead_camera src/mock_overhead_camera.cpp)
target_link_libraries(mock_overhead_camera ${catkin_LIBRARIES})
target_compile_options(mock_overhead_camera PRIVATE -Wall -Wextra)
install(TARGETS mock_overhead_camera RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# Source files are not executable; these relays run them with the
# workspace's Python, so rosrun finds exactly one program each.
catkin_install_python(PROGRAMS
  nodes/mock_kinect
  nodes/mock_nxt_brick
  nodes/mock_youbot
  nodes/mock_transport
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

install(DIRECTORY config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # ROS-free unit tests of the mocks' cores (pytest, no roscore).
  catkin_run_tests_target(pytest unit pytest-unit.xml
    COMMAND "env PYTHONDONTWRITEBYTECODE=1 ${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test --junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-unit.xml"
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
endif()
