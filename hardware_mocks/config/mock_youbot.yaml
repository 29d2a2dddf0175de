# mock_youbot params (private namespace of the node).
initial_pose:    [0.0, 0.0, 0.0]   # [m, m, rad] in map; default origin
rate:            50.0    # [Hz] odom, joint_states, ground truth; default 50
max_vx:          0.8     # [m/s] base velocity limits; default 0.8
max_vy:          0.8     # [m/s] default 0.8
max_wz:          1.5     # [rad/s] default 1.5
max_accel:       1.0     # [m/s^2] default 1.0
max_yaw_accel:   3.0     # [rad/s^2] default 3.0
joint_speed:     1.0     # [rad/s] arm joint interpolation; default 1.0
gripper_speed:   0.02    # [m/s] finger interpolation; default 0.02
cmd_timeout:     0.5     # [s] base stops without cmd_vel; default 0.5
battery_v:       24.0    # [V] initial battery; default 24.0
publish_tf:      false   # tf map -> <robot>/base_link ground truth (no localisation); default false
publish_odom_tf: false   # tf <robot>/odom -> <robot>/base_link; default false
# Fault injection, as for mock_nxt_brick; garbage_at: odom carries NaN,
# truncate_at: joint_states with 7 names but 3 positions, link_drop_at: no
# odom/joint_states and commands ignored for link_drop_for, low_battery_at:
# battery reads low_battery_v (default 20.0 V).
faults: {}
