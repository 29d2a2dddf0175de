# A three-team workshop as a newcomer writes it from docs/scenario.md (issue 21): 6x4, 4x4 and
# 7x3 workspaces, youBot workers and NXT chargers, static obstacles, a
# crowded pit stop (two robots start in it), batteries, tag ids outside the shipped tag list,
# and a team (woodshop) that cannot finish alone: it has no wet worker for its cut stage.
factory:
  name: workshop
  max_makespan: 30
  step_duration: 2.0
  transfer:
    max_robots: {wet_worker: 1, dry_worker: 1}
    delay: 2
robot_types:
  wet_worker: {exchangeable: true,  can: [cut, carve, assemble, paint_black, paint_color, stamp]}
  dry_worker: {exchangeable: true,  can: [carve, assemble, stamp]}
  charger:    {exchangeable: false, can: [charge]}
teams:
  - name: woodshop
    stages: [cut, carve]
    optimize: [makespan, actions]
    workspace: {size: [6, 4], pit_stop: [1, 1], obstacles: [[3, 2], [4, 3]], cell_size: 0.5,
                origin: [0.0, 0.0, 0.0]}
    toys: [{id: plank1, slot: 2}, {id: plank2, slot: 5}]
    robots:
      - {name: wd1, type: dry_worker, start: [1, 1], battery: 14, hardware: youbot, tag: 101}
      - {name: wd2, type: dry_worker, start: [1, 1], hardware: youbot, tag: 102}
      - {name: wc1, type: charger, start: [6, 1], hardware: nxt, tag: 103}
  - name: paintshop
    stages: [paint_black, stamp]
    optimize: [makespan, early]
    workspace: {size: [4, 4], pit_stop: [1, 1], obstacles: [[2, 3]], cell_size: 0.5,
                origin: [4.0, 0.0, 0.0]}
    toys: [{id: can1, slot: 3}]
    robots:
      - {name: pw1, type: wet_worker, start: [2, 1], hardware: youbot, tag: 201}
      - {name: pw2, type: wet_worker, start: [4, 1], hardware: youbot, tag: 202}
  - name: stampers
    stages: [stamp]
    optimize: [makespan, actions]
    workspace: {size: [7, 3], pit_stop: [1, 1], obstacles: [[4, 2]], cell_size: 0.5,
                origin: [0.0, 3.0, 0.0]}
    toys: [{id: box1, slot: 3}, {id: box2, slot: 6}]
    robots:
      - {name: sd1, type: dry_worker, start: [2, 1], hardware: youbot, tag: 301}
      - {name: sc1, type: charger, start: [7, 1], hardware: nxt, tag: 302}
