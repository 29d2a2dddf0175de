"""factory_monitoring.watchdog: how a run ends, decided from statuses on a fake clock (no ROS)."""
import pytest

from factory_msgs.msg import RunVerdict
from std_msgs.msg import String

from factory_monitoring import watchdog
from factory_monitoring.watchdog import (ABORTED, COMPLETED, FATAL, STOPPED, RunWatchdog,
                                         WatchdogSettings, parse_run_status, verdict_fields)

TEAMS = ("team1", "team2")


SETTINGS = WatchdogSettings(stall_timeout_s=60.0, failed_grace_s=10.0)


def coordinated():
    w = RunWatchdog(SETTINGS, started_at=100.0)
    w.on_mediator_status("coordinating", "coordinating", 101.0)
    w.on_mediator_status("done", "done: global makespan 12, 1 transfer(s)", 130.0)
    w.on_nodes(["/team1/executor", "/team2/executor", "/team1/team_planner"], 131.0)
    for team in TEAMS:
        w.on_team_status(team, "running", 0, 12, "", 132.0)
    return w


def test_every_team_done_is_completed():
    w = coordinated()
    w.on_team_status("team1", "done", 12, 12, "all 12 step(s)", 150.0)
    assert w.check(150.0, TEAMS) is None
    w.on_team_status("team2", "done", 12, 12, "all 12 step(s)", 151.0)
    end = w.check(151.0, TEAMS)
    assert end.kind == COMPLETED and "51.0 s into the run" in end.what


def test_no_progress_for_the_stall_timeout_stops_and_names_the_gone_node():
    w = coordinated()
    w.on_team_status("team1", "running", 3, 12, "", 140.0)
    w.on_nodes(["/team2/executor", "/team1/team_planner"], 150.0)     # team1's executor died
    # the same status again is no progress
    w.on_team_status("team1", "running", 3, 12, "", 190.0)
    assert w.check(199.9, TEAMS) is None
    end = w.check(200.0, TEAMS)
    assert end.kind == STOPPED
    assert "no progress of any team for 60 s" in end.what
    assert "last progress: team1: running at step 3" in end.what
    assert "/team1/executor (gone for 50 s)" in end.what
    assert (end.cause, end.gone_nodes) == (watchdog.STALL, ("/team1/executor",))
    assert "team1 running at step 3/12" in end.what


def test_a_respawned_node_is_not_gone_and_transfers_are_progress():
    w = coordinated()
    w.on_nodes(["/team2/executor", "/team1/team_planner"], 140.0)
    w.on_nodes(["/team1/executor", "/team2/executor", "/team1/team_planner"], 145.0)
    w.on_transfer_event("robot_arrived of w2", 180.0)
    assert w.check(239.0, TEAMS) is None
    assert "nodes gone" not in w.check(240.0, TEAMS).what


def test_a_failed_team_that_stays_failed_is_a_fatal_fault():
    w = coordinated()
    w.on_team_status("team1", "failed", 4, 12, "step 4: w1: STALLED; no replan left", 150.0,
                     "task_failed", ["w1"])
    assert w.check(159.0, TEAMS) is None
    end = w.check(160.0, TEAMS)
    assert end.kind == FATAL
    # the team, its step, its cause and robots as fields, from the status's fields
    assert (end.cause, end.team, end.step, end.execution_cause, end.robots) == (
        watchdog.TEAM_FAILED, "team1", 4, "task_failed", ("w1",))
    assert end.what.startswith("team team1 failed at step 4 50.0 s into the run")
    assert end.what.endswith("step 4: w1: STALLED; no replan left")


def test_a_failure_that_recovers_within_the_grace_is_not_an_end():
    w = coordinated()
    w.on_team_status("team1", "failed", 4, 12, "x", 150.0)
    w.on_team_status("team1", "running", 4, 14, "", 155.0)
    assert w.check(175.0, TEAMS) is None


def test_a_mediator_error_is_a_fatal_fault_and_the_first_verdict_stays():
    w = RunWatchdog(WatchdogSettings(), started_at=0.0)
    w.on_mediator_status("error", "error: team busy does not answer", 5.0)
    end = w.check(5.0, TEAMS)
    assert end.kind == FATAL and "team busy does not answer" in end.what
    assert end.cause == watchdog.MEDIATOR_ERROR and end.team == ""
    assert w.abort(6.0, "SIGINT") is end


def test_the_mediator_state_decides_not_its_wording():
    w = RunWatchdog(WatchdogSettings(coordination_timeout_s=100.0), started_at=0.0)
    w.on_mediator_status("done", "error-free: global makespan 3", 1.0)
    assert w.check(2.0, TEAMS) is None and w.coordinated_at == 1.0
    w.on_mediator_status("error", "re-coordination from step 2 failed", 3.0)
    end = w.check(3.0, TEAMS)
    assert end.kind == FATAL and "re-coordination from step 2 failed" in end.what


def test_a_watchdog_that_sees_a_recoordination_first_counts_the_run_as_coordinated():
    w = RunWatchdog(WatchdogSettings(coordination_timeout_s=100.0), started_at=0.0)
    w.on_mediator_status("recoordinated", "recoordinated from step 4: global makespan 9", 1.0)
    assert w.coordinated_at == 1.0
    end = w.check(150.0, TEAMS)
    assert end is None or "coordination_timeout" not in end.what


