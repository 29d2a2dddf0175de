"""The multi-shot loop (solver.TeamSolver), the query engine's groundings, and the ROS-free core
of the team_planner node (team_host.TeamPlannerHost). Tiny instances, no roscore."""
from __future__ import annotations

import logging
import sys
from typing import Any, Dict, List

import pytest

from factory_planning import hybrid
from factory_planning.costs import trapezoid_time_s
from factory_planning.instance import team_facts
from factory_planning.protocol import Query
from factory_planning.solver import TeamSolver
from factory_planning.team_host import TeamPlannerHost
from factory_planning.team_planner import TeamPlanner
from scenario_builder import tiny_scenario

TWO_WORKERS = [{"name": "w1", "type": "wet_worker", "start": [1, 1]},
               {"name": "w2", "type": "wet_worker", "start": [3, 1]}]


class RepairAgain:
    """A checker that rejects the first `rounds` models it is shown (the hook TeamSolver calls
    after every model; hybrid.Feasibility adds constraints there)."""

    def __init__(self, rounds: int):
        self.rounds = rounds
        self.seen = 0

    def attach(self, solver: TeamSolver) -> None:
        pass

    def repair(self, solver: TeamSolver, model: Any) -> bool:
        self.seen += 1
        return self.seen <= self.rounds


def test_repair_rounds_are_a_loop_not_recursion():
    # far more rounds than Python's recursion limit: a recursive solve ends in RecursionError
    rounds = sys.getrecursionlimit() + 200
    team = tiny_scenario().teams[0]
    checker = RepairAgain(rounds)
    instance = team_facts(team, tiny_scenario().robot_types, 10, hybrid=checker)
    solver = TeamSolver(instance)
    model = solver.solve(10)
    assert model is not None and model.completion <= 10
    assert checker.seen == rounds + 1 and solver.stats.solves == rounds + 1


def test_a_rejected_plan_is_solved_again_and_an_accepted_one_returned():
    scenario = tiny_scenario()
    checker = RepairAgain(2)
    instance = team_facts(scenario.teams[0], scenario.robot_types, 10, hybrid=checker)
    solver = TeamSolver(instance)
    assert solver.solve(10) is not None and checker.seen == 3
    unsat = RepairAgain(5)
    instance = team_facts(scenario.teams[0], scenario.robot_types, 10, hybrid=unsat)
    assert TeamSolver(instance).solve(1) is None and unsat.seen == 0    # no model, no check


def test_query_groundings_are_the_translators_facts_for_their_horizon():
    scenario = tiny_scenario(max_makespan=30)
    with TeamPlanner(scenario, "team1") as planner:
        engine = planner.engine
        assert planner.min_makespan() == 7
        grounded = engine.solver_for(7).instance
        assert 7 <= grounded.horizon < 30          # lower bound + GROUND_AHEAD, below k
        assert grounded.text == planner._query_facts(grounded.horizon).text
        assert f"horizon({grounded.horizon})." in grounded.text
        assert "horizon(30)." not in grounded.text
        assert engine.instance.horizon == 30 and "horizon(30)." in engine.instance.text
        # a question above the grounding rebuilds it from the translator, for the new horizon
        rebuilt = engine.solver_for(29).instance
        assert rebuilt.horizon == 29 and rebuilt.text == planner._query_facts(29).text


def test_missing_library_time_estimate_is_logged_not_printed(monkeypatch, caplog, capsys):
    monkeypatch.setitem(sys.modules, "factory_feasibility", None)      # as if not built
    monkeypatch.setattr(hybrid, "_missing_module_reported", False)
    # no front end's handler (an earlier cogfactory call in this process installs one)
    monkeypatch.setattr(logging.getLogger("factory_planning"), "handlers", [])
    with caplog.at_level(logging.WARNING, logger="factory_planning"):
        assert hybrid.move_time_estimate() is trapezoid_time_s
        assert hybrid.move_time_estimate() is trapezoid_time_s
    warnings = [r for r in caplog.records if r.name == "factory_planning.hybrid"]
    assert len(warnings) == 1                                           # once per process
    assert warnings[0].levelno == logging.WARNING
    assert warnings[0].getMessage().startswith(
        "time costs use the trapezoid estimate: the feasibility module factory_feasibility is "
        "not importable")
    out, err = capsys.readouterr()
    assert out == "" and err == ""                  # a node routes the record to rosout


def test_cli_prints_library_warnings_on_stderr(monkeypatch, capsys):
    from factory_planning.logs import to_stderr
    monkeypatch.setitem(sys.modules, "factory_feasibility", None)
    monkeypatch.setattr(hybrid, "_missing_module_reported", False)
    to_stderr("cogfactory")
    hybrid.move_time_estimate()
    assert capsys.readouterr().err.startswith(
        "cogfactory: warning: time costs use the trapezoid estimate: ")


