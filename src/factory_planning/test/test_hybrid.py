"""Hybrid reasoning (factory_planning.hybrid): PRE, INT, GREPL and REPL against the OMPL
feasibility library.

These tests need the compiled module `factory_feasibility`. The package's catkin test target
(`catkin_make run_tests_factory_planning`) runs them in the devel environment; by hand:

    source <ws>/devel/setup.bash
    .venv/bin/python -m pytest -q src/factory_planning/test/test_hybrid.py

Without the module they fail (not skip) and say so.
"""
from __future__ import annotations

import copy
from typing import Any, Dict, List, Optional, Tuple

import pytest

from factory_planning import hybrid
from factory_planning.costs import trapezoid_time_s
from factory_planning.instance import neighbour_moves
from factory_planning.plan_io import TeamPlan, team_plan_to_json
from factory_planning.protocol import Query
from factory_planning.scenario import Scenario, ScenarioError, parse_scenario
from factory_planning.team_planner import TeamPlanner
from factory_planning.validator import validate_team_plan

try:
    import factory_feasibility as ff
    MISSING: Optional[str] = None
except ImportError as err:          # reported by the fixture below, as a failure
    ff = None
    MISSING = str(err)

Cell = Tuple[int, int]


@pytest.fixture(autouse=True)
def feasibility_module() -> None:
    if MISSING is not None:
        pytest.fail(f"factory_feasibility is not importable ({MISSING}); build the workspace "
                    "and `source <ws>/devel/setup.bash` (see this file's docstring)",
                    pytrace=False)


# -- scenarios ----------------------------------------------------------------------------------

# A 5x3 workspace with the obstacle (3,2) and a shelf 5 cm deep along the south wall in cell
# (3,1): a disc of radius 0.22 m no longer fits into (3,1) (0.20 m to the shelf), one of 0.15 m
# does. The grid rule knows only obstacle cells, so it lets the wide robot take the short
# southern route (4 moves) instead of the northern one (5 moves).
SHELF = [1.0, 0.0, 1.5, 0.05]
WIDE_M, THIN_M = 0.22, 0.15


def narrow_document(feasibility: Optional[Dict[str, Any]], radius: float = WIDE_M
                    ) -> Dict[str, Any]:
    document = {
        "factory": {"name": "narrow_passage", "max_makespan": 12},
        "robot_types": {"wet_worker": {"exchangeable": True, "can": ["cut"], "radius": radius}},
        "teams": [{
            "name": "team1", "stages": ["cut"],
            "workspace": {"size": [5, 3], "pit_stop": [1, 1], "obstacles": [[3, 2]]},
            "toys": [{"id": "t1", "slot": 5}],
            "robots": [{"name": "w1", "type": "wet_worker", "start": [2, 1], "tool": "cut"}],
        }],
    }
    if feasibility is not None:
        document["teams"][0]["feasibility"] = feasibility
    return document


# A 3x2 workspace, pit stop (3,1). w2 holds the tool and goes from (2,1) to the toy's cell
# (1,2). The only one-move way is the diagonal past (1,1), where w1 stands; for discs of
# 0.2 m the diagonal passes w1's centre at 0.35 m < 0.4 m, and every other step of w1 in that
# step is forbidden by the grid rules or collides too. The grid rules allow the diagonal.
def squeeze_document(feasibility: Optional[Dict[str, Any]]) -> Dict[str, Any]:
    document = {
        "factory": {"name": "squeeze", "max_makespan": 8},
        "robot_types": {"wet_worker": {"exchangeable": True, "can": ["cut"], "radius": 0.2}},
        "teams": [{
            "name": "team1", "stages": ["cut"],
            "workspace": {"size": [3, 2], "pit_stop": [3, 1]},
            "toys": [{"id": "t1", "slot": 1}],
            "robots": [{"name": "w1", "type": "wet_worker", "start": [1, 1]},
                       {"name": "w2", "type": "wet_worker", "start": [2, 1], "tool": "cut"}],
        }],
    }
    if feasibility is not None:
        document["teams"][0]["feasibility"] = feasibility
    return document


