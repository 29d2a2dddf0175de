cmake_minimum_required(VERSION 3.10)
project(factory_execution)

set(CMAKE_CXX_STANDARD 14)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS actionlib actionlib_msgs factory_geometry factory_msgs roscpp std_msgs tf2_ros)
find_package(yaml-cpp REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core
  CATKIN_DEPENDS actionlib actionlib_msgs factory_geometry factory_msgs roscpp std_msgs tf2_ros
  DEPENDS YAML_CPP
)

include_directories(include ${catkin_INCLUDE_DIRS} ${YAML_CPP_INCLUDE_DIR})

# ROS-free core: the Executor control loop behind ExecutorIo, and its building blocks (step
# schedule and checks, step barrier, binding of borrowed robots, tracked state) and the progress
# it keeps in its run store for a restart (YAML). Only factory_geometry and yaml-cpp (private,
# executor_progress.cpp), no ROS.
add_library(${PROJECT_NAME}_core src/execution_core.cpp src/executor.cpp src/executor_progress.cpp)
target_link_libraries(${PROJECT_NAME}_core ${factory_geometry_LIBRARIES} ${YAML_CPP_LIBRARIES})
target_compile_options(${PROJECT_NAME}_core PRIVATE -Wall -Wextra)

# The thin node, one per team: <team>/executor.
add_executable(executor src/executor_node.cpp)
add_dependencies(executor ${catkin_EXPORTED_TARGETS})
target_link_libraries(executor ${PROJECT_NAME}_core ${catkin_LIBRARIES})
target_compile_options(executor PRIVATE -Wall -Wextra)

install(TARGETS ${PROJECT_NAME}_core
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS executor RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # Unit tests: no roscore.
  catkin_add_gtest(test_execution_core test/test_execution_core.cpp)
  target_link_libraries(test_execution_core ${PROJECT_NAME}_core)
  # The Executor driven through a scripted fake ExecutorIo and a fake clock.
  catkin_add_gtest(test_executor test/test_executor.cpp)
  target_link_libraries(test_executor ${PROJECT_NAME}_core)
endif()
