# One team, one worker, one toy with one stage, for the replanning rostest
# (tests/test/execution_replan.test). The workspace matches team1 in
# factory_drivers/config/workspaces.yaml, so the drivers map its cells.
factory:
  name: replan_one_team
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
    workspace: {size: [5, 3], pit_stop: [1, 1], obstacles: [], cell_size: 0.5, origin: [0.0, 0.0, 0.0]}
    toys: [{id: t1, slot: 3}]
    robots:
      - {name: fw1, type: wet_worker, start: [1, 1], hardware: mock, tag: 1}
