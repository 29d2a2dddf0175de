cmake_minimum_required(VERSION 3.10)
project(factory_perception)

set(CMAKE_CXX_STANDARD 14)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS
  camera_calibration_parsers camera_info_manager cv_bridge diagnostic_msgs factory_geometry factory_msgs geometry_msgs
  image_transport nav_msgs pcl_conversions roscpp sensor_msgs std_msgs tf2 tf2_ros
  visualization_msgs)

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d videoio)
find_package(apriltag REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_obstacles ${PROJECT_NAME}_synthetic_camera ${PROJECT_NAME}_tags ${PROJECT_NAME}_workspace
  CATKIN_DEPENDS diagnostic_msgs factory_geometry factory_msgs geometry_msgs nav_msgs roscpp sensor_msgs std_msgs
                 visualization_msgs
  DEPENDS OpenCV
)

include_directories(include ${catkin_INCLUDE_DIRS})
include_directories(SYSTEM ${OpenCV_INCLUDE_DIRS})

find_package(PkgConfig REQUIRED)
pkg_check_modules(YAML_CPP REQUIRED yaml-cpp)

# =========================================================== shared by both
# A team's share of the scenario as perception reads it (ROS-free, yaml-cpp).
add_library(${PROJECT_NAME}_workspace src/team_workspace.cpp)
target_include_directories(${PROJECT_NAME}_workspace SYSTEM PRIVATE ${YAML_CPP_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_workspace ${factory_geometry_LIBRARIES} ${YAML_CPP_LIBRARIES})
target_compile_options(${PROJECT_NAME}_workspace PRIVATE -Wall -Wextra)
install(TARGETS ${PROJECT_NAME}_workspace
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})

# =========================================================== obstacle detection (Kinect, PCL)
# PCL headers compile slowly: PCL stays in few translation units.
find_package(PCL 1.10 REQUIRED COMPONENTS common filters io sample_consensus segmentation)
pkg_check_modules(FREENECT REQUIRED libfreenect)

