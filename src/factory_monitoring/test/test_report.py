"""factory_monitoring.report and the factory_report CLI on small bags written with the rosbag
Python API (no roscore)."""
import json
import os
import subprocess
import sys

import genpy
import pytest
import rosbag
from std_msgs.msg import String

from factory_msgs.msg import (Cell, ExecutionStatus, ObstacleGrid, OperatorState, Plan, RunVerdict,
                              TimedAction)
from factory_monitoring.report import (ReportError, ThrottledProgress, read_bag, require_plan,
                                       summary, write_report)
from factory_monitoring.watchdog import COMPLETED
from factory_planning.scenario import parse_scenario_text
from factory_planning.validator import validate_plan

HERE = os.path.dirname(os.path.abspath(__file__))
CLI = os.path.join(HERE, "..", "scripts", "factory_report")
T0 = 100.0        # [s] bag time of the first message

# One team, one toy: change tool at the pit stop, move west, cut. Valid in 3 steps.
SCENARIO = """
factory: {name: solo_factory, max_makespan: 6, step_duration: 1.0,
          transfer: {max_robots: {wet_worker: 1}, delay: 1}}
robot_types:
  wet_worker: {exchangeable: true, can: [cut]}
teams:
  - name: solo
    stages: [cut]
    optimize: [makespan, actions]
    workspace: {size: [2, 1], pit_stop: [2, 1], obstacles: [], cell_size: 0.5,
                origin: [0.0, 0.0, 0.0]}
    toys: [{id: t1, slot: 1}]
    robots: [{name: w1, type: wet_worker, start: [2, 1], hardware: mock, tag: 1}]
"""
SOLO_ACTIONS = [{"t": 0, "robot": "w1", "action": "change_tool", "tool": "cut"},
                {"t": 1, "robot": "w1", "action": "move", "to": [1, 1]},
                {"t": 2, "robot": "w1", "action": "process", "toy": "t1", "stage": "cut"}]
SOLO_PLAN = {"scenario": "solo_factory", "makespan": 3, "transfers": [],
             "teams": {"solo": {"makespan": 3, "cost": {"actions": 3},
                                "actions": SOLO_ACTIONS}},
             "stats": {"queries": 2}}

TWO_TEAMS_PLAN = {
    "scenario": "toy_factory", "makespan": 12,
    "transfers": [{"from": "team1", "to": "team2", "type": "wet_worker", "count": 1,
                   "lend_step": 4, "arrive_step": 6, "robots": ["w2"]}],
    "teams": {
        "team1": {"makespan": 11, "cost": {"actions": 2},
                  "actions": [{"t": 0, "robot": "w1", "action": "change_tool", "tool": "cut"},
                              {"t": 4, "robot": "w2", "action": "lend", "to": "team2"}]},
        "team2": {"makespan": 12, "cost": {"early": 9},
                  "actions": [{"t": 6, "robot": "w2", "action": "move", "to": [2, 1]},
                              {"t": 7, "robot": "w2", "action": "process", "toy": "u1",
                               "stage": "paint"}]}},
    "stats": {"queries": 57}}


def team_plan(team, makespan, n_actions):
    actions = [TimedAction(t=i, robot="r", action="change_tool", tool="none")
               for i in range(n_actions)]
    return Plan(scenario="toy_factory", team=team, makespan=makespan, actions=actions,
                cost_names=["actions"], cost_values=[float(n_actions)])


def write_bag(path, entries):
    """entries: (seconds after T0, topic, message)."""
    with rosbag.Bag(path, "w") as bag:
        for dt, topic, msg in entries:
            bag.write(topic, msg, t=genpy.Time.from_sec(T0 + dt))
    return path


def factory_bag(path, plan=TWO_TEAMS_PLAN, extra=()):
    return write_bag(path, [
        (0.0, "/mediator/status", String(data="coordinating")),
        (2.0, "/team1/plan", team_plan("team1", 11, 2)),
        (2.5, "/team2/plan", team_plan("team2", 12, 2)),
        (3.0, "/mediator/plan", String(data=json.dumps(plan))),
        (3.1, "/mediator/status",
         String(data=f"done: global makespan {plan['makespan']}, "
                     f"{len(plan['transfers'])} transfer(s)")),
        (3.5, "/tf_static", String(data="not read by the report")),
    ] + list(extra))


