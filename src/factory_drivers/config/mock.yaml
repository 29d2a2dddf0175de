# driver_node params for the in-process simulated robot (hardware: mock).
hardware: mock
mock:
  speed_factor:     1.0     # actual / commanded speed (fault: < 1 slow, 0 stall); default 1.0
  action_duration:  0.5     # [s] change_tool / process / charge; default 0.5
  link_down:        false   # fault: every task LINK_LOST; default false
  low_battery:      false   # fault: every task LOW_BATTERY; default false
  can_charge:       true    # default true
  can_manipulate:   true    # default true
