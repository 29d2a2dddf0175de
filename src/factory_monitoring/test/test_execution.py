"""Planned against executed (factory_monitoring.execution) and the report folder on bags of runs
written with the rosbag Python API: steps from statuses, moves ended by poses, replans and
their causes, failures, an aborted run, transfers planned against actual, obstacle changes,
faults from /rosout_agg, the pictures and the page (no roscore)."""
import json
import math
import os

import genpy
import pytest
import rosbag
from geometry_msgs.msg import TransformStamped
from rosgraph_msgs.msg import Log
from std_msgs.msg import String
from tf2_msgs.msg import TFMessage

from factory_msgs.msg import (Cell, ExecutionStatus, GlobalPlan, ObstacleGrid, Plan, TeamOutcome,
                              TimedAction, Transfer, TransferEvent)
from factory_monitoring.bag import read_bag
from factory_monitoring.execution import team_executions, transfer_outcomes
from factory_monitoring.report import full_plan, summary, write_report

T0 = 50.0        # [s] bag time of the first message
CELL = 0.5       # [m]

# A solo team on a 3x1 grid at origin (1, 0): w1 changes tool at (1,1), moves to (2,1) and (3,1).
SOLO = {"scenario": "solo_factory", "makespan": 3, "transfers": [],
        "teams": {"solo": {"makespan": 3, "cost": {"actions": 3}, "actions": [
            {"t": 0, "robot": "w1", "action": "change_tool", "tool": "cut"},
            {"t": 1, "robot": "w1", "action": "move", "to": [2, 1]},
            {"t": 2, "robot": "w1", "action": "move", "to": [3, 1]}]}}}


def action_msg(action):
    msg = TimedAction(t=action["t"], robot=action["robot"], action=action["action"])
    if action["action"] == "move":
        msg.to = Cell(x=action["to"][0], y=action["to"][1])
    msg.tool = action.get("tool", "")
    msg.toy, msg.stage = action.get("toy", ""), action.get("stage", "")
    msg.team = (action.get("to") or "") if action["action"] == "lend" else ""
    return msg


def plan_msg(team, makespan, actions):
    return Plan(scenario="f", team=team, makespan=makespan,
                actions=[action_msg(a) for a in actions], cost_names=["actions"],
                cost_values=[float(len(actions))])


def status(team, state, step, makespan=3, detail="", busy=(), cause="none", robots=()):
    return ExecutionStatus(team=team, state=state, step=step, makespan=makespan,
                           busy_robots=list(busy), detail=detail, cause=cause,
                           robots=list(robots))


def tf(parent, child, x, y, yaw=0.0):
    t = TransformStamped()
    t.header.frame_id, t.child_frame_id = parent, child
    t.transform.translation.x, t.transform.translation.y = x, y
    t.transform.rotation.z, t.transform.rotation.w = math.sin(yaw / 2), math.cos(yaw / 2)
    return TFMessage(transforms=[t])


def grid(team, width, height, perceived=()):
    return ObstacleGrid(team=team, width=width, height=height, cell_size=CELL,
                        perceived_cells=[Cell(x=x, y=y) for x, y in perceived])


def centre(origin_x, cell):
    return origin_x + (cell[0] - 0.5) * CELL, (cell[1] - 0.5) * CELL


def write(path, entries):
    with rosbag.Bag(path, "w") as bag:
        for dt, topic, msg in sorted(entries, key=lambda e: e[0]):
            bag.write(topic, msg, t=genpy.Time.from_sec(T0 + dt))
    return path


def solo_entries(done=True):
    """The solo run: steps at 10, 12, 14 s (done at 16 s); w1 reaches (2,1) at 13.2 s."""
    entries = [
        (0.0, "/tf_static", tf("map", "solo/workspace", 1.0, 0.0)),
        (0.1, "/solo/obstacles", grid("solo", 3, 1)),
        (0.2, "/tf_static", tf("solo/workspace", "solo/pit_stop", 0.25, 0.25)),
        (5.0, "/solo/plan", plan_msg("solo", 3, SOLO["teams"]["solo"]["actions"])),
        (6.0, "/mediator/plan", String(data=json.dumps(SOLO))),
        (10.0, "/solo/execution/status", status("solo", "running", 0, busy=["w1"])),
        (12.0, "/solo/execution/status", status("solo", "running", 1, busy=["w1"])),
        (14.0, "/solo/execution/status", status("solo", "running", 2, busy=["w1"])),
    ]
    if done:
        entries.append((16.0, "/solo/execution/status", status("solo", "done", 3)))
    path = [(0.0, (1, 1)), (12.0, (1, 1)), (12.6, (1.5, 1)), (13.2, (2, 1)), (14.0, (2, 1)),
            (14.5, (2.5, 1)), (15.1, (3, 1)), (15.9, (3, 1))]
    for t, cell in path:
        x, y = centre(1.0, cell)
        entries.append((t + 0.05, "/tf", tf("map", "w1/base_link", x, y)))
    return entries