def run_cli(*args):
    return subprocess.run([sys.executable, CLI, *args], capture_output=True, text=True,
                          check=False)


def test_report_reads_global_plan_team_plans_and_timeline(tmp_path):
    report = read_bag(factory_bag(str(tmp_path / "f.bag")))
    assert report.global_plan == TWO_TEAMS_PLAN
    assert {t: (p.makespan, p.actions, p.updates) for t, p in report.team_plans.items()} == \
        {"team1": (11, 2, 1), "team2": (12, 2, 1)}
    assert [(e.time_s, e.source, e.text) for e in report.events] == [
        (0.0, "mediator", "coordinating"),
        (2.0, "team1", "plan published, makespan 11"),
        (2.5, "team2", "plan published, makespan 12"),
        (3.0, "mediator", "global plan published"),
        (3.1, "mediator", "done: global makespan 12, 1 transfer(s)")]
    assert report.messages == 6
    assert report.duration_s == pytest.approx(3.5)


def test_summary_gives_makespans_transfers_and_status_times(tmp_path):
    report = read_bag(factory_bag(str(tmp_path / "f.bag")))
    lines = summary(report, require_plan(report)).splitlines()
    assert lines[1] == ("recorded: global plan (1), team plans (2); not in the bag: "
                        "coordination progress, execution statuses, transfer events, robot "
                        "poses, obstacle grids, workspace frames, workspace markers")
    assert lines[2] == ("run: no execution recorded (planning only, or the bag was closed "
                        "before the teams started) and no watchdog verdict")
    assert lines[3] == "toy_factory: global makespan 12, 1 transfer(s)"
    assert lines[4] == ("  transfer: team1 lends 1 wet_worker (w2) at step 4, arriving at "
                        "team2 at step 6")
    assert lines[5] == "  team1: makespan 11, 2 actions, actions 2 (proven optimal)"
    assert lines[6] == "  team2: makespan 12, 2 actions, early 9 (proven optimal)"
    assert lines[7].startswith("status timeline")
    assert lines[8].split() == ["0.0", "mediator:", "coordinating"]
    assert lines[-1].split()[:3] == ["3.1", "mediator:", "done:"]


def test_replans_and_mismatching_team_plans_are_pointed_out(tmp_path):
    bag = factory_bag(str(tmp_path / "f.bag"), extra=[
        (5.0, "/team2/plan", team_plan("team2", 14, 3)),
        (5.5, "/team2/execution/status",
         ExecutionStatus(team="team2", state="replanning", step=5, makespan=12,
                         detail="w2 blocked"))])
    report = read_bag(bag)
    text = summary(report, require_plan(report))
    assert "team2: makespan 12, 2 actions, early 9 (proven optimal); /team2/plan: makespan " \
           "14, 2 plan(s) published" in text
    assert "team2: execution replanning, step 5/12 (w2 blocked)" in text


def test_execution_section_gives_steps_state_and_wall_time(tmp_path):
    bag = factory_bag(str(tmp_path / "f.bag"), extra=[
        (4.0, "/team1/execution/status",
         ExecutionStatus(team="team1", state="running", step=0, makespan=11)),
        (4.5, "/team2/execution/status",
         ExecutionStatus(team="team2", state="running", step=0, makespan=12)),
        (9.0, "/team2/execution/status",
         ExecutionStatus(team="team2", state="failed", step=3, makespan=12,
                         detail="step 3: w2: STALLED: no progress")),
        (16.5, "/team1/execution/status",
         ExecutionStatus(team="team1", state="done", step=11, makespan=11))])
    report = read_bag(bag)
    lines = summary(report, require_plan(report)).splitlines()
    at = lines.index("execution:")
    assert lines[at + 1] == "  team1: done, 11/11 steps executed, 12.5 s wall time"
    assert lines[at + 2] == ("  team2: failed, 3/12 steps executed, 4.5 s wall time: "
                             "step 3: w2: STALLED: no progress")


def stamped(dt, **fields):
    """An ExecutionStatus made at T0 + dt (header stamp); dt None leaves the stamp unset."""
    status = ExecutionStatus(**fields)
    if dt is not None:
        status.header.stamp = genpy.Time.from_sec(T0 + dt)
    return status


