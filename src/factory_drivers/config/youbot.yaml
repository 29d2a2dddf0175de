# driver_node params for a KUKA youBot (hardware: youbot). Topics are
# relative: cmd_vel, odom, joint_states, arm_1/arm_controller/position_command,
# arm_1/gripper_controller/position_command, battery (optional).
hardware: youbot
youbot:
  joint_tolerance:   0.05    # [rad] arm joint reached; default 0.05
  gripper_tolerance: 0.002   # [m] finger reached; default 0.002
  waypoint_timeout:  8.0     # [s] waypoint not reached = STALLED; default 8.0
  odom_timeout:      1.0     # [s] no odom for longer = LINK_LOST; default 1.0
  min_battery_v:     22.0    # [V] below = LOW_BATTERY; 0 = no check; default 0
  # Arm primitives: for change_tool and process, a map from the tool / stage
  # name (or `default`) to a list of waypoints
  #   {arm: [j1..j5] rad, gripper: [left, right] m, dwell: s}
  # (arm or gripper may be left out). The tool's / stage's own entry wins
  # over `default`. Keep joints inside the youBot limits: j1 [0.011, 5.84],
  # j2 [0.011, 2.61], j3 [-5.02, -0.016], j4 [0.023, 3.42], j5 [0.111, 5.64],
  # fingers [0, 0.0115].
  primitives:
    change_tool:
      default:                 # over the tool rack behind the robot, swap, back
        - {arm: [2.95, 1.05, -2.44, 1.73, 2.95], gripper: [0.0115, 0.0115]}
        - {arm: [2.95, 2.20, -1.60, 2.90, 2.95], dwell: 0.2}
        - {gripper: [0.0, 0.0], dwell: 0.2}
        - {arm: [0.011, 0.011, -0.016, 0.023, 0.111]}
    process:
      default:                 # reach to the line, work, retract
        - {arm: [2.95, 1.60, -1.20, 1.40, 2.95]}
        - {arm: [2.95, 1.90, -1.00, 1.10, 2.95], dwell: 0.3}
        - {arm: [0.011, 0.011, -0.016, 0.023, 0.111]}
      cut:                     # a cutting stroke left-right
        - {arm: [2.95, 1.60, -1.20, 1.40, 2.95]}
        - {arm: [2.70, 1.70, -1.10, 1.30, 2.95]}
        - {arm: [3.20, 1.70, -1.10, 1.30, 2.95]}
        - {arm: [0.011, 0.011, -0.016, 0.023, 0.111]}
