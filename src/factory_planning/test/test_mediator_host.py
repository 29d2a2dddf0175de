"""The mediator's run-time half without ROS (factory_planning.mediator_host): re-coordinations
started, queued, limited and failed; releases addressed; a restart in the middle of a
re-coordination runs it again from its run store with its queue. Workload-model teams
(test_recoordination.two_borrowers) answer; the background work runs when the test says so."""
from __future__ import annotations

from typing import Any, Callable, List, Tuple

import pytest

from factory_planning import coordination_status
from factory_planning.coordination_status import DONE, ERROR, RECOORDINATED, RECOORDINATING
from factory_planning.mediator_host import MediatorHost
from factory_planning.protocol import BORROW, Commitment
from factory_planning.run_store import RunStore
from test_recoordination import two_borrowers


class Outputs:
    """Everything the host publishes, in order."""

    def __init__(self):
        self.statuses: List[Any] = []
        self.plans: List[Tuple[Any, Tuple[int, int]]] = []
        self.failed = 0

    def status(self, status):
        self.statuses.append(status)

    def plan(self, summary, stamp):
        self.plans.append((summary, stamp))

    def progress(self, snapshot):
        pass

    def progress_failed(self):
        self.failed += 1


class Clock:
    def __init__(self):
        self.t = 100

    def __call__(self) -> Tuple[int, int]:
        self.t += 1
        return (self.t, 0)


class Work:
    """`start` for the host: holds each background job until the test runs it."""

    def __init__(self):
        self.jobs: List[Callable[[], None]] = []

    def __call__(self, job):
        self.jobs.append(job)

    def run_next(self):
        self.jobs.pop(0)()


LOST1 = (Commitment(BORROW, "x", 1, 3),)
LOST2 = (Commitment(BORROW, "x", 1, 7),)


@pytest.fixture
def setup(tmp_path):
    public, teams, summary = two_borrowers()
    outputs, work, clock = Outputs(), Work(), Clock()
    store = RunStore(str(tmp_path), "run1", "/mediator")

    def host(limit=3, state=None):
        options = dict(stamp_now=clock, store=store, lead=2, limit=limit, start=work)
        if state is not None:
            return MediatorHost.restore(state, public, teams, outputs, **options)
        done = coordination_status.done(summary, "done", (50, 0))
        h = MediatorHost(public, teams, summary, done, outputs, **options)
        h.save_assignment((50, 0))
        return h

    return host, teams, outputs, work, store


def test_a_report_recoordinates_from_s_and_publishes_the_new_plan(setup):
    host, teams, outputs, work, store = setup
    h = host()
    h.team_step("lender", 3)
    h.team_step("needy2", 4)
    reply = h.report("needy1", 4, list(LOST1), "robot lost")
    assert reply.accepted and not reply.queued
    recoordinating = outputs.statuses[-1]
    # s: the reported 4, or needy2 at 4 + the lead of 2 (lender's plan ends at 12: running)
    assert (recoordinating.state, recoordinating.from_step) == (RECOORDINATING, 6)
    assert recoordinating.teams == ["needy1"]
    assert store.load()["recoordinating"]["step"] == 6
    assert not outputs.plans                      # nothing assigned before the work runs
    work.run_next()
    summary, stamp = outputs.plans[-1]
    assert summary["from_step"] == 6 and summary["recoordinated"]["team"] == "needy1"
    done = outputs.statuses[-1]
    assert done.state == RECOORDINATED and done.from_step == 6
    # the teams assigned carry the new assignment's stamp, which the status names
    assert all(t.assignment == done.assignment for t in teams)
    assert done.assignment != (50, 0)
    assert teams[1].assigned[2] == 6
    kept = store.load()
    assert kept["recoordinating"] is None and kept["summary"]["from_step"] == 6
    assert kept["stamp"] == list(stamp) and kept["recoordinations"] == 1


def test_reports_during_a_recoordination_are_queued_and_served_by_one_next(setup):
    host, teams, outputs, work, store = setup
    h = host()
    assert h.report("needy1", 4, list(LOST1), "lost").accepted
    second = h.report("needy2", 5, list(LOST2), "lost")
    assert second.accepted and second.queued
    again = h.report("lender", 5, [], "its robot is stuck")    # two teams queued at once
    assert again.accepted and again.queued
    assert [r["team"] for r in store.load()["queued"]] == ["needy2", "lender"]
    work.run_next()
    # the first one ended: the two queued reports start one re-coordination together
    assert [s.state for s in outputs.statuses[-2:]] == [RECOORDINATED, RECOORDINATING]
    assert sorted(outputs.statuses[-1].teams) == ["lender", "needy2"]
    assert len(work.jobs) == 1 and store.load()["queued"] == []
    work.run_next()
    final = outputs.statuses[-1]
    assert final.state == RECOORDINATED
    assert set(outputs.plans[-1][0]["recoordinated"]["reporters"]) == {"needy2", "lender"}
    assert store.load()["recoordinations"] == 2


