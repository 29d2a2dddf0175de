cmake_minimum_required(VERSION 3.10)
project(factory_feasibility)

if(NOT CMAKE_CXX_STANDARD)
  set(CMAKE_CXX_STANDARD 17)
endif()
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS factory_geometry factory_msgs message_generation roscpp)
find_package(ompl REQUIRED)
# Debian's pybind11-dev; finds the interpreter catkin was configured with (PYTHON_EXECUTABLE).
find_package(pybind11 CONFIG REQUIRED)

catkin_python_setup()

add_service_files(FILES CheckMove.srv)
generate_messages(DEPENDENCIES factory_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core
  CATKIN_DEPENDS factory_geometry factory_msgs message_runtime roscpp
  DEPENDS OMPL
)

include_directories(include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS} ${OMPL_INCLUDE_DIRS})

# ROS-free core: geometry, OMPL planning, cache (cells and points from factory_geometry).
add_library(${PROJECT_NAME}_core
  src/geometry.cpp
  src/workspace.cpp
)
target_link_libraries(${PROJECT_NAME}_core ${factory_geometry_LIBRARIES} ${OMPL_LIBRARIES})

# Python module factory_feasibility._core, placed inside the devel-space Python package.
# (pybind11_add_module without its extras, spelled out so that catkin_lint can follow it.)
add_library(${PROJECT_NAME}_py MODULE src/python_bindings.cpp)
target_link_libraries(${PROJECT_NAME}_py PRIVATE pybind11::module ${PROJECT_NAME}_core)
pybind11_extension(${PROJECT_NAME}_py)
set_target_properties(${PROJECT_NAME}_py PROPERTIES
  OUTPUT_NAME _core
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_PYTHON_DESTINATION}
)

# Thin ROS node: params + obstacles topic -> core -> check_move service.
add_executable(feasibility_node src/feasibility_node.cpp)
add_dependencies(feasibility_node ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})
target_link_libraries(feasibility_node ${PROJECT_NAME}_core ${catkin_LIBRARIES})

install(TARGETS ${PROJECT_NAME}_core
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION}
)
install(TARGETS feasibility_node
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
install(TARGETS ${PROJECT_NAME}_py
  LIBRARY DESTINATION ${CATKIN_PACKAGE_PYTHON_DESTINATION}
)
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION}
)

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)

  catkin_add_gtest(test_geometry test/test_geometry.cpp)
  target_link_libraries(test_geometry ${PROJECT_NAME}_core)

  catkin_add_gtest(test_workspace test/test_workspace.cpp)
  target_link_libraries(test_workspace ${PROJECT_NAME}_core)

  add_rostest_gtest(test_feasibility_service test/feasibility_service.test test/test_feasibility_service.cpp)
  target_link_libraries(test_feasibility_service ${catkin_LIBRARIES})
  add_dependencies(test_feasibility_service feasibility_node ${${PROJECT_NAME}_EXPORTED_TARGETS})

  # The Python API through the built module, with the workspace interpreter.
  catkin_run_tests_target(pytest test_feasibility_py pytest-test_feasibility_py.xml
    COMMAND "env FACTORY_FEASIBILITY_REQUIRE_MODULE=1 PYTHONDONTWRITEBYTECODE=1 ${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test/test_feasibility_py.py --junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-test_feasibility_py.xml"
    DEPENDENCIES ${PROJECT_NAME}_py
  )
endif()
