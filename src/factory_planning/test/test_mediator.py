"""Mediator search against brute force, on teams whose answers come from a workload model.

A model team has `robots[x]` robots of each type and `work` robot-steps to do, which only the
types in `useful` can do. It finishes in L steps if its useful robots present over the steps
0..L-1 give at least `work` robot-steps. The brute force tries every transfer choice allowed by
DESIGN §4 and judges each team with that team's own answers, as the mediator must.
"""
from __future__ import annotations

import itertools
import random
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence

import pytest

from factory_planning.assembly import assemble, bind_transfers
from factory_planning.mediator import (Assignment, Mediator, MediatorError, NoCollaboration,
                                       PublicFactory, TransferRelay)
from factory_planning.protocol import LEND, Q1, Q2, Q3, AnswerCache, Commitment, Query
from factory_planning.scenario import TransferSpec
from factory_planning.plan_schema import borrowed_arrivals


@dataclass
class ModelTeam:
    name: str
    robots: Dict[str, int]
    work: int
    useful: Sequence[str]
    batches: List[List[Query]] = field(default_factory=list)
    assigned: Optional[List[Commitment]] = None
    plan: Optional[dict] = None          # kept by the team; the mediator gets an Assignment

    def capacity(self, horizon: int) -> int:
        return sum(n * horizon for x, n in self.robots.items() if x in self.useful)

    def answer(self, q: Query) -> bool:
        base = self.capacity(q.horizon)
        if q.kind == Q1:
            return base >= self.work
        helps = q.robot_type in self.useful
        if q.kind == Q2:
            if self.robots.get(q.robot_type, 0) < q.count or q.step > q.horizon:
                return False
            return base - (q.count * (q.horizon - q.step) if helps else 0) >= self.work
        return base + (q.count * (q.horizon - q.step) if helps else 0) >= self.work

    def answer_batch(self, queries):
        self.batches.append(list(queries))
        return [self.answer(q) for q in queries]

    def assign(self, commitments, horizon):
        self.assigned = list(commitments)
        actions = []
        for c in commitments:
            if c.kind == LEND:
                for k in range(c.count):
                    actions.append({"t": c.step, "robot": f"{self.name}_{c.robot_type}_{k}",
                                    "action": "lend", "to": None})
        for arrival in borrowed_arrivals(commitments):
            actions.append({"t": arrival.step, "robot": arrival.robot, "action": "move",
                            "to": [1, 2]})
        self.plan = {"makespan": horizon, "actions": actions}
        return Assignment(makespan=horizon)


def factory(teams, max_robots, horizon, delay=1):
    return PublicFactory(name="model", max_makespan=horizon,
                         transfer=TransferSpec(max_robots=dict(max_robots), delay=delay),
                         teams=[t.name for t in teams])


def brute_force(teams: List[ModelTeam], max_robots: Dict[str, int], horizon: int,
                delay: int) -> Optional[int]:
    """Smallest L <= horizon for which some transfer choice satisfies every team."""
    names = [t.name for t in teams]
    by_name = {t.name: t for t in teams}
    types = [x for x, m in max_robots.items() if m > 0]
    for L in range(1, horizon + 1):
        # Lenders are the teams that finish alone, borrowers the others (DESIGN §4).
        alone = {n for n in names if by_name[n].answer(Query(Q1, L))}
        pairs = [(i, j) for i in names for j in names if i in alone and j not in alone]
        options = [None] + [(x, u, l) for x in types for u in range(1, max_robots[x] + 1)
                            for l in range(0, L + 1)]
        for choice in itertools.product(options, repeat=len(pairs)):
            f = {p: c for p, c in zip(pairs, choice) if c is not None}
            if satisfied(by_name, f, L, delay, max_robots):
                return L
    return None


