# mock_nxt_brick params (private namespace of the node).
link:                 /tmp/c1_nxt   # symlink made to point at the pty; default /tmp/<robot>_nxt
battery_mv:           8200          # [mV] initial battery; default 8200
drain_mv_per_s:       0.5           # [mV/s] idle drain (plus load drain); default 0.5
max_motor_speed_dps:  800.0         # [deg/s] regulated speed at power 100; default 800 (match the driver)
publish_tf:           false         # tf map -> <robot>/base_link ground truth; default false
rate:                 30.0          # [Hz] ground truth; default 30
initial_pose:         [0.0, 0.0, 0.0]   # [m, m, rad] in map; default origin
kinematics:                         # for the ground truth; match ~nxt/* of the driver
  wheel_radius:       0.024         # [m]
  base_radius:        0.085         # [m]
  wheel_angles_deg:   [0.0, 120.0, 240.0]
  motor_signs:        [1, 1, 1]
  gear_ratio:         1.0
# Fault injection: seconds on the fault clock (motion: since the first
# non-zero motor power; start: since the mock started). Unset or < 0 = off.
faults: {}
#  stall_at:        1.0     # wheels blocked
#  slow_at:         0.0     # speed x slow_factor
#  slow_factor:     0.2
#  link_drop_at:    0.5     # pty closed, re-created after link_drop_for
#  link_drop_for:   1.0     # [s]; < 0 forever
#  garbage_at:      0.5     # replies replaced by bytes with a bad length prefix
#  truncate_at:     0.5     # replies cut to half their length
#  low_battery_at:  0.5     # battery reads low_battery_mv
#  low_battery_mv:  5900
#  clock:           motion  # motion | start
