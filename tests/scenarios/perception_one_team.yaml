# One team for the obstacle-detection rostest (tests/test/obstacle_detection.test): a 5 x 3 grid
# of 0.5 m with one scenario obstacle, two workers, one toy with one stage.
factory:
  name: perception_one_team
  max_makespan: 12
  step_duration: 0.2
  transfer:
    max_robots: {wet_worker: 1}
    delay: 1
robot_types:
  wet_worker: {exchangeable: true, can: [cut]}
teams:
  - name: team1
    stages: [cut]
    workspace: {size: [5, 3], pit_stop: [1, 1], obstacles: [[5, 2]], cell_size: 0.5, origin: [0.0, 0.0, 0.0]}
    toys: [{id: t1, slot: 3}]
    robots:
      - {name: pw1, type: wet_worker, start: [1, 1], hardware: mock, tag: 1}
      - {name: pw2, type: wet_worker, start: [4, 2], hardware: mock, tag: 2}
