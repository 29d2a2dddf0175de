"""Re-coordination from step s (issue 9, docs/coordination.md), without ROS: the mediator asks
its questions again about the remaining problem, every team answers from its own state at s
(a team on plan from the state its plan reaches at s, the reporting team from its held replan
state), transfers under way stay facts on both sides, and the new commitments go to the teams
affected. Real planners (clingo) on tests/scenarios/recoordination_three_teams.yaml, and the
workload model teams of test_mediator for the kept transfers."""
from __future__ import annotations

from typing import Dict, List, Optional, Sequence

import pytest
import yaml

from factory_planning.mediator import (Assignment, Mediator, MediatorError, NoCollaboration,
                                       PublicFactory, recoordinate)
from factory_planning.protocol import BORROW, LEND, Q1, Q2, Q3, AnswerCache, Commitment, Query
from factory_planning.recoordination import (BrokenReport, ReportError, ReportQueue,
                                             check_report, initial_state, kept_commitments,
                                             pick_step, state_at)
from factory_planning.scenario import (TransferSpec, load_scenario, parse_scenario_text,
                                       public_view, team_view)
from factory_planning.team_host import ReplanRobot, TeamPlannerHost
from scenario_builder import REPO

THREE = REPO / "tests" / "scenarios" / "recoordination_three_teams.yaml"


class HostClient:
    """A team reached in-process through its host's service handlers (what the node calls),
    recording every request the mediator makes."""

    def __init__(self, host: TeamPlannerHost):
        self.host = host
        self.name = host.team.name
        self.batches: List[List[Query]] = []
        self.kept: List[List[Commitment]] = []
        self.assigned: List[tuple] = []

    def answer_batch(self, queries: Sequence[Query], kept: Sequence[Commitment] = ()):
        self.batches.append(list(queries))
        self.kept.append(list(kept))
        answers, error = self.host.handle_query(queries, kept)
        if error:
            raise MediatorError(error)
        return answers

    def assign(self, commitments, horizon, from_step=0):
        self.assigned.append((list(commitments), horizon, from_step))
        reply = self.host.handle_assign(commitments, horizon, from_step=from_step)
        if not reply.ok:
            raise MediatorError(reply.error)
        return Assignment(makespan=reply.makespan, optimal=reply.optimal)


@pytest.fixture(scope="module")
def factory():
    scenario = load_scenario(str(THREE))
    hosts = {t: TeamPlannerHost(parse_scenario_text(yaml.safe_dump(team_view(scenario, t)),
                                                    f"{t} share"))
             for t in scenario.team_names}
    clients = {t: HostClient(h) for t, h in hosts.items()}
    public = PublicFactory.from_view(public_view(scenario))
    mediator = Mediator(public, list(clients.values()))
    summary = mediator.assign_all(mediator.coordinate())
    mediator.close()
    yield public, hosts, clients, summary
    for h in hosts.values():
        h.close()


def test_the_first_coordination_lends_quicks_wet_worker(factory):
    _, _, _, summary = factory
    assert [(t["from"], t["to"], t["type"], t["lend_step"], t["arrive_step"])
            for t in summary["transfers"]] == [("quick", "needy", "wet_worker", 0, 1)]
    assert "from_step" not in summary


