"""Team planner: minimum makespans against a breadth-first search, plans against the validator,
queries, commitments and secondary optimisations. Tiny instances only (no roscore)."""
from __future__ import annotations

import itertools
import json
from collections import deque
from typing import Optional

import pytest

from factory_planning.cli import main
from factory_planning.plan_io import team_plan_from_json, team_plan_to_json
from factory_planning.scenario import Scenario, parse_scenario
from factory_planning.team_planner import (Commitment, PlanningError, Query, QueryError,
                                           RobotState, TeamPlanner, TeamState, lower_bound)
from factory_planning.validator import validate_team_plan
from scenario_builder import tiny_document

WET = "wet_worker"
DRY = "dry_worker"


def scenario(width=3, height=2, robots=None, toys=None, obstacles=(), stages=("cut", "carve"),
             max_makespan=12, transfer=None) -> Scenario:
    doc = tiny_document(width=width, height=height, obstacles=obstacles, robots=robots,
                        toys=toys, stages=stages, max_makespan=max_makespan)
    if transfer is not None:
        doc["factory"]["transfer"] = transfer
    return parse_scenario(doc, "tiny.yaml")


def check_valid(sc: Scenario, plan, commitments=()) -> dict:
    entry = team_plan_to_json(plan)
    violations = validate_team_plan(sc, "team1", json.loads(json.dumps(entry)), commitments)
    assert violations == [], str(violations[0])
    return entry


# ---------------------------------------------------------------------------------------------
# Breadth-first search over joint states (no battery, no charger): the reference optimum
# ---------------------------------------------------------------------------------------------

def diagonal(a, b) -> bool:
    return abs(a[0] - b[0]) == 1 and abs(a[1] - b[1]) == 1


def bfs_makespan(sc: Scenario, limit: int = 20, state=None) -> Optional[int]:
    """Minimum makespan by breadth-first search; `state` = (cells, tools, done) overrides the
    scenario's start (robots in scenario order, toys in scenario order)."""
    team = sc.teams[0]
    ws = team.workspace
    robots = team.robots
    caps = [sc.robot_types[r.type].stages for r in robots]
    toys = team.toys
    n_stages = len(team.stages)

    def moves_from(cell):
        out = []
        for dx, dy in itertools.product((-1, 0, 1), repeat=2):
            to = (cell[0] + dx, cell[1] + dy)
            if (dx, dy) == (0, 0) or not ws.free(to):
                continue
            if dx and dy and (not ws.free((cell[0] + dx, cell[1]))
                              or not ws.free((cell[0], cell[1] + dy))):
                continue
            out.append(to)
        return out

    def options(i, pos, tool, done):
        opts = [("wait",)]
        opts += [("move", to) for to in moves_from(pos)]
        if pos == ws.pit_stop:
            opts += [("tool", s) for s in team.stages if s in caps[i] and s != tool]
        for j, toy in enumerate(toys):
            if done[j] < n_stages and pos == ws.line_cell(toy.slot):
                stage = team.stages[done[j]]
                if tool == stage and stage in caps[i]:
                    opts.append(("process", j))
        return opts

    start = (tuple(r.start for r in robots), tuple(r.tool for r in robots),
             tuple(0 for _ in toys)) if state is None else state
    seen = {start}
    frontier = deque([(start, 0)])
    while frontier:
        (pos, tools, done), depth = frontier.popleft()
        if all(d == n_stages for d in done):
            return depth
        if depth >= limit:
            continue
        per_robot = [options(i, pos[i], tools[i], done) for i in range(len(robots))]
        for combo in itertools.product(*per_robot):
            nxt = list(pos)
            for i, a in enumerate(combo):
                if a[0] == "move":
                    nxt[i] = a[1]
            occupied = [c for c in nxt if c != ws.pit_stop]
            if len(occupied) != len(set(occupied)):
                continue
            bad = False
            for i, k in itertools.combinations(range(len(robots)), 2):
                if combo[i][0] == "move" and combo[k][0] == "move":
                    if pos[i] == nxt[k] and pos[k] == nxt[i]:
                        bad = True
                    block = {pos[i], nxt[i], (pos[i][0], nxt[i][1]), (nxt[i][0], pos[i][1])}
                    if diagonal(pos[i], nxt[i]) and diagonal(pos[k], nxt[k]) and \
                            {pos[k], nxt[k]} == block - {pos[i], nxt[i]}:
                        bad = True
            processed = [a[1] for a in combo if a[0] == "process"]
            if bad or len(processed) != len(set(processed)):
                continue
            new_tools = tuple(a[1] if a[0] == "tool" else tools[i] for i, a in enumerate(combo))
            new_done = tuple(d + (j in processed) for j, d in enumerate(done))
            state = (tuple(nxt), new_tools, new_done)
            if state not in seen:
                seen.add(state)
                frontier.append((state, depth + 1))
    return None


