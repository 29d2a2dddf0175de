cmake_minimum_required(VERSION 3.10)
project(factory_hardware_mocks)

find_package(catkin REQUIRED)
catkin_python_setup()
catkin_package()

# Source files are not executable; these relays run them with the
# workspace's Python, so rosrun finds exactly one program each.
catkin_install_python(PROGRAMS
  nodes/mock_nxt_brick
  nodes/mock_youbot
  nodes/mock_transport
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

install(DIRECTORY config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