def satisfied(teams, f, L, delay, max_robots) -> bool:
    for name, team in teams.items():
        out = [(j, c) for (i, j), c in f.items() if i == name]
        inc = [(i, c) for (i, j), c in f.items() if j == name]
        if out and inc:
            return False                       # a team either lends or borrows
        if out:
            types = {c[0] for _, c in out}
            if len(types) != 1:
                return False
            x = types.pop()
            total = sum(c[1] for _, c in out)
            if total > max_robots[x]:
                return False                   # Definition 1 (b): m <= m̄_x
            if not team.answer(Query(Q2, L, x, total,
                                     min(c[2] for _, c in out))):
                return False
        elif inc:
            types = {c[0] for _, c in inc}
            if len(types) != 1:
                return False
            x = types.pop()
            arrival = max(c[2] + delay for _, c in inc)
            # Definition 1 (a): some m <= m̄_x, at most the robots received, suffices.
            most = min(sum(c[1] for _, c in inc), max_robots[x])
            if arrival > L or not any(team.answer(Query(Q3, L, x, m, arrival))
                                      for m in range(1, most + 1)):
                return False
        elif not team.answer(Query(Q1, L)):
            return False
    return True


def random_teams(rng: random.Random, types: List[str]) -> List[ModelTeam]:
    teams = []
    for index in range(3):
        robots = {x: rng.randint(0, 2) for x in types}
        if not any(robots.values()):
            robots[types[0]] = 1
        useful = [x for x in types if rng.random() < 0.8] or [types[0]]
        teams.append(ModelTeam(f"team{index + 1}", robots, rng.randint(2, 14), useful))
    return teams


@pytest.mark.parametrize("seed", range(60))
def test_global_makespan_matches_brute_force(seed):
    rng = random.Random(seed)
    types = ["wet", "dry"][:rng.randint(1, 2)]
    max_robots = {x: rng.randint(1, 2) for x in types}
    horizon, delay = rng.randint(4, 7), rng.randint(0, 2)
    teams = random_teams(rng, types)
    expected = brute_force(teams, max_robots, horizon, delay)
    mediator = Mediator(factory(teams, max_robots, horizon, delay), teams)
    try:
        if expected is None:
            with pytest.raises(NoCollaboration):
                mediator.coordinate()
            return
        coordination = mediator.coordinate()
        assert coordination.makespan == expected
        summary = mediator.assign_all(coordination)
    finally:
        mediator.close()
    # The mediator's summary holds no action, cell or robot of any team.
    assert "actions" not in repr(summary) and all("robots" not in t
                                                  for t in summary["transfers"])
    plan = assemble(summary, {t.name: t.plan for t in teams})
    # Each team was told only its own commitments, and they satisfy it.
    f = {}
    for lender, borrower, step, count, x in coordination.transfers:
        f[(lender, borrower)] = (x, count, step)
    assert satisfied({t.name: t for t in teams}, f, expected, delay, max_robots)
    for team in teams:
        mine = coordination.commitments(mediator.factory)[team.name]
        assert team.assigned == mine
    # Borrowed robots are bound to the lenders' robots.
    for transfer in plan["transfers"]:
        borrower_robots = {a["robot"] for a in plan["teams"][transfer["to"]]["actions"]}
        assert set(transfer["robots"]) <= borrower_robots
        assert all(r.startswith(transfer["from"]) for r in transfer["robots"])


def test_mediator_asks_no_question_twice_and_uses_monotonicity():
    teams = [ModelTeam("team1", {"wet": 1}, 12, ["wet"]),
             ModelTeam("team2", {"wet": 3}, 6, ["wet"])]
    mediator = Mediator(factory(teams, {"wet": 2}, 12, delay=1), teams)
    coordination = mediator.coordinate()
    mediator.close()
    assert coordination.makespan < 12               # team1 alone needs 12 steps
    assert coordination.transfers[0][:2] == ("team2", "team1")
    for team in teams:
        asked = [q for batch in team.batches for q in batch]
        assert len(asked) == len(set(asked))
        # No question was asked whose answer the answers of earlier batches implied.
        known = AnswerCache()
        for batch in team.batches:
            assert all(known.lookup(query) is None for query in batch)
            for query in batch:
                known.add(query, team.answer(query))
    assert mediator.stats.inferred > 0


def _boundary(team: ModelTeam, kind: str, horizon: int, count: int) -> Optional[int]:
    """Earliest lend (Q2) or latest borrow (Q3) step of a model team, by trying every step."""
    steps = [l for l in range(horizon + 1) if team.answer(Query(kind, horizon, "wet", count, l))]
    return (min(steps) if kind == Q2 else max(steps)) if steps else None


