"""The mediator's typed progress while it coordinates (factory_planning.coordination_progress):
what the ROS-free mediator reports, the throttle in front of /mediator/progress, the one line
people see, and the `done` status naming capped local plans."""
from __future__ import annotations

import dataclasses

from test_mediator import ModelTeam, factory

from factory_msgs.msg import CoordinationProgress
from factory_planning.coordination_progress import (ASSIGNING, DONE, EARLIEST_LENDS,
                                                    OWN_MAKESPANS, SEARCHING, ProgressTracker,
                                                    Snapshot, Throttle, progress_text)
from factory_planning.mediator import Assignment, Mediator, MediatorError, done_text


def coordinated(teams, max_robots, horizon, delay=1):
    snapshots = []
    mediator = Mediator(factory(teams, max_robots, horizon, delay), teams,
                        on_progress=snapshots.append)
    try:
        summary = mediator.assign_all(mediator.coordinate())
    finally:
        mediator.close()
    return mediator, summary, snapshots


def phases(snapshots):
    return [p for i, p in enumerate(s.phase for s in snapshots)
            if i == 0 or p != snapshots[i - 1].phase]


def test_progress_follows_the_search_the_bounds_tried_and_the_questions_asked():
    teams = [ModelTeam("team1", {"wet": 1}, 12, ["wet"]),
             ModelTeam("team2", {"wet": 3}, 6, ["wet"])]
    mediator, summary, snapshots = coordinated(teams, {"wet": 2}, 12)
    assert summary["transfers"]               # team2 lends: every phase is gone through
    assert phases(snapshots) == [OWN_MAKESPANS, SEARCHING, EARLIEST_LENDS, ASSIGNING, DONE]
    searching = [s for s in snapshots if s.phase == SEARCHING]
    # every bound the bisection tried is shown, in order, inside the range still open
    tried = [s.horizon for i, s in enumerate(searching)
             if i == 0 or s.horizon != searching[i - 1].horizon]
    assert tried == mediator.stats.horizons
    assert all(s.lowest <= s.horizon <= s.highest for s in searching)
    # the best so far is only ever a bound that worked, and it only goes down
    bests = [s.best for s in searching if s.best]
    assert bests == sorted(bests, reverse=True)
    questions = [s.questions for s in snapshots]
    assert questions == sorted(questions)
    assert snapshots[-1].questions == summary["stats"]["queries"]
    assert snapshots[-1].inferred == summary["stats"]["inferred"]
    assert snapshots[-1].rounds == summary["stats"]["rounds"]
    assert any(s.teams_asked == ["team1", "team2"] for s in snapshots)
    assert snapshots[-1].best == summary["makespan"]
    assert snapshots[-1].teams_asked == []


def test_teams_still_planning_go_down_as_each_local_plan_is_ready():
    seen = []
    teams = [ModelTeam("team1", {"wet": 2}, 8, ["wet"]),
             ModelTeam("team2", {"wet": 2}, 8, ["wet"])]
    mediator = Mediator(factory(teams, {"wet": 1}, 10, delay=3), teams,
                        on_progress=seen.append)
    try:
        coordination = mediator.coordinate()
        mediator.assign_all(coordination)
    finally:
        mediator.close()
    assigning = [s for s in seen if s.phase in (ASSIGNING, DONE)]
    assert assigning[0].teams_planning == ["team1", "team2"] and not assigning[0].teams_planned
    assert sorted(assigning[-1].teams_planned) == ["team1", "team2"]
    assert assigning[-1].teams_planning == [] and assigning[-1].phase == DONE
    # one at a time: a team leaves `planning` exactly when it joins `planned`
    for s in assigning:
        assert sorted(s.teams_planning + s.teams_planned) == ["team1", "team2"]


class FailingTeam(ModelTeam):
    def assign(self, commitments, horizon):
        raise RuntimeError("no plan within 4 steps")


def test_a_team_that_fails_its_local_plan_is_no_longer_shown_planning():
    seen = []
    teams = [ModelTeam("team1", {"wet": 2}, 8, ["wet"]),
             FailingTeam("team2", {"wet": 2}, 8, ["wet"])]
    mediator = Mediator(factory(teams, {"wet": 1}, 10, delay=3), teams,
                        on_progress=seen.append)
    try:
        coordination = mediator.coordinate()
        try:
            mediator.assign_all(coordination)
        except MediatorError:
            pass
    finally:
        mediator.close()
    assert seen[-1].phase == ASSIGNING and seen[-1].teams_planning == []


