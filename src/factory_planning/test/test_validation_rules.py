"""Validation that knows the hardware and the floor (issue 21): a robot's type against what its
backend's driver can do, tags in camera mode, overlapping workspaces, and the backend table
against the C++ drivers it describes."""
from __future__ import annotations

import copy
import glob
import math
import re

import pytest
import yaml

from factory_planning.backends import (ACTIONS, BACKEND_ACTIONS, CHARGE, MOVE, mock_stand_in,
                                       type_actions)
from factory_planning.cli import main
from factory_planning.scenario import (HARDWARE_KINDS, ScenarioError, check_localization,
                                       load_scenario, overlap_depth, parse_scenario,
                                       workspace_corners)
from scenario_builder import REPO, SCENARIOS, tiny_document

DRIVERS = REPO / "src" / "factory_drivers"
# C++ hook of RobotDriver -> the RobotTask action it carries out (robot_driver.cpp's execute)
HOOKS = {"changeTool": "change_tool", "process": "process", "charge": "charge"}
# backend -> the class driver_factory.cpp builds for it, and its header and source
CLASSES = {"mock": "MockDriver", "youbot": "YoubotDriver", "nxt": "NxtDriver"}


def refusal(document) -> str:
    with pytest.raises(ScenarioError) as err:
        parse_scenario(document, "tiny.yaml")
    message = str(err.value)
    assert "\n" not in message
    return message


# -- the backend table against the drivers ------------------------------------------------------

def cpp_abilities(backend: str) -> set:
    """What the C++ driver of a backend does with the shipped config: `move` (RobotDriver), and
    each task hook its class overrides, unless the override hands the task back to RobotDriver's
    refusal behind a flag that the backend's shipped YAML (config/<backend>.yaml) sets false."""
    name = CLASSES[backend]
    factory = (DRIVERS / "src" / "driver_factory.cpp").read_text()
    assert re.search(rf'hardware == "{backend}"\)(?:(?!hardware ==).)*?new {name}\(', factory,
                     re.S), \
        f"driver_factory.cpp no longer builds {name} for {backend}"
    stem = re.sub(r"(?<!^)(?=[A-Z])", "_", name).lower()          # NxtDriver -> nxt_driver
    header = (DRIVERS / "include" / "factory_drivers" / f"{stem}.h").read_text()
    source = (DRIVERS / "src" / f"{stem}.cpp").read_text()
    shipped = yaml.safe_load((DRIVERS / "config" / f"{backend}.yaml").read_text())[backend]
    able = {MOVE}
    for hook, action in HOOKS.items():
        if not re.search(rf"void {hook}\(TaskContext& ctx\) override;", header):
            continue
        body = re.search(rf"void {name}::{hook}\(TaskContext& ctx\)\s*\{{(.*?)\n\}}", source, re.S)
        assert body, f"{stem}.cpp: no definition of {name}::{hook}"
        gate = re.search(rf"if \(!\w+\.(\w+)\)\s*RobotDriver::{hook}\(ctx\);", body.group(1))
        if gate is None or shipped[gate.group(1)] is True:
            able.add(action)
    return able


@pytest.mark.parametrize("backend", sorted(CLASSES))
def test_backend_table_is_what_the_cpp_drivers_do(backend):
    assert set(BACKEND_ACTIONS) == set(CLASSES) == set(HARDWARE_KINDS)
    assert BACKEND_ACTIONS[backend] == cpp_abilities(backend)


def test_the_base_driver_refuses_every_hook_it_does_not_get():
    # the premise of cpp_abilities: a hook not overridden is INVALID_GOAL
    source = (DRIVERS / "src" / "robot_driver.cpp").read_text()
    for hook in HOOKS:
        body = re.search(rf"void RobotDriver::{hook}\(TaskContext& ctx\)\s*\{{(.*?)\n\}}",
                         source, re.S)
        assert body and "INVALID_GOAL" in body.group(1), hook
    task = (DRIVERS / "src" / "task.cpp").read_text()
    assert all(f'return "{action}"' in task for action in ACTIONS)


def test_youbot_arm_primitives_are_shipped_for_what_the_table_says():
    primitives = yaml.safe_load((DRIVERS / "config" / "youbot.yaml").read_text())["youbot"][
        "primitives"]
    assert {"change_tool", "process"} <= set(primitives)


def test_type_actions_follow_design_section_4():
    assert type_actions(["cut", "carve"]) == {"move", "change_tool", "process"}
    assert type_actions(["charge"]) == {"move", "charge"}


def test_a_mock_robot_stands_in_with_a_mock_that_can_do_its_type():
    assert mock_stand_in(type_actions(["cut"])) == "youbot"
    assert mock_stand_in(type_actions([CHARGE])) == "nxt"