def test_fewer_lenders_borrowers_are_asked_only_at_the_arrivals_of_the_offers():
    # One lender, two borrowers: the lender's earliest lends are searched exactly; past its
    # first question per type a borrower is asked about an arrival step only if a lender's
    # earliest lend plus the delay gives it (docs/coordination.md, "Thresholds").
    teams = [ModelTeam("team1", {"wet": 2}, 6, ["wet"]),
             ModelTeam("team2", {"wet": 1}, 11, ["wet"]),
             ModelTeam("team3", {"wet": 1}, 10, ["wet"])]
    delay = 1
    mediator = Mediator(factory(teams, {"wet": 2}, 12, delay=delay), teams)
    coordination = mediator.coordinate()
    mediator.close()
    assert len(coordination.transfers) == 2 and coordination.makespan < 11
    for borrower in teams[1:]:
        asked = [q for batch in borrower.batches for q in batch if q.kind == Q3]
        assert asked
        for q in asked:
            if q.step == 0:
                assert q.count == 2                  # the easiest: the most robots, first
                continue
            offers = {_boundary(teams[0], Q2, q.horizon, m) for m in (1, 2)}
            assert q.step in {l + delay for l in offers if l is not None}, q


def test_fewer_borrowers_lenders_are_asked_only_at_the_deadlines_of_the_borrower():
    # One borrower, two lenders: the borrower's latest borrows are searched exactly, a lender
    # is asked only about the lend steps that meet a deadline exactly.
    teams = [ModelTeam("team1", {"wet": 1}, 14, ["wet"]),
             ModelTeam("team2", {"wet": 2}, 6, ["wet"]),
             ModelTeam("team3", {"wet": 2}, 9, ["wet"])]
    delay = 2
    mediator = Mediator(factory(teams, {"wet": 2}, 12, delay=delay), teams)
    coordination = mediator.coordinate()
    mediator.close()
    assert coordination.transfers and coordination.makespan < 12
    for lender in teams[1:]:
        asked = [q for batch in lender.batches for q in batch if q.kind == Q2]
        assert asked
        for q in asked:
            deadlines = {_boundary(teams[0], Q3, q.horizon, m) for m in (1, 2)}
            assert q.step in {l - delay for l in deadlines if l is not None}, q


def test_lenders_asked_at_deadlines_still_lend_at_their_earliest_step():
    # team3 accepts the step the deadline gives (2) and can lend from step 0: the transfer
    # leaves at 0, its earliest lend for the total it lends (W1), as an exact search gives
    teams = [ModelTeam("team1", {"wet": 1}, 14, ["wet"]),
             ModelTeam("team2", {"wet": 1}, 9, ["wet"]),
             ModelTeam("team3", {"wet": 2}, 6, ["wet"])]
    mediator = Mediator(factory(teams, {"wet": 2}, 12, delay=2), teams)
    coordination = mediator.coordinate()
    mediator.close()
    assert coordination.makespan == 9 and coordination.transfers
    by_name = {t.name: t for t in teams}
    for lender, _borrower, step, _count, _x in coordination.transfers:
        total = sum(c for i, _j, _l, c, _y in coordination.transfers if i == lender)
        assert step == _boundary(by_name[lender], Q2, coordination.makespan, total) == 0


def test_no_help_possible_keeps_own_makespans():
    teams = [ModelTeam("team1", {"wet": 2}, 8, ["wet"]), ModelTeam("team2", {"wet": 2}, 8, ["wet"])]
    mediator = Mediator(factory(teams, {"wet": 1}, 10, delay=3), teams)
    coordination = mediator.coordinate()
    mediator.close()
    assert (coordination.makespan, coordination.transfers) == (4, [])


def test_infeasible_factory_names_each_team():
    teams = [ModelTeam("team1", {"wet": 1}, 50, ["wet"]),
             ModelTeam("team2", {"wet": 1}, 3, ["wet"])]
    mediator = Mediator(factory(teams, {"wet": 1}, 6), teams)
    with pytest.raises(NoCollaboration) as err:
        mediator.coordinate()
    mediator.close()
    assert "team1 cannot finish alone, team2 alone in 3" in str(err.value)


class Silent(ModelTeam):
    def answer_batch(self, queries):
        raise TimeoutError("no answer in 5.0 s")


