"""`cogfactory plan`: the whole pipeline with team planners in worker processes."""
from __future__ import annotations

import json

import pytest
import yaml

from factory_planning.cli import main
from factory_planning.scenario import load_scenario
from factory_planning.team_planner import TeamPlanner
from factory_planning.validator import validate_plan
from scenario_builder import REPO, SCENARIOS

TINY = REPO / "tests" / "scenarios" / "tiny_two_teams.yaml"


def own_makespans(scenario):
    result = {}
    for team in scenario.team_names:
        with TeamPlanner(scenario, team) as planner:
            result[team] = planner.min_makespan()
    return result


@pytest.mark.parametrize("path", [TINY, SCENARIOS / "toy_factory.yaml"], ids=lambda p: p.stem)
def test_plan_beats_the_worst_team_alone_and_validates(path, tmp_path, capsys):
    out, png = tmp_path / "plan.json", tmp_path / "plan.png"
    assert main(["plan", str(path), "--out", str(out), "--gantt", str(png)]) == 0
    stdout = capsys.readouterr().out
    scenario = load_scenario(str(path))
    plan = json.loads(out.read_text())
    assert validate_plan(scenario, plan) == []
    alone = own_makespans(scenario)
    assert plan["stats"]["own_makespans"] == alone
    assert plan["makespan"] < max(alone.values())
    assert plan["transfers"] and all(t["robots"] for t in plan["transfers"])
    assert f"global makespan {plan['makespan']}" in stdout
    # the end-to-end figure holds every part of the run
    stats = plan["stats"]
    parts = stats["setup_s"] + stats["t_query_s"] + stats["t_coord_s"] + stats["t_local_s"]
    assert parts <= stats["total_s"] + 0.01 and f"end to end {stats['total_s']:.2f} s" in stdout
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert main(["validate", str(path), str(out)]) == 0


def test_no_plan_within_the_horizon_exits_3(tmp_path, capsys):
    document = yaml.safe_load(TINY.read_text())
    document["factory"]["max_makespan"] = 2
    short = tmp_path / "short.yaml"
    short.write_text(yaml.safe_dump(document))
    assert main(["plan", str(short), "--out", str(tmp_path / "p.json")]) == 3
    err = capsys.readouterr().err
    assert "no global plan within max_makespan 2" in err
    assert "busy cannot finish alone" in err and "Traceback" not in err
    assert not (tmp_path / "p.json").exists()


def test_a_dead_team_worker_is_reported_not_waited_for():
    from factory_planning.local_teams import ProcessTeamClient, TeamWorkerError
    from factory_planning.protocol import Query
    client = ProcessTeamClient(load_scenario(str(TINY)), "busy")
    try:
        assert client.answer_batch([Query("Q1", 14)]) == [True]
        client.process.kill()
        client.process.join()
        with pytest.raises(TeamWorkerError, match="team busy: planner process ended"):
            client.answer_batch([Query("Q1", 13)])
    finally:
        client.close()