# -- a robot's type against its backend --------------------------------------------------------

YOUBOT_DRY = {"name": "d0", "type": "dry_worker", "start": [2, 1], "hardware": "youbot"}


@pytest.mark.parametrize("robots, message", [
    ([{"name": "w1", "type": "wet_worker", "start": [1, 1], "hardware": "nxt"}],
     "teams[0].robots[0].hardware: w1 is a wet_worker: a worker, which changes tools and "
     "processes, but an NXT cannot (its driver refuses change_tool and process with "
     "INVALID_GOAL); use hardware: youbot (or mock) for a worker, or give the NXT a charger type "
     "(can: [charge]), which only moves and charges"),
    ([YOUBOT_DRY, {"name": "c1", "type": "charger", "start": [3, 1], "hardware": "youbot"}],
     "teams[0].robots[1].hardware: c1 is a charger, which charges, but a youBot cannot (its "
     "driver refuses charge with INVALID_GOAL); use hardware: nxt (or mock) for a charger, or "
     "give the youBot a worker type (one whose `can` lists stages)"),
])
def test_a_robot_whose_backend_cannot_do_its_type_is_refused(robots, message):
    assert refusal(tiny_document(robots=robots)) == f"tiny.yaml: {message}"


@pytest.mark.parametrize("robots", [
    [{"name": "w1", "type": "wet_worker", "start": [1, 1], "hardware": "youbot"},
     {"name": "c1", "type": "charger", "start": [3, 1], "hardware": "nxt"}],
    [{"name": "w1", "type": "wet_worker", "start": [1, 1], "hardware": "mock"},
     {"name": "c1", "type": "charger", "start": [3, 1]}],          # mock, the default
])
def test_robots_their_backend_can_drive_are_accepted(robots):
    parse_scenario(tiny_document(robots=robots), "tiny.yaml")


# -- tags and localisation ---------------------------------------------------------------------

def untagged_toy_factory(tmp_path):
    document = yaml.safe_load((SCENARIOS / "toy_factory.yaml").read_text())
    del document["teams"][1]["robots"][2]["tag"]                  # d2
    path = tmp_path / "untagged.yaml"
    path.write_text(yaml.safe_dump(document))
    return path


def test_camera_mode_needs_a_tag_on_every_robot(tmp_path, capsys):
    path = untagged_toy_factory(tmp_path)
    assert main(["check-scenario", str(path), "--localization", "camera"]) == 2
    out, err = capsys.readouterr()
    assert out == ""
    assert err.splitlines() == [
        "cogfactory: untagged.yaml: teams[1].robots[2].tag: localization:=camera needs a `tag:` "
        "on every robot; d2 has none (the overhead cameras localise robots by their AprilTags); "
        "add tag: ID (a tag36h11 id, 0..586, not used by another robot) to each in the "
        "scenario, or use localization:=ground_truth"]


def test_ground_truth_mode_and_the_default_need_no_tags(tmp_path, capsys):
    path = untagged_toy_factory(tmp_path)
    assert main(["check-scenario", str(path)]) == 0
    assert "localization ground_truth" in capsys.readouterr().out
    assert main(["check-scenario", str(path), "--localization", "ground_truth"]) == 0


def test_an_unknown_localization_is_refused_in_one_line(capsys):
    assert main(["check-scenario", str(SCENARIOS / "toy_factory.yaml"),
                 "--localization", "gps"]) == 2
    err = capsys.readouterr().err
    assert len(err.splitlines()) == 1 and "invalid choice: 'gps'" in err
    with pytest.raises(ScenarioError, match="localization 'gps' is unknown"):
        check_localization(load_scenario(str(SCENARIOS / "toy_factory.yaml")), "gps")


def test_tags_are_unique_in_every_mode():
    robots = [{"name": "w1", "type": "wet_worker", "start": [1, 1], "tag": 7},
              {"name": "w2", "type": "dry_worker", "start": [2, 1], "tag": 7}]
    assert "teams[0].robots[1].tag: tag 7 is already used by w1; give every robot its own " \
           "AprilTag id" in refusal(tiny_document(robots=robots))


# -- workspaces on the floor -------------------------------------------------------------------

def two_teams(origin_b, size_b=(4, 2), cell_b=0.5, shared=None):
    """team1's 2 x 1 m floor at the map's origin, team2's where asked, team3 far from both."""
    document = tiny_document()
    for name, origin in (("team2", origin_b), ("team3", (20.0, 20.0, 0.0))):
        team = copy.deepcopy(document["teams"][0])
        team["name"] = name
        team["robots"][0]["name"] = f"w{name[-1]}"
        team["workspace"].update(origin=list(origin), size=list(size_b), cell_size=cell_b)
        document["teams"].append(team)
    document["teams"][0]["workspace"].update(origin=[0.0, 0.0, 0.0], cell_size=0.5)  # 2 x 1 m
    if shared is not None:
        document["factory"]["shared_floor"] = shared
    return document