def test_unreachable_team_is_named():
    teams = [ModelTeam("team1", {"wet": 1}, 4, ["wet"]), Silent("team2", {"wet": 1}, 4, ["wet"])]
    mediator = Mediator(factory(teams, {"wet": 1}, 6), teams)
    with pytest.raises(MediatorError, match="team team2 did not answer .* no answer in 5.0 s"):
        mediator.coordinate()
    mediator.close()


def test_public_factory_from_view_and_delays():
    view = {"factory": {"name": "toy", "max_makespan": 9,
                        "transfer": {"max_robots": {"wet": 2, "dry": 0}, "delay": 2,
                                     "delays": [{"from": "a", "to": "b", "type": "wet",
                                                 "steps": 5}]}},
            "teams": ["a", "b"]}
    public = PublicFactory.from_view(view)
    assert public.types == ["wet"]
    assert public.delay("a", "b", "wet") == 5 and public.delay("b", "a", "wet") == 2
    with pytest.raises(MediatorError, match="public factory parameters: factory: nothing"):
        PublicFactory.from_view({"teams": ["a"]})


def test_bind_transfers_renames_borrowed_robots_in_arrival_order():
    public = PublicFactory("toy", 10, TransferSpec({"wet": 2}, 1), ["a", "b", "c"])
    from factory_planning.mediator import Coordination
    coordination = Coordination(6, {"a": 3, "b": 4, "c": None},
                                [("a", "c", 3, 1, "wet"), ("b", "c", 1, 1, "wet")])
    plans = {"a": {"makespan": 4,
                   "actions": [{"t": 3, "robot": "wa", "action": "lend", "to": None}]},
             "b": {"makespan": 4,
                   "actions": [{"t": 1, "robot": "wb", "action": "lend", "to": None}]},
             "c": {"makespan": 6, "actions": [
                 {"t": 2, "robot": "borrowed:wet:1", "action": "move", "to": [1, 2]},
                 {"t": 4, "robot": "borrowed:wet:2", "action": "move", "to": [1, 2]}]}}
    transfers = bind_transfers([
        {"from": lender, "to": borrower, "type": x, "count": u, "lend_step": step,
         "arrive_step": step + public.delay(lender, borrower, x)}
        for lender, borrower, step, u, x in coordination.transfers], plans)
    assert [t["robots"] for t in transfers] == [["wa"], ["wb"]]
    assert [a["robot"] for a in plans["c"]["actions"]] == ["wb", "wa"]   # wb arrives at 2
    assert plans["a"]["actions"][0]["to"] == "c"


class PlannerTeam:
    """A real team planner with the ModelTeam interface the brute force uses."""

    def __init__(self, scenario, name):
        from factory_planning.team_planner import TeamPlanner
        self.name = name
        self.planner = TeamPlanner(scenario, name)

    def answer(self, query):
        return self.planner.answer(query)

    def answer_batch(self, queries):
        return self.planner.answer_batch(queries)

    def assign(self, commitments, horizon):
        from factory_planning.plan_io import team_plan_to_json
        plan = self.planner.plan(commitments, horizon=horizon)
        self.plan = team_plan_to_json(plan)
        return Assignment(plan.makespan, plan.optimal)


def test_global_makespan_of_real_planners_matches_brute_force():
    from factory_planning.scenario import load_scenario, public_view
    from factory_planning.validator import validate_plan
    from scenario_builder import REPO
    scenario = load_scenario(str(REPO / "tests" / "scenarios" / "tiny_two_teams.yaml"))
    teams = [PlannerTeam(scenario, name) for name in scenario.team_names]
    expected = brute_force(teams, scenario.transfer.max_robots, scenario.max_makespan,
                           scenario.transfer.delay)
    mediator = Mediator(PublicFactory.from_view(public_view(scenario)), teams)
    coordination = mediator.coordinate()
    plan = assemble(mediator.assign_all(coordination), {t.name: t.plan for t in teams})
    mediator.close()
    assert coordination.makespan == expected
    assert plan["makespan"] == expected
    assert validate_plan(scenario, plan) == []