def test_steps_are_runs_between_statuses_and_moves_end_when_the_robot_arrives(tmp_path):
    report = read_bag(write(str(tmp_path / "solo.bag"), solo_entries()))
    report.step_duration_s = 1.0
    executions, step_s = team_executions(report)
    solo = executions["solo"]
    assert step_s == 1.0
    assert [(r.step, r.start_s, r.end_s, r.outcome) for r in solo.runs] == [
        (0, 10.0, 12.0, "ok"), (1, 12.0, 14.0, "ok"), (2, 14.0, 16.0, "ok")]
    bars = {b.step: b for b in solo.executed}
    assert (bars[0].action, bars[0].start_s, bars[0].end_s) == ("change_tool", 10.0, 12.0)
    assert bars[1].end_s == pytest.approx(13.25)        # arrived on (2,1), before the step end
    assert bars[2].end_s == pytest.approx(15.15)
    assert [(b.step, b.start_s, b.end_s) for b in solo.planned] == [
        (0, 10.0, 11.0), (1, 11.0, 12.0), (2, 12.0, 13.0)]
    assert (solo.final_state, solo.steps_done, solo.final_makespan) == ("done", 3, 3)


def test_step_duration_without_a_scenario_is_the_shortest_step_executed(tmp_path):
    report = read_bag(write(str(tmp_path / "solo.bag"), solo_entries()))
    _, step_s = team_executions(report)
    assert step_s == 2.0


def test_a_replanned_step_runs_again_with_the_new_plan_and_keeps_its_cause(tmp_path):
    replanned = [{"t": 0, "robot": "w1", "action": "change_tool", "tool": "cut"},
                 {"t": 1, "robot": "w1", "action": "change_tool", "tool": "none"},
                 {"t": 2, "robot": "w1", "action": "move", "to": [2, 1]},
                 {"t": 3, "robot": "w1", "action": "move", "to": [3, 1]}]
    entries = [e for e in solo_entries(done=False) if e[1] != "/solo/execution/status"] + [
        (10.0, "/solo/execution/status", status("solo", "running", 0)),
        (12.0, "/solo/execution/status", status("solo", "running", 1)),
        (13.0, "/solo/execution/status",
         status("solo", "replanning", 1, detail="step 1: w1: no progress for 2.0 s",
                cause=ExecutionStatus.TASK_FAILED, robots=["w1"])),
        (13.5, "/solo/plan", plan_msg("solo", 4, replanned)),
        (14.0, "/solo/execution/status", status("solo", "running", 1, makespan=4)),
        (15.0, "/solo/execution/status", status("solo", "running", 2, makespan=4)),
        (17.0, "/solo/execution/status", status("solo", "running", 3, makespan=4)),
        (19.0, "/solo/execution/status", status("solo", "done", 4, makespan=4))]
    report = read_bag(write(str(tmp_path / "r.bag"), entries))
    report.step_duration_s = 1.0
    solo = team_executions(report)[0]["solo"]
    assert [(r.step, r.outcome) for r in solo.runs] == [
        (0, "ok"), (1, "replanned"), (1, "ok"), (2, "ok"), (3, "ok")]
    first, again = [b for b in solo.executed if b.step == 1]
    assert (first.action, first.outcome) == ("move", "failed")     # the failure names w1
    assert (again.action, again.label, again.outcome) == ("change_tool", "none", "ok")
    assert [(r.step, r.cause, r.robots, r.detail) for r in solo.replans] == [
        (1, "task_failed", ["w1"], "step 1: w1: no progress for 2.0 s")]
    assert (solo.planned_makespan, solo.final_makespan, solo.steps_done) == (3, 4, 4)
    text = summary(report, report.global_plan)
    assert "solo: planned makespan 3 (3.0 s); executed 4 step(s) in 9.0 s, final plan " \
           "makespan 4, done; 1 replan(s)" in text
    assert "  solo at 13.0 s, step 1: [task_failed: w1] step 1: w1: no progress for 2.0 s" in text


