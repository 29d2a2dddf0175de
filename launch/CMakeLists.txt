cmake_minimum_required(VERSION 3.10)
project(factory_bringup)
find_package(catkin REQUIRED)
catkin_python_setup()
catkin_package()

# Devel-space relays get the workspace's Python (the venv) as interpreter; the sources stay
# non-executable so rosrun finds exactly one program of each name.
catkin_install_python(PROGRAMS
  scripts/bench_ros_path
  scripts/generate_launch
  scripts/launch_guard
  scripts/put_obstacle
  scripts/wait_for_factory
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}
        PATTERN "generated" EXCLUDE)     # written by factory.launch at run time
install(PROGRAMS scripts/demo DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # ROS-free unit tests (pytest, no roscore): machines files, the generated launch file as
  # roslaunch's own loader reads it.
  catkin_run_tests_target(pytest unit pytest-unit.xml
    COMMAND "env PYTHONDONTWRITEBYTECODE=1 ${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test --junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-unit.xml"
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
endif()
