# Bad scenario: factory.shared_floor names a team the factory does not have.
# expect: factory.shared_floor[0][1]: unknown team 'team3'; use one of: team1, team2
factory:
  name: toy_factory
  max_makespan: 28
  step_duration: 2.0
  shared_floor: [[team1, team3]]
  transfer:
    max_robots: {wet_worker: 2, dry_worker: 2}
    delay: 2
robot_types:
  wet_worker: {exchangeable: true,  can: [cut, carve, assemble, paint_black, paint_color, stamp]}
  dry_worker: {exchangeable: true,  can: [carve, assemble, stamp]}
  charger:    {exchangeable: false, can: [charge]}
teams:
  - name: team1
    stages: [cut, carve, assemble]
    optimize: [makespan, actions]
    workspace:
      size: [5, 3]
      pit_stop: [1, 1]
      obstacles: [[3, 2]]
      cell_size: 0.5
      origin: [0.0, 0.0, 0.0]
    toys: [{id: t1, slot: 2}, {id: t2, slot: 4}, {id: t3, slot: 5}]
    robots:
      - {name: w1, type: wet_worker, start: [1, 2], tool: none, battery: 12, hardware: youbot, tag: 0}
      - {name: d1, type: dry_worker, start: [2, 1], tool: none, battery: 12, hardware: youbot, tag: 1}
      - {name: c1, type: charger,    start: [5, 1],                          hardware: nxt,    tag: 2}
  - name: team2
    stages: [paint_black, paint_color, stamp]
    optimize: [makespan, early]
    workspace:
      size: [5, 3]
      pit_stop: [1, 1]
      obstacles: [[4, 2]]
      cell_size: 0.5
      origin: [4.0, 0.0, 0.0]
    toys: [{id: s1, slot: 2}]
    robots:
      - {name: w2, type: wet_worker, start: [1, 2], tool: none, battery: 12, hardware: youbot, tag: 3}
      - {name: w3, type: wet_worker, start: [2, 2], tool: none, battery: 12, hardware: youbot, tag: 4}
      - {name: d2, type: dry_worker, start: [2, 1], tool: none, battery: 12, hardware: youbot, tag: 5}
      - {name: c2, type: charger,    start: [5, 1],                          hardware: nxt,    tag: 6}