def plan_for(document: Dict[str, Any], **kwargs: Any) -> Tuple[Scenario, TeamPlan]:
    scenario = parse_scenario(document, document["factory"]["name"])
    with TeamPlanner(scenario, "team1") as planner:
        return scenario, planner.plan(**kwargs)


def geometric_violations(scenario: Scenario, plan: TeamPlan) -> List[str]:
    """hybrid.geometric_violations of a team1 plan (tested on its own below)."""
    return hybrid.geometric_violations(scenario, "team1", plan.actions, plan.makespan)


def assert_valid(scenario: Scenario, plan: TeamPlan) -> None:
    assert validate_team_plan(scenario, "team1", team_plan_to_json(plan)) == []


# -- the geometric replay itself (the benchmark and the tests below rely on it) ----------------

def move(t: int, robot: str, to: Cell) -> Dict[str, Any]:
    return {"t": t, "robot": robot, "action": "move", "to": list(to)}


def test_replay_reports_a_move_the_footprint_cannot_make():
    wide = parse_scenario(narrow_document({"moves": "grid", "boxes": [SHELF]}), "wide")
    actions = [move(0, "w1", (3, 1)), move(1, "w1", (4, 1))]
    assert hybrid.geometric_violations(wide, "team1", actions, 2) == [
        "step 0 w1: (2, 1)->(3, 1) is infeasible for its footprint",
        "step 1 w1: (3, 1)->(4, 1) is infeasible for its footprint"]
    thin = parse_scenario(narrow_document({"moves": "grid", "boxes": [SHELF]}, radius=THIN_M),
                          "thin")
    assert hybrid.geometric_violations(thin, "team1", actions, 2) == []
    no_shelf = parse_scenario(narrow_document(None), "plain")     # no key: obstacle cells only
    assert hybrid.geometric_violations(no_shelf, "team1", actions, 2) == []


def test_replay_reports_concurrent_collisions_off_the_pit_stop_only():
    scenario = parse_scenario(squeeze_document(None), "squeeze")
    diagonal = [move(0, "w2", (1, 2))]                  # past w1 standing at (1,1)
    assert hybrid.geometric_violations(scenario, "team1", diagonal, 1) == [
        "step 0: w1 and w2 collide"]
    assert hybrid.geometric_violations(scenario, "team1", diagonal, 0) == []   # not replayed
    apart = [move(0, "w1", (1, 2)), move(0, "w2", (3, 1))]         # w2 into the pit stop
    assert hybrid.geometric_violations(scenario, "team1", apart, 1) == []


def test_replay_places_borrowed_robots_at_the_pit_stop_with_their_types_footprint():
    scenario = parse_scenario(narrow_document({"moves": "grid", "boxes": [SHELF]}), "b")
    borrowed = "borrowed:wet_worker:1"
    actions = [move(0, "w1", (1, 2)),                   # out of the borrowed robot's way
               move(1, borrowed, (2, 1)),               # its first move: from the pit stop
               move(2, borrowed, (3, 1)), move(3, "x9", (1, 3))]
    assert hybrid.geometric_violations(scenario, "team1", actions, 4) == [
        "step 2 borrowed:wet_worker:1: (2, 1)->(3, 1) is infeasible for its footprint",
        "step 3 x9: not a robot of team1"]


# -- moves: PRE / INT / GREPL / REPL ------------------------------------------------------------

def test_grid_rule_plan_violates_the_geometry():
    scenario, plan = plan_for(narrow_document({"moves": "grid", "boxes": [SHELF]}))
    assert_valid(scenario, plan)
    assert plan.makespan == 5
    problems = geometric_violations(scenario, plan)
    assert problems and all("infeasible" in p for p in problems)
    assert plan.stats["feasibility"]["checks"] == 0