BFS_CASES = {
    "one-wet-one-toy": dict(robots=[{"name": "w1", "type": WET, "start": [1, 1]},
                                    {"name": "d1", "type": DRY, "start": [3, 1]}],
                            toys=[{"id": "t1", "slot": 2}]),
    "two-toys-same-slot": dict(robots=[{"name": "w1", "type": WET, "start": [1, 1]},
                                       {"name": "d1", "type": DRY, "start": [1, 2]}],
                               toys=[{"id": "t1", "slot": 3}, {"id": "t2", "slot": 3}]),
    "obstacle-corner": dict(robots=[{"name": "w1", "type": WET, "start": [3, 1]},
                                    {"name": "w2", "type": WET, "start": [1, 2]}],
                            toys=[{"id": "t1", "slot": 1}, {"id": "t2", "slot": 3}],
                            obstacles=[[2, 1]]),
    "tools-held": dict(robots=[{"name": "w1", "type": WET, "start": [2, 1], "tool": "cut"},
                               {"name": "d1", "type": DRY, "start": [3, 2], "tool": "carve"}],
                       toys=[{"id": "t1", "slot": 1}, {"id": "t2", "slot": 2}]),
    "pit-on-line": dict(width=3, height=1,
                        robots=[{"name": "w1", "type": WET, "start": [2, 1]},
                                {"name": "w2", "type": WET, "start": [3, 1]}],
                        toys=[{"id": "t1", "slot": 1}, {"id": "t2", "slot": 3}]),
}


@pytest.mark.parametrize("case", sorted(BFS_CASES))
def test_min_makespan_equals_breadth_first_search(case):
    sc = scenario(**BFS_CASES[case])
    expected = bfs_makespan(sc)
    planner = TeamPlanner(sc, "team1")
    assert planner.min_makespan() == expected
    plan = planner.plan(optimize="makespan")
    assert plan.makespan == expected
    check_valid(sc, plan)


def test_no_plan_within_the_horizon():
    sc = scenario(robots=[{"name": "d1", "type": DRY, "start": [1, 1]}],
                  toys=[{"id": "t1", "slot": 2}], transfer={"max_robots": {WET: 1}})
    planner = TeamPlanner(sc, "team1")
    assert planner.min_makespan() is None            # nobody can cut
    assert planner.answer(Query("Q3", 12, WET, 1, 0))  # a borrowed wet worker can
    with pytest.raises(PlanningError, match="no plan within 12 steps"):
        planner.plan()


def test_work_bound_refutes_an_overloaded_team_without_search():
    # one wet worker, four toys on four slots: 8 processes, 6 moves between cells, a second
    # tool session (back to the pit stop, change, out again) after its first process at step 2
    overloaded = dict(width=4, height=2, robots=[{"name": "w1", "type": WET, "start": [1, 1]}],
                      toys=[{"id": f"t{i}", "slot": i} for i in range(1, 5)])
    sc = scenario(max_makespan=30, **overloaded)
    bound = lower_bound(sc.teams[0], sc)
    assert bound == 19                   # the per-toy and per-slot bounds alone give 6
    exact = TeamPlanner(sc, "team1")
    exact.engine.lower_bound = 0         # the plain search, no bound
    assert bound <= exact.min_makespan() == 21
    short = scenario(max_makespan=bound - 1, **overloaded)
    planner = TeamPlanner(short, "team1")
    assert planner.min_makespan() is None
    assert not planner.answer(Query("Q2", bound - 1, WET, 1, 3))
    assert planner.stats.solved == 0     # refuted by the bound, not by a search


