"""Scenario model: loading, every validation rule, and the public/private views."""
from __future__ import annotations

import copy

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


def test_enough_bad_scenarios():
    assert len(BAD_FILES) >= 15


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
