"""`cogfactory bench`: the query batch of one team of any scenario (`bench queries`), the
options of table1 and their one-line refusals. The benchmarks themselves are timed elsewhere
(docs/benchmarks.md); here only what they report is checked."""
from __future__ import annotations

import json

import pytest
import yaml

from factory_planning.bench import table1
from factory_planning.cli import main
from factory_planning.scenario import parse_scenario
from factory_planning.team_planner import Query, TeamPlanner
from scenario_builder import tiny_document

ROBOTS = [{"name": "w1", "type": "wet_worker", "start": [2, 1]},
          {"name": "d1", "type": "dry_worker", "start": [3, 1]}]
TOYS = [{"id": "t1", "slot": 2}, {"id": "t2", "slot": 3}]


@pytest.fixture
def scenario_file(tmp_path):
    doc = tiny_document(width=3, height=2, robots=ROBOTS, toys=TOYS, max_makespan=12)
    doc["factory"]["transfer"] = {"max_robots": {"wet_worker": 1, "dry_worker": 1}}
    path = tmp_path / "tiny.yaml"
    path.write_text(yaml.safe_dump(doc))
    return path, parse_scenario(doc, "tiny.yaml")


def test_bench_queries_runs_table1_batch_for_any_team(scenario_file, tmp_path, capsys):
    path, scenario = scenario_file
    out = tmp_path / "queries.json"
    assert main(["bench", "queries", str(path), "team1", "--json", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "load" in printed and "clingo" in printed          # self-describing
    (record,) = json.loads(out.read_text())
    family = table1.run_family("5x3", 2, cap_s=60.0)
    assert set(record) == set(family)                          # table1's record fields
    assert not record["capped"] and record["machine"]["cores"] >= 1
    # the answers are the team's own: checked against a fresh planner
    with TeamPlanner(scenario, "team1") as planner:
        opt = planner.min_makespan()
        assert record["optimum"] == opt
        tasks = table1.query_batch(planner, opt)
        assert sorted(record["answers"]) == sorted(" ".join(map(str, t)) for t in tasks)
        for task in tasks:
            kind, horizon, count, robot_type = task
            step = record["answers"][" ".join(map(str, task))]
            if step is None:
                continue
            q = "Q2" if kind == "earliest_lend" else "Q3"
            assert planner.answer(Query(q, horizon, robot_type, count, step))
            beyond = step - 1 if q == "Q2" else step + 1
            if 0 <= beyond <= (horizon - 1 if q == "Q2" else horizon):
                assert not planner.answer(Query(q, horizon, robot_type, count, beyond))


def test_answers_from_an_earlier_run_are_compared(scenario_file, tmp_path, capsys):
    path, _ = scenario_file
    first = tmp_path / "first.json"
    assert main(["bench", "queries", str(path), "team1", "--json", str(first)]) == 0
    capsys.readouterr()
    assert main(["bench", "queries", str(path), "team1", "--answers-from", str(first)]) == 0
    assert "answers: identical to" in capsys.readouterr().out
    (record,) = json.loads(first.read_text())
    task = sorted(record["answers"])[0]
    value = record["answers"][task]
    record["answers"][task] = 99 if value is None else None     # a reference that differs
    record["optimum"] += 1
    changed = tmp_path / "changed.json"
    changed.write_text(json.dumps([record]))
    assert main(["bench", "queries", str(path), "team1", "--answers-from", str(changed)]) == 1
    printed = capsys.readouterr().out
    assert f"{task}: {value}, reference {record['answers'][task]}" in printed
    assert f"optimum {record['optimum'] - 1}, reference {record['optimum']}" in printed
    assert "2 difference(s)" in printed


@pytest.mark.parametrize("content, message", [
    ("not json", "cannot read it as JSON"),
    ('{"a": 1}', "not a list of records"),
])
def test_answers_from_bad_file_is_one_line(content, message, scenario_file, tmp_path, capsys):
    path, _ = scenario_file
    bad = tmp_path / "bad.json"
    bad.write_text(content)
    assert main(["bench", "queries", str(path), "team1", "--answers-from", str(bad)]) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1


def test_table1_batch_generalises_to_any_types():
    sc = table1.family_scenario("5x3", 2)
    with TeamPlanner(sc, "team") as planner:
        tasks = table1.query_batch(planner, 27)
    # the seed's batch: lends for L in {opt, opt+2} of the robots the team has, borrows for
    # L in {opt-1, opt-2}, m in {1, 2}, wet then dry
    lends = [t for t in tasks if t[0] == "earliest_lend"]
    borrows = [t for t in tasks if t[0] == "latest_borrow"]
    assert lends == [("earliest_lend", L, 1, x) for L in (27, 29)
                     for x in ("wet_worker", "dry_worker")]
    assert borrows == [("latest_borrow", L, m, x) for L in (26, 25)
                       for x in ("wet_worker", "dry_worker") for m in (1, 2)]


@pytest.mark.parametrize("argv, message", [
    (["bench", "queries"], "give SCENARIO TEAM"),
    (["bench", "queries", "TINY", "nobody"], "no team 'nobody'"),
    (["bench", "queries", "missing.yaml", "team1"], "missing.yaml"),
    (["bench", "table2", "TINY"], "only `bench queries` takes SCENARIO TEAM"),
    (["bench", "table1", "--toys", "0"], "is not a number of toys"),
    (["bench", "table1", "--toys", "3", "--hard"], "give one of them"),
    (["bench", "scale", "--hard"], "only for bench table1"),
    (["bench", "table1", "--cap", "0"], "is not a duration"),
    (["bench", "scale", "--timeout", "x"], "is not a time cap"),
])
def test_bench_bad_arguments_are_one_line(argv, message, scenario_file, capsys):
    path, _ = scenario_file
    argv = [str(path) if a == "TINY" else a for a in argv]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err


def test_distributed_local_plan_counts_a_capped_search_at_its_cap():
    # one computer per team: a capped cost search runs until its cap on its own computer, so
    # the CPU share it got on the shared machine must not stand for that step
    from factory_planning.bench.scale import distributed_local_s
    assert distributed_local_s(25.5, capped=True, timeout_s=60.0) == 60.0
    assert distributed_local_s(25.5, capped=False, timeout_s=60.0) == 25.5
    assert distributed_local_s(3.0, capped=True, timeout_s=0.0) == 3.0    # cap 0: first plan
    assert distributed_local_s(None, capped=True, timeout_s=60.0) is None


def test_scale_chart_draws_both_deployments(tmp_path):
    from PIL import Image

    from factory_planning.bench.scale import draw_scale
    record = {"teams": 16, "optimize": "makespan", "t_query_s": 38.8, "t_coord_s": 0.02,
              "t_local_s": 8.2, "seconds": 51.6, "distributed_setup_s": 0.0,
              "distributed_query_s": 10.0, "distributed_local_s": 2.6, "distributed_s": 12.6,
              "seed_projection_s": 57.0}
    alone = dict(record, distributed_s=None)
    both, one = tmp_path / "both.png", tmp_path / "one.png"
    draw_scale([record], str(both), target_s=30.0)
    draw_scale([alone], str(one), target_s=30.0)
    # a bar per deployment: the chart without the per-team figures is one bar shorter
    assert Image.open(both).size[1] > Image.open(one).size[1]
