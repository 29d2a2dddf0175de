# mock_transport params. teams: one entry per team, {pit_stop: [x, y] cell,
# cell_size: m, origin: [x, y, yaw] of <team>/workspace in map}.
delay:  4.0     # [s] pit stop to pit stop; default 4.0
teams:
  team1: {pit_stop: [1, 1], cell_size: 0.5, origin: [0.0, 0.0, 0.0]}
  team2: {pit_stop: [1, 1], cell_size: 0.5, origin: [3.0, 0.0, 0.0]}
faults: {}      # slow_at, slow_factor, link_drop_at, link_drop_for (clock: start)
