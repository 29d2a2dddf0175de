# driver_node params for a LEGO NXT three-omniwheel robot (hardware: nxt).
hardware: nxt
nxt:
  device:               /dev/rfcomm0   # tty/RFCOMM/pty path, or usb / usb:N; default /dev/rfcomm0
  reply_timeout:        0.3     # [s] per direct command; default 0.3
  ports:                [0, 1, 2]      # motor port (0 A, 1 B, 2 C) of wheel 0, 1, 2; default [0, 1, 2]
  wheel_radius:         0.024   # [m] default 0.024
  base_radius:          0.085   # [m] centre to wheel contact; default 0.085
  wheel_angles_deg:     [0.0, 120.0, 240.0]   # [deg] wheel positions from the body x axis; default [0, 120, 240]
  motor_signs:          [1, 1, 1]      # +1/-1 per motor; default [1, 1, 1]
  gear_ratio:           1.0     # motor turns per wheel turn; default 1.0
  max_motor_speed_dps:  800.0   # [deg/s] motor speed at power 100 (speed regulation); default 800
  regulated:            true    # brick speed regulation; default true
  min_battery_v:        6.5     # [V] below = LOW_BATTERY; default 6.5
  battery_empty_v:      6.0     # [V] 0 % in BatteryState; default 6.0
  battery_full_v:       9.0     # [V] 100 %; default 9.0
  battery_period:       1.0     # [s] GETBATTERYLEVEL polling; default 1.0
  keepalive_period:     30.0    # [s] KEEPALIVE; default 30
  reconnect_period:     0.5     # [s] retry after a link drop; default 1.0
  idle_odometry_period: 0.2     # [s] tacho polling while idle; default 0.2
  max_protocol_errors:  3       # malformed replies in a row = HARDWARE_ERROR; default 3
  max_timeouts:         2       # reply timeouts in a row = LINK_LOST; default 2
  tone_hz:              880     # [Hz] charge signal; default 880
  tone_ms:              200     # [ms] default 200
  charge_duration:      2.0     # [s] default 2.0
  can_manipulate:       false   # accept change_tool/process as timed dwells; default false
  manipulate_duration:  1.0     # [s] default 1.0
