"""Every reproduction of issue 10 ("input safety and privacy") as a test: each one failed (or
hung) before the boundaries were validated. Hangs are turned into failures by a watchdog of a
generous two minutes (hang detection on a shared machine, not a speed assertion).

Contract checked throughout: bad input is refused with one line (the library's error type, or
`cogfactory` exit 2), never a traceback, a silently wrong answer or a crash.
"""
from __future__ import annotations

import json
import signal
from contextlib import contextmanager
from pathlib import Path

import pytest
import yaml

from factory_planning import cli
from factory_planning.collaboration import CollaborationInputError, instance_from_dict, solve
from factory_planning.protocol import Commitment, Query
from factory_planning.scenario import (ScenarioError, load_scenario, parse_scenario_text,
                                       team_view)
from factory_planning.validator import validate_plan
from scenario_builder import REPO, SCENARIOS, tiny_plan

TOY = SCENARIOS / "toy_factory.yaml"
TINY = REPO / "tests" / "scenarios" / "tiny_two_teams.yaml"
HANG_S = 120          # [s] watchdog: far above the milliseconds these take once fixed


@contextmanager
def no_hang(seconds: int = HANG_S):
    """Fail (instead of blocking the suite) if the body runs for `seconds`."""
    def expired(_signum, _frame):
        raise AssertionError(f"still running after {seconds} s: the input is not bounded")
    previous = signal.signal(signal.SIGALRM, expired)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)


def toy_text() -> str:
    return TOY.read_text(encoding="utf-8")


def refused(text: str, tmp_path: Path, name: str = "mutant.yaml") -> str:
    """The one-line ScenarioError a scenario text is refused with (as a file)."""
    path = tmp_path / name
    path.write_bytes(text.encode("utf-8", "surrogateescape") if isinstance(text, str) else text)
    with no_hang(), pytest.raises(ScenarioError) as info:
        load_scenario(str(path))
    message = str(info.value)
    assert "\n" not in message and "\r" not in message, message
    return message


# -- scenario loader ------------------------------------------------------------------------

def test_non_utf8_bytes_are_refused_with_their_line(tmp_path):
    data = toy_text().encode("utf-8").replace(b"team1 makes", b"team1 \xff\xfe makes", 1)
    message = refused(data, tmp_path)
    assert "mutant.yaml: line 1" in message and "UTF-8" in message


def test_a_list_where_a_name_belongs_is_refused(tmp_path):
    text = toy_text().replace("{name: w1, type: wet_worker,", "{name: w1, type: [wet_worker],")
    message = refused(text, tmp_path)
    assert "teams[0].robots[0].type" in message


def test_a_map_where_a_team_name_belongs_is_refused(tmp_path):
    text = toy_text().replace("- name: team2", "- name: {team2: 1}")
    assert "teams[1].name" in refused(text, tmp_path)


def test_refusals_are_one_line_for_control_characters_and_keys_with_newlines(tmp_path):
    refused(toy_text().replace("team1 makes", "team1 \x00 makes", 1), tmp_path, "nul.yaml")
    refused(toy_text().replace("  name: toy_factory", '  "name\\nx": toy_factory'), tmp_path,
            "key.yaml")
    refused(toy_text().replace("name: toy_factory", 'name: "toy\\nfactory"'), tmp_path,
            "value.yaml")


@pytest.mark.parametrize("old, new, where", [
    ("step_duration: 2.0", "step_duration: .nan", "factory.step_duration"),
    ("step_duration: 2.0", "step_duration: .inf", "factory.step_duration"),
    ("cell_size: 0.5\n      origin: [0.0", "cell_size: .inf\n      origin: [0.0",
     "teams[0].workspace.cell_size"),
    ("origin: [4.0, 0.0, 0.0]", "origin: [.nan, 0.0, 0.0]", "teams[1].workspace.origin"),
])
def test_non_finite_numbers_are_refused(tmp_path, old, new, where):
    assert old in toy_text()
    message = refused(toy_text().replace(old, new, 1), tmp_path)
    assert where in message and "finite" in message


def test_a_million_obstacles_are_refused_before_any_duplicate_check(tmp_path):
    cells = ", ".join(f"[{1 + i % 5}, {1 + (i // 5) % 3}]" for i in range(1_000_000))
    text = toy_text().replace("obstacles: [[3, 2]]", f"obstacles: [{cells}]", 1)
    message = refused(text, tmp_path)
    assert "limit" in message


