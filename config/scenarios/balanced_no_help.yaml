# Two equal teams with equal work: any robot lent away slows the lender as much as it helps the
# borrower, and the transfer delay eats the rest, so the best global plan has no transfer.
factory:
  name: balanced_no_help
  max_makespan: 16
  step_duration: 2.0
  transfer:
    max_robots: {wet_worker: 1}
    delay: 6
robot_types:
  wet_worker: {exchangeable: true,  can: [cut, carve, assemble, paint_black, paint_color, stamp]}
  charger:    {exchangeable: false, can: [charge]}
teams:
  - name: maker
    stages: [cut, carve]
    optimize: [makespan, fuel]
    workspace:
      size: [4, 2]
      pit_stop: [1, 1]
      obstacles: []
      cell_size: 0.5
      origin: [0.0, 0.0, 0.0]
    toys: [{id: a1, slot: 2}, {id: a2, slot: 4}]
    robots:
      - {name: m1, type: wet_worker, start: [1, 2], hardware: mock, tag: 10}
      - {name: m2, type: wet_worker, start: [2, 1], hardware: mock, tag: 11}
  - name: painter
    stages: [paint_black, stamp]
    optimize: [makespan, actions]
    workspace:
      size: [4, 2]
      pit_stop: [1, 1]
      obstacles: []
      cell_size: 0.5
      origin: [3.0, 0.0, 0.0]
    toys: [{id: b1, slot: 2}, {id: b2, slot: 4}]
    robots:
      - {name: p1, type: wet_worker, start: [1, 2], hardware: mock, tag: 12}
      - {name: p2, type: wet_worker, start: [2, 1], hardware: mock, tag: 13}