@pytest.mark.parametrize("case", sorted(BFS_CASES))
def test_lower_bound_is_below_the_breadth_first_optimum(case):
    sc = scenario(**BFS_CASES[case])
    assert lower_bound(sc.teams[0], sc) <= bfs_makespan(sc)


# ---------------------------------------------------------------------------------------------
# Plans: validator, capabilities, battery and charging
# ---------------------------------------------------------------------------------------------

MIXED = dict(width=4, height=2,
             robots=[{"name": "w1", "type": WET, "start": [1, 2]},
                     {"name": "d1", "type": DRY, "start": [2, 1]},
                     {"name": "d2", "type": DRY, "start": [4, 1]}],
             toys=[{"id": "t1", "slot": 2}, {"id": "t2", "slot": 3}, {"id": "t3", "slot": 4}],
             stages=("cut", "carve", "paint"), max_makespan=20)


def test_dry_workers_never_cut_or_paint():
    sc = scenario(**MIXED)
    plan = TeamPlanner(sc, "team1").plan(optimize="makespan")
    check_valid(sc, plan)
    processes = [a for a in plan.actions if a["action"] == "process"]
    assert len(processes) == 9
    assert all(a["stage"] == "carve" for a in processes if a["robot"].startswith("d"))
    assert any(a["robot"].startswith("d") for a in processes)      # the dry workers help


def test_battery_forces_a_charge():
    robots = [{"name": "w1", "type": WET, "start": [1, 1], "battery": 3},
              {"name": "c1", "type": "charger", "start": [3, 1]}]
    sc = scenario(robots=robots, toys=[{"id": "t1", "slot": 3}], max_makespan=16)
    plan = TeamPlanner(sc, "team1").plan(optimize="makespan")
    check_valid(sc, plan)
    assert any(a["action"] == "charge" and a["target"] == "w1" for a in plan.actions)
    no_battery = scenario(robots=[{"name": "w1", "type": WET, "start": [1, 1]}, robots[1]],
                          toys=[{"id": "t1", "slot": 3}], max_makespan=16)
    assert TeamPlanner(no_battery, "team1").min_makespan() < plan.makespan


# ---------------------------------------------------------------------------------------------
# Queries and commitments
# ---------------------------------------------------------------------------------------------

LENDER = dict(width=4, height=2,
              robots=[{"name": "w1", "type": WET, "start": [1, 1]},
                      {"name": "w2", "type": WET, "start": [4, 1]},
                      {"name": "d1", "type": DRY, "start": [3, 1]}],
              toys=[{"id": "t1", "slot": 2}, {"id": "t2", "slot": 4}], max_makespan=14,
              transfer={"max_robots": {WET: 2, DRY: 1}})


def test_earliest_lend_and_latest_borrow_are_boundaries():
    sc = scenario(**LENDER)
    planner = TeamPlanner(sc, "team1")
    opt = planner.min_makespan()
    assert not planner.answer(Query("Q1", opt - 1))
    lend = planner.earliest_lend(opt + 1, 1, WET)
    assert lend is not None
    fresh = TeamPlanner(sc, "team1")            # no cache: the boundary is real
    assert fresh.answer(Query("Q2", opt + 1, WET, 1, lend))
    if lend > 0:
        assert not fresh.answer(Query("Q2", opt + 1, WET, 1, lend - 1))
    borrow = planner.latest_borrow(opt - 1, 1, WET)
    assert borrow is not None
    assert fresh.answer(Query("Q3", opt - 1, WET, 1, borrow))
    assert not fresh.answer(Query("Q3", opt - 1, WET, 1, borrow + 1))


