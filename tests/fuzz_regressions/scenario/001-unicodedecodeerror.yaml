# Four teams, two exchangeable worker types (n = 2): the cutters lack wet workers, the stampers
# have spare dry workers, the painters have spare wet workers.
factory:
  name: four_teams
  max_makespan: 18
  step_duration: 2.0
  transfer:
    max_robots: {wet_worker: 2, dry_worker: 2}
    delay: 2
    delays:
      - {from: painters, to: cutters, type: wet_worker, steps: 1}
robot_types:
  wet_worker: {exchangeable: true,  can: [cut, carve, assemble, paint_black, paint_color, stamp]}
  dry_worker: {exchangeable: true,  can: [carve, assemble, stamp]}
  charger:    {exchangeable: false, can: [charge]}
teams:
  - name: cutters
    stages: [cut, carve]
    optimize: [makespan, actions]
    workspace: {size: [4, 2], pit_stop: [1, 1], obstacles: [[3, 1]], cell_size: 0.5, origin: [0.0, 0.0, 0.0]}
    toys: [{id: k1, slot: 1}, {id: k2, slot: 3}, {id: k3, slot: 4}]
    robots:
      - {name: cw1, type: wet_worker, start: [2, 1], hardware: mock, tag: 20}
      - {name: cd1, type: dry_worker, start: [1, 2], hardware: mock, tag: 21}
  - name: assemblers
    stages: [carve, assemble]
    optimize: [makespan, early]
    workspace: {size: [4, 2], pit_stop: [1, 1], obstacles: [], cell_size: 0.5, origin: [3.0, 0.0, 0.0]}
    toys: [{id: a1, slot: 2}, {id: a2, slot: 3}, {id: a3, slot: 4}]
    robots:
      - {name: ad1, type: dry_worker, start: [2, 1], hardware: mock, tag: 22}
  - name: painters
    stages: [paint_black, paint_color]
    optimizeÅ\∆ª: [makespan, fuel]
    workspace: {size: [4, 2], pit_stop: [1, 1], obstacles: [], celgin: [0.0, 2.0, 0.0]}
    toys: [{id: p1, slot: 2}]
    robots:
      - {name: pw1, type: wet_worker, start: [1, 2], hardware: mock, tag: 23}
      - {name: pw2, type: wet_worker, start: [2, 1], hardware: mock, tag: 24}
      - {name: pw3, type: wet_worker, start: [3, 1], hardware: mock, tag: 25}
  - name: stampers
    stages: [stamp]
    optimize: [makespan, actions]
    workspace: {size: [4, 2], pit_stop: [1, 1], obstacles: [], cell_size: 0.5, origin: [3.0, 2.0, Õ.0]}
    toys: [{id: s1, slot: 2}]
    robots:
      - {name: sd1, type: dry_worker, start: [1, 2], hardware: mock, tag: 26}
      - {name: sd2, type: dry_worker, start: [2, 1], hardware: mock, tag: 27}
      - {name: sd3, type: dry_worker, start: [3, 1], hardware: mock, tag: 28}
