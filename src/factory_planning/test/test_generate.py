"""The seeded scenario generator (factory_planning.generate, `cogfactory generate`): the same
seed gives the same file, every file validates with the real parser and respects what each
robot backend can do, the floors do not overlap, the draws cover the ranges the soak promises,
and generated factories have plans within their max_makespan."""
from __future__ import annotations

import json
import math
from typing import List, Tuple

import pytest

from factory_planning import generate
from factory_planning.cli import main
from factory_planning.scenario import Scenario, Workspace, parse_scenario_text
from factory_planning.validator import validate_plan

SEEDS = range(300)
Box = Tuple[float, float, float, float]


def parsed(seed: int, teams=None) -> Scenario:
    return parse_scenario_text(generate.generate(seed, teams), f"gen_{seed}.yaml")


@pytest.fixture(scope="module")
def factories() -> List[Scenario]:
    return [parsed(seed) for seed in SEEDS]


def floor(ws: Workspace) -> Box:
    """The workspace's floor in map as a bounding box (min x, min y, max x, max y)."""
    x0, y0, yaw = ws.origin
    w, h = ws.width * ws.cell_size, ws.height * ws.cell_size
    xs, ys = [], []
    for x, y in ((0, 0), (w, 0), (0, h), (w, h)):
        xs.append(x0 + x * math.cos(yaw) - y * math.sin(yaw))
        ys.append(y0 + x * math.sin(yaw) + y * math.cos(yaw))
    return min(xs), min(ys), max(xs), max(ys)


def overlap(a: Box, b: Box) -> bool:
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


def test_same_seed_same_file_other_seed_other_file():
    assert generate.generate(7) == generate.generate(7)
    assert generate.generate(7, 4) == generate.generate(7, 4)
    assert generate.generate(7) != generate.generate(8)
    assert len({generate.generate(seed) for seed in range(20)}) == 20


def test_every_seed_validates_within_the_bounds(factories):
    for scenario in factories:
        assert 2 <= len(scenario.teams) <= 5
        assert scenario.max_makespan <= generate.MAX_HORIZON
        for team in scenario.teams:
            ws = team.workspace
            assert 3 <= ws.width <= 8 and 3 <= ws.height <= 5, scenario.name
            assert 0.3 <= ws.cell_size <= 1.0
            assert len(team.toys) * len(team.stages) <= generate.MAX_WORK


def test_backends_do_only_what_they_can(factories):
    """No NXT is a worker (it cannot process or change tools), no youBot a charger (it cannot
    charge); a mock robot stands in with the mock that can."""
    for scenario in factories:
        for team in scenario.teams:
            for robot in team.robots:
                if robot.type == "charger":
                    assert robot.hardware in ("nxt", "mock"), (scenario.name, robot.name)
                else:
                    assert robot.hardware in ("youbot", "mock"), (scenario.name, robot.name)


def test_floors_do_not_overlap_and_tags_are_unique(factories):
    for scenario in factories:
        boxes = [floor(t.workspace) for t in scenario.teams]
        for i, a in enumerate(boxes):
            assert not any(overlap(a, b) for b in boxes[i + 1:]), scenario.name
        tags = [r.tag for t in scenario.teams for r in t.robots]
        assert None not in tags and len(set(tags)) == len(tags)


def needs_help(scenario: Scenario, team) -> bool:
    """No robot of the team's own can do one of its stages."""
    can = set().union(*(scenario.robot_types[r.type].stages for r in team.robots))
    return not set(team.stages) <= can


def test_the_draws_cover_the_ranges(factories):
    teams = [t for s in factories for t in s.teams]
    assert {len(s.teams) for s in factories} == {2, 3, 4, 5}
    assert {t.workspace.width for t in teams} == set(range(3, 9))
    assert {t.workspace.height for t in teams} == {3, 4, 5}
    sizes = {t.workspace.cell_size for t in teams}
    assert min(sizes) == 0.3 and max(sizes) == 1.0
    robots = [(r.type, r.hardware) for t in teams for r in t.robots]
    assert {("wet_worker", "youbot"), ("dry_worker", "youbot"), ("charger", "nxt"),
            ("wet_worker", "mock"), ("dry_worker", "mock"), ("charger", "mock")} <= set(robots)
    assert any(t.workspace.obstacles for t in teams)
    assert any(sum(r.start == t.workspace.pit_stop for r in t.robots) >= 3 for t in teams)
    assert any(needs_help(s, t) for s in factories for t in s.teams)
    assert any(t.workspace.origin[2] != 0.0 for t in teams)
    tags = {r.tag for t in teams for r in t.robots}
    assert max(tags) > 31 and 0 in tags          # beyond the shipped tag list, and within it
    assert any(r.battery for t in teams for r in t.robots)