def test_the_timeline_is_by_stamp_so_a_burst_after_a_network_cut_keeps_its_times(tmp_path):
    # team2's steps 5..7 were made during a 10 s cut and reached the recorder together at 15 s
    bag = factory_bag(str(tmp_path / "f.bag"), extra=[
        (4.0, "/team1/execution/status",
         stamped(4.0, team="team1", state="running", step=4, makespan=11)),
        (15.0, "/team2/execution/status",
         stamped(5.0, team="team2", state="running", step=5, makespan=12)),
        (15.0, "/team2/execution/status",
         stamped(6.0, team="team2", state="running", step=6, makespan=12)),
        (15.0, "/team2/execution/status",
         stamped(7.0, team="team2", state="running", step=7, makespan=12)),
        (15.5, "/team1/execution/status",       # unset stamp: when it was received
         stamped(None, team="team1", state="running", step=9, makespan=11)),
        (16.0, "/team1/execution/status",       # a clock ahead: never after its arrival
         stamped(30.0, team="team1", state="done", step=11, makespan=11))])
    report = read_bag(bag)
    timeline = [(e.time_s, e.source, e.text.split(",")[1].strip()) for e in report.events
                if e.text.startswith("execution")]
    assert timeline == [(4.0, "team1", "step 4/11"), (5.0, "team2", "step 5/12"),
                        (6.0, "team2", "step 6/12"), (7.0, "team2", "step 7/12"),
                        (15.5, "team1", "step 9/11"), (16.0, "team1", "step 11/11")]
    assert [s.time_s for s in report.statuses["team2"]] == [5.0, 6.0, 7.0]


def test_a_status_stamped_before_the_recording_began_is_at_its_start(tmp_path):
    bag = write_bag(str(tmp_path / "f.bag"), [
        (0.5, "/team1/execution/status",        # latched, made 3 s before the recorder
         stamped(-3.0, team="team1", state="waiting", step=0, makespan=11))])
    assert [e.time_s for e in read_bag(bag).events] == [0.0]


def test_team_without_recorded_plan_is_named(tmp_path):
    bag = write_bag(str(tmp_path / "f.bag"),
                    [(0.0, "/mediator/plan", String(data=json.dumps(TWO_TEAMS_PLAN)))])
    report = read_bag(bag)
    assert "no plan recorded on /team1/plan" in summary(report, require_plan(report))


def test_write_report_draws_the_gantt_charts_and_keeps_the_plan(tmp_path):
    report = read_bag(factory_bag(str(tmp_path / "run.bag")))
    text, files = write_report(report, str(tmp_path / "out"))
    assert files["gantt"] == str(tmp_path / "out" / "gantt.png")
    for kind in ("gantt", "plan_gantt"):
        with open(files[kind], "rb") as stream:
            assert stream.read(8) == b"\x89PNG\r\n\x1a\n"
    assert not any(k.startswith("topdown_") for k in files)     # no workspace frame recorded
    with open(files["plan"], encoding="utf-8") as stream:
        assert json.load(stream) == TWO_TEAMS_PLAN
    with open(files["summary"], encoding="utf-8") as stream:
        assert stream.read() == text + "\n"


def jpeg_frame(value):
    import cv2
    import numpy as np
    from sensor_msgs.msg import CompressedImage
    ok, data = cv2.imencode(".jpg", np.full((12, 16, 3), value, dtype=np.uint8))
    assert ok
    return CompressedImage(format="rgb8; jpeg compressed bgr8", data=data.tobytes())


def test_the_page_shows_each_teams_last_recorded_ar_view(tmp_path):
    from sensor_msgs.msg import CompressedImage
    report = read_bag(factory_bag(str(tmp_path / "run.bag"), extra=[
        (4.0, "/team1/ar_view_throttled/compressed", jpeg_frame(10)),
        (5.0, "/team1/ar_view_throttled/compressed", jpeg_frame(200)),
        (5.0, "/team2/ar_view_throttled/compressed",
         CompressedImage(format="rgb8; jpeg compressed bgr8", data=b"not a jpeg")),
    ]))
    said = []
    _, files = write_report(report, str(tmp_path / "out"), progress=said.append)
    with open(files["ar_team1"], "rb") as stream:
        assert stream.read() == bytes(jpeg_frame(200).data)       # the last frame, as recorded
    assert "ar_team2" not in files
    assert any(line.startswith("team2's AR view at 5.0 s left out:") for line in said)
    with open(files["page"], encoding="utf-8") as stream:
        assert 'src="ar_team1.jpg"' in stream.read()