def test_a_million_duplicate_obstacles_are_refused(tmp_path):
    cells = ", ".join("[3, 2]" for _ in range(1_000_000))
    message = refused(toy_text().replace("obstacles: [[3, 2]]", f"obstacles: [{cells}]", 1),
                      tmp_path)
    assert "limit" in message or "listed twice" in message


def test_deep_nesting_is_refused(tmp_path):
    deep = "[" * 100_000 + "]" * 100_000
    message = refused(toy_text().replace("obstacles: [[3, 2]]", f"obstacles: {deep}", 1),
                      tmp_path)
    assert "nest" in message


def test_a_5000_digit_number_is_refused(tmp_path):
    message = refused(toy_text().replace("max_makespan: 28", "max_makespan: " + "9" * 5000),
                      tmp_path)
    assert "digits" in message


# -- cogfactory validate ----------------------------------------------------------------------

def rules(plan):
    return [v.rule for v in validate_plan(load_scenario(str(TINY)), plan)]


def test_the_hand_made_plan_is_valid():
    assert rules(tiny_plan()) == []


def test_a_plan_that_leaves_a_team_out_is_invalid():
    plan = tiny_plan()
    del plan["teams"]["idle"]
    assert rules(plan)[:1] == ["team-missing"]


def test_a_team_makespan_above_max_makespan_is_invalid():
    plan = tiny_plan()
    plan["teams"]["busy"]["makespan"] = plan["makespan"] = 20       # max_makespan is 14
    assert rules(plan)[:1] == ["makespan-limit"]


def test_a_wrong_top_level_makespan_is_invalid():
    plan = tiny_plan()
    plan["makespan"] = 9
    assert rules(plan)[:1] == ["makespan-global"]


def test_a_wrong_scenario_name_is_invalid():
    plan = tiny_plan()
    plan["scenario"] = "toy_factory"
    assert rules(plan)[:1] == ["scenario-name"]


def test_a_lend_at_step_one_billion_is_judged_without_walking_every_step():
    plan = tiny_plan()
    plan["teams"]["idle"]["actions"].append(
        {"t": 1_000_000_000, "robot": "iw2", "action": "lend", "to": None})
    with no_hang():
        found = rules(plan)
    assert found and found[0] in ("after-makespan", "makespan-limit")


def test_validate_cli_exit_codes(tmp_path, capsys):
    good, bad = tmp_path / "good.json", tmp_path / "bad.json"
    good.write_text(json.dumps(tiny_plan()))
    plan = tiny_plan()
    del plan["teams"]["idle"]
    bad.write_text(json.dumps(plan))
    assert cli.main(["validate", str(TINY), str(good)]) == 0
    assert cli.main(["validate", str(TINY), str(bad)]) == 1
    nan = tmp_path / "nan.json"
    nan.write_text(json.dumps(tiny_plan()).replace('"makespan": 7', '"makespan": NaN', 1))
    assert cli.main(["validate", str(TINY), str(nan)]) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1


# -- cogfactory collaborate -------------------------------------------------------------------

def collab(**changes):
    data = {"types": ["wet_worker"], "max_robots": {"wet_worker": 1}, "horizon": 12,
            "delay": [["team1", "team2", "wet_worker", 2]],
            "lend_earliest": [["team1", 1, "wet_worker", 3]],
            "borrow_latest": [["team2", 1, "wet_worker", 6]], "teams": ["team1", "team2"]}
    data.update(changes)
    return data


def test_the_base_instance_has_a_collaboration():
    assert solve(instance_from_dict(collab())).exists


@pytest.mark.parametrize("changes", [
    {"horizon": 2 ** 31},
    {"horizon": 2 ** 32 + 12},
    {"delay": [["team1", "team2", "wet_worker", 2 ** 32]]},
    {"lend_earliest": [["team1", 2 ** 32 + 1, "wet_worker", 3]]},
])
def test_numbers_outside_clingos_range_are_refused(changes):
    with pytest.raises(CollaborationInputError) as info:
        instance_from_dict(collab(**changes))
    assert "\n" not in str(info.value)


def test_a_team_name_is_never_program_text():
    evil = "team1\n:- #true."
    data = json.loads(json.dumps(collab()).replace('"team1"', json.dumps(evil)))
    result = solve(instance_from_dict(data))
    assert result.exists
    assert [row[0] for row in result.f] == [evil]


