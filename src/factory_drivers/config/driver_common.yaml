# driver_node params shared by every backend (load into <robot>/driver).
# Units in brackets; the default follows.
hardware:          mock    # mock | youbot | nxt; default mock
# robot:           w1      # default: the node's namespace
# team:            team1   # workspace used when a goal leaves `team` empty
map_frame:         map     # default map
# base_frame:      w1/base_link   # default <robot>/base_link
use_localisation:  true    # tf map -> <robot>/base_link; false: odometry only; default true
# initial_pose:    [0.25, 0.25, 0.0]  # [m, m, rad] map pose at start if never localised
default_cell_size: 0.5     # [m] for teams found only through tf map -> <team>/workspace; default 0.5
publish_rate:      10.0    # [Hz] odom / battery; default 10
motion:
  xy_tolerance:       0.03   # [m] arrived when closer to the cell centre; default 0.03
  yaw_tolerance:      0.10   # [rad] default 0.10
  max_speed:          0.20   # [m/s] default 0.20
  max_accel:          0.40   # [m/s^2] default 0.40
  max_yaw_rate:       0.80   # [rad/s] default 0.80
  kp_xy:              1.5    # [1/s] default 1.5
  kp_yaw:             1.5    # [1/s] default 1.5
  control_rate:       20.0   # [Hz] default 20
  stall_timeout:      2.0    # [s] no progress for this long = STALLED; default 2.0
  stall_min_progress: 0.01   # [m] default 0.01
  pose_timeout:       2.0    # [s] a fix older than this (by its stamp) is dropped; default 2.0
timeouts:                    # [s] per task when the goal's timeout is 0
  move:         30.0         # default 30
  change_tool:  20.0         # default 20
  process:      20.0         # default 20
  charge:       20.0         # default 20
  stop:         5.0          # default 5
