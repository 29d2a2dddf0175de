# Two teams of Table I size (8x3 grid, k = 29, 9 robots each, the seed's cut > carve > assemble
# workflow): team1 has Table I's 4 toys, team2 is overloaded with 6. Generated like the
# `bench table1` family 8x3:9 (bench/table1.py); the planning target of docs/benchmarks.md
# (two-team factory planned end to end, local plans proven optimal).
factory:
  name: two_teams_8x3
  max_makespan: 29
  step_duration: 2.0
  transfer:
    max_robots: {wet_worker: 2, dry_worker: 2}
    delay: 2
robot_types:
  wet_worker: {exchangeable: true, can: [cut, carve, assemble]}
  dry_worker: {exchangeable: true, can: [carve, assemble]}
teams:
  - name: team1
    stages: [cut, carve, assemble]
    optimize: [makespan, actions]
    workspace: {size: [8, 3], pit_stop: [1, 1], obstacles: [[3, 2], [6, 2]], cell_size: 0.5, origin: [0.0, 0.0, 0.0]}
    toys: [{id: t01, slot: 1}, {id: t02, slot: 2}, {id: t03, slot: 3}, {id: t04, slot: 4}]
    robots:
      - {name: aw1, type: wet_worker, start: [8, 1], hardware: mock, tag: 0}
      - {name: ad2, type: dry_worker, start: [7, 1], hardware: mock, tag: 1}
      - {name: aw3, type: wet_worker, start: [6, 1], hardware: mock, tag: 2}
      - {name: ad4, type: dry_worker, start: [5, 1], hardware: mock, tag: 3}
      - {name: aw5, type: wet_worker, start: [4, 1], hardware: mock, tag: 4}
      - {name: ad6, type: dry_worker, start: [3, 1], hardware: mock, tag: 5}
      - {name: aw7, type: wet_worker, start: [8, 2], hardware: mock, tag: 6}
      - {name: ad8, type: dry_worker, start: [7, 2], hardware: mock, tag: 7}
      - {name: aw9, type: wet_worker, start: [5, 2], hardware: mock, tag: 8}
  - name: team2
    stages: [cut, carve, assemble]
    optimize: [makespan, actions]
    workspace: {size: [8, 3], pit_stop: [1, 1], obstacles: [[3, 2], [6, 2]], cell_size: 0.5, origin: [0.0, 4.5, 0.0]}
    toys: [{id: t01, slot: 1}, {id: t02, slot: 2}, {id: t03, slot: 3}, {id: t04, slot: 4}, {id: t05, slot: 5}, {id: t06, slot: 6}]
    robots:
      - {name: bw1, type: wet_worker, start: [8, 1], hardware: mock, tag: 9}
      - {name: bd2, type: dry_worker, start: [7, 1], hardware: mock, tag: 10}
      - {name: bw3, type: wet_worker, start: [6, 1], hardware: mock, tag: 11}
      - {name: bd4, type: dry_worker, start: [5, 1], hardware: mock, tag: 12}
      - {name: bw5, type: wet_worker, start: [4, 1], hardware: mock, tag: 13}
      - {name: bd6, type: dry_worker, start: [3, 1], hardware: mock, tag: 14}
      - {name: bw7, type: wet_worker, start: [8, 2], hardware: mock, tag: 15}
      - {name: bd8, type: dry_worker, start: [7, 2], hardware: mock, tag: 16}
      - {name: bw9, type: wet_worker, start: [5, 2], hardware: mock, tag: 17}