@pytest.mark.parametrize("method", ["pre", "int", "grepl", "repl"])
def test_each_method_gives_a_feasible_optimal_plan(method):
    scenario, plan = plan_for(narrow_document({"moves": method, "boxes": [SHELF]}))
    assert_valid(scenario, plan)
    assert geometric_violations(scenario, plan) == []
    assert plan.makespan == 6               # the northern route: 5 moves + cut
    stats = plan.stats["feasibility"]
    assert stats["method"] == {"moves": method, "collisions": "none", "collision_scope": "any"}
    assert stats["checks"] > 0
    if method in ("pre", "int"):
        assert stats["replans"] == 0
    else:
        assert stats["replans"] >= 1
    if method == "grepl":
        assert stats["move_constraints"] >= 1 and stats["excluded_plans"] == 0
    if method == "repl":
        assert stats["excluded_plans"] == stats["replans"] and stats["move_constraints"] == 0


def test_int_checks_only_moves_the_search_considers():
    _, pre = plan_for(narrow_document({"moves": "pre", "boxes": [SHELF]}))
    _, interleaved = plan_for(narrow_document({"moves": "int", "boxes": [SHELF]}))
    # PRE checks every pair of neighbouring free cells, INT a subset of the grid's moves
    scenario = parse_scenario(narrow_document(None), "plain")
    neighbours = len(neighbour_moves(scenario.team("team1").workspace))
    assert pre.stats["feasibility"]["move_checks"] == neighbours
    assert 0 < interleaved.stats["feasibility"]["move_checks"] < neighbours


def test_pre_is_footprint_aware():
    _, thin = plan_for(narrow_document({"moves": "pre", "boxes": [SHELF]}, radius=THIN_M))
    _, wide = plan_for(narrow_document({"moves": "pre", "boxes": [SHELF]}, radius=WIDE_M))
    assert thin.makespan == 5 and wide.makespan == 6
    assert any(a.get("to") == [3, 1] for a in thin.actions)


def test_pre_denies_moves_per_type():
    document = narrow_document({"moves": "pre", "collisions": "grepl", "boxes": [SHELF]})
    document["robot_types"]["dry_worker"] = {"exchangeable": True, "can": ["cut"],
                                             "radius": THIN_M}
    document["teams"][0]["robots"].append({"name": "d1", "type": "dry_worker",
                                           "start": [1, 3]})
    scenario = parse_scenario(document, "two_types")
    with TeamPlanner(scenario, "team1") as planner:
        text = planner.engine.instance.text
        assert "edge((2,1),(3,1))." in text          # the thin type has the move
        feasibility = planner.hybrid
        union, per_type = feasibility.pre_moves()
        assert ((2, 1), (3, 1)) in per_type["dry_worker"]
        assert ((2, 1), (3, 1)) not in per_type["wet_worker"]
        plan = planner.plan()
    assert_valid(scenario, plan)
    assert geometric_violations(scenario, plan) == []
    assert not any(a["robot"] == "w1" and a.get("to") == [3, 1] for a in plan.actions)


def test_queries_follow_the_geometry():
    for method, expected in (("grid", True), ("pre", False), ("int", False), ("grepl", False)):
        scenario = parse_scenario(narrow_document({"moves": method, "boxes": [SHELF]}), "q")
        with TeamPlanner(scenario, "team1") as planner:
            assert planner.answer(Query("Q1", 5)) is expected, method
            assert planner.answer(Query("Q1", 6)) is True
            assert planner.min_makespan() == (5 if expected else 6)


# -- collisions: GREPL / REPL -------------------------------------------------------------------

def test_grid_rules_allow_a_colliding_plan():
    scenario, plan = plan_for(squeeze_document(None))
    assert_valid(scenario, plan)
    assert plan.makespan == 2
    problems = geometric_violations(scenario, plan)
    assert problems and all("collide" in p for p in problems)
    assert "feasibility" not in plan.stats


@pytest.mark.parametrize("moves, scope", [("grid", "any"), ("pre", "any"), ("int", "any"),
                                          ("grid", "step")])