def test_cached_answers_equal_fresh_answers():
    sc = scenario(**LENDER)
    planner = TeamPlanner(sc, "team1")
    queries = [Query("Q1", L) for L in range(4, 10)]
    queries += [Query("Q2", L, x, m, l) for L in (7, 9) for x, m in ((WET, 1), (WET, 2),
                                                                       (DRY, 1))
                for l in (0, 3, 6)]
    queries += [Query("Q3", L, WET, m, l) for L in (5, 6) for m in (1, 2) for l in (0, 2, 4)]
    batch = planner.answer_batch(queries)
    for query, expected in zip(queries[::3], batch[::3]):
        assert TeamPlanner(sc, "team1").answer(query) == expected, str(query)
    assert planner.stats.solved < len(queries)


def test_parallel_batch_equals_sequential():
    sc = scenario(**LENDER)
    queries = [Query("Q2", 8, WET, 1, l) for l in range(0, 8)] + [Query("Q1", 6)]
    with TeamPlanner(sc, "team1", jobs=2) as parallel:
        assert parallel.answer_batch(queries) == TeamPlanner(sc, "team1").answer_batch(queries)


def test_plan_respects_lend_commitment():
    sc = scenario(**LENDER)
    planner = TeamPlanner(sc, "team1")
    opt = planner.min_makespan()
    lend = planner.earliest_lend(opt + 1, 1, WET)
    commitments = [Commitment("lend", WET, 1, lend)]
    plan = planner.plan(commitments, optimize="makespan")
    assert plan.makespan <= opt + 1
    check_valid(sc, plan, commitments)
    lends = [a for a in plan.actions if a["action"] == "lend"]
    assert [(a["t"], a["to"]) for a in lends] == [(lend, None)]
    assert all(a["t"] <= lend for a in plan.actions if a["robot"] == lends[0]["robot"])


def test_plan_respects_borrow_commitment():
    sc = scenario(**LENDER)
    planner = TeamPlanner(sc, "team1")
    opt = planner.min_makespan()
    step = planner.latest_borrow(opt - 1, 1, WET)
    commitments = [Commitment("borrow", WET, 1, step)]
    plan = planner.plan(commitments, optimize="makespan")
    assert plan.makespan == opt - 1
    check_valid(sc, plan, commitments)
    borrowed = [a for a in plan.actions if a["robot"] == "borrowed:wet_worker:1"]
    assert borrowed and min(a["t"] for a in borrowed) >= step


def test_a_borrowed_robot_that_arrived_early_fulfils_its_borrow_in_a_replan():
    # The transport brought the borrowed robot during step 0 for a borrow at step `step`; an
    # obstacle makes the team replan at step 1. Before, the replan expected one more robot
    # from the commitment and named borrowed:wet_worker:2, which nobody sends.
    sc = scenario(**LENDER)
    planner = TeamPlanner(sc, "team1")
    opt = planner.min_makespan()
    step = planner.latest_borrow(opt - 1, 1, WET)
    assert step >= 2
    commitments = [Commitment("borrow", WET, 1, step)]
    first = planner.plan(commitments, optimize="makespan")
    robots = {r.name: RobotState(tuple(r.start), r.tool) for r in sc.team("team1").robots}
    pit_stop = tuple(sc.team("team1").workspace.pit_stop)
    robots["borrowed:wet_worker:1"] = RobotState(pit_stop, "none")
    plan = planner.replan(1, TeamState(robots=robots), commitments, optimize="makespan")
    names = {a["robot"] for a in plan.actions}
    assert "borrowed:wet_worker:2" not in names
    assert plan.makespan <= first.makespan + 1      # its step 0 shifted by one
    check_valid(sc, plan, [Commitment("borrow", WET, 1, 1)])    # the robot is here from step 1


