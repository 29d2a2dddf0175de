# mock_transport params. The transport is given no team's data: a borrower's pit stop is the
# tf frame <team>/pit_stop published by that team's workspace_publisher.
delay:      4.0     # [s] pit stop to pit stop; default 4.0
map_frame:  map     # frame of the teleport target; default map
faults:     {}      # slow_at, slow_factor, link_drop_at, link_drop_for (clock: start)