def test_a_lost_robot_is_reported_and_the_mediator_recoordinates_from_s(factory):
    public, hosts, clients, summary = factory
    needy = hosts["needy"]
    # The executor's replan after the lost robot: nd1 cannot cut, so there is no plan.
    reply = needy.handle_replan(1, [ReplanRobot("nd1", (3, 1))], [], [])
    assert not reply.ok and "no plan" in reply.error
    assert needy.held is not None and needy.held[0] == 1
    for c in clients.values():
        c.batches.clear()
        c.assigned.clear()
    broken = [Commitment(BORROW, "wet_worker", 1, 1)]
    new = recoordinate(public, clients, summary, 4, "needy", broken)
    # every question is from step 4; the lost transfer (lend 0 < 4) is not kept: nothing is
    assert all(q.from_step == 4 for c in clients.values() for b in c.batches for q in b)
    assert all(k == [] for c in clients.values() for k in c.kept)
    # quick has no wet worker left at 4 (qw1 was lent at 0): steady fills in, lending at >= 4
    assert [t for t in new["transfers"] if t["lend_step"] < 4] == []
    (fill,) = new["transfers"]
    assert (fill["from"], fill["to"], fill["type"]) == ("steady", "needy", "wet_worker")
    assert fill["lend_step"] >= 4 and fill["arrive_step"] == fill["lend_step"] + 1
    assert new["from_step"] == 4 and new["makespan_optimal"] is True
    assert new["recoordinated"]["team"] == "needy"
    # new commitments went to the affected teams only, with from_step 4
    assigned = {t: c.assigned for t, c in clients.items() if c.assigned}
    assert set(assigned) == {"needy", "steady"}
    assert assigned["needy"][0][0] == [Commitment(BORROW, "wet_worker", 1, fill["arrive_step"])]
    assert assigned["steady"][0][0] == [Commitment(LEND, "wet_worker", 1, fill["lend_step"])]
    assert all(a[0][2] == 4 for a in assigned.values())
    # the teams' new plans start at 4 and keep their new commitments
    assert all(a["t"] >= 4 for a in needy.base[2])
    assert needy.base[0] == 4 and needy.held is None
    lends = [a for a in hosts["steady"].base[2] if a["action"] == "lend"]
    assert [(a["t"], a["robot"]) for a in lends] == [(fill["lend_step"], "sw1")]
    borrowed = {a["robot"] for a in needy.base[2]}
    assert borrowed == {"borrowed:wet_worker:1"}
    assert new["teams"]["needy"]["makespan"] <= new["makespan"] <= public.max_makespan
    assert new["teams"]["quick"] == summary["teams"]["quick"]     # not assigned, unchanged


def test_a_team_on_plan_answers_from_its_plans_state_at_s(factory):
    _, hosts, _, _ = factory
    quick = hosts["quick"]
    assert quick.held is None and quick.base[0] == 0
    at4 = quick.state_for(4)
    assert "qw1" not in at4.robots          # lent at step 0, gone from step 1 on
    assert set(at4.robots) == {"qd1"}
    # so quick cannot lend a wet worker from step 4, whatever the step
    assert quick.handle_query([Query(Q2, 16, "wet_worker", 1, 10, 4)]) == ([False], "")
    # and its own Q1 from 4 is answered from that state: done by its makespan
    m = quick.base[2] and max(a["t"] for a in quick.base[2]) + 1
    assert quick.handle_query([Query(Q1, max(m, 4), from_step=4)]) == ([True], "")


def test_state_at_applies_the_plan_prefix():
    scenario = load_scenario(str(THREE))
    team = scenario.team("steady")
    actions = [{"t": 0, "robot": "sw1", "action": "move", "to": [1, 1]},
               {"t": 1, "robot": "sw1", "action": "change_tool", "tool": "paint"},
               {"t": 2, "robot": "sw1", "action": "move", "to": [1, 2]},
               {"t": 3, "robot": "sw1", "action": "process", "toy": "s1", "stage": "paint"},
               {"t": 5, "robot": "sw1", "action": "lend", "to": None}]
    s3 = state_at(team, scenario.robot_types, 0, initial_state(team), actions, [], 3)
    assert s3.robots["sw1"].cell == (1, 2) and s3.robots["sw1"].tool == "paint"
    assert s3.done == {}
    s5 = state_at(team, scenario.robot_types, 0, initial_state(team), actions, [], 5)
    assert s5.done == {"s1": 1} and "sw1" in s5.robots      # at the pit stop until 5 ...
    s6 = state_at(team, scenario.robot_types, 0, initial_state(team), actions, [], 6)
    assert "sw1" not in s6.robots                             # ... gone from 6
    arrivals = [Commitment(BORROW, "wet_worker", 1, 4)]
    b = state_at(team, scenario.robot_types, 0, initial_state(team), [], arrivals, 4)
    assert b.robots["borrowed:wet_worker:1"].cell == team.workspace.pit_stop
    assert "borrowed:wet_worker:1" not in state_at(team, scenario.robot_types, 0,
                                                   initial_state(team), [], arrivals, 3).robots