@pytest.mark.parametrize("query, message", [
    (Query("Q2", 8, "robot_x", 1, 2), "unknown or non-exchangeable robot type 'robot_x'"),
    (Query("Q2", 8, "charger", 1, 2), "unknown or non-exchangeable robot type 'charger'"),
    (Query("Q3", 8, WET, 0, 2), "count 0 must be at least 1"),
    (Query("Q2", 8, WET, 1, 9), "step 9 is outside 0..8 (the horizon)"),
    (Query("Q1", 15), "horizon 15 is outside 0..14 (max makespan)"),
    (Query("Q3", 8, WET, 3, 2), "count 3 exceeds the transfer bound 2 for wet_worker"),
    (Query("Q4", 8), "unknown query kind 'Q4'"),
])
def test_bad_queries_raise_query_error(query, message):
    planner = TeamPlanner(scenario(**LENDER), "team1")
    with pytest.raises(QueryError) as err:
        planner.answer(query)
    assert message in str(err.value)
    assert "\n" not in str(err.value)
    assert isinstance(err.value, ValueError)


def test_replan_from_a_state_equals_breadth_first_search():
    sc = scenario(**BFS_CASES["tools-held"])
    planner = TeamPlanner(sc, "team1")
    cells, tools, done = ((2, 2), (3, 1)), ("none", "carve"), (1, 0)
    state = TeamState(robots={"w1": RobotState(cells[0], tools[0]),
                              "d1": RobotState(cells[1], tools[1])},
                      done={"t1": done[0], "t2": done[1]})
    plan = planner.replan(4, state, optimize="makespan")
    assert plan.makespan == 4 + bfs_makespan(sc, state=(cells, tools, done))
    assert min(a["t"] for a in plan.actions) >= 4
    processes = sorted((a["toy"], a["stage"]) for a in plan.actions if a["action"] == "process")
    assert processes == [("t1", "carve"), ("t2", "carve"), ("t2", "cut")]


# ---------------------------------------------------------------------------------------------
# Secondary optimisations
# ---------------------------------------------------------------------------------------------

SLACK = dict(width=4, height=2,
             robots=[{"name": "w1", "type": WET, "start": [1, 2]},
                     {"name": "w2", "type": WET, "start": [4, 1]},
                     {"name": "d1", "type": DRY, "start": [2, 1]}],
             toys=[{"id": "t1", "slot": 2}, {"id": "t2", "slot": 4}], max_makespan=12)


@pytest.mark.parametrize("cost", ["actions", "early", "fuel", "time"])
def test_secondary_optimisation_improves_its_cost(cost):
    sc = scenario(**SLACK)
    planner = TeamPlanner(sc, "team1")
    baseline = planner.plan(optimize="makespan")
    optimised = planner.plan(optimize=cost)
    check_valid(sc, optimised)
    assert optimised.makespan == baseline.makespan
    assert optimised.optimal
    assert optimised.cost == {cost: optimised.all_costs[cost]}
    assert optimised.all_costs[cost] < baseline.all_costs[cost]


BOUND_CASES = {
    "slack": SLACK,
    "battery": dict(width=3, height=2, toys=[{"id": "t1", "slot": 2}], max_makespan=12,
                    robots=[{"name": "w1", "type": WET, "start": [1, 2], "battery": 3},
                            {"name": "c1", "type": "charger", "start": [3, 1]}]),
    "borrow": dict(width=4, height=2, max_makespan=10, robots=[{"name": "d1", "type": DRY,
                                                                  "start": [2, 1]}],
                   toys=[{"id": "t1", "slot": 3}, {"id": "t2", "slot": 4}]),
}


# the costs as plain #minimize statements over the actions, without the action counts and the
# bounds of optimize-bounds.lp (what optimize-{actions,fuel}.lp said before they were written
# over acts/2)
PLAIN_COSTS = {
    "actions": "#minimize{ 1,R,T : does(R,A,T), A != lend }.",
    "fuel": "#minimize{ W,R,T : mv(R,C1,C2,T), fuel_cost(C1,C2,W) ; "
            "100,R,T : does(R,A,T), A != lend, not moving(R,T) }.",
}


