cmake_minimum_required(VERSION 3.10)
project(factory_planning)

find_package(catkin REQUIRED)
catkin_python_setup()
catkin_package()

get_filename_component(FACTORY_PYTHON_BIN "${PYTHON_EXECUTABLE}" DIRECTORY)
catkin_add_env_hooks(50.factory_python SHELLS sh DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/env-hooks)

# Devel-space relays get the workspace's Python (the venv) as interpreter; the sources stay
# non-executable so rosrun finds exactly one program of each name.
catkin_install_python(PROGRAMS
  scripts/assemble_plan
  scripts/cogfactory
  nodes/mediator
  nodes/team_planner
  nodes/workspace_publisher
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # ROS-free unit tests (pytest, no roscore), run by `catkin_make run_tests` like every suite.
  catkin_run_tests_target(pytest unit pytest-unit.xml
    COMMAND "env PYTHONDONTWRITEBYTECODE=1 ${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test --junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-unit.xml"
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
endif()
