cmake_minimum_required(VERSION 3.10)
project(factory_monitoring)

find_package(catkin REQUIRED)
catkin_python_setup()
catkin_package()

# Devel-space relays get the workspace's Python (the venv) as interpreter; the sources stay
# non-executable so rosrun finds exactly one program of each name.
catkin_install_python(PROGRAMS
  scripts/factory_report
  scripts/factory_recorder
  scripts/rviz_config
  scripts/rviz_snapshot
  nodes/ar_view_decompress
  nodes/factory_watchdog
  nodes/plan_markers
  nodes/transfer_markers
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # ROS-free unit tests (pytest, no roscore): bags are written with the rosbag Python API.
  catkin_run_tests_target(pytest unit pytest-unit.xml
    COMMAND "env PYTHONDONTWRITEBYTECODE=1 MPLBACKEND=Agg ${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test --junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-unit.xml"
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
endif()