def test_a_report_beyond_the_limit_stops_the_run_naming_the_team(setup):
    host, _, outputs, work, _ = setup
    h = host(limit=1)
    assert h.report("needy1", 4, list(LOST1), "lost").accepted
    work.run_next()
    reply = h.report("needy2", 8, list(LOST2), "lost")
    assert not reply.accepted and "~max_recoordinations" in reply.error
    assert outputs.statuses[-1].state == ERROR and outputs.statuses[-1].teams == ["needy2"]
    assert not work.jobs


def test_a_failed_recoordination_is_an_error_and_drops_the_queue(setup):
    host, teams, outputs, work, store = setup
    h = host()
    teams[0].robots = {}                 # the lender has nothing left to lend: no plan from s
    teams[0].work = 100
    assert h.report("needy1", 4, list(LOST1), "lost").accepted
    assert h.report("needy2", 5, list(LOST2), "lost").queued
    work.run_next()
    error = outputs.statuses[-1]
    assert error.state == ERROR and error.from_step == 4 and "failed" in error.detail
    assert outputs.failed == 1 and not work.jobs
    assert store.load()["queued"] == [] and store.load()["status"]["state"] == ERROR


def test_a_bad_report_is_refused_and_changes_nothing(setup):
    host, _, outputs, work, store = setup
    h = host()
    before = store.load()
    reply = h.report("nobody", 4, [], "x")
    assert not reply.accepted and "team nobody is not one of" in reply.error
    assert outputs.statuses == [] and not work.jobs and store.load() == before


def test_a_restart_during_a_recoordination_runs_it_again_with_its_queue(setup):
    host, teams, outputs, work, store = setup
    first = host()
    assert first.report("needy1", 4, list(LOST1), "lost").accepted
    assert first.report("needy2", 5, list(LOST2), "lost").queued
    work.jobs.clear()                    # the process is killed before its work ends
    outputs.statuses.clear()
    state = store.load()
    assert state["status"]["state"] == RECOORDINATING
    second = host(state=state)
    # the plan and the RECOORDINATING status are published again, and the work runs again
    assert outputs.plans and outputs.statuses[-1].state == RECOORDINATING
    assert outputs.statuses[-1].from_step == 4
    assert len(work.jobs) == 1
    work.run_next()
    assert [s.state for s in outputs.statuses[-2:]] == [RECOORDINATED, RECOORDINATING]
    assert outputs.statuses[-1].teams == ["needy2"]         # the queue was not lost
    work.run_next()
    assert outputs.statuses[-1].state == RECOORDINATED
    assert second.queue.used == 2 and store.load()["recoordinations"] == 2


def test_a_restart_after_the_assignment_publishes_it_and_starts_no_work(setup):
    host, _, outputs, work, store = setup
    host()
    second = host(state=store.load())
    assert outputs.statuses[-1].state == DONE and outputs.plans[-1][1] == (50, 0)
    assert not work.jobs and second.queue.used == 0


def test_releases_are_addressed_and_a_restart_routes_them_again_in_order(setup):
    host, _, _, _, store = setup
    h = host()
    out = h.release("lender", 2, "lw1")
    assert (out.to_team, out.robot_type, out.borrowed_as) == ("needy1", "x", "borrowed:x:1")
    assert h.release("lender", 2, "lw1") == out                 # the same event again
    assert h.release("lender", 5, "lw2") is None                # no transfer at 5
    assert h.release("lender", 3, "lw2").to_team == "needy2"
    again = host(state=store.load())
    assert again.release("lender", 3, "lw2").to_team == "needy2"
    assert again.routed == [["lender", 2, "lw1"], ["lender", 3, "lw2"]]


def test_an_unusable_run_store_is_refused(setup):
    host, _, _, _, store = setup
    host()
    state = store.load()
    state["recoordinating"] = {"step": "soon", "reports": [{"team": "needy1", "step": 4,
                                                             "reason": "x", "broken": []}]}
    with pytest.raises(ValueError, match="step 'soon'"):
        host(state=state)