def test_transfers_under_way_are_kept_and_the_broken_one_dropped():
    transfers = [{"from": "a", "to": "b", "type": "x", "count": 1, "lend_step": 2,
                  "arrive_step": 5},
                 {"from": "c", "to": "b", "type": "x", "count": 1, "lend_step": 1,
                  "arrive_step": 2},
                 {"from": "a", "to": "d", "type": "x", "count": 1, "lend_step": 6,
                  "arrive_step": 8}]
    # from 4: a->b (lend 2 < 4, arriving 5 > 4) stays for b; c->b arrived already (history);
    # a->d has not started and is free to change
    assert kept_commitments(transfers, 4) == {"b": [Commitment(BORROW, "x", 1, 5)]}
    assert kept_commitments(transfers, 4, [("b", Commitment(BORROW, "x", 1, 5))]) == {}


def test_queries_from_different_steps_are_never_compared():
    cache = AnswerCache()
    cache.add(Query(Q1, 10), True)
    assert cache.lookup(Query(Q1, 12)) is True
    assert cache.lookup(Query(Q1, 12, from_step=3)) is None
    cache.add(Query(Q3, 10, "x", 1, 5, 3), False)
    assert cache.lookup(Query(Q3, 9, "x", 1, 6, 3)) is False
    assert cache.lookup(Query(Q3, 9, "x", 1, 6)) is None


def test_a_step_before_the_plan_in_use_is_refused(factory):
    _, hosts, _, _ = factory
    steady = hosts["steady"]
    base = steady.base
    try:
        steady.base = (5, base[1], [])
        answers, error = steady.handle_query([Query(Q1, 10, from_step=4)])
        assert answers == [] and "from_step 4 is before step 5" in error
    finally:
        steady.base = base


def test_a_batch_from_two_steps_or_kept_without_a_step_is_refused(factory):
    _, hosts, _, _ = factory
    steady = hosts["steady"]
    answers, error = steady.handle_query([Query(Q1, 10, from_step=2), Query(Q1, 10)])
    assert answers == [] and "one batch" in error
    answers, error = steady.handle_query([Query(Q1, 10)], [Commitment(BORROW, "wet_worker", 1,
                                                                       3)])
    assert answers == [] and "kept commitment" in error
    answers, error = steady.handle_query([Query(Q1, 10, from_step=99)])
    assert answers == [] and "from_step 99" in error


# -- the model teams of test_mediator: a kept transfer is a fact on both sides -----------------

class ModelFromStep:
    """A workload model team (robots of each type, robot-steps of work) that answers from step s:
    the work done before s by its robots is gone, a kept arrival counts from its step."""

    def __init__(self, name: str, robots: Dict[str, int], work: int):
        self.name, self.robots, self.work = name, dict(robots), work
        self.kept_seen: List[List[Commitment]] = []
        self.assigned: Optional[tuple] = None

    def capacity(self, L: int, s: int, kept: Sequence[Commitment]) -> int:
        cap = self.robots.get("x", 0) * (L - s)
        cap += sum(c.count * max(0, L - c.step) for c in kept if c.kind == BORROW)
        return cap

    def left(self, s: int) -> int:
        return max(0, self.work - self.robots.get("x", 0) * s)

    def answer_batch(self, queries, kept=()):
        self.kept_seen.append(list(kept))
        out = []
        for q in queries:
            s = q.from_step
            cap = self.capacity(q.horizon, s, kept)
            if q.kind == Q2:
                if q.count > self.robots.get("x", 0) or q.step < s:
                    out.append(False)
                    continue
                cap -= q.count * (q.horizon - q.step)
            elif q.kind == Q3:
                cap += q.count * (q.horizon - q.step)
            out.append(cap >= self.left(s))
        return out

    def assign(self, commitments, horizon, from_step=0):
        self.assigned = (list(commitments), horizon, from_step)
        return Assignment(makespan=horizon)