def test_bag_without_plan_gives_the_last_mediator_status(tmp_path):
    bag = write_bag(str(tmp_path / "f.bag"), [
        (0.0, "/mediator/status", String(data="coordinating")),
        (1.0, "/mediator/status", String(data="error: team idle does not answer"))])
    with pytest.raises(ReportError, match=r"no global plan on /mediator/plan \(last mediator "
                                          r"status: error: team idle does not answer\)"):
        require_plan(read_bag(bag))


def test_bag_with_nothing_from_the_mediator(tmp_path):
    bag = write_bag(str(tmp_path / "f.bag"), [(0.0, "/team1/plan", team_plan("team1", 3, 1))])
    with pytest.raises(ReportError, match="nothing on /mediator/status either"):
        require_plan(read_bag(bag))


def test_plan_that_is_not_json_is_rejected_with_its_time(tmp_path):
    bag = write_bag(str(tmp_path / "f.bag"), [
        (0.0, "/mediator/status", String(data="coordinating")),
        (1.5, "/mediator/plan", String(data="{not json"))])
    with pytest.raises(ReportError, match=r"/mediator/plan at 1.5 s is not a JSON plan"):
        read_bag(bag)


def test_json_that_is_not_a_plan_is_rejected(tmp_path):
    bag = write_bag(str(tmp_path / "f.bag"), [(0.0, "/mediator/plan", String(data="[1, 2]"))])
    with pytest.raises(ReportError, match="is not a plan document"):
        read_bag(bag)


def test_missing_bag(tmp_path):
    with pytest.raises(ReportError, match="no such bag file"):
        read_bag(str(tmp_path / "none.bag"))


def test_interrupted_recording_suggests_reindex(tmp_path):
    (tmp_path / "f.bag.active").write_bytes(b"#ROSBAG V2.0\n")
    with pytest.raises(ReportError, match="rosbag reindex"):
        read_bag(str(tmp_path / "f.bag"))


@pytest.mark.parametrize("content", [b"", b"hello, not a bag\n" * 20,
                                     b"#ROSBAG V2.0\n" + b"\x00\xff" * 300])
def test_corrupt_bag_is_one_report_error(tmp_path, content):
    path = tmp_path / "f.bag"
    path.write_bytes(content)
    with pytest.raises(ReportError) as info:
        read_bag(str(path))
    assert str(info.value).startswith(f"{path}: ")
    assert "\n" not in str(info.value)


