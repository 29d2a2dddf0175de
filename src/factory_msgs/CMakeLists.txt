cmake_minimum_required(VERSION 3.10)
project(factory_msgs)

find_package(catkin REQUIRED COMPONENTS actionlib_msgs geometry_msgs message_generation std_msgs)

add_message_files(FILES
  Cell.msg
  Commitment.msg
  CoordinationProgress.msg
  CoordinationStatus.msg
  ExecutionStatus.msg
  GlobalPlan.msg
  ObstacleGrid.msg
  OperatorState.msg
  Plan.msg
  Query.msg
  RobotPose.msg
  RobotPoseArray.msg
  RobotState.msg
  RunVerdict.msg
  TagDetection.msg
  TagDetectionArray.msg
  TeamOutcome.msg
  TimedAction.msg
  Transfer.msg
  TransferEvent.msg
)
add_service_files(FILES
  AddObstacle.srv
  Assign.srv
  OperatorCommand.srv
  RemoveObstacle.srv
  Replan.srv
  ReportBroken.srv
  TeamQuery.srv
  TeamQueryBatch.srv
)
add_action_files(FILES
  RobotTask.action
)
generate_messages(DEPENDENCIES actionlib_msgs geometry_msgs std_msgs)

catkin_package(CATKIN_DEPENDS actionlib_msgs geometry_msgs message_runtime std_msgs)