def test_a_replan_from_the_next_step_keeps_the_step_in_flight_executed(tmp_path):
    # an obstacle seen during step 1: the executor finishes step 1, then replans from step 2
    entries = [e for e in solo_entries(done=False) if e[1] != "/solo/execution/status"] + [
        (10.0, "/solo/execution/status", status("solo", "running", 0)),
        (12.0, "/solo/execution/status", status("solo", "running", 1)),
        (13.5, "/solo/execution/status",
         status("solo", "replanning", 2, detail="obstacle at (3,1) on the plan")),
        (14.0, "/solo/execution/status", status("solo", "running", 2)),
        (16.0, "/solo/execution/status", status("solo", "done", 3))]
    report = read_bag(write(str(tmp_path / "n.bag"), entries))
    solo = team_executions(report)[0]["solo"]
    assert [(r.step, r.outcome) for r in solo.runs] == [(0, "ok"), (1, "ok"), (2, "ok")]
    assert solo.steps_done == 3                  # as the executor's 3/3 steps executed says
    text = summary(report, report.global_plan)
    assert "executed 3 step(s)" in text and "done, 3/3 steps executed" in text


def test_an_aborted_run_ends_its_last_step_at_the_bag_end_and_says_so(tmp_path):
    report = read_bag(write(str(tmp_path / "a.bag"), solo_entries(done=False)))
    solo = team_executions(report)[0]["solo"]
    assert solo.runs[-1].outcome == "interrupted"
    assert solo.runs[-1].end_s == pytest.approx(report.duration_s)
    assert solo.executed[-1].outcome == "interrupted"
    text = summary(report, report.global_plan)
    assert "solo: running, 2/3 steps executed" in text
    assert "the run was interrupted: the bag ends while solo was still executing" in text


def test_a_failed_step_is_a_fault_and_the_other_robots_of_it_are_cancelled(tmp_path):
    actions = [{"t": 0, "robot": "w1", "action": "move", "to": [2, 1]},
               {"t": 0, "robot": "w2", "action": "move", "to": [3, 1]}]
    # the detail names w1 too (e.g. a driver's line): the status's robots decide, not the words
    report = read_bag(write(str(tmp_path / "f.bag"), [
        (0.0, "/solo/plan", plan_msg("solo", 1, actions)),
        (2.0, "/solo/execution/status", status("solo", "running", 0, makespan=1)),
        (3.0, "/solo/execution/status",
         status("solo", "failed", 0, makespan=1, detail="step 0: w1 blocks w2: STALLED",
                cause=ExecutionStatus.TASK_FAILED, robots=["w2"]))]))
    solo = team_executions(report)[0]["solo"]
    assert [(r.step, r.outcome, r.end_s) for r in solo.runs] == [(0, "failed", 3.0)]
    assert {b.robot: b.outcome for b in solo.executed} == {"w1": "cancelled", "w2": "failed"}
    assert [(f.time_s, f.step, f.cause, f.robots) for f in solo.failures] == [
        (3.0, 0, "task_failed", ["w2"])]
    assert "  solo failed at 3.0 s, step 0: [task_failed: w2] step 0: w1 blocks w2: STALLED" in \
        summary(report, {"makespan": 1, "teams": {"solo": {"makespan": 1, "actions": actions}}})


def test_a_failure_without_robots_fails_every_action_of_its_step(tmp_path):
    # a cause that names no robot (or a bag of a release before the field): nobody cancelled
    actions = [{"t": 0, "robot": "w1", "action": "move", "to": [2, 1]},
               {"t": 0, "robot": "w2", "action": "move", "to": [3, 1]}]
    report = read_bag(write(str(tmp_path / "g.bag"), [
        (0.0, "/solo/plan", plan_msg("solo", 1, actions)),
        (2.0, "/solo/execution/status", status("solo", "running", 0, makespan=1)),
        (3.0, "/solo/execution/status",
         status("solo", "failed", 0, makespan=1, detail="step 0: w2: replan failed",
                cause=ExecutionStatus.REPLAN_FAILED))]))
    solo = team_executions(report)[0]["solo"]
    assert {b.robot: b.outcome for b in solo.executed} == {"w1": "failed", "w2": "failed"}


# Two teams: lender lends w2 at its step 1; borrower uses it as borrowed:wet_worker:1 from step 2.
TWO = {"scenario": "two", "makespan": 4,
       "transfers": [{"from": "lender", "to": "borrower", "type": "wet_worker", "count": 1,
                      "lend_step": 1, "arrive_step": 2, "robots": ["w2"]}],
       "teams": {"lender": {"makespan": 2, "cost": {}, "actions": [
                    {"t": 1, "robot": "w2", "action": "lend", "to": "borrower"}]},
                 "borrower": {"makespan": 4, "cost": {}, "actions": [
                    {"t": 2, "robot": "w2", "action": "move", "to": [2, 1]}]}}}


