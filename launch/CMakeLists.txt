cmake_minimum_required(VERSION 3.10)
project(factory_bringup)
find_package(catkin REQUIRED)
catkin_package()

# Devel-space relays get the workspace's Python (the venv) as interpreter; the sources stay
# non-executable so rosrun finds exactly one program of each name.
catkin_install_python(PROGRAMS
  nodes/team_launcher
  scripts/wait_for_factory
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(PROGRAMS scripts/demo DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