def test_a_kept_transfer_is_sent_to_its_borrower_and_counted_in_its_answers():
    teams = [ModelFromStep("lender", {"x": 3}, 6), ModelFromStep("borrower", {"x": 1}, 20),
             ModelFromStep("other", {"x": 2}, 8)]
    public = PublicFactory(name="model", max_makespan=20,
                           transfer=TransferSpec(max_robots={"x": 2}, delay=2),
                           teams=[t.name for t in teams])
    summary = {"scenario": "model", "makespan": 12, "makespan_optimal": True,
               "transfers": [{"from": "lender", "to": "borrower", "type": "x", "count": 1,
                              "lend_step": 3, "arrive_step": 5},
                             {"from": "other", "to": "borrower", "type": "x", "count": 1,
                              "lend_step": 2, "arrive_step": 4}],
               "teams": {"lender": {"makespan": 12, "own_makespan": 2, "optimal": True},
                         "borrower": {"makespan": 12, "own_makespan": None, "optimal": True},
                         "other": {"makespan": 12, "own_makespan": 4, "optimal": True}}}
    clients = {t.name: t for t in teams}
    # the borrower reports the robot from `other` (arriving 4) lost; re-coordinate from 4
    new = recoordinate(public, clients, summary, 4, "borrower",
                       [Commitment(BORROW, "x", 1, 4)])
    kept = Commitment(BORROW, "x", 1, 5)
    assert all(k == [kept] for k in clients["borrower"].kept_seen)
    assert all(k == [] for k in clients["lender"].kept_seen)
    assert kept in clients["borrower"].assigned[0] and clients["borrower"].assigned[2] == 4
    # the kept transfer stays in the new plan, the lost one is gone
    assert {(t["from"], t["lend_step"]) for t in new["transfers"] if t["lend_step"] < 4} == \
        {("lender", 3)}
    assert new["from_step"] == 4


def test_no_plan_from_s_is_no_collaboration():
    teams = [ModelFromStep("lender", {"x": 1}, 30), ModelFromStep("borrower", {"x": 0}, 30)]
    public = PublicFactory(name="model", max_makespan=12,
                           transfer=TransferSpec(max_robots={"x": 1}, delay=1),
                           teams=[t.name for t in teams])
    summary = {"scenario": "model", "makespan": 12, "transfers": [],
               "teams": {"lender": {"makespan": 12}, "borrower": {"makespan": 12}}}
    with pytest.raises(NoCollaboration):
        recoordinate(public, {t.name: t for t in teams}, summary, 5, "borrower", [])


def test_s_is_the_reported_step_or_a_lead_after_the_latest_running_team():
    makespans = {"a": 10, "b": 12, "c": 4}
    # b at 5 is the latest running team: s = 5 + 2; c is done (4 of 4) and does not count
    assert pick_step(3, "a", {"a": 3, "b": 5, "c": 4}, makespans) == 7
    # the reporter's own step counts as reported, not with the lead
    assert pick_step(6, "a", {"a": 6, "b": 2}, makespans) == 6
    assert pick_step(6, "a", {"a": 6, "b": 5}, makespans, lead=3) == 8
    assert pick_step(2, "a", {}, makespans) == 2            # no step heard: the reported one


@pytest.mark.parametrize("team, step, commitments, reason, match", [
    ("nobody", 1, [], "x", "team nobody is not one of"),
    ("needy", -1, [], "x", "step -1 is outside 0..24"),
    ("needy", 25, [], "x", "step 25 is outside"),
    ("needy", True, [], "x", "step True"),
    ("needy", 1, [Commitment("steal", "wet_worker", 1, 2)], "x", "not a lend or borrow"),
    ("needy", 1, [Commitment(BORROW, "wet_worker", 0, 2)], "x", "at least one robot"),
    ("needy", 1, [Commitment(BORROW, "wet_worker", 1, 99)], "x", "at a step in 0..24"),
    ("needy", 1, [], "y" * 10000, "the reason is not text"),
])
def test_a_bad_report_is_refused_on_one_line(team, step, commitments, reason, match):
    with pytest.raises(ReportError, match=match) as err:
        check_report(["needy", "quick", "steady"], 24, team, step, commitments, reason)
    assert "\n" not in str(err.value)


