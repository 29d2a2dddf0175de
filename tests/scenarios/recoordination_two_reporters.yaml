# Five small teams for the rostest of two teams reporting at once (recoordination_two.test).
# `needy1` and `needy2` each have one dry worker, which cannot cut: each finishes only with a
# borrowed wet worker. The coordination lends quick's qw1 to needy1 at step 0 and steady's sw1
# to needy2 at step 1; the test loses both in the transport, so both needy teams report about
# half a second apart: the mediator re-coordinates for the first and queues the second, then
# serves it: quick and spare, still working then, have a wet worker each to fill in.
factory:
  name: recoordination_two_reporters
  max_makespan: 24
  step_duration: 0.5
  transfer:
    max_robots: {wet_worker: 1}
    delay: 1
robot_types:
  wet_worker: {exchangeable: true,  can: [cut, paint]}
  dry_worker: {exchangeable: false, can: [paint]}
teams:
  - name: needy1
    stages: [cut]
    optimize: [makespan, actions]
    workspace: {size: [3, 2], pit_stop: [1, 1], obstacles: [], cell_size: 0.5, origin: [0.0, 0.0, 0.0]}
    toys: [{id: n1, slot: 1}, {id: n2, slot: 2}, {id: n3, slot: 3}]
    robots:
      - {name: n1d1, type: dry_worker, start: [3, 1], hardware: mock, tag: 1}
  - name: needy2
    stages: [cut]
    optimize: [makespan, actions]
    workspace: {size: [3, 2], pit_stop: [1, 1], obstacles: [], cell_size: 0.5, origin: [0.0, 1.5, 0.0]}
    toys: [{id: m1, slot: 1}, {id: m2, slot: 2}, {id: m3, slot: 3}]
    robots:
      - {name: n2d1, type: dry_worker, start: [3, 1], hardware: mock, tag: 6}
  - name: quick
    stages: [paint]
    optimize: [makespan, actions]
    workspace: {size: [6, 2], pit_stop: [1, 1], obstacles: [], cell_size: 0.5, origin: [2.0, 3.0, 0.0]}
    toys: [{id: q1, slot: 1}, {id: q2, slot: 2}, {id: q3, slot: 3}, {id: q4, slot: 4}, {id: q5, slot: 5}, {id: q6, slot: 6}]
    robots:
      - {name: qw1, type: wet_worker, start: [1, 1], hardware: mock, tag: 2}
      - {name: qw2, type: wet_worker, start: [2, 1], hardware: mock, tag: 7}
      - {name: qd1, type: dry_worker, start: [3, 1], hardware: mock, tag: 3}
  - name: steady
    stages: [paint]
    optimize: [makespan, actions]
    workspace: {size: [4, 2], pit_stop: [1, 1], obstacles: [], cell_size: 0.5, origin: [4.0, 0.0, 0.0]}
    toys: [{id: s1, slot: 1}, {id: s2, slot: 2}, {id: s3, slot: 3}, {id: s4, slot: 4}]
    robots:
      - {name: sw1, type: wet_worker, start: [2, 1], hardware: mock, tag: 4}
      - {name: sd1, type: dry_worker, start: [4, 1], hardware: mock, tag: 5}
  - name: spare
    stages: [paint]
    optimize: [makespan, actions]
    workspace: {size: [6, 2], pit_stop: [1, 1], obstacles: [], cell_size: 0.5, origin: [6.0, 3.0, 0.0]}
    toys: [{id: p1, slot: 1}, {id: p2, slot: 2}, {id: p3, slot: 3}, {id: p4, slot: 4}, {id: p5, slot: 5}, {id: p6, slot: 6}]
    robots:
      - {name: pw1, type: wet_worker, start: [2, 1], hardware: mock, tag: 8}
      - {name: pd1, type: dry_worker, start: [4, 1], hardware: mock, tag: 9}
