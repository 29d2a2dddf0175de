cmake_minimum_required(VERSION 3.10)
project(factory_geometry)

set(CMAKE_CXX_STANDARD 14)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}
)

include_directories(include)

add_library(${PROJECT_NAME} src/run_store.cpp src/workspace_geometry.cpp)
target_compile_options(${PROJECT_NAME} PRIVATE -Wall -Wextra)
set_target_properties(${PROJECT_NAME} PROPERTIES POSITION_INDEPENDENT_CODE ON)

install(TARGETS ${PROJECT_NAME}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_workspace_geometry test/test_workspace_geometry.cpp)
  target_link_libraries(test_workspace_geometry ${PROJECT_NAME})
  catkin_add_gtest(test_run_store test/test_run_store.cpp)
  target_link_libraries(test_run_store ${PROJECT_NAME})
endif()