def test_a_good_report_keeps_one_line_of_reason():
    assert check_report(["needy"], 24, "needy", 1, [Commitment(BORROW, "wet_worker", 1, 1)],
                        "lost\nrobot") == ("needy", 1, "lost\\nrobot")   # escaped: one line


# -- more than one report: queued, served by the next re-coordination, bounded per run --------

def report(team: str, step: int = 3) -> BrokenReport:
    return BrokenReport(team, step, (Commitment(BORROW, "x", 1, step),), "lost")


def test_a_report_during_a_recoordination_is_queued_and_served_next():
    queue = ReportQueue(limit=3)
    assert queue.offer(report("a")) == ReportQueue.START
    assert queue.offer(report("b", 4)) == ReportQueue.QUEUED
    assert queue.offer(report("c")) == ReportQueue.QUEUED
    assert queue.offer(report("b", 5)) == ReportQueue.QUEUED      # b's later report replaces
    verdict, waiting = queue.finished(ok=True)
    assert verdict == ReportQueue.START and queue.busy and queue.used == 2
    assert [(r.team, r.step) for r in waiting] == [("c", 3), ("b", 5)]
    assert queue.finished(ok=True) == ("", [])
    assert not queue.busy and queue.used == 2


def test_reports_beyond_the_limit_stop_the_run_naming_the_team():
    queue = ReportQueue(limit=1)
    assert queue.offer(report("a")) == ReportQueue.START
    assert queue.offer(report("b")) == ReportQueue.QUEUED
    verdict, waiting = queue.finished(ok=True)
    assert verdict == ReportQueue.OVER_LIMIT and [r.team for r in waiting] == ["b"]
    assert queue.offer(report("c")) == ReportQueue.OVER_LIMIT
    assert ReportQueue(limit=0).offer(report("a")) == ReportQueue.OVER_LIMIT
    # a restarted mediator counts the re-coordinations its run store kept
    assert ReportQueue(limit=2, used=2).offer(report("a")) == ReportQueue.OVER_LIMIT


def test_a_failed_recoordination_drops_the_queue():
    queue = ReportQueue(limit=5)
    queue.offer(report("a"))
    queue.offer(report("b"))
    assert queue.finished(ok=False) == ("", [])
    assert not queue.busy and queue.used == 1


@pytest.mark.parametrize("limit", [-1, True, 1.5, "3"])
def test_a_bad_limit_is_refused(limit):
    with pytest.raises(ValueError, match="max re-coordinations"):
        ReportQueue(limit=limit)


def test_a_report_names_its_team_and_commitments():
    assert report("b", 4).why() == "team b cannot keep borrow 1 x at step 4: lost"


def test_s_of_several_reports_leaves_every_reporter_out_of_the_lead():
    makespans = {"a": 10, "b": 12, "c": 12}
    # b reported too: its step is not counted with the lead, c (at 5) is
    assert pick_step(4, ["a", "b"], {"a": 3, "b": 8, "c": 5}, makespans) == 7
    assert pick_step(4, {"a", "b", "c"}, {"a": 3, "b": 8, "c": 5}, makespans) == 4


def two_borrowers():
    """A lender and two borrowers, each borrower's robot lent before s (lend steps 2 and 3):
    (public factory, model teams, summary)."""
    teams = [ModelFromStep("lender", {"x": 3}, 6), ModelFromStep("needy1", {"x": 1}, 14),
             ModelFromStep("needy2", {"x": 1}, 14)]
    public = PublicFactory(name="model", max_makespan=20,
                           transfer=TransferSpec(max_robots={"x": 2}, delay=1),
                           teams=[t.name for t in teams])
    summary = {"scenario": "model", "makespan": 12, "makespan_optimal": True,
               "transfers": [{"from": "lender", "to": "needy1", "type": "x", "count": 1,
                              "lend_step": 2, "arrive_step": 3},
                             {"from": "lender", "to": "needy2", "type": "x", "count": 1,
                              "lend_step": 3, "arrive_step": 7}],
               "teams": {"lender": {"makespan": 12, "own_makespan": 2, "optimal": True},
                         "needy1": {"makespan": 12, "own_makespan": 14, "optimal": True},
                         "needy2": {"makespan": 12, "own_makespan": 14, "optimal": True}}}
    return public, teams, summary