@pytest.mark.parametrize("case, cost", [(c, k) for c in sorted(BOUND_CASES)
                                        for k in sorted(PLAIN_COSTS)])
def test_cost_bounds_keep_the_optimum(case, cost):
    # optimize-bounds.lp counts actions per robot with redundant lower bounds and the costs are
    # written over those counts; the optimum must equal that of the plain #minimize (the bounds
    # cut no optimal plan, the rewriting keeps the cost)
    from factory_planning.solver import TeamSolver
    sc = scenario(**BOUND_CASES[case])
    planner = TeamPlanner(sc, "team1")
    commitments = [Commitment("borrow", WET, 1, 2)] if case == "borrow" else []
    plan = planner.plan(commitments, optimize=cost)
    assert plan.optimal
    instance, extra = planner._plan_instance(commitments, plan.makespan, None,
                                             planner.time_estimate(cost))
    best = TeamSolver(instance, extra).optimize(plan.makespan, PLAIN_COSTS[cost] + "\n")
    assert best is not None and best.optimal
    scale = {"actions": 1, "fuel": 100}[cost]
    assert best.cost == [round(plan.cost[cost] * scale)]


@pytest.mark.parametrize("case, cost", [(c, k) for c in sorted(BOUND_CASES)
                                        for k in ("actions", "early", "fuel")])
def test_relaxation_bounds_the_optimum_from_below(case, cost):
    # relaxation.lp drops the collisions: its optimum can only be lower (never above the
    # team's optimum; equal where no robot is in another's way)
    sc = scenario(**BOUND_CASES[case])
    planner = TeamPlanner(sc, "team1")
    commitments = [Commitment("borrow", WET, 1, 2)] if case == "borrow" else []
    plan = planner.plan(commitments, optimize=cost)
    assert plan.optimal
    instance, extra = planner._plan_instance(commitments, plan.makespan, None,
                                             planner.time_estimate(cost))
    relaxed = planner._relaxed_bound(cost, instance, extra, plan.makespan, 60.0)
    assert relaxed is not None and relaxed <= plan.cost[cost]


def test_relaxation_is_below_when_robots_are_in_the_way():
    # w2 holds the way out of the dead end (3,2): without collisions w1 walks through it
    sc = scenario(width=3, height=2, obstacles=[[2, 1]], stages=("cut",),
                  robots=[{"name": "w1", "type": WET, "start": [1, 1]},
                          {"name": "w2", "type": WET, "start": [2, 2]}],
                  toys=[{"id": "t1", "slot": 3}])
    planner = TeamPlanner(sc, "team1")
    plan = planner.plan(optimize="actions", horizon=12)
    instance, extra = planner._plan_instance([], plan.makespan, None, planner.time_estimate())
    assert plan.optimal
    assert planner._relaxed_bound("actions", instance, extra, plan.makespan,
                                  60.0) < plan.cost["actions"]


def test_capped_cost_search_reports_the_relaxation_bound(monkeypatch):
    # as if the cap had stopped the team's cost search after its best plan: the reported bound
    # is the relaxation's proven optimum (above the structural bound), and a plan that meets
    # it is proven optimal by it
    from factory_planning.solver import TeamSolver
    sc = scenario(**SLACK)
    planner = TeamPlanner(sc, "team1")
    best = planner.plan(optimize="actions")
    structural = planner.plan(optimize="actions", timeout_s=0).cost_bound["actions"]
    original = TeamSolver.optimize

    def stopped(self, limit, program, timeout_s=None):
        model = original(self, limit, program, timeout_s)
        if self.program == "team.lp":
            model.optimal = False
        return model

    monkeypatch.setattr(TeamSolver, "optimize", stopped)
    instance, extra = planner._plan_instance([], best.makespan, None, planner.time_estimate())
    relaxed = planner._relaxed_bound("actions", instance, extra, best.makespan, 60.0)
    assert structural < relaxed <= best.cost["actions"]
    plan = planner.plan(optimize="actions", timeout_s=30)
    assert plan.cost == best.cost
    assert plan.optimal == (relaxed == best.cost["actions"])
    assert plan.cost_bound == ({} if plan.optimal else {"actions": relaxed})