def test_grepl_adds_collision_constraints_until_feasible(moves, scope):
    scenario, plan = plan_for(squeeze_document({"moves": moves, "collisions": "grepl",
                                                "collision_scope": scope}))
    assert_valid(scenario, plan)
    assert geometric_violations(scenario, plan) == []
    assert plan.makespan == 3
    stats = plan.stats["feasibility"]
    assert stats["collision_constraints"] >= 1 and stats["replans"] >= 1
    assert stats["collision_checks"] >= 1 and stats["excluded_plans"] == 0


def test_repl_excludes_plans_until_feasible():
    scenario, plan = plan_for(squeeze_document({"collisions": "repl"}))
    assert_valid(scenario, plan)
    assert geometric_violations(scenario, plan) == []
    assert plan.makespan == 3
    stats = plan.stats["feasibility"]
    assert stats["excluded_plans"] >= 1 and stats["collision_constraints"] == 0


def test_repl_gives_up_after_max_replans():
    scenario = parse_scenario(squeeze_document({"collisions": "repl", "max_replans": 1}), "s")
    with TeamPlanner(scenario, "team1") as planner:
        with pytest.raises(hybrid.HybridError, match="after 1 replans"):
            planner.plan()


def test_grepl_collision_part_names_robots_cells_and_step():
    for scope in ("any", "step"):
        scenario = parse_scenario(squeeze_document({"collisions": "grepl",
                                                    "collision_scope": scope}), "s")
        with TeamPlanner(scenario, "team1") as planner:
            assert planner.answer(Query("Q1", 2)) is False
            learned = planner.hybrid._collisions
            part = planner.hybrid._collision_part(*sorted(learned)[0])
        assert learned and all(c[6] == 0 for c in learned)      # all in step 0
        assert ("w1", (1, 1), (1, 1), "w2", (2, 1), (1, 2), 0) in learned
        assert part[0] == ("collision" if scope == "step" else "collision_any")
        assert len(part[1]) == (7 if scope == "step" else 6)


# -- default, time estimates, scenario key ------------------------------------------------------

def test_without_the_key_nothing_changes():
    scenario = parse_scenario(narrow_document(None), "plain")
    assert scenario.team("team1").feasibility is None
    with TeamPlanner(scenario, "team1") as planner:
        assert planner.hybrid is None
        plan = planner.plan()
    assert plan.makespan == 5 and "feasibility" not in plan.stats


def test_time_optimisation_uses_the_library_estimate():
    estimate = hybrid.move_time_estimate()
    assert estimate is not trapezoid_time_s            # the library's, not the fallback
    scenario = parse_scenario(narrow_document({"moves": "pre", "boxes": [SHELF]}), "t")
    rt = scenario.robot_types["wet_worker"]
    assert estimate(rt, 0.5) == pytest.approx(ff.trapezoid_time(0.5, rt.max_speed,
                                                                rt.max_accel), rel=1e-6)
    _, plan = plan_for(narrow_document({"moves": "pre", "boxes": [SHELF]}), optimize="time")
    assert plan.makespan == 6 and plan.cost["time"] > 0


@pytest.mark.parametrize("change, message", [
    ({"moves": "pre", "boxes": [[1.0, 0.0, 0.5, 0.1]]},
     "teams[0].feasibility.boxes[0]: [1.0, 0.0, 0.5, 0.1] is not a box inside the 2.5 x 1.5 m "
     "workspace; use 0 <= min < max <= the workspace size"),
    ({"collisions": "always"},
     "teams[0].feasibility.collisions: 'always' is not a collisions method; use one of: none, "
     "grepl, repl"),
    ({"max_replans": 0}, "teams[0].feasibility.max_replans: 0 is below 1; use a value of at "
                         "least 1"),
    ({"moves": "pre", "speed": 2}, "teams[0].feasibility.speed: unknown key; remove it or use "
                                   "one of: moves, collisions, boxes, max_replans, "
                                   "collision_scope"),
])
def test_bad_feasibility_entries(change, message):
    with pytest.raises(ScenarioError) as err:
        parse_scenario(narrow_document(copy.deepcopy(change)), "bad.yaml")
    assert str(err.value) == f"bad.yaml: {message}"