def test_transfer_bindings_number_borrowed_robots_per_type_by_arrival():
    from factory_planning.assembly import transfer_bindings
    transfers = [
        {"from": "t3", "to": "t1", "type": "wet", "count": 1, "lend_step": 2, "arrive_step": 5,
         "robots": ["x3"]},
        {"from": "t2", "to": "t1", "type": "wet", "count": 2, "lend_step": 1, "arrive_step": 3,
         "robots": ["x1", "x2"]},
        {"from": "t2", "to": "t4", "type": "dry", "count": 1, "lend_step": 1, "arrive_step": 3,
         "robots": ["d1"]}]
    assert transfer_bindings(transfers) == {
        "t1": {"x1": "borrowed:wet:1", "x2": "borrowed:wet:2", "x3": "borrowed:wet:3"},
        "t4": {"d1": "borrowed:dry:1"}}


def test_transfer_relay_routes_released_robots_like_the_assembled_plan():
    transfers = [
        {"from": "t2", "to": "t1", "type": "wet", "count": 1, "lend_step": 1, "arrive_step": 3},
        {"from": "t2", "to": "t4", "type": "wet", "count": 1, "lend_step": 1, "arrive_step": 2},
        {"from": "t3", "to": "t1", "type": "wet", "count": 1, "lend_step": 2, "arrive_step": 5}]
    relay = TransferRelay(transfers)
    assert relay.route("t2", 1, "x1") == ("t1", "wet", "borrowed:wet:1")
    assert relay.route("t2", 1, "x1") == ("t1", "wet", "borrowed:wet:1")    # repeated event
    assert relay.route("t2", 1, "x2") == ("t4", "wet", "borrowed:wet:1")
    assert relay.route("t2", 1, "x9") is None                               # no room left
    assert relay.route("t3", 2, "y1") == ("t1", "wet", "borrowed:wet:2")
    assert relay.route("t3", 3, "y2") is None                               # wrong step
    assert relay.route("t3\n", 2, "y2") is None and relay.route("t3", True, "y2") is None
    plans = {"t2": {"makespan": 2, "actions": [
                 {"t": 1, "robot": "x2", "action": "lend", "to": None},
                 {"t": 1, "robot": "x1", "action": "lend", "to": None}]},
             "t3": {"makespan": 3, "actions": [
                 {"t": 2, "robot": "y1", "action": "lend", "to": None}]},
             "t1": {"makespan": 6, "actions": []}, "t4": {"makespan": 6, "actions": []}}
    bound = bind_transfers(transfers, plans)
    assert [t["robots"] for t in bound] == [["x1"], ["x2"], ["y1"]]


class TimedTeam(ModelTeam):
    """A model team that reports CPU seconds per request like a team worker process: one
    second per question of a batch and `plan_s` for its local plan."""
    plan_s: float = 0.0
    last_cpu_s: Optional[float] = None

    def answer_batch(self, queries):
        self.last_cpu_s = float(len(queries))
        return super().answer_batch(queries)

    def assign(self, commitments, horizon):
        self.last_cpu_s = self.plan_s
        return super().assign(commitments, horizon)


def test_distributed_time_is_the_slowest_team_per_round():
    # one computer per team: each round costs the slowest team's seconds, the local plans the
    # slowest plan; a client that does not report its CPU time makes the figure unknown
    teams = [TimedTeam("team1", {"wet": 2}, 4, ["wet"]), TimedTeam("team2", {"wet": 1}, 9, ["wet"])]
    teams[0].plan_s, teams[1].plan_s = 2.5, 7.0
    mediator = Mediator(factory(teams, {"wet": 1}, 12), teams)
    mediator.assign_all(mediator.coordinate())
    asked: Dict[int, List[int]] = {}
    for team in teams:
        for index, batch in enumerate(team.batches):
            asked.setdefault(index, []).append(len(batch))
    stats = mediator.stats.to_dict()
    assert stats["rounds"] == mediator.stats.rounds >= len(asked)
    assert stats["distributed_local_s"] == 7.0
    # every round asks each team at most one batch; the sum of the per-round maxima is
    # between the slowest team's total and the sum over all teams
    total = [sum(len(b) for b in team.batches) for team in teams]
    assert max(total) <= stats["distributed_query_s"] <= sum(total)
    untimed = [ModelTeam("team1", {"wet": 2}, 4, ["wet"]), ModelTeam("team2", {"wet": 1}, 9,
                                                                      ["wet"])]
    mediator = Mediator(factory(untimed, {"wet": 1}, 12), untimed)
    mediator.assign_all(mediator.coordinate())
    assert mediator.stats.to_dict()["distributed_query_s"] is None
    assert mediator.stats.to_dict()["distributed_local_s"] is None
