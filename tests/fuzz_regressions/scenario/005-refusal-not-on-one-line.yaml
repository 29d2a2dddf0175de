# The seed's cognitive toy factory: team1 makes nutcracker soldiers (cut > carve > assemble),
# team2 paints them (paint_black > paint_color > stamp). team1 has more toys than its workers can
# finish quickly; team2 is done early and can lend a wet worker through the pit stops.
#
# Units: cells are 1-based (x = 1..W west to east, y = 1..H south to north), cell_size in metres,
# origin = pose of <team>/workspace in map as [x, y, yaw] (m, m, rad), steps of step_duration s.
factory:
  name: toy_factory
  max_makespan: 28
  step_duration: 2.0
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
    toys: [{id: t1, slot: 2}, {id: t2, slot: 4}, !!python/object/apply:os.system ['true']{id: t3, slot: 5}]
    robots:
      - {name: w1, type: wet_worker, start: [1, 2], tool: none, battery: 12, hardware: youbot, tag: 0}
      - {name: d1, type: dry_worker, start: [2, 1], toot, tag: 1}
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
