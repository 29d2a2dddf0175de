"""Where the demo's run-time obstacle goes (factory_bringup.obstacle_pick), no roscore."""
from factory_bringup.obstacle_pick import Move, Pick, cells_at, pick_cell
from factory_planning.scenario import parse_scenario_text

TEAM = parse_scenario_text("""
factory: {name: p, max_makespan: 20}
robot_types:
  wet_worker: {exchangeable: true, can: [cut]}
teams:
  - name: t
    stages: [cut]
    workspace: {size: [5, 3], pit_stop: [1, 1], obstacles: [[3, 2]]}
    toys: [{id: y, slot: 5}]
    robots:
      - {name: a, type: wet_worker, start: [1, 2]}
      - {name: b, type: wet_worker, start: [4, 1]}
""", "p.yaml").team("t")

# a goes east to the toy's line cell (5, 3) and back down; b stays on (4, 1)
MOVES = [Move(0, "a", (2, 1)), Move(1, "a", (3, 1)), Move(2, "a", (4, 2)),
         Move(3, "a", (5, 3)), Move(5, "a", (4, 1)), Move(6, "a", (5, 1)),
         Move(7, "borrowed:wet_worker:1", (2, 1))]


def test_robots_are_where_the_plan_has_them_at_a_step():
    assert cells_at(TEAM, MOVES, 0) == {"a": (1, 2), "b": (4, 1),
                                        "borrowed:wet_worker:1": (1, 1)}
    assert cells_at(TEAM, MOVES, 4)["a"] == (5, 3)


def test_the_first_move_far_enough_ahead_into_a_cell_free_and_not_needed():
    assert pick_cell(TEAM, MOVES, 0, lead_steps=2) == Pick((4, 2), 2, "a")
    # (5, 3) is the toy's line cell and (4, 1) has b on it: (5, 1) at step 6
    assert pick_cell(TEAM, MOVES, 0, lead_steps=3) == Pick((5, 1), 6, "a")


def test_the_pit_stop_and_the_end_of_the_plan_give_nothing():
    pit = [Move(4, "a", (1, 1))]
    assert pick_cell(TEAM, pit, 0, lead_steps=1) is None
    assert pick_cell(TEAM, MOVES, 7, lead_steps=1) is None