# ROS-free obstacle library: cloud checks, camera poses, the team's workspace, the detector
# (the only PCL filters/segmentation unit), PCD reading, depth -> cloud, synthetic scenes and
# the offline tool's logic.
add_library(${PROJECT_NAME}_obstacles
  src/camera_pose.cpp
  src/cloud_view.cpp
  src/depth_cloud.cpp
  src/detect_obstacles_tool.cpp
  src/obstacle_detector.cpp
  src/pcd_cloud.cpp
  src/synthetic_scene.cpp
)
target_include_directories(${PROJECT_NAME}_obstacles SYSTEM PRIVATE ${PCL_INCLUDE_DIRS} ${YAML_CPP_INCLUDE_DIRS})
target_compile_definitions(${PROJECT_NAME}_obstacles PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(${PROJECT_NAME}_obstacles ${PROJECT_NAME}_workspace ${factory_geometry_LIBRARIES} ${PCL_LIBRARIES}
                      ${YAML_CPP_LIBRARIES})
target_compile_options(${PROJECT_NAME}_obstacles PRIVATE -Wall -Wextra)

# <team>/obstacle_detector: the thin node (no PCL headers).
add_executable(obstacle_detector src/obstacle_detector_node.cpp)
add_dependencies(obstacle_detector ${catkin_EXPORTED_TARGETS})
target_link_libraries(obstacle_detector ${PROJECT_NAME}_obstacles ${catkin_LIBRARIES})
target_compile_options(obstacle_detector PRIVATE -Wall -Wextra)

# kinect_node: libfreenect registered depth -> organised PointCloud2.
add_executable(kinect_node src/kinect_node.cpp)
add_dependencies(kinect_node ${catkin_EXPORTED_TARGETS})
target_include_directories(kinect_node SYSTEM PRIVATE ${FREENECT_INCLUDE_DIRS})
target_link_libraries(kinect_node ${PROJECT_NAME}_obstacles ${catkin_LIBRARIES} ${FREENECT_LIBRARIES})
target_compile_options(kinect_node PRIVATE -Wall -Wextra)

# save_cloud: the next cloud to a PCD file, for detect_obstacles.
add_executable(save_cloud src/save_cloud.cpp)
add_dependencies(save_cloud ${catkin_EXPORTED_TARGETS})
target_link_libraries(save_cloud ${PROJECT_NAME}_obstacles ${catkin_LIBRARIES})
target_compile_options(save_cloud PRIVATE -Wall -Wextra)

# Offline tool and benchmark: no roscore.
add_executable(detect_obstacles src/detect_obstacles.cpp)
target_link_libraries(detect_obstacles ${PROJECT_NAME}_obstacles)
target_compile_options(detect_obstacles PRIVATE -Wall -Wextra)
add_executable(bench_obstacles src/bench_obstacles.cpp)
target_include_directories(bench_obstacles PRIVATE test)  # the tests' synthetic scenes
target_link_libraries(bench_obstacles ${PROJECT_NAME}_obstacles)
target_compile_options(bench_obstacles PRIVATE -Wall -Wextra)

catkin_install_python(PROGRAMS scripts/plot_bench_obstacles DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

install(TARGETS ${PROJECT_NAME}_obstacles
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS bench_obstacles detect_obstacles kinect_node obstacle_detector save_cloud
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  # Unit tests: no roscore. The PCD fixtures are written with PCL's own writers.
  catkin_add_gtest(test_obstacle_detector test/test_obstacle_detector.cpp)
  target_link_libraries(test_obstacle_detector ${PROJECT_NAME}_obstacles)
  catkin_add_gtest(test_obstacle_inputs test/test_obstacle_inputs.cpp)
  target_link_libraries(test_obstacle_inputs ${PROJECT_NAME}_obstacles)
  catkin_add_gtest(test_obstacle_tool test/test_obstacle_tool.cpp)
  target_include_directories(test_obstacle_tool SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(test_obstacle_tool PRIVATE ${PCL_DEFINITIONS})
  target_link_libraries(test_obstacle_tool ${PROJECT_NAME}_obstacles ${PCL_LIBRARIES})
endif()

# =========================================================== AprilTag localisation (OpenCV)
# ROS-free core: image checks, libapriltag detection, tag/robot poses, extrinsic calibration,
# the team's scenario share and tag list, the AR view drawing.
add_library(${PROJECT_NAME}_tags
  src/ar_view.cpp src/camera_image.cpp src/image_file.cpp src/tag_config.cpp src/tag_detector.cpp src/tag_judge.cpp src/tag_localizer.cpp)
target_link_libraries(${PROJECT_NAME}_tags ${PROJECT_NAME}_workspace ${factory_geometry_LIBRARIES} apriltag::apriltag apriltag::apriltag-utils ${OpenCV_LIBS} yaml-cpp)
target_compile_options(${PROJECT_NAME}_tags PRIVATE -Wall -Wextra)
# The synthetic overhead camera: mock_overhead_camera, the gtests and bench_tags render with it.
add_library(${PROJECT_NAME}_synthetic_camera src/synthetic_camera.cpp)
target_link_libraries(${PROJECT_NAME}_synthetic_camera ${PROJECT_NAME}_tags)
target_compile_options(${PROJECT_NAME}_synthetic_camera PRIVATE -Wall -Wextra)

# Thin nodes.
add_executable(ar_localization src/ar_localization_node.cpp)
add_dependencies(ar_localization ${catkin_EXPORTED_TARGETS})
target_link_libraries(ar_localization ${PROJECT_NAME}_tags ${catkin_LIBRARIES})
add_executable(camera_node src/camera_node.cpp)
target_link_libraries(camera_node ${PROJECT_NAME}_tags ${catkin_LIBRARIES})

# Offline tools (no roscore) and the benchmark.
add_executable(detect_tags src/detect_tags.cpp)
target_link_libraries(detect_tags ${PROJECT_NAME}_tags)
add_executable(calibrate_camera src/calibrate_camera.cpp)
target_link_libraries(calibrate_camera ${PROJECT_NAME}_tags ${camera_calibration_parsers_LIBRARIES})
add_executable(bench_tags src/bench_tags.cpp)
target_link_libraries(bench_tags ${PROJECT_NAME}_synthetic_camera)
foreach(t ar_localization camera_node detect_tags calibrate_camera bench_tags)
  target_compile_options(${t} PRIVATE -Wall -Wextra)
endforeach()

# The fuzz harnesses' target (src/factory_planning/test/fuzzers.py): every perception input
# check in one process (installed like the benchmarks, so `make fuzz` works on an install).
add_executable(perception_fuzz_target test/perception_fuzz_target.cpp)
target_include_directories(perception_fuzz_target PRIVATE test)
target_link_libraries(perception_fuzz_target ${PROJECT_NAME}_obstacles ${PROJECT_NAME}_tags)
target_compile_options(perception_fuzz_target PRIVATE -Wall -Wextra)
install(TARGETS perception_fuzz_target RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# The benchmark's chart (matplotlib), run with the workspace's Python.
catkin_install_python(PROGRAMS scripts/plot_tag_bench DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

install(TARGETS ${PROJECT_NAME}_synthetic_camera ${PROJECT_NAME}_tags
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS ar_localization bench_tags calibrate_camera camera_node detect_tags
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # Unit tests: no roscore; images come from the synthetic camera.
  catkin_add_gtest(test_tag_detector test/test_tag_detector.cpp)
  target_link_libraries(test_tag_detector ${PROJECT_NAME}_synthetic_camera)
  catkin_add_gtest(test_tag_localizer test/test_tag_localizer.cpp)
  target_link_libraries(test_tag_localizer ${PROJECT_NAME}_synthetic_camera)
  catkin_add_gtest(test_tag_config test/test_tag_config.cpp)
  target_link_libraries(test_tag_config ${PROJECT_NAME}_tags)
  catkin_add_gtest(test_ar_view test/test_ar_view.cpp)
  target_link_libraries(test_ar_view ${PROJECT_NAME}_synthetic_camera)
  # detect_tags as an operator runs it, on tags drawn by OpenCV's aruco (not libapriltag) and
  # on real photos (test/data/real) checked against OpenCV's aruco.
  catkin_run_tests_target(pytest detect_tags pytest-detect_tags.xml
    COMMAND "env PYTHONDONTWRITEBYTECODE=1 DETECT_TAGS=${CATKIN_DEVEL_PREFIX}/lib/${PROJECT_NAME}/detect_tags ${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test/test_detect_tags.py ${CMAKE_CURRENT_SOURCE_DIR}/test/test_real_tags.py --junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-detect_tags.xml"
    DEPENDENCIES detect_tags
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
endif()

install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
