# Two tiny teams for integration tests: `busy` has three toys and one worker, `idle` two workers
# and one toy, so lending an idle worker shortens the global makespan. Small enough to plan in
# well under a second.
factory:
  name: tiny_two_teams
  max_makespan: 14
  step_duration: 0.5
  transfer:
    max_robots: {wet_worker: 1}
    delay: 1
robot_types:
  wet_worker: {exchangeable: true,  can: [cut, paint]}
teams:
  - name: busy
    stages: [cut]
    optimize: [makespan, actions]
    workspace: {size: [3, 2], pit_stop: [1, 1], obstacles: [], cell_size: 0.5, origin: [0.0, 0.0, 0.0]}
    toys: [{id: b1, slot: 1}, {id: b2, slot: 2}, {id: b3, slot: 3}]
    robots:
      - {name: bw1, type: wet_worker, start: [1, 1], hardware: mock, tag: 1}
  - name: idle
    stages: [paint]
    optimize: [makespan, early]
    workspace: {size: [3, 2], pit_stop: [1, 1], obstacles: [], cell_size: 0.5, origin: [2.0, 0.0, 0.0]}
    toys: [{id: i1, slot: 2}]
    robots:
      - {name: iw1, type: wet_worker, start: [1, 1], hardware: mock, tag: 2}
      - {name: iw2, type: wet_worker, start: [3, 1], hardware: mock, tag: 3}
