# Tags laid flat on the floor for calibrate_camera (docs/perception.md), in the team's
# workspace frame. At least 4, spread over the view (not in a line); bigger is better.
#
#   calibration_tags:
#     - {id: ID, size: EDGE, cell: [X, Y]}            # centred on a cell
#     - {id: ID, size: EDGE, position: [X, Y], yaw: A} # anywhere [m, m], rotated [rad]
#
#   size  [m] edge of the black square;  z  optional [m] height (default 0, on the floor)
#   yaw   optional [rad] of the printed tag's right edge from the workspace's x axis (default 0)
calibration_tags:
  - {id: 20, size: 0.16, cell: [1, 1]}
  - {id: 21, size: 0.16, cell: [5, 1]}
  - {id: 22, size: 0.16, cell: [1, 3]}
  - {id: 23, size: 0.16, cell: [5, 3]}
  - {id: 24, size: 0.16, cell: [3, 2]}