def two_team_entries():
    return [
        (0.0, "/tf_static", tf("map", "lender/workspace", 0.0, 0.0)),
        (0.0, "/tf_static", tf("map", "borrower/workspace", 3.0, 0.0)),
        (0.1, "/lender/obstacles", grid("lender", 2, 1)),
        (0.1, "/borrower/obstacles", grid("borrower", 2, 1)),
        (0.2, "/borrower/obstacles", grid("borrower", 2, 1, perceived=[(2, 1)])),
        (9.0, "/borrower/obstacles", grid("borrower", 2, 1)),
        (1.0, "/lender/plan", plan_msg("lender", 2, [
            {"t": 1, "robot": "w2", "action": "lend", "to": None}])),
        (1.0, "/borrower/plan", plan_msg("borrower", 4, [
            {"t": 2, "robot": "borrowed:wet_worker:1", "action": "move", "to": [2, 1]}])),
        (1.5, "/mediator/plan", String(data=json.dumps(TWO))),
        (2.0, "/lender/execution/status", status("lender", "running", 0, makespan=2)),
        (2.0, "/borrower/execution/status", status("borrower", "running", 0, makespan=4)),
        (4.0, "/lender/execution/status", status("lender", "running", 1, makespan=2)),
        (4.0, "/borrower/execution/status", status("borrower", "running", 1, makespan=4)),
        (4.2, "/transfer_events", TransferEvent(event="transfer_out", robot="w2",
                                                from_team="lender", step=1)),
        (4.3, "/transfer_events", TransferEvent(event="transfer_out", robot="w2",
                                                robot_type="wet_worker", from_team="lender",
                                                to_team="borrower", step=1,
                                                borrowed_as="borrowed:wet_worker:1")),
        (5.3, "/transfer_events", TransferEvent(event="robot_arrived", robot="w2",
                                                robot_type="wet_worker", from_team="lender",
                                                to_team="borrower", step=1,
                                                borrowed_as="borrowed:wet_worker:1")),
        (6.0, "/lender/execution/status", status("lender", "done", 2, makespan=2)),
        (6.0, "/borrower/execution/status", status("borrower", "running", 2, makespan=4)),
        (6.5, "/rosout_agg", Log(level=Log.ERROR, name="/w2/driver", msg="lost odometry")),
        (6.6, "/rosout_agg", Log(level=Log.ERROR, name="/w2/driver", msg="lost odometry")),
        (6.7, "/rosout_agg", Log(level=Log.WARN, name="/borrower/executor", msg="slow")),
        (6.8, "/rosout_agg", Log(level=Log.INFO, name="/borrower/executor", msg="fine")),
        (8.0, "/borrower/execution/status", status("borrower", "running", 3, makespan=4)),
        (10.0, "/borrower/execution/status", status("borrower", "done", 4, makespan=4)),
    ]


def test_the_page_counts_the_warnings_of_each_teams_own_nodes(tmp_path):
    from factory_monitoring.report import team_problems
    report = read_bag(write(str(tmp_path / "w.bag"), two_team_entries()))
    # the borrower's executor warned once (INFO is not counted); the driver is no team's node
    assert (team_problems(report, "borrower"), team_problems(report, "lender")) == (1, 0)


def test_transfers_planned_against_actual_steps(tmp_path):
    report = read_bag(write(str(tmp_path / "two.bag"), two_team_entries()))
    executions, _ = team_executions(report)
    (outcome,) = transfer_outcomes(report, executions)
    assert (outcome.robot, outcome.planned_lend, outcome.planned_arrival) == ("w2", 1, 2)
    assert (outcome.lent_step, outcome.lent_s, outcome.arrived_s) == (1, 4.2, 5.3)
    assert outcome.arrival_step == 1             # the borrower was at its step 1
    borrower = executions["borrower"]
    assert {b.robot for b in borrower.executed} == {"w2"}       # bound by the events
    lend = [b for b in executions["lender"].executed if b.action == "lend"][0]
    assert lend.start_s == pytest.approx(4.2)
    text = summary(report, report.global_plan)
    assert ("  w2: lender -> borrower (wet_worker): planned lend step 1, arrival step 2; "
            "actual: lent at step 1 (4.2 s), arrived at 5.3 s (during borrower's step 1)") in text


def test_the_summary_says_what_the_bag_holds(tmp_path):
    report = read_bag(write(str(tmp_path / "two.bag"), two_team_entries()))
    assert summary(report, report.global_plan).splitlines()[1] == (
        "recorded: global plan (1), team plans (2), execution statuses (8), transfer events (3), "
        "obstacle grids (4), workspace frames (2 team(s)); not in the bag: coordination "
        "progress, robot poses, workspace markers")


