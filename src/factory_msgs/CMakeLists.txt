cmake_minimum_required(VERSION 3.10)
project(factory_msgs)

find_package(catkin REQUIRED COMPONENTS message_generation std_msgs geometry_msgs actionlib_msgs)

add_message_files(FILES
  Cell.msg
  Query.msg
  Commitment.msg
  TimedAction.msg
  Transfer.msg
  Plan.msg
  RobotState.msg
  ObstacleGrid.msg
  RobotPose.msg
  RobotPoseArray.msg
  TransferEvent.msg
  ExecutionStatus.msg
)
add_service_files(FILES
  TeamQuery.srv
  TeamQueryBatch.srv
  Assign.srv
  Replan.srv
)
add_action_files(FILES
  RobotTask.action
)
generate_messages(DEPENDENCIES std_msgs geometry_msgs actionlib_msgs)

catkin_package(CATKIN_DEPENDS message_runtime std_msgs geometry_msgs actionlib_msgs)