def test_a_team_that_needs_help_has_a_lender(factories):
    """Transfers of wet workers are allowed, and another team has a wet worker to spare (one
    more worker beside it)."""
    for scenario in factories:
        if not scenario.transfer.max_robots.get("wet_worker"):
            assert not any(needs_help(scenario, t) for t in scenario.teams)
        for team in (t for t in scenario.teams if needs_help(scenario, t)):
            others = [t for t in scenario.teams if t is not team]
            workers = [[r.type for r in t.robots if r.type != "charger"] for t in others]
            assert any("wet_worker" in w and len(w) >= 2 for w in workers), scenario.name


def test_teams_argument():
    for seed in range(10):
        assert len(parsed(seed, 5).teams) == 5
    with pytest.raises(generate.GeneratorError, match="6 teams: use 2..5"):
        generate.generate(1, 6)


def test_command_writes_the_same_file(tmp_path, capsys):
    out = tmp_path / "s.yaml"
    assert main(["generate", "--seed", "3", "--teams", "4", "--out", str(out)]) == 0
    assert out.read_text() == generate.generate(3, 4)
    assert main(["generate", "--seed", "3"]) == 0
    assert capsys.readouterr().out == generate.generate(3)
    assert main(["generate", "--seed", "3", "--teams", "9"]) == 2
    assert main(["generate", "--seed", "3", "--out", str(tmp_path / "no" / "s.yaml")]) == 2
    assert "does not exist" in capsys.readouterr().err


@pytest.mark.parametrize("seed", [0, 1])
def test_generated_factories_have_valid_plans(seed, tmp_path):
    """Seed 1 has two teams that cannot finish alone: the plan lends them the spares."""
    path, out = tmp_path / "s.yaml", tmp_path / "plan.json"
    path.write_text(generate.generate(seed))
    scenario = parsed(seed)
    assert main(["plan", str(path), "--out", str(out)]) == 0
    plan = json.loads(out.read_text())
    assert validate_plan(scenario, plan) == []
    assert plan["makespan"] <= scenario.max_makespan
    needy = {t.name for t in scenario.teams if needs_help(scenario, t)}
    assert needy <= {t["to"] for t in plan["transfers"]}


def test_a_fit_bounds_the_floors_and_the_cells():
    """With a Fit, every floor is one it accepts and every cell at least its smallest cell for
    the robots that may meet in a pit stop; the draw stays deterministic."""
    fit = generate.Fit(floor_seen=lambda w, h: w <= 3.0 and h <= 2.0,
                       min_cell=lambda robots: 0.3 if robots <= 4 else 0.5)
    for seed in range(40):
        text = generate.generate(seed, None, fit)
        assert text == generate.generate(seed, None, fit)
        scenario = parse_scenario_text(text, "fit.yaml")
        # workers visit any pit stop; chargers stay home
        robots = sum(r.type != "charger" for t in scenario.teams for r in t.robots) + \
            max(sum(r.type == "charger" for r in t.robots) for t in scenario.teams)
        for team in scenario.teams:
            ws = team.workspace
            assert ws.width * ws.cell_size <= 3.0 + 1e-9 and ws.height * ws.cell_size <= 2.0 + 1e-9
            assert ws.cell_size >= (0.3 if robots <= 4 else 0.5) - 1e-9


def test_the_mock_perception_fit_is_the_bring_ups():
    """`cogfactory generate --perception`: the mock Kinect finds a mounting for every floor."""
    kinect_sim = pytest.importorskip("factory_hardware_mocks.kinect_sim")
    pytest.importorskip("factory_bringup.factory_launch")
    from factory_planning.commands.generate import mock_perception_fit
    fit = mock_perception_fit()
    for seed in range(5):
        for team in parse_scenario_text(generate.generate(seed, None, fit), "p.yaml").teams:
            ws = team.workspace
            kinect_sim.default_body_pose(ws.width * ws.cell_size, ws.height * ws.cell_size)


def test_kept_soak_regressions_still_validate():
    """The scenarios of failed soak seeds (tests/scenarios/soak/) stay valid fixtures, each
    naming its seed and its failure."""
    from scenario_builder import REPO
    kept = sorted((REPO / "tests" / "scenarios" / "soak").glob("*.yaml"))
    for path in kept:
        text = path.read_text()
        assert text.startswith("# Soak regression: `cogfactory generate --seed "), path.name
        parse_scenario_text(text, path.name)