def test_capped_cost_search_reports_bound_and_gap():
    # a cap of 0 s stops the cost search before it starts (deterministic): the first plan is
    # returned, not claimed optimal, with a proven lower bound below its cost
    sc = scenario(**SLACK)
    planner = TeamPlanner(sc, "team1")
    best = planner.plan(optimize="actions")
    capped = planner.plan(optimize="actions", timeout_s=0)
    check_valid(sc, capped)
    assert best.optimal and not capped.optimal
    assert capped.makespan == best.makespan
    bound = capped.cost_bound["actions"]
    assert 0 < bound <= best.cost["actions"] <= capped.cost["actions"]
    entry = team_plan_to_json(capped)
    assert entry["optimal"] is False and entry["cost_cap_s"] == 0
    assert entry["cost_bound"] == {"actions": bound}
    gap = entry["cost_gap"]["actions"]
    assert gap == round((capped.cost["actions"] - bound) / capped.cost["actions"], 3) and gap > 0
    back = team_plan_from_json("team1", json.loads(json.dumps(entry)))
    assert not back.optimal and back.cost_bound == {"actions": bound}


def test_cli_capped_cost_is_reported(tmp_path, capsys):
    doc = tiny_document(**{k: v for k, v in SLACK.items()})
    path = tmp_path / "slack.yaml"
    import yaml
    path.write_text(yaml.safe_dump(doc))
    out = tmp_path / "plan.json"
    assert main(["plan-team", str(path), "team1", "--optimize", "actions", "--timeout", "0",
                 "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "NOT proven optimal (cost search capped at 0 s; lower bound actions >= " in printed
    entry = json.loads(out.read_text())["teams"]["team1"]
    assert entry["optimal"] is False and set(entry["cost_bound"]) == {"actions"}
    assert main(["plan-team", str(path), "team1", "--timeout", "-1"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "is not a time cap" in err


# ---------------------------------------------------------------------------------------------
# Plan I/O and CLI
# ---------------------------------------------------------------------------------------------

def test_plan_json_round_trip():
    sc = scenario(**SLACK)
    plan = TeamPlanner(sc, "team1").plan(optimize="actions")
    entry = team_plan_to_json(plan)
    assert set(entry) == {"makespan", "cost", "optimal", "actions"} and entry["optimal"] is True
    back = team_plan_from_json("team1", json.loads(json.dumps(entry)))
    assert team_plan_to_json(back) == entry
    fields = {"move": {"t", "robot", "action", "to"}, "change_tool": {"t", "robot", "action",
                                                                       "tool"},
              "process": {"t", "robot", "action", "toy", "stage"}}
    for action in entry["actions"]:
        assert set(action) == fields[action["action"]]


def test_cli_plan_team(tmp_path, capsys):
    doc = tiny_document(**{k: v for k, v in SLACK.items()})
    doc["factory"]["transfer"] = {"max_robots": {WET: 1}}
    path = tmp_path / "slack.yaml"
    import yaml
    path.write_text(yaml.safe_dump(doc))
    out = tmp_path / "plan.json"
    code = main(["plan-team", str(path), "team1", "--lend", "wet_worker:1:3",
                 "--optimize", "actions", "--out", str(out)])
    assert code == 0
    document = json.loads(out.read_text())
    assert set(document) == {"scenario", "makespan", "transfers", "teams", "stats"}
    assert document["transfers"] == []
    team = document["teams"]["team1"]
    assert [a["t"] for a in team["actions"] if a["action"] == "lend"] == [3]
    assert "team1" in capsys.readouterr().out
    assert main(["plan-team", str(path), "team1", "--lend", "wet_worker:x:3"]) == 2
    err = capsys.readouterr().err
    assert "TYPE:COUNT:STEP" in err and len(err.strip().splitlines()) == 1