def test_a_type_name_is_never_program_text():
    evil = "wet\n:- #true."
    data = json.loads(json.dumps(collab()).replace('"wet_worker"', json.dumps(evil)))
    assert solve(instance_from_dict(data)).exists


def test_a_huge_transfer_bound_is_refused():
    with no_hang(), pytest.raises(CollaborationInputError) as info:
        instance_from_dict(collab(max_robots={"wet_worker": 1_000_000}))
    assert "limit" in str(info.value)


# -- cogfactory plan-team ---------------------------------------------------------------------

def one_line_exit_2(argv, capsys):
    with no_hang():
        try:
            code = cli.main(argv)
        except SystemExit as exit_:          # argparse before the fix
            code = exit_.code
    err = capsys.readouterr().err.strip()
    assert code == 2, err
    assert len(err.splitlines()) == 1, err
    return err


@pytest.mark.parametrize("borrow", ["wet_worker:99:3", "wet_worker:\u00b2:3",
                                    "wet_worker:99999999999:3", "[wet]:1:3"])
def test_bad_borrow_arguments_are_refused(capsys, borrow):
    err = one_line_exit_2(["plan-team", str(TOY), "team2", "--borrow", borrow], capsys)
    assert "--borrow" in err


def test_an_output_folder_that_does_not_exist_is_refused_before_planning(tmp_path, capsys,
                                                                           monkeypatch):
    from factory_planning.commands import plan_team

    def no_planning(*_args, **_kwargs):
        raise AssertionError("planning started before --out was checked")
    monkeypatch.setattr(plan_team, "TeamPlanner", no_planning)
    out = tmp_path / "missing" / "plan.json"
    err = one_line_exit_2(["plan-team", str(TOY), "team2", "--out", str(out)], capsys)
    assert "--out" in err and "missing" in err


# -- team planner services (the node's ROS-free core) -----------------------------------------

def team_share(team: str):
    scenario = load_scenario(str(TINY))
    return parse_scenario_text(yaml.safe_dump(team_view(scenario, team)), f"{team} share")


def test_assign_with_a_billion_robots_is_refused_at_once():
    from factory_planning.team_host import TeamPlannerHost
    host = TeamPlannerHost(team_share("busy"))
    try:
        with no_hang():
            reply = host.handle_assign([Commitment("borrow", "wet_worker", 1_000_000_000, 3)])
        assert not reply.ok and "1000000000" in reply.error and not reply.publish
    finally:
        host.close()


def test_assign_with_99_robots_is_ok_false_not_a_transport_error():
    from factory_planning.team_host import TeamPlannerHost
    host = TeamPlannerHost(team_share("busy"))
    try:
        reply = host.handle_assign([Commitment("borrow", "wet_worker", 99, 3)])
        assert not reply.ok and "99" in reply.error
        assert host.commitments == []
    finally:
        host.close()


def test_a_failed_replan_leaves_the_planner_as_it_was():
    from factory_planning.instance import RobotState, TeamState
    from factory_planning.team_host import TeamPlannerHost
    from factory_planning.team_planner import PlanningError
    host = TeamPlannerHost(team_share("idle"))
    try:
        before = host.answer([Query("Q1", 14), Query("Q1", 3)])
        state = TeamState(robots={"iw1": RobotState((1, 1)), "iw2": RobotState((3, 1))})
        every_cell = [(x, y) for x in (1, 2, 3) for y in (1, 2)]
        with pytest.raises(PlanningError):
            host.replan(0, state, every_cell)
        assert host.answer([Query("Q1", 14), Query("Q1", 3)]) == before == [True, True]
        assert host.perceived == frozenset()
    finally:
        host.close()


def test_a_replan_with_an_impossible_battery_is_refused_and_not_published():
    from factory_planning.team_host import ReplanRobot, TeamPlannerHost
    host = TeamPlannerHost(team_share("idle"))
    try:
        assert host.handle_assign([]).ok
        reply = host.handle_replan(0, [ReplanRobot("iw1", (1, 1), "none", 2 ** 31 - 1),
                                       ReplanRobot("iw2", (3, 1), "none", None)], [], [])
        assert not reply.ok and not reply.publish
        assert "battery" in reply.error
    finally:
        host.close()
