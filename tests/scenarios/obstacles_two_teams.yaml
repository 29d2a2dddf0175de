# Two teams that exchange nothing, for the run-time obstacle rostest
# (tests/test/execution_obstacles.test): the test puts a perceived obstacle on a cell of
# `north`'s remaining plan mid-run (north must replan around it) and one on a cell away from
# `south`'s plan (south must not replan). One worker each, two toys far apart on the line, so
# the robot crosses the grid and a detour always exists.
factory:
  name: obstacles_two_teams
  max_makespan: 16
  step_duration: 0.5
robot_types:
  worker: {exchangeable: false, can: [cut]}
teams:
  - name: north
    stages: [cut]
    optimize: [makespan, actions]
    workspace: {size: [5, 3], pit_stop: [1, 1], obstacles: [], cell_size: 0.5, origin: [0.0, 0.0, 0.0]}
    toys: [{id: n1, slot: 5}, {id: n2, slot: 2}]
    robots:
      - {name: nw1, type: worker, start: [1, 1], hardware: mock, tag: 1}
  - name: south
    stages: [cut]
    optimize: [makespan, actions]
    workspace: {size: [5, 3], pit_stop: [1, 1], obstacles: [], cell_size: 0.5, origin: [3.0, 0.0, 0.0]}
    toys: [{id: s1, slot: 5}, {id: s2, slot: 2}]
    robots:
      - {name: sw1, type: worker, start: [1, 1], hardware: mock, tag: 2}