def test_coordination_that_never_ends_is_stopped():
    w = RunWatchdog(WatchdogSettings(coordination_timeout_s=100.0), started_at=0.0)
    w.on_mediator_status("coordinating", "coordinating", 1.0)
    assert w.check(99.0, TEAMS) is None           # no stall while the mediator coordinates
    end = w.check(100.0, TEAMS)
    assert end.kind == STOPPED and "'coordinating'" in end.what


def test_abort_says_where_the_teams_were():
    w = coordinated()
    end = w.abort(140.0, "the launch was stopped (SIGINT, Ctrl-C)")
    assert (end.kind, end.cause) == (ABORTED, watchdog.SIGINT)
    assert end.text().startswith("aborted by SIGINT: the launch was stopped (SIGINT, Ctrl-C) "
                                 "40.0 s into the run; team1 running at step 0/12")


@pytest.mark.parametrize("bad", [0.0, -1.0, float("nan"), True, "10", 1e9])
def test_settings_are_checked(bad):
    with pytest.raises(ValueError, match="stall_timeout_s"):
        RunWatchdog(WatchdogSettings(stall_timeout_s=bad), started_at=0.0)


def test_the_constants_are_the_messages():
    assert (watchdog.RUNNING, COMPLETED, STOPPED, FATAL, ABORTED) == (
        RunVerdict.RUNNING, RunVerdict.COMPLETED, RunVerdict.STOPPED, RunVerdict.FATAL,
        RunVerdict.ABORTED)
    assert (watchdog.NONE, watchdog.STALL, watchdog.COORDINATION_TIMEOUT, watchdog.MEDIATOR_ERROR,
            watchdog.TEAM_FAILED, watchdog.SIGINT) == (
        RunVerdict.NONE, RunVerdict.STALL, RunVerdict.COORDINATION_TIMEOUT,
        RunVerdict.MEDIATOR_ERROR, RunVerdict.TEAM_FAILED, RunVerdict.SIGINT)


def test_a_verdict_is_read_by_its_fields_and_an_old_string_by_its_words():
    msg = RunVerdict(state=RunVerdict.FATAL, cause=RunVerdict.TEAM_FAILED, team="team1", step=4,
                     execution_cause="robot_lost", robots=["w1"], detail="completed: not really")
    end = verdict_fields(msg)
    assert (end.kind, end.cause, end.team, end.step, end.robots) == (
        FATAL, watchdog.TEAM_FAILED, "team1", 4, ("w1",))
    assert end.ended and end.text() == "fatal fault: completed: not really"
    old = verdict_fields(String(data="stopped by watchdog: no progress"))
    assert (old.kind, old.what, old.cause, old.ended) == (STOPPED, "no progress", "none", True)
    assert not verdict_fields(String(data="running: teams a, b")).ended


def test_run_status_text_round_trips():
    assert parse_run_status("stopped by watchdog: no progress") == (STOPPED, "no progress")
    assert parse_run_status("completed: every team done") == (COMPLETED, "every team done")
    assert parse_run_status("something else") == ("something else", "")


# -- the operator's commands -------------------------------------------------------------------

def test_a_pause_is_not_a_stall_and_a_resume_restarts_the_stall_clock():
    w = coordinated()
    assert w.command(watchdog.PAUSE, "  inspect\nthe pit stop ", 140.0) == ""
    assert (w.operator_state, w.operator_reason, w.commands) == (
        watchdog.OPERATOR_PAUSED, "inspect the pit stop", 1)
    assert w.check(140.0 + 10 * SETTINGS.stall_timeout_s, TEAMS) is None    # long pause
    assert w.command(watchdog.RESUME, "", 800.0) == ""
    assert w.operator_state == watchdog.OPERATOR_RUNNING
    assert w.check(859.9, TEAMS) is None           # the stall counts from the resume
    end = w.check(860.0, TEAMS)
    assert end.kind == STOPPED and "resumed by the operator after 660 s" in end.what


def test_commands_that_cannot_be_done_now_are_refused_with_why():
    w = RunWatchdog(SETTINGS, started_at=100.0)
    assert "still coordinating" in w.command(watchdog.PAUSE, "", 101.0)
    w = coordinated()
    assert "not paused" in w.command(watchdog.RESUME, "", 140.0)
    w.on_mediator_status("recoordinating", "recoordinating from step 4: …", 141.0)
    assert "re-coordinating" in w.command(watchdog.PAUSE, "", 142.0)
    w.on_mediator_status("recoordinated", "recoordinated from step 4: …", 150.0)
    assert w.command(watchdog.PAUSE, "lunch", 151.0) == ""
    assert "already paused 4 s ago (lunch); RESUME first" in w.command(watchdog.PAUSE, "",
                                                                        155.0)
    assert "unknown command 7" in w.command(7, "", 156.0)
    assert w.commands == 1                         # refusals change nothing


def test_an_abort_ends_the_run_with_the_operators_reason():
    w = coordinated()
    assert w.command(watchdog.ABORT, "a toy fell off the belt", 145.0) == ""
    end = w.check(146.0, TEAMS)
    assert end.kind == ABORTED and end.cause == watchdog.OPERATOR
    assert end.text().startswith("aborted by the operator: a toy fell off the belt (45.0 s "
                                 "into the run); team1 running at step 0/12")
    assert w.operator_state == watchdog.OPERATOR_ABORTED
    assert "the run has ended (aborted)" in w.command(watchdog.RESUME, "", 147.0)
    # a later SIGINT (the launch stopping) keeps the operator's verdict
    assert w.abort(150.0, "the launch was stopped").cause == watchdog.OPERATOR
