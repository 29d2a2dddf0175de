# Bad scenario: more replans per question than the planner allows (each one grounds another
# part on a long-lived Control; a value this large once ended in a RecursionError).
# expect: teams[0].feasibility.max_replans: 1000000 is above 10000; use a value of at most 10000
factory:
  name: toy_factory
  max_makespan: 20
robot_types:
  wet_worker: {exchangeable: true, can: [cut]}
teams:
  - name: team1
    stages: [cut]
    feasibility: {moves: repl, collisions: repl, max_replans: 1000000}
    workspace: {size: [5, 3], pit_stop: [1, 1]}
    toys: [{id: t1, slot: 2}]
    robots:
      - {name: w1, type: wet_worker, start: [1, 2]}
