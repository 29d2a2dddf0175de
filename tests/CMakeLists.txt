cmake_minimum_required(VERSION 3.10)
project(factory_tests)
find_package(catkin REQUIRED)
catkin_package()

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  # Test nodes get devel-space relays running the workspace's Python (the venv).
  catkin_install_python(PROGRAMS
    test/workspace_publisher_check
    DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  add_rostest(test/workspace_publisher.test)
endif()
