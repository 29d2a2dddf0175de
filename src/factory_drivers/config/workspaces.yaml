# Team workspace geometry for driver_node (~workspaces). One entry per team:
#   <team>: {cell_size: m, origin: [x, y, yaw] of <team>/workspace in map (m, m, rad), size: [W, H]}
# size is optional (bounds check of goals). Cell (x, y) centre in map:
#   origin + R(yaw) * ((x - 0.5) * cell_size, (y - 0.5) * cell_size)
# The integrator generates this from the scenario's teams[*].workspace.
workspaces:
  team1: {cell_size: 0.5, origin: [0.0, 0.0, 0.0], size: [5, 3]}
  team2: {cell_size: 0.5, origin: [3.0, 0.0, 0.0], size: [5, 3]}