def test_overlapping_workspaces_are_refused_with_the_fix():
    message = refusal(two_teams((1.0, 0.5, 0.0)))
    assert message == (
        "tiny.yaml: teams[1].workspace: the floor of team2 overlaps the floor of team1 "
        "(teams[0]) by 0.5 m (each workspace is size x cell_size from its origin in map; floors "
        "must not overlap); move the origin of one (e.g. teams[1].workspace.origin x >= 2 or "
        "y >= 1), or declare them shared: factory.shared_floor: [[team1, team2]]")


def test_a_turned_workspace_that_reaches_into_another_is_refused():
    # team2's 2 x 1 m floor from (2.5, 0) turned by +90 deg covers x 1.5..2.5, y 0..2 (into
    # team1's 0..2 x 0..1); turned by -90 deg it covers x 2.5..3.5, y -2..0
    assert "overlaps the floor of team1" in refusal(two_teams((2.5, 0.0, math.pi / 2)))
    parse_scenario(two_teams((2.5, 0.0, -math.pi / 2)), "tiny.yaml")     # y 0..-2: apart


@pytest.mark.parametrize("origin", [(2.0, 0.0, 0.0), (0.0, 1.0, 0.0), (2.0, 1.0, 0.0),
                                    (-2.0, -1.0, 0.0)])
def test_workspaces_that_only_touch_are_accepted(origin):
    parse_scenario(two_teams(origin), "tiny.yaml")


def test_declared_shared_floor_allows_the_overlap():
    scenario = parse_scenario(two_teams((1.0, 0.5, 0.0), shared=[["team2", "team1"]]), "t.yaml")
    assert scenario.shared_floor == {frozenset({"team1", "team2"})}


@pytest.mark.parametrize("shared, message", [
    ([["team1", "team1"]], "factory.shared_floor[0]: team1 is paired with itself; name two "
                           "different teams"),
    ([["team1", "team2"], ["team2", "team1"]],
     "factory.shared_floor[1]: team2 and team1 are already paired in factory.shared_floor[0]"),
    ([["team1"]], "factory.shared_floor[0]: expected a pair of teams [team_a, team_b], found "),
    ("team1", "factory.shared_floor: expected a list of team pairs"),
])
def test_a_bad_shared_floor_is_refused(shared, message):
    assert f"tiny.yaml: {message}" in refusal(two_teams((5.0, 0.0, 0.0), shared=shared))


def test_the_shared_floor_stays_out_of_a_teams_view():
    from factory_planning.scenario import team_view
    scenario = parse_scenario(two_teams((1.0, 0.5, 0.0), shared=[["team1", "team2"]]), "t.yaml")
    view = team_view(scenario, "team2")
    assert "shared_floor" not in view["factory"]
    parse_scenario(view, "team2-view")


def test_overlap_depth_of_squares():
    unit = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]
    assert overlap_depth(unit, [(x + 0.75, y) for x, y in unit]) == pytest.approx(0.25)
    assert overlap_depth(unit, [(x + 1.0, y) for x, y in unit]) == pytest.approx(0.0)
    assert overlap_depth(unit, [(x + 3.0, y + 3.0) for x, y in unit]) < 0


def test_workspace_corners_follow_the_origin_and_yaw():
    ws = parse_scenario(two_teams((1.0, 2.0, math.pi / 2)), "t.yaml").teams[1].workspace
    assert workspace_corners(ws) == [pytest.approx(p) for p in
                                     [(1.0, 2.0), (1.0, 4.0), (0.0, 4.0), (0.0, 2.0)]]


# -- what ships still validates ----------------------------------------------------------------

def shipped_scenarios():
    patterns = ["config/scenarios/*.yaml", "tests/scenarios/*.yaml", "tests/scenarios/*/*.yaml"]
    paths = sorted({p for pattern in patterns for p in glob.glob(str(REPO / pattern))})
    return [p for p in paths if "/bad/" not in p and "fuzz" not in p]


@pytest.mark.parametrize("path", shipped_scenarios(), ids=lambda p: p.split("/")[-1])
def test_shipped_scenarios_and_fixtures_pass_the_new_rules(path):
    document = yaml.safe_load(open(path, encoding="utf-8"))
    if not (isinstance(document, dict) and "teams" in document):
        pytest.skip("not a scenario")
    scenario = load_scenario(path)
    if path.startswith(str(SCENARIOS)):
        check_localization(scenario, "camera")       # the card's mode: every robot tagged
