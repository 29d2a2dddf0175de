"""Scenario model: loading, every validation rule, and the public/private views."""
from __future__ import annotations

import copy
import math

import pytest
import yaml

from factory_planning.cli import main
from factory_planning.scenario import (ScenarioError, load_scenario, parse_scenario, public_view,
                                       team_view)
from scenario_builder import BAD_SCENARIOS, SCENARIOS, tiny_document

BAD_FILES = sorted(BAD_SCENARIOS.glob("*.yaml"))


def expected_error(path) -> str:
    for line in path.read_text().splitlines():
        if line.startswith("# expect: "):
            return line[len("# expect: "):]
    raise AssertionError(f"{path.name} has no `# expect:` line")


def all_keys(value) -> set:
    if isinstance(value, dict):
        return set(value).union(*(all_keys(v) for v in value.values()))
    if isinstance(value, list):
        return set().union(*(all_keys(v) for v in value))
    return set()


# Each bad fixture and what it checks: (YAML path, rule). A fixture removed, renamed or turned
# into another rule's check fails test_every_bad_scenario_checks_its_rule.
BAD_RULES = {
    "bad_feasibility_method": ("teams[0].feasibility.moves", "is not a moves method"),
    "bad_optimize": ("teams[0].optimize", "is not a known optimisation"),
    "cell_outside": ("teams[0].workspace.obstacles[1]", "is outside the 5x3 grid"),
    "charger_in_transfer": ("factory.transfer.max_robots.charger", "is not exchangeable"),
    "duplicate_robot": ("teams[1].robots[0].name", "robot name w1 is already used"),
    "duplicate_tag": ("teams[1].robots[0].tag", "tag 0 is already used"),
    "duplicate_team": ("teams[1].name", "team name team1 is already used"),
    "malformed_yaml": ("line 5, column 1", "malformed YAML"),
    "max_replans_too_large": ("teams[0].feasibility.max_replans", "is above 10000"),
    "missing_key": ("teams[0].robots", "missing required key"),
    "negative_delay": ("factory.transfer.delay", "is below 0"),
    "negative_override_delay": ("factory.transfer.delays[0].steps", "is below 0"),
    "negative_size": ("teams[0].workspace.size", "has a size <= 0"),
    "nxt_worker": ("teams[1].robots[1].hardware", "but an NXT cannot"),
    "overlapping_workspaces": ("teams[1].workspace", "overlaps the floor of team1"),
    "pit_stop_on_obstacle": ("teams[1].workspace.pit_stop", "is an obstacle cell"),
    "shared_floor_unknown_team": ("factory.shared_floor[0][1]", "unknown team 'team3'"),
    "start_conflict": ("teams[1].robots[1].start", "is already taken by"),
    "start_on_obstacle": ("teams[0].robots[1].start", "is an obstacle cell"),
    "toy_slot_blocked": ("teams[0].toys[1].slot", "in front of slot 4 is an obstacle"),
    "toy_slot_outside": ("teams[1].toys[0].slot", "is outside the line"),
    "unknown_key": ("factory.speed", "unknown key"),
    "unknown_robot_type": ("teams[0].robots[1].type", "unknown robot type 'hover_worker'"),
    "unknown_stage": ("teams[0].stages[3]", "no robot type can do stage polish"),
    "unknown_tool": ("teams[0].robots[0].tool", "unknown tool 'paint_black'"),
    "wrong_type": ("factory.max_makespan", "expected an integer"),
    "youbot_charger": ("teams[0].robots[2].hardware", "but a youBot cannot"),
    "zero_makespan": ("factory.max_makespan", "is below 1"),
}


def test_enough_bad_scenarios():
    assert len(BAD_FILES) >= 15
    assert sorted(p.stem for p in BAD_FILES) == sorted(BAD_RULES)


@pytest.mark.parametrize("path", BAD_FILES, ids=lambda p: p.stem)
def test_every_bad_scenario_checks_its_rule(path):
    yaml_path, rule = BAD_RULES[path.stem]
    expected = expected_error(path)
    assert expected.startswith(f"{yaml_path}: "), expected
    assert rule in expected.split(";")[0], expected


@pytest.mark.parametrize("path", BAD_FILES, ids=lambda p: p.stem)
def test_bad_scenario_gives_one_line_error_and_exit_2(path, capsys):
    code = main(["check-scenario", str(path)])
    out, err = capsys.readouterr()
    assert code == 2
    assert out == ""
    assert err.splitlines() == [f"cogfactory: {path.name}: {expected_error(path)}"]
    assert "Traceback" not in err


@pytest.mark.parametrize("path", sorted(SCENARIOS.glob("*.yaml")), ids=lambda p: p.stem)
def test_shipped_scenarios_are_valid(path, capsys):
    assert main(["check-scenario", str(path)]) == 0
    assert "valid scenario" in capsys.readouterr().out


def test_missing_file_is_reported(capsys):
    assert main(["check-scenario", "/nonexistent/factory.yaml"]) == 2
    assert "cannot read the scenario file" in capsys.readouterr().err


def test_toy_factory_model():
    scenario = load_scenario(str(SCENARIOS / "toy_factory.yaml"))
    assert scenario.team_names == ["team1", "team2"]
    team1 = scenario.team("team1")
    assert team1.stages == ("cut", "carve", "assemble")
    assert team1.workspace.line_cell(2) == (2, 3)
    assert (3, 2) in team1.workspace.obstacles and not team1.workspace.free((3, 2))
    assert scenario.robot_types["dry_worker"].stages == {"carve", "assemble", "stamp"}
    assert scenario.robot_types["charger"].is_charger
    assert scenario.exchangeable_types == ["wet_worker", "dry_worker"]
    assert team1.robot("c1").battery is None and team1.robot("w1").battery == 12