def test_obstacle_changes_and_faults_are_summarised(tmp_path):
    report = read_bag(write(str(tmp_path / "two.bag"), two_team_entries()))
    text = summary(report, report.global_plan).splitlines()
    at = text.index("perceived obstacles (changes, and the replans until the team's next "
                    "change):")
    assert [line.split() for line in text[at + 1:at + 3]] == [
        ["0.2", "borrower:", "+(2,1);", "no", "replan", "after", "it"],
        ["9.0", "borrower:", "-(2,1);", "no", "replan", "after", "it"]]
    at = text.index("faults:")
    assert text[at + 1] == "  ERROR /w2/driver (x2): lost odometry"
    assert text[at + 2] == "  warnings: /borrower/executor 1"


def global_plan(stamp_s):
    """The mediator's GlobalPlan of TWO: makespans and the transfer, no actions or robots."""
    msg = GlobalPlan(scenario="two", makespan=4, makespan_optimal=True,
                     teams=[TeamOutcome(team="lender", makespan=2, own_makespan=2, optimal=True),
                            TeamOutcome(team="borrower", makespan=4, own_makespan=6,
                                        optimal=True)],
                     transfers=[Transfer(from_team="lender", to_team="borrower",
                                         robot_type="wet_worker", count=1, lend_step=1,
                                         arrive_step=2)])
    msg.header.stamp = genpy.Time.from_sec(stamp_s)
    return msg


def test_a_typed_global_plan_is_assembled_and_the_executed_robots_bound(tmp_path):
    entries = [e for e in two_team_entries() if e[1] != "/mediator/plan"]
    entries.append((1.5, "/mediator/plan", global_plan(T0 + 1.5)))
    report = read_bag(write(str(tmp_path / "p.bag"), entries))
    plan = full_plan(report)
    assert plan["transfers"][0]["robots"] == ["w2"]
    assert plan["teams"]["borrower"]["actions"] == [
        {"t": 2, "robot": "w2", "action": "move", "to": [2, 1]}]
    executions, _ = team_executions(report)
    assert {b.robot for b in executions["borrower"].executed} == {"w2"}
    assert "recorded: global plan (1)" in summary(report, plan)


def test_report_folder_has_the_pictures_and_a_page_tying_them(tmp_path):
    report = read_bag(write(str(tmp_path / "two.bag"), two_team_entries()))
    text, files = write_report(report, str(tmp_path / "report"))
    assert set(files) == {"page", "summary", "plan", "gantt", "plan_gantt", "topdown_lender",
                          "topdown_borrower"}
    for kind, path in files.items():
        if path.endswith(".png"):
            with open(path, "rb") as stream:
                assert stream.read(8) == b"\x89PNG\r\n\x1a\n", kind
    with open(files["page"], encoding="utf-8") as stream:
        page = stream.read()
    for name in ("gantt.png", "plan_gantt.png", "topdown_lender.png", "topdown_borrower.png",
                 "summary.txt", "plan.json"):
        assert f'"{name}"' in page
    assert "<td>w2</td>" in page and "lender &rarr; borrower" in page
    with open(files["plan"], encoding="utf-8") as stream:
        assert json.load(stream) == TWO


def test_trajectories_are_cut_where_a_robot_leaves_the_workspace(tmp_path):
    from factory_monitoring.charts import local_trajectories
    entries = two_team_entries() + [
        (4.0, "/tf", tf("map", "w2/base_link", 0.25, 0.25)),
        (4.5, "/tf", tf("map", "w2/base_link", 0.75, 0.25)),
        (5.3, "/tf", tf("map", "w2/base_link", 3.25, 0.25)),    # teleported to the borrower
        (7.0, "/tf", tf("map", "w2/base_link", 3.75, 0.25))]
    report = read_bag(write(str(tmp_path / "t.bag"), entries))
    lender = local_trajectories(report, "lender")["w2"]
    borrower = local_trajectories(report, "borrower")["w2"]
    assert [[(round(x, 2), round(y, 2)) for x, y in piece] for piece in lender] == \
        [[(0.25, 0.25), (0.75, 0.25)]]
    assert [[(round(x, 2), round(y, 2)) for x, y in piece] for piece in borrower] == \
        [[(0.25, 0.25), (0.75, 0.25)]]
    assert report.pit_stops == {}


def test_pit_stops_come_from_the_teams_pit_stop_frames(tmp_path):
    report = read_bag(write(str(tmp_path / "solo.bag"), solo_entries()))
    assert report.pit_stops == {"solo": (0.25, 0.25)}
    assert os.path.basename(report.path) == "solo.bag"