def test_truncated_bag_is_one_report_error(tmp_path):
    good = factory_bag(str(tmp_path / "good.bag"))
    data = open(good, "rb").read()
    path = tmp_path / "cut.bag"
    path.write_bytes(data[:len(data) // 2])
    with pytest.raises(ReportError):
        require_plan(read_bag(str(path)))


def test_progress_only_for_long_bags():
    lines = []
    quiet = ThrottledProgress(lines.append, period_s=0.0, minimum=100)
    quiet(10, 10)
    assert lines == []
    loud = ThrottledProgress(lines.append, period_s=0.0, minimum=100)
    loud(50, 200)
    loud(200, 200)
    assert lines == ["reading bag: 50/200 messages (25 %)",
                     "reading bag: 200/200 messages (100 %)"]


def test_the_solo_plan_fixture_is_valid():
    # Guards the CLI tests below: the fixture itself must satisfy the validator.
    assert validate_plan(parse_scenario_text(SCENARIO, "solo.yaml"), SOLO_PLAN) == []


def test_cli_writes_report_and_validates(tmp_path):
    scenario = tmp_path / "solo.yaml"
    scenario.write_text(SCENARIO)
    bag = factory_bag(str(tmp_path / "solo.bag"), plan=SOLO_PLAN)
    result = run_cli(bag, "--out", str(tmp_path / "out"), "--scenario", str(scenario))
    assert result.returncode == 0, result.stderr
    assert "solo_factory: global makespan 3, 0 transfer(s)" in result.stdout
    assert "validation: the global plan satisfies every rule" in result.stdout
    assert f"gantt: {tmp_path / 'out' / 'gantt.png'}" in result.stdout
    assert f"page: {tmp_path / 'out' / 'index.html'}" in result.stdout
    assert os.path.getsize(tmp_path / "out" / "gantt.png") > 0


def test_cli_default_folder_is_beside_the_bag(tmp_path):
    bag = factory_bag(str(tmp_path / "solo.bag"), plan=SOLO_PLAN)
    result = run_cli(bag)
    assert result.returncode == 0, result.stderr
    assert os.path.isfile(tmp_path / "solo_report" / "index.html")


def test_cli_exits_1_when_the_recorded_plan_breaks_a_rule(tmp_path):
    scenario = tmp_path / "solo.yaml"
    scenario.write_text(SCENARIO)
    broken = json.loads(json.dumps(SOLO_PLAN))
    broken["teams"]["solo"]["actions"][1]["to"] = [1, 2]      # outside the 2x1 grid
    bag = factory_bag(str(tmp_path / "solo.bag"), plan=broken)
    result = run_cli(bag, "--scenario", str(scenario))
    assert result.returncode == 1, result.stderr
    assert "validation: FAILED:" in result.stdout


@pytest.mark.parametrize("setup, message", [
    ("missing", "no such bag file"),
    ("corrupt", "not a readable bag"),
    ("no_plan", "no global plan on /mediator/plan"),
])
def test_cli_bad_input_is_one_line_and_exit_2(tmp_path, setup, message):
    path = tmp_path / "f.bag"
    if setup == "corrupt":
        path.write_bytes(b"garbage" * 50)
    elif setup == "no_plan":
        write_bag(str(path), [(0.0, "/mediator/status", String(data="coordinating"))])
    result = run_cli(str(path), "--out", str(tmp_path))
    assert result.returncode == 2
    assert result.stdout == ""
    assert result.stderr.count("\n") == 1 and "Traceback" not in result.stderr
    assert result.stderr.startswith("factory_report: ") and message in result.stderr


def test_cli_bad_scenario_is_exit_2(tmp_path):
    bag = factory_bag(str(tmp_path / "f.bag"))
    result = run_cli(bag, "--scenario", str(tmp_path / "nope.yaml"))
    assert result.returncode == 2
    assert "cannot read the scenario file" in result.stderr and "Traceback" not in result.stderr


def obstacles(team, perceived):
    return ObstacleGrid(team=team, width=5, height=3, cell_size=0.5, static_cells=[Cell(3, 2)],
                        perceived_cells=[Cell(*c) for c in perceived])


def test_obstacle_changes_and_the_replans_after_them(tmp_path):
    bag = factory_bag(str(tmp_path / "f.bag"), extra=[
        (3.0, "/team1/obstacles", obstacles("team1", [])),
        (5.0, "/team1/obstacles", obstacles("team1", [(2, 2)])),
        (5.5, "/team1/execution/status", ExecutionStatus(team="team1", state="replanning", step=3,
                                                          makespan=11, detail="(2,2) blocked")),
        (6.0, "/team1/obstacles", obstacles("team1", [(2, 2)])),      # no change: not listed
        (7.0, "/team2/obstacles", obstacles("team2", [(4, 1)])),
        (9.0, "/team1/obstacles", obstacles("team1", [])),
    ])
    report = read_bag(bag)
    changes = [(c.team, c.added, c.removed, c.replans) for c in report.obstacle_changes]
    assert changes == [("team1", [(2, 2)], [], ["(2,2) blocked"]), ("team2", [(4, 1)], [], []),
                       ("team1", [], [(2, 2)], [])]
    text = summary(report, TWO_TEAMS_PLAN)
    assert "team1: +(2,2); 1 replan(s) after it: (2,2) blocked" in text
    assert "team2: +(4,1); no replan after it" in text
    assert "team1: -(2,2); no replan after it" in text
    assert "team1: perceived obstacles +(2,2)" in text


# -- bags of the privacy-preserving mediator: /mediator/plan is a factory_msgs/GlobalPlan -----

def solo_plan_msg(stamp_s, actions=SOLO_ACTIONS, makespan=3):
    from factory_msgs.msg import Cell
    msg = Plan(scenario="solo_factory", team="solo", makespan=makespan,
               cost_names=["actions"], cost_values=[float(len(actions))])
    msg.header.stamp = genpy.Time.from_sec(stamp_s)
    for a in actions:
        item = TimedAction(t=a["t"], robot=a["robot"], action=a["action"])
        if a["action"] == "move":
            item.to = Cell(x=a["to"][0], y=a["to"][1])
        item.tool, item.toy, item.stage = a.get("tool", ""), a.get("toy", ""), a.get("stage", "")
        msg.actions.append(item)
    return msg


def global_plan_msg(stamp_s, optimal=True):
    from factory_msgs.msg import GlobalPlan, TeamOutcome
    msg = GlobalPlan(scenario="solo_factory", makespan=3, makespan_optimal=True, queries=2,
                     teams=[TeamOutcome(team="solo", makespan=3, own_makespan=3,
                                        optimal=optimal)])
    msg.header.stamp = genpy.Time.from_sec(stamp_s)
    return msg


def test_typed_global_plan_is_assembled_from_the_plan_each_team_published_for_it(tmp_path):
    replan = SOLO_ACTIONS[1:]                         # a later replan must not be taken
    bag = write_bag(str(tmp_path / "f.bag"), [
        (1.0, "/solo/plan", solo_plan_msg(T0 + 1.0)),
        (2.0, "/mediator/plan", global_plan_msg(T0 + 2.0)),
        (2.1, "/mediator/status", String(data="done: global makespan 3, 0 transfer(s)")),
        (5.0, "/solo/plan", solo_plan_msg(T0 + 5.0, replan, makespan=3))])
    report = read_bag(bag)
    assert report.global_summary["teams"] == {"solo": {"makespan": 3, "own_makespan": 3,
                                                       "optimal": True}}
    plan = require_plan(report)
    assert plan["teams"]["solo"]["actions"] == SOLO_ACTIONS
    assert plan["teams"]["solo"]["optimal"] is True and plan["transfers"] == []
    assert validate_plan(parse_scenario_text(SCENARIO, "solo.yaml"), plan) == []
    assert "solo_factory: global makespan 3, 0 transfer(s)" in summary(report, plan)


def test_typed_global_plan_without_the_teams_plan_is_named(tmp_path):
    bag = write_bag(str(tmp_path / "f.bag"), [(2.0, "/mediator/plan", global_plan_msg(T0))])
    with pytest.raises(ReportError, match=r"no plan of team solo on /solo/plan"):
        require_plan(read_bag(bag))


def status(team, state, step, makespan=12, detail=""):
    return ExecutionStatus(team=team, state=state, step=step, makespan=makespan, detail=detail)


def verdict(state, detail, cause="none", **fields):
    return RunVerdict(state=state, detail=detail, cause=cause, **fields)


@pytest.mark.parametrize("extra, expected", [
    # the watchdog's verdict, whatever the statuses say (its state decides, not its words)
    ([(4.0, "/team1/execution/status", status("team1", "running", 3)),
      (5.0, "/factory/run", verdict(RunVerdict.RUNNING, "teams team1, team2")),
      (9.0, "/factory/run", verdict(RunVerdict.STOPPED, "no progress of any team for 60 s",
                                    RunVerdict.STALL))],
     "run: stopped by watchdog: no progress of any team for 60 s (at 9.0 s of the bag)"),
    ([(4.0, "/factory/run", verdict(RunVerdict.FATAL, "team team1 failed at step 3",
                                    RunVerdict.TEAM_FAILED, team="team1", step=3,
                                    execution_cause="robot_lost", robots=["w1"])),
      (4.5, "/team1/execution/status", status("team1", "done", 12)),
      (4.6, "/team2/execution/status", status("team2", "done", 12))],
     "run: fatal fault: team team1 failed at step 3 (at 4.0 s of the bag)"),
    # an old bag's String verdicts
    ([(4.0, "/team1/execution/status", status("team1", "running", 3)),
      (5.0, "/factory/run", String(data="running: teams team1, team2")),
      (9.0, "/factory/run", String(data="stopped by watchdog: no progress of any team for 60 s"))],
     "run: stopped by watchdog: no progress of any team for 60 s (at 9.0 s of the bag)"),
    ([(4.0, "/factory/run", String(data="aborted by SIGINT: the launch was stopped"))],
     "run: aborted by SIGINT: the launch was stopped (at 4.0 s of the bag)"),
    # no verdict: what the statuses show
    ([(4.0, "/team1/execution/status", status("team1", "done", 12)),
      (4.5, "/team2/execution/status", status("team2", "done", 12))],
     "run: completed (every team done; no watchdog verdict recorded)"),
    ([(4.0, "/team1/execution/status", status("team1", "failed", 3, detail="x")),
      (4.5, "/team2/execution/status", status("team2", "running", 3))],
     "run: ended with team1 failed and no watchdog verdict recorded (the bag was closed "
     "before the watchdog decided)"),
    ([(4.0, "/team1/execution/status", status("team1", "running", 3))],
     "run: aborted: the bag was closed while the run was still going and no watchdog verdict "
     "was recorded (stopped from outside: SIGINT, Ctrl-C or a killed launch)"),
])
def test_summary_says_how_the_run_ended(tmp_path, extra, expected):
    report = read_bag(factory_bag(str(tmp_path / "f.bag"), extra=extra))
    assert summary(report, require_plan(report)).splitlines()[2] == expected


def test_the_optimality_claim_after_a_recoordination_is_for_the_remaining_problem_only():
    from factory_monitoring.report import optimality_line
    assert optimality_line(None) is None
    assert "proven optimal (no smaller" in optimality_line({"makespan_optimal": True})
    assert "not proven optimal" in optimality_line({"makespan_optimal": False})
    line = optimality_line({"makespan_optimal": True, "from_step": 6})
    assert "re-coordinated from step 6" in line
    assert "optimal for the remaining problem from step 6 under the transfers kept" in line
    assert "not proven optimal for the whole run" in line


def test_a_capped_local_plan_is_reported_with_its_cap_bound_and_gap(tmp_path):
    capped = solo_plan_msg(T0 + 1.0)
    capped.optimal, capped.cost_bounds, capped.cost_cap_s = False, [2.0], 60.0
    bag = write_bag(str(tmp_path / "f.bag"), [
        (1.0, "/solo/plan", capped),
        (2.0, "/mediator/plan", global_plan_msg(T0 + 2.0, optimal=False))])
    report = read_bag(bag)
    text = summary(report, require_plan(report))
    assert "  solo: makespan 3, 3 actions, actions 3 (cost search capped at 60 s; bound 2, " \
           "gap 33 %)" in text.splitlines()


def progress_msg(phase, **fields):
    from factory_msgs.msg import CoordinationProgress
    return CoordinationProgress(phase=phase, **fields)


def test_the_mediators_progress_is_in_the_timeline_at_each_change_and_summed_up(tmp_path):
    bag = factory_bag(str(tmp_path / "f.bag"), extra=[
        (0.5, "/mediator/progress", progress_msg("own_makespans", questions=4,
                                                 teams_asked=["team1", "team2"])),
        (1.0, "/mediator/progress", progress_msg("searching", horizon=12, lowest=10,
                                                 highest=13, questions=9)),
        (1.5, "/mediator/progress", progress_msg("searching", horizon=12, lowest=10,
                                                 highest=13, questions=15)),   # same bound
        (2.0, "/mediator/progress", progress_msg("assigning", best=12, questions=20,
                                                 teams_planning=["team1", "team2"])),
        (2.6, "/mediator/progress", progress_msg("assigning", best=12, questions=20,
                                                 teams_planning=["team1"],
                                                 teams_planned=["team2"])),
        (3.0, "/mediator/progress", progress_msg("done", best=12, questions=20,
                                                 teams_planned=["team2", "team1"],
                                                 elapsed_s=2.9))])
    report = read_bag(bag)
    assert len(report.progress) == 6
    coordination = [(e.time_s, e.text) for e in report.events
                    if e.text.startswith("coordination: ")]
    assert [t for t, _ in coordination] == [0.5, 1.0, 2.0, 2.6, 3.0]   # 1.5 asked, no news
    assert coordination[1][1].startswith("coordination: trying global makespan L = 12 "
                                         "(open 10..13); 9 question(s) answered")
    assert "still planning team1 (team2 ready)" in coordination[3][1]
    lines = summary(report, require_plan(report)).splitlines()
    assert lines[1].startswith("recorded: global plan (1), coordination progress (6), ")
    assert ("  coordination (6 progress update(s), the last at 3.0 s): done: global makespan "
            "12, every local plan ready; 20 question(s) answered (at 3 s)") in lines


# ---------------------------------------------------------------- the typed /mediator/status

def coordination_status(state, detail, **fields):
    from factory_msgs.msg import CoordinationStatus
    return CoordinationStatus(state=state, detail=detail, **fields)


def test_a_typed_mediator_status_is_read_by_its_fields(tmp_path):
    bag = write_bag(str(tmp_path / "f.bag"), [
        (0.0, "/mediator/status", coordination_status("coordinating", "coordinating")),
        (1.0, "/mediator/status", coordination_status(
            "error", "no global plan within 6 steps", teams=["idle"]))])
    report = read_bag(bag)
    assert [(t, s.state, s.teams) for t, s in report.mediator_statuses] == [
        (0.0, "coordinating", []), (1.0, "error", ["idle"])]
    assert report.mediator_failed          # from the state: the detail has no "error" in it
    assert [e.text for e in report.events if e.source == "mediator"] == [
        "coordinating", "no global plan within 6 steps"]
    with pytest.raises(ReportError, match=r"last mediator status: no global plan within 6 steps"):
        require_plan(report)


def test_an_old_bag_with_string_statuses_still_reports():
    """A bag recorded before the typed messages (committed: the String /mediator/status and
    /factory/run, the Plan without its assignment stamp)."""
    report = read_bag(os.path.join(HERE, "data", "old_string_status.bag"))
    assert [(s.state, s.detail) for _, s in report.mediator_statuses] == [
        ("done", "done: global makespan 5, 1 transfer(s)")]
    assert not report.mediator_failed
    assert require_plan(report)["makespan"] == 5
    assert set(report.team_plans) == {"busy", "idle"}
    assert [v.kind for _, v in report.run_states if v.ended] == [COMPLETED]
    # its execution statuses have no cause and no robots: read by presence
    statuses = [s for records in report.statuses.values() for s in records]
    assert statuses and all((s.cause, s.robots) == ("", []) for s in statuses)
    assert summary(report, require_plan(report)).splitlines()[2].startswith("run: completed: ")


def operator_state(dt, state, reason, commands):
    msg = OperatorState(state=state, reason=reason, commands=commands)
    msg.header.stamp = genpy.Time.from_sec(T0 + dt)
    return msg


def test_the_operators_pause_resume_and_abort_are_in_the_report(tmp_path):
    report = read_bag(factory_bag(str(tmp_path / "f.bag"), extra=[
        (4.0, "/factory/operator", operator_state(4.0, OperatorState.RUNNING, "", 0)),
        (10.0, "/factory/operator", operator_state(10.0, OperatorState.PAUSED, "lunch", 1)),
        (32.5, "/factory/operator", operator_state(32.5, OperatorState.RUNNING, "", 2)),
        (40.0, "/factory/operator", operator_state(40.0, OperatorState.ABORTED,
                                                   "a toy fell", 3)),
        (40.2, "/factory/run", verdict(RunVerdict.ABORTED, "a toy fell (40.2 s into the run)",
                                       RunVerdict.OPERATOR))]))
    assert [(t, s) for t, s, _ in report.operator] == [(10.0, "paused"), (32.5, "running"),
                                                        (40.0, "aborted")]
    lines = summary(report, require_plan(report)).splitlines()
    assert lines[2] == ("run: aborted by the operator: a toy fell (40.2 s into the run) "
                        "(at 40.2 s of the bag)")
    at = lines.index("operator:")
    assert lines[at + 1:at + 4] == ["     10.0  paused (lunch)",
                                    "     32.5  resumed (no reason given) after 22.5 s paused",
                                    "     40.0  aborted (a toy fell)"]
    assert ("operator", "paused (lunch)") in [(e.source, e.text) for e in report.events]