def test_delay_override_applies_to_its_pair_and_type_only():
    document = tiny_document()
    document["teams"].append(copy.deepcopy(document["teams"][0]))
    document["teams"][1]["name"] = "team2"
    document["teams"][1]["robots"][0]["name"] = "w2"
    document["teams"][1]["workspace"]["origin"] = [3.0, 0.0, 0.0]     # beside team1's floor
    document["factory"]["transfer"]["delays"] = [
        {"from": "team1", "to": "team2", "type": "wet_worker", "steps": 4}]
    scenario = parse_scenario(document)
    assert scenario.delay("team1", "team2", "wet_worker") == 4
    assert scenario.delay("team2", "team1", "wet_worker") == 1
    assert scenario.delay("team1", "team2", "dry_worker") == 1


def test_public_view_holds_no_workspace_data():
    scenario = load_scenario(str(SCENARIOS / "toy_factory.yaml"))
    view = public_view(scenario)
    assert set(view) == {"factory", "teams"}
    assert view["teams"] == ["team1", "team2"]
    assert not all_keys(view) & {"workspace", "robots", "toys", "stages", "obstacles", "pit_stop"}
    assert "w1" not in yaml.safe_dump(view)


def test_team_view_is_a_valid_one_team_scenario_without_other_teams():
    scenario = load_scenario(str(SCENARIOS / "toy_factory.yaml"))
    view = team_view(scenario, "team2")
    text = yaml.safe_dump(view)
    assert "team1" not in text and "w1" not in text and "delay" not in text
    private = parse_scenario(view, "team2-view")
    assert private.team_names == ["team2"]
    assert private.team("team2") == scenario.team("team2")


def test_views_do_not_alias_the_scenario():
    scenario = load_scenario(str(SCENARIOS / "toy_factory.yaml"))
    view = team_view(scenario, "team1")
    view["teams"][0]["robots"].clear()
    assert scenario.raw["teams"][0]["robots"]


@pytest.mark.parametrize("mutate, message", [
    (lambda d: d["robot_types"]["charger"].update(exchangeable=True),
     "robot_types.charger.exchangeable: chargers are never exchanged between teams"),
    (lambda d: d["teams"][0]["robots"][0].update(name="borrowed_1"),
     "starts with the reserved word borrowed"),
    (lambda d: d["teams"][0]["robots"][0].update(battery=0),
     "teams[0].robots[0].battery: 0 is below 1"),
    (lambda d: d["teams"][0]["robots"][0].update(hardware="lego"),
     "teams[0].robots[0].hardware: unknown hardware 'lego'"),
    (lambda d: d["teams"][0].update(stages=[]), "teams[0].stages: the team has no stage"),
    (lambda d: d.update(teams=[]), "teams: the factory has no team"),
    (lambda d: d["teams"][0]["workspace"].update(cell_size=-0.5),
     "teams[0].workspace.cell_size: -0.5 must be greater than 0"),
    (lambda d: d["teams"][0]["toys"].append({"id": "t1", "slot": 3}),
     "teams[0].toys[1].id: toy id t1 is already used"),
    (lambda d: d["teams"][0]["robots"][0].update(name="W 1"),
     "teams[0].robots[0].name: 'W 1' is not a valid robot name"),
])
def test_more_rules(mutate, message):
    document = tiny_document()
    mutate(document)
    with pytest.raises(ScenarioError) as err:
        parse_scenario(document, "tiny.yaml")
    assert message in str(err.value)
    assert "\n" not in str(err.value)


# -- workspace geometry (DESIGN §3; the same conventions as the C++ factory_geometry) ----------

def geometry_workspace(origin=(0.0, 0.0, 0.0)):
    document = tiny_document(width=5, height=3)
    document["teams"][0]["workspace"].update(cell_size=0.5, origin=list(origin))
    return parse_scenario(document, "geometry.yaml").teams[0].workspace


def test_cell_centres_in_the_workspace_frame_and_in_map():
    ws = geometry_workspace()
    assert ws.cell_centre_local((1, 1)) == (0.25, 0.25)
    assert ws.cell_centre_local((5, 3)) == (2.25, 1.25)
    turned = geometry_workspace((1.0, 2.0, math.pi / 2))
    x, y, yaw = turned.cell_pose((1, 1))
    assert (x, y, yaw) == pytest.approx((0.75, 2.25, math.pi / 2))   # x_local -> +y in map
    x, y, _ = turned.cell_pose((3, 1))
    assert (x, y) == pytest.approx((0.75, 3.25))


def test_cells_are_half_open():
    ws = geometry_workspace()
    assert ws.cell_at_local((0.0, 0.0)) == (1, 1)
    assert ws.cell_at_local((0.4999, 0.4999)) == (1, 1)
    assert ws.cell_at_local((0.5, 0.5)) == (2, 2)            # a cell's far edges are the next's
    assert ws.cell_at_local((-0.01, 0.2)) == (0, 1)          # off the grid: no clamping
    assert ws.cell_at_local((2.5, 1.5)) == (6, 4) and not ws.inside((6, 4))


def test_map_and_workspace_frame_round_trip():
    ws = geometry_workspace((-3.0, 1.5, 2.0))
    for cell in ws.cells():
        x, y, _ = ws.cell_pose(cell)
        assert ws.cell_at((x, y)) == cell
        assert ws.to_local((x, y)) == pytest.approx(ws.cell_centre_local(cell))
    assert ws.to_map(ws.to_local((0.3, -0.7))) == pytest.approx((0.3, -0.7))