def test_a_queued_report_is_served_with_its_own_broken_commitment_dropped():
    # Two borrowers each lose the robot lent to them before s; the second report was queued
    # behind the first. The first re-coordination (from 4, needy1 alone) keeps needy2's lost
    # transfer as a fact; the next one (from 6) serves needy2: its broken borrow is dropped,
    # it is asked from 6 and assigned with from_step 6.
    public, teams, summary = two_borrowers()
    clients = {t.name: t for t in teams}
    queue = ReportQueue(limit=2)
    first, second = (BrokenReport("needy1", 4, (Commitment(BORROW, "x", 1, 3),), "lost"),
                     BrokenReport("needy2", 5, (Commitment(BORROW, "x", 1, 7),), "lost"))
    assert queue.offer(first) == ReportQueue.START
    assert queue.offer(second) == ReportQueue.QUEUED
    one = recoordinate(public, clients, summary, 4, first.team, list(first.broken))
    # needy2 was not a reporter yet: its transfer under way stays kept for it
    assert all(k == [Commitment(BORROW, "x", 1, 7)] for k in clients["needy2"].kept_seen)
    assert [(t["to"], t["lend_step"]) for t in one["transfers"] if t["lend_step"] < 4] == \
        [("needy2", 3)]
    verdict, waiting = queue.finished(ok=True)
    assert verdict == ReportQueue.START and [r.team for r in waiting] == ["needy2"]
    s = pick_step(max(r.step for r in waiting), [r.team for r in waiting],
                  {"lender": 2, "needy1": 4, "needy2": 5},
                  {t: v["makespan"] for t, v in one["teams"].items()})
    assert s == 6                                    # needy1 at 4 + the lead
    for t in teams:
        t.kept_seen.clear()
        t.assigned = None
    two = recoordinate(public, clients, one, s, waiting[0].team, list(waiting[0].broken))
    assert two["from_step"] == 6 and two["recoordinated"]["team"] == "needy2"
    assert clients["needy2"].kept_seen and all(k == [] for k in clients["needy2"].kept_seen)
    assert clients["needy2"].assigned[2] == 6
    assert not [t for t in two["transfers"] if t["to"] == "needy2" and t["lend_step"] == 3]
    assert queue.finished(ok=True) == ("", [])


def test_queued_reports_of_two_teams_are_served_by_one_recoordination():
    teams = [ModelFromStep("lender", {"x": 3}, 6), ModelFromStep("needy1", {"x": 1}, 14),
             ModelFromStep("needy2", {"x": 1}, 14)]
    public = PublicFactory(name="model", max_makespan=20,
                           transfer=TransferSpec(max_robots={"x": 2}, delay=1),
                           teams=[t.name for t in teams])
    summary = {"scenario": "model", "makespan": 12,
               "transfers": [{"from": "lender", "to": "needy1", "type": "x", "count": 1,
                              "lend_step": 2, "arrive_step": 3},
                             {"from": "lender", "to": "needy2", "type": "x", "count": 1,
                              "lend_step": 3, "arrive_step": 5}],
               "teams": {"lender": {"makespan": 12}, "needy1": {"makespan": 12},
                         "needy2": {"makespan": 12}}}
    clients = {t.name: t for t in teams}
    new = recoordinate(public, clients, summary, 6, "needy1", [Commitment(BORROW, "x", 1, 3)],
                       also={"needy2": [Commitment(BORROW, "x", 1, 5)]})
    # both lost transfers are dropped, both reporters assigned from 6
    assert not [t for t in new["transfers"] if t["lend_step"] < 6]
    assert {"needy1", "needy2"} <= set(new["recoordinated"]["assigned"])
    assert set(new["recoordinated"]["reporters"]) == {"needy1", "needy2"}
    assert clients["needy1"].assigned[2] == 6 and clients["needy2"].assigned[2] == 6