# -- the team_planner node's core -------------------------------------------------------------

class CountingPlanners:
    """Makes real TeamPlanners and counts how often each is closed."""

    def __init__(self, monkeypatch: pytest.MonkeyPatch):
        self.made: List[TeamPlanner] = []
        self.closed: Dict[int, int] = {}
        close = TeamPlanner.close

        def counting_close(planner: TeamPlanner) -> None:
            self.closed[id(planner)] = self.closed.get(id(planner), 0) + 1
            close(planner)
        monkeypatch.setattr(TeamPlanner, "close", counting_close)

    def __call__(self, scenario: Any, team: str, jobs: int) -> TeamPlanner:
        self.made.append(TeamPlanner(scenario, team, jobs=jobs))
        return self.made[-1]


def workers_of(planner: TeamPlanner) -> List[Any]:
    assert planner._pool is not None, "the batch did not start the worker pool"
    return [process for process, _conn in planner._pool.workers]


BATCH = [Query("Q1", 4), Query("Q1", 5)]      # the optimum with two workers is 5


def test_host_closes_the_planner_in_use_and_each_replaced_one_once(monkeypatch):
    planners = CountingPlanners(monkeypatch)
    scenario = tiny_scenario(robots=TWO_WORKERS)
    host = TeamPlannerHost(scenario, jobs=2, make_planner=planners)
    assert host.answer(BATCH) == [False, True]
    first_workers = workers_of(host.planner)
    assert all(p.is_alive() for p in first_workers)
    assert host.set_obstacles({(4, 2)}) is True
    first, second = planners.made
    assert host.planner is second
    assert planners.closed == {id(first): 1}
    assert not any(p.is_alive() for p in first_workers)
    assert host.set_obstacles({(4, 2)}) is False          # unchanged: no rebuild
    assert host.answer(BATCH) == [False, True]
    second_workers = workers_of(second)
    host.close()                                          # the node's shutdown hook
    assert planners.closed == {id(first): 1, id(second): 1}
    assert not any(p.is_alive() for p in second_workers)


def test_host_keeps_cells_robots_and_toys_need_free(caplog):
    scenario = tiny_scenario(robots=TWO_WORKERS)
    host = TeamPlannerHost(scenario)
    with caplog.at_level(logging.INFO, logger="factory_planning"):
        host.set_obstacles({(1, 1), (2, 2), (3, 2), (9, 9)})
    obstacles = host.planner.team.workspace.obstacles
    assert obstacles == frozenset({(3, 2)})     # pit stop, line cell (2,2), off-grid kept out
    messages = [r.getMessage() for r in caplog.records]
    assert ("team1: perceived obstacles at [(1, 1), (2, 2), (9, 9)] ignored: the pit stop, "
            "robot start cells and line cells must stay free") in messages
    assert "team1: 1 perceived obstacle(s) now in the planning facts" in messages
    host.close()


def test_host_replans_keep_the_robots_current_cells_free_not_their_starts():
    from factory_planning.instance import RobotState, TeamState
    scenario = tiny_scenario(robots=TWO_WORKERS, toys=[{"id": "t1", "slot": 2}])
    host = TeamPlannerHost(scenario)
    host.assign([], horizon=10)
    # w2 left its start (3,1) for (3,2); an obstacle now stands on (3,1), none under w2
    state = TeamState(robots={"w1": RobotState((1, 1)), "w2": RobotState((3, 2))})
    host.replan(1, state, extra_obstacles={(3, 1), (3, 2)})
    assert host.planner.team.workspace.obstacles == frozenset({(3, 1)})
    planner = host.planner
    host.replan(1, state, extra_obstacles={(3, 1)})      # the same obstacles: no rebuild
    assert host.planner is planner
    host.close()


def test_host_replans_with_the_assigned_commitments_and_extra_obstacles():
    from factory_planning.instance import RobotState, TeamState
    from factory_planning.protocol import Commitment
    scenario = tiny_scenario(robots=TWO_WORKERS, toys=[{"id": "t1", "slot": 2}])
    host = TeamPlannerHost(scenario)
    lend = [Commitment("lend", "wet_worker", 1, 0)]
    plan = host.assign(lend, horizon=10)
    assert host.commitments == lend
    assert any(a["action"] == "lend" and a["t"] == 0 for a in plan.actions)
    state = TeamState(robots={"w2": RobotState((2, 1))}, done=host.done_counts(["t1:cut"]))
    assert host.done_counts(["t1:cut", "t1:carve", "t9:paint"]) == {"t1": 2}
    replanned = host.replan(1, state, extra_obstacles={(3, 2)})
    assert host.perceived == frozenset({(3, 2)})
    assert all(a["t"] >= 1 for a in replanned.actions)
    assert [a["stage"] for a in replanned.actions if a["action"] == "process"] == ["carve"]
    host.close()
