# Three small teams for the re-coordination rostest (recoordination.test). `needy` has one dry
# worker, which cannot cut: it finishes only with a borrowed wet worker. `quick` can lend one at
# once and is done early; `steady` has more to paint and can lend its wet worker later. The test
# loses the first lent robot in the transport, so `needy` cannot keep its commitment and the
# mediator re-coordinates: `steady` fills in.
factory:
  name: recoordination_three_teams
  max_makespan: 24
  step_duration: 0.5
  transfer:
    max_robots: {wet_worker: 1}
    delay: 1
robot_types:
  wet_worker: {exchangeable: true,  can: [cut, paint]}
  dry_worker: {exchangeable: false, can: [paint]}
teams:
  - name: needy
    stages: [cut]
    optimize: [makespan, actions]
    workspace: {size: [3, 2], pit_stop: [1, 1], obstacles: [], cell_size: 0.5, origin: [0.0, 0.0, 0.0]}
    toys: [{id: n1, slot: 2}]
    robots:
      - {name: nd1, type: dry_worker, start: [3, 1], hardware: mock, tag: 1}
  - name: quick
    stages: [paint]
    optimize: [makespan, actions]
    workspace: {size: [3, 2], pit_stop: [1, 1], obstacles: [], cell_size: 0.5, origin: [2.0, 0.0, 0.0]}
    toys: [{id: q1, slot: 3}]
    robots:
      - {name: qw1, type: wet_worker, start: [1, 1], hardware: mock, tag: 2}
      - {name: qd1, type: dry_worker, start: [3, 1], hardware: mock, tag: 3}
  - name: steady
    stages: [paint]
    optimize: [makespan, actions]
    workspace: {size: [4, 2], pit_stop: [1, 1], obstacles: [], cell_size: 0.5, origin: [4.0, 0.0, 0.0]}
    toys: [{id: s1, slot: 1}, {id: s2, slot: 2}, {id: s3, slot: 3}, {id: s4, slot: 4}]
    robots:
      - {name: sw1, type: wet_worker, start: [2, 1], hardware: mock, tag: 4}
      - {name: sd1, type: dry_worker, start: [4, 1], hardware: mock, tag: 5}
