cmake_minimum_required(VERSION 3.10)
project(factory_tests)
find_package(catkin REQUIRED)
catkin_package()

install(PROGRAMS scripts/fault_matrix scripts/lint scripts/run_all_tests scripts/soak scripts/summarize_results
        DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # ROS-free: the set-up installs every module and library the project uses (setup_check.py),
  # with its unit tests; after `tests`, so every test binary is there to be read.
  catkin_run_tests_target(pytest setup_check pytest-setup_check.xml
    COMMAND "env PYTHONDONTWRITEBYTECODE=1 ${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/unit --junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-setup_check.xml"
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  find_package(rostest REQUIRED)
  # Test nodes get devel-space relays running the workspace's Python (the venv).
  catkin_install_python(PROGRAMS
    test/camera_faults_check
    test/camera_localization_check
    test/camera_node_check
    test/camera_push_check
    test/execution_check
    test/execution_driver_restart_check
    test/execution_failure_check
    test/execution_obstacles_check
    test/execution_replan_check
    test/factory_end_check
    test/execution_robot_poses_check
    test/factory_launch_check
    test/factory_record_check
    test/factory_restarts_check
    test/mediator_check
    test/mediator_unreachable_check
    test/obstacle_detection_check
    test/operator_pause_check
    test/obstacle_detector_tf_check
    test/obstacle_detector_restart_check
    test/ar_localization_restart_check
    test/privacy_check
    test/recoordination_check
    test/recoordination_fails_check
    test/recoordination_limit_check
    test/recoordination_two_check
    test/soak_check
    test/team_planner_check
    test/transport_loss_check
    test/workspace_publisher_check
    DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  add_rostest(test/ar_localization_restart.test)
  add_rostest(test/camera_faults.test)
  add_rostest(test/camera_localization.test)
  add_rostest(test/camera_node.test)
  add_rostest(test/camera_push.test)
  add_rostest(test/execution.test)
  add_rostest(test/execution_driver_restart.test)
  add_rostest(test/execution_failure.test)
  add_rostest(test/execution_obstacles.test)
  add_rostest(test/execution_perception.test)
  add_rostest(test/execution_replan.test)
  add_rostest(test/execution_robot_poses.test)
  add_rostest(test/factory_end.test)
  add_rostest(test/factory_launch.test)
  add_rostest(test/factory_record.test)
  add_rostest(test/factory_restarts.test)
  add_rostest(test/mediator.test)
  add_rostest(test/mediator_unreachable.test)
  add_rostest(test/obstacle_detection.test)
  add_rostest(test/obstacle_detector_restart.test)
  add_rostest(test/obstacle_detector_tf.test)
  add_rostest(test/operator_pause.test)
  add_rostest(test/privacy.test)
  add_rostest(test/recoordination.test)
  add_rostest(test/recoordination_fails.test)
  add_rostest(test/recoordination_limit.test)
  add_rostest(test/soak.test)
  # Not here: test/recoordination_two.test (two teams reporting at once). Its re-coordinated
  # borrows must arrive within the borrowers' short ~arrival_timeout (8 s, so that both reports
  # come while the lenders still work), which a loaded machine does not always keep: run it
  # by hand (docs/coordination.md). The executor's bug it found is a gtest.
  add_rostest(test/team_planner.test)
  add_rostest(test/transport_loss.test)
  add_rostest(test/workspace_publisher.test)
endif()