def test_no_callback_no_cost():
    tracker = ProgressTracker(None)
    tracker.update(phase=SEARCHING)             # nothing kept, nothing emitted
    assert tracker.state.phase == OWN_MAKESPANS


def test_throttle_holds_back_and_sends_the_newest_after_the_period():
    now = [0.0]
    sent = []
    throttle = Throttle(sent.append, period_s=0.5, clock=lambda: now[0])
    throttle.offer("a")                  # the first goes out at once
    now[0] = 0.1
    throttle.offer("b")
    now[0] = 0.2
    throttle.offer("c")                  # b is replaced, not queued
    now[0] = 0.4
    throttle.flush()
    assert sent == ["a"]
    now[0] = 0.5
    throttle.flush()
    assert sent == ["a", "c"]
    now[0] = 0.7
    throttle.flush()                     # nothing held: nothing sent
    throttle.offer("d")
    now[0] = 1.0
    throttle.flush()
    assert sent == ["a", "c", "d"]


def test_snapshot_fields_are_the_message_fields():
    snapshot = Snapshot(phase=ASSIGNING, best=12, questions=40, teams_planning=["team2"],
                        teams_planned=["team1"], elapsed_s=3.5)
    msg = CoordinationProgress(**dataclasses.asdict(snapshot))
    assert msg.phase == CoordinationProgress.ASSIGNING
    assert {CoordinationProgress.OWN_MAKESPANS, CoordinationProgress.SEARCHING,
            CoordinationProgress.EARLIEST_LENDS, CoordinationProgress.DONE} == \
        {OWN_MAKESPANS, SEARCHING, EARLIEST_LENDS, DONE}
    assert progress_text(msg) == progress_text(snapshot)


def test_progress_text_says_the_bound_the_questions_and_who_is_busy():
    text = progress_text(Snapshot(phase=SEARCHING, horizon=19, lowest=18, highest=20, best=21,
                                  questions=57, inferred=12, rounds=9,
                                  teams_asked=["team1", "team2"], elapsed_s=14.2))
    assert text == ("trying global makespan L = 19 (open 18..20, best so far 21); 57 "
                    "question(s) answered, 12 inferred, in 9 round(s); asking team1, team2 "
                    "(at 14 s)")
    text = progress_text(Snapshot(phase=ASSIGNING, best=18, questions=60,
                                  teams_planning=["woodshop"], teams_planned=["paintshop"],
                                  elapsed_s=40.0))
    assert text.startswith("global makespan 18: local plans, still planning woodshop "
                           "(paintshop ready); 60 question(s) answered")
    again = progress_text(Snapshot(phase=SEARCHING, from_step=7, horizon=15, lowest=15,
                                   highest=16))
    assert again.startswith("re-coordinating from step 7: trying global makespan L = 15 "
                            "(open 15..16); 0 question(s) answered")


def test_done_status_names_the_teams_whose_cost_search_was_capped():
    summary = {"makespan": 18, "transfers": [{}, {}],
               "teams": {"paintshop": {"optimal": True}, "woodshop": {"optimal": False}}}
    assert done_text(summary) == ("done: global makespan 18, 2 transfer(s); local cost not "
                                  "proven optimal for woodshop (cost search capped; the bound "
                                  "is on its plan)")
    summary["teams"]["woodshop"]["optimal"] = True
    assert done_text(summary) == "done: global makespan 18, 2 transfer(s)"


def test_a_capped_assignment_reaches_the_done_status():
    class Capped(ModelTeam):
        def assign(self, commitments, horizon):
            reply = super().assign(commitments, horizon)
            return Assignment(makespan=reply.makespan, optimal=False)
    teams = [ModelTeam("team1", {"wet": 2}, 8, ["wet"]), Capped("team2", {"wet": 2}, 8, ["wet"])]
    _mediator, summary, _ = coordinated(teams, {"wet": 1}, 10, delay=3)
    assert "not proven optimal for team2 " in done_text(summary)

