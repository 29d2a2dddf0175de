cmake_minimum_required(VERSION 3.10)
project(brics_actuator)

find_package(catkin REQUIRED COMPONENTS message_generation)

# Same definitions as upstream brics_actuator: md5sums must match, do not edit.
add_message_files(FILES
  JointPositions.msg
  JointValue.msg
  JointVelocities.msg
  Poison.msg
)
generate_messages()

catkin_package(CATKIN_DEPENDS message_runtime)
