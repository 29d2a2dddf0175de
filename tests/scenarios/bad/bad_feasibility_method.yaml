# Bad scenario: an unknown hybrid-reasoning method for the move check.
# expect: teams[0].feasibility.moves: 'ompl' is not a moves method; use one of: grid, pre, int, grepl, repl
factory:
  name: toy_factory
  max_makespan: 20
robot_types:
  wet_worker: {exchangeable: true, can: [cut]}
teams:
  - name: team1
    stages: [cut]
    feasibility: {moves: ompl, collisions: grepl}
    workspace: {size: [5, 3], pit_stop: [1, 1]}
    toys: [{id: t1, slot: 2}]
    robots:
      - {name: w1, type: wet_worker, start: [1, 2]}
