"""FINDCOLLABORATION_n: the ASP solver against an exhaustive search, and `cogfactory collaborate`.

The exhaustive search and its Definition 1 checker are written here, independently of the
library, and enumerate every partial function f on small random inputs.
"""
from __future__ import annotations

import itertools
import json
import random
from typing import Any, Dict, List, Optional, Tuple

import clingo
import pytest

from factory_planning import cli
from factory_planning.bench.generators import generate_instance
from factory_planning.collaboration import (CollaborationInputError, CollaborationInstance,
                                            instance_facts, instance_from_dict, profiles,
                                            solve, transport)
from factory_planning.collaboration_check import check_collaboration
from factory_planning.paths import mediator_encoding

# --- the test's own reading of Definition 1 ---------------------------------------------------


def definition1_holds(data: Dict[str, Any], f: Dict[Tuple[Any, Any, Any], Tuple[int, int]]) -> bool:
    """Does f = {(i, j, x): (l, u)} satisfy Definition 1 on the JSON instance `data`?"""
    bound = {x: data["max_robots"][str(x)] for x in data["types"]}
    horizon = data["horizon"]
    delay = {(i, j, x): t for i, j, x, t in data["delay"]}
    lend = {(i, m, x): s for i, m, x, s in data["lend_earliest"]}
    need = {(j, m, x): s for j, m, x, s in data["borrow_latest"]}
    lenders_x = {(i, x) for i, _, x, _ in data["lend_earliest"]}
    borrowers_x = {(j, x) for j, _, x, _ in data["borrow_latest"]}
    for (i, j, x), (step, count) in f.items():
        if (i, x) not in lenders_x or (j, x) not in borrowers_x:
            return False
        if not (0 <= step <= horizon and 1 <= count <= bound[x]):
            return False
        if (i, j, x) not in delay or delay[(i, j, x)] > horizon:
            return False
    # borrowers take exactly one type, and condition (a) holds for it
    for j in {j for j, _ in borrowers_x}:
        mine = [(k, v) for k, v in f.items() if k[1] == j]
        kinds = {k[2] for k, _ in mine}
        if len(kinds) != 1:
            return False
        x = kinds.pop()
        arrive = max(v[0] + delay[k] for k, v in mine)
        total = sum(v[1] for _, v in mine)
        if not any((j, m, x) in need and arrive <= need[(j, m, x)] and m <= total
                   for m in range(1, bound[x] + 1)):
            return False
    # lenders lend at most one type, and condition (b) holds for it
    for i in {i for i, _ in lenders_x}:
        mine = [(k, v) for k, v in f.items() if k[0] == i]
        if not mine:
            continue
        kinds = {k[2] for k, _ in mine}
        if len(kinds) != 1:
            return False
        x = kinds.pop()
        first = min(v[0] for _, v in mine)
        total = sum(v[1] for _, v in mine)
        if not any((i, m, x) in lend and lend[(i, m, x)] <= first and m >= total
                   for m in range(1, bound[x] + 1)):
            return False
    return True


def all_partial_functions(data: Dict[str, Any]):
    """Every partial f on Lenders_x x Borrowers_x x {x} with values in {0..l̄} x {1..m̄_x}."""
    bound = {x: data["max_robots"][str(x)] for x in data["types"]}
    lenders_x = sorted({(i, x) for i, _, x, _ in data["lend_earliest"]}, key=str)
    borrowers_x = sorted({(j, x) for j, _, x, _ in data["borrow_latest"]}, key=str)
    keys = [(i, j, x) for i, x in lenders_x for j, y in borrowers_x if x == y]
    options = [[None] + [(s, u) for s in range(data["horizon"] + 1) for u in range(1, bound[x] + 1)]
               for _, _, x in keys]
    for values in itertools.product(*options):
        yield {k: v for k, v in zip(keys, values) if v is not None}


def exhaustive_exists(data: Dict[str, Any]) -> bool:
    return any(definition1_holds(data, f) for f in all_partial_functions(data))


def as_map(rows: List[List[Any]]) -> Dict[Tuple[Any, Any, Any], Tuple[int, int]]:
    out = {}
    for i, j, step, count, x in rows:
        assert (i, j, x) not in out, "f is a function: one value per (lender, borrower, type)"
        out[(i, j, x)] = (step, count)
    return out


def random_small(seed: int) -> Dict[str, Any]:
    """2-3 teams, 1-2 types, m̄ <= 2, horizon <= 4; inputs may be partial and non-monotone."""
    rng = random.Random(seed)
    types = ["wet", "dry"][:rng.choice([1, 2, 2])]
    bound = {x: rng.randint(1, 2) for x in types}
    horizon = rng.randint(1, 4)
    names = rng.choice([["a", "b", "c"], [1, 2, 3], ["a", 2, "c"]])[:rng.choice([2, 3, 3, 3])]
    borrowers = set(rng.sample(names, rng.randint(1, len(names) - 1)))
    lend, need = [], []
    for team in names:
        rows = [[team, m, x, rng.randint(0, horizon)]
                for x in types if rng.random() < 0.8
                for m in range(1, bound[x] + 1) if rng.random() < 0.7]
        if not rows:      # every team has a role; a random count and step keep it partial
            x = rng.choice(types)
            rows = [[team, rng.randint(1, bound[x]), x, rng.randint(0, horizon)]]
        (need if team in borrowers else lend).extend(rows)
    delay = [[i, j, x, rng.randint(0, 2)] for i in names for j in names if i != j for x in types
             if rng.random() < 0.9]
    return {"types": types, "max_robots": {x: bound[x] for x in types}, "horizon": horizon,
            "delay": delay, "lend_earliest": lend, "borrow_latest": need}


# --- solver against the exhaustive search -----------------------------------------------------

@pytest.mark.parametrize("chunk", range(8))
def test_solver_matches_exhaustive_search(chunk: int) -> None:
    answers = set()
    for seed in range(chunk * 50, chunk * 50 + 50):
        data = random_small(seed)
        result = solve(instance_from_dict(data))
        expected = exhaustive_exists(data)
        assert result.exists == expected, f"seed {seed}: {json.dumps(data)}"
        if result.exists:
            assert definition1_holds(data, as_map([list(r) for r in result.f])), f"seed {seed}"
        else:
            assert result.f == []
        answers.add(expected)
    assert answers == {True, False}, "each chunk should contain both answers"


def master_choices(inst: CollaborationInstance) -> List[Any]:
    """Every answer set of the ASP master (no Hall cuts): the lenders' and borrowers' choices
    of type and level, as (lend, need) maps {team: (type, level, step)}."""
    facts, teams = instance_facts(inst)
    ctl = clingo.Control(["--models=0"], logger=lambda code, message: None)
    ctl.load(str(mediator_encoding()))
    ctl.add("base", [], facts)
    ctl.ground([("base", [])])
    models: List[Any] = []
    ctl.solve(on_model=lambda m, found=models: found.append(m.symbols(shown=True)))
    choices = []
    for symbols in models:
        lend: Dict[Any, Any] = {}
        need: Dict[Any, Any] = {}
        for sym in symbols:
            team, x, level, step = (a.number for a in sym.arguments)
            (lend if sym.name == "lend" else need)[teams[team]] = (inst.types[x], level, step)
        choices.append((lend, need))
    return choices


def test_master_and_transport_are_sound_and_complete() -> None:
    # Every answer set of the master whose flows meet every borrower gives a collaboration
    # (soundness of the master, the flows and W1's lend step), and whenever one exists some
    # answer set does (completeness: no constraint of the master loses a collaboration; the
    # Hall cuts only steer the search to such an answer set).
    for seed in range(500, 620):
        data = random_small(seed)
        inst = instance_from_dict(data)
        lend_by = profiles(inst).lend_by
        any_flow = False
        for lend, need in master_choices(inst):
            rows = []
            for x in inst.types:
                flows, short = transport(inst, x, lend, need)
                if flows is None:
                    assert short, f"seed {seed}: a short flow names its Hall violators"
                    break
                rows += [(i, j, u, x) for i, j, u in flows]
            else:
                any_flow = True
                total: Dict[Any, int] = {}
                for i, _j, u, _x in rows:
                    total[i] = total.get(i, 0) + u
                f = [[i, j, lend_by[(i, x)][total[i] - 1], u, x] for i, j, u, x in rows]
                assert definition1_holds(data, as_map(f)), f"seed {seed}: {f}"
        assert any_flow == exhaustive_exists(data), f"seed {seed}"


def test_hall_cuts_are_exercised_and_exact() -> None:
    # instances whose first choice of types and levels has no flow: the solver adds Hall cuts
    # and still agrees with the exhaustive search
    with_cuts = 0
    for seed in range(400):
        data = random_small(seed)
        result = solve(instance_from_dict(data))
        assert result.exists == exhaustive_exists(data), f"seed {seed}"
        if result.cuts:
            with_cuts += 1
            assert result.rounds > 1
    assert with_cuts >= 5, "the random inputs should need Hall cuts now and then"


def test_library_checker_agrees_with_definition() -> None:
    rng = random.Random(7)
    for seed in range(300, 340):
        data = random_small(seed)
        inst = instance_from_dict(data)
        functions = list(all_partial_functions(data))
        for f in rng.sample(functions, min(60, len(functions))):
            rows = [[i, j, s, u, x] for (i, j, x), (s, u) in f.items()]
            assert (check_collaboration(inst, rows) == []) == definition1_holds(data, f), \
                f"seed {seed}: f = {rows}"


# --- semantics on hand-made inputs ------------------------------------------------------------

def base(**changes: Any) -> Dict[str, Any]:
    data = {"types": ["wet"], "max_robots": {"wet": 2}, "horizon": 10,
            "delay": [["l1", "b", "wet", 1], ["l2", "b", "wet", 1]],
            "lend_earliest": [], "borrow_latest": []}
    data.update(changes)
    return data


def test_non_monotone_lend_earliest_uses_a_larger_count() -> None:
    # lending 1 robot is possible at step 2 because 2 robots could leave at step 2
    data = base(lend_earliest=[["l1", 1, "wet", 5], ["l1", 2, "wet", 2]],
                borrow_latest=[["b", 1, "wet", 3]])
    result = solve(instance_from_dict(data))
    assert result.exists
    assert definition1_holds(data, as_map(result.f))


def test_non_monotone_borrow_latest_uses_a_smaller_count() -> None:
    # receiving 2 robots at step 5 suffices because 1 robot by step 5 would
    data = base(lend_earliest=[["l1", 2, "wet", 4]], borrow_latest=[["b", 1, "wet", 5],
                                                                   ["b", 2, "wet", 1]])
    result = solve(instance_from_dict(data))
    assert result.exists
    assert definition1_holds(data, as_map(result.f))


def test_two_lenders_serve_one_borrower() -> None:
    # each lender can spare one robot; the borrower needs two
    data = base(lend_earliest=[["l1", 1, "wet", 0], ["l2", 1, "wet", 2]],
                borrow_latest=[["b", 2, "wet", 3]])
    result = solve(instance_from_dict(data))
    assert result.exists
    assert sorted(r[0] for r in result.f) == ["l1", "l2"]
    assert definition1_holds(data, as_map(result.f))


def test_borrower_too_early_has_no_collaboration() -> None:
    data = base(lend_earliest=[["l1", 1, "wet", 3]], borrow_latest=[["b", 1, "wet", 3]])
    assert not solve(instance_from_dict(data)).exists


def test_missing_delay_means_no_route() -> None:
    data = base(delay=[], lend_earliest=[["l1", 1, "wet", 0]], borrow_latest=[["b", 1, "wet", 9]])
    assert not solve(instance_from_dict(data)).exists


def test_generated_instances_are_monotone_and_solutions_check() -> None:
    for seed in range(6):
        inst = generate_instance(8, 2, 4, seed)
        lend = {(i, m, x): s for i, m, x, s in inst.lend_earliest}
        need = {(j, m, x): s for j, m, x, s in inst.borrow_latest}
        for (i, m, x), s in lend.items():
            assert (i, m - 1, x) not in lend or lend[(i, m - 1, x)] <= s
        for (j, m, x), s in need.items():
            assert (j, m - 1, x) not in need or need[(j, m - 1, x)] <= s
        assert set(inst.lenders()).isdisjoint(inst.borrowers())
        result = solve(inst)
        if result.exists:
            assert definition1_holds(inst.to_dict(), as_map([list(r) for r in result.f]))
    again = generate_instance(8, 2, 4, 3)
    assert again.to_dict() == generate_instance(8, 2, 4, 3).to_dict()


# --- the command ------------------------------------------------------------------------------

def run_cli(tmp_path, capsys, content: Any, raw: Optional[str] = None) -> Tuple[int, str, str]:
    path = tmp_path / "instance.json"
    path.write_text(raw if raw is not None else json.dumps(content))
    code = cli.main(["collaborate", str(path)])
    out, err = capsys.readouterr()
    return code, out, err


def test_cli_prints_answer_json(tmp_path, capsys) -> None:
    data = base(lend_earliest=[["l1", 1, "wet", 2], [7, 1, "wet", 0]],
                borrow_latest=[["b", 1, "wet", 4]],
                delay=[["l1", "b", "wet", 5], [7, "b", "wet", 3]])
    code, out, err = run_cli(tmp_path, capsys, data)
    assert code == 0 and err == ""
    answer = json.loads(out)
    assert set(answer) == {"exists", "f", "seconds"}
    assert answer["exists"] is True
    assert answer["f"] == [[7, "b", 0, 1, "wet"]]       # integer team ids stay integers
    assert isinstance(answer["seconds"], float) and answer["seconds"] >= 0


def test_cli_no_collaboration_is_an_answer(tmp_path, capsys) -> None:
    data = base(lend_earliest=[["l1", 1, "wet", 9]], borrow_latest=[["b", 1, "wet", 4]])
    code, out, _ = run_cli(tmp_path, capsys, data)
    assert code == 0
    assert json.loads(out)["exists"] is False and json.loads(out)["f"] == []


BAD_INPUTS = [
    ({k: v for k, v in base().items() if k != "horizon"}, "missing key(s) horizon"),
    (base(horizon="ten"), "horizon: found"),
    (base(horizon=-1), "expected an integer in 0..500"),
    (base(lend_earliest=[["l1", 1, "oily", 2]]), "unknown type"),
    (base(max_robots={"wet": 2, "oily": 1}), "unknown type 'oily'"),
    (base(max_robots={}), "no bound for type 'wet'"),
    (base(teams=["l1", "b"]), "unknown team 'l2'"),
    (base(lend_earliest=[["l1", 1, "wet", -3]]), "step -3"),
    (base(lend_earliest=[["l1", 3, "wet", 1]]), "count 3"),
    (base(borrow_latest=[["b", 1, "wet", 11]]), "step 11"),
    (base(delay=[["l1", "b", "wet", -1]]), "steps -1"),
    (base(delay=[["l1", "b", "wet"]]), "expected [lender, borrower, type, steps]"),
    (base(delay=[["l1", "l1", "wet", 1]]), "a delay joins two teams"),
    (base(lend_earliest=[[["l1"], 1, "wet", 1]]), "a team is a string (at most 64 characters)"),
    (base(lend_earliest=[["l1", 1, "wet", 1], ["l1", 1, "wet", 2]]), "second row"),
    (base(lend_earliest=[["b", 1, "wet", 1]], borrow_latest=[["b", 1, "wet", 4]]),
     "not both"),
    (base(typo=1), "unknown key(s) typo"),
    ([1, 2], "an instance is a JSON object"),
]


@pytest.mark.parametrize("content,message", BAD_INPUTS)
def test_cli_bad_input_is_one_line_and_exit_2(tmp_path, capsys, content, message) -> None:
    code, out, err = run_cli(tmp_path, capsys, content)
    assert code == 2
    assert out == ""
    assert err.count("\n") == 1 and err.startswith("cogfactory: ")
    assert message in err
    assert "instance.json" in err


def test_cli_not_json_and_missing_file(tmp_path, capsys) -> None:
    code, _, err = run_cli(tmp_path, capsys, None, raw="{ not json")
    assert code == 2 and "malformed JSON" in err and err.count("\n") == 1
    code = cli.main(["collaborate", str(tmp_path / "absent.json")])
    _, err = capsys.readouterr()
    assert code == 2 and "cannot read" in err and err.count("\n") == 1


def test_library_raises_input_error() -> None:
    with pytest.raises(CollaborationInputError, match="unknown type"):
        CollaborationInstance(types=["wet"], max_robots={"wet": 1}, horizon=3,
                              lend_earliest=[("a", 1, "dry", 0)])


# --- the benchmark ----------------------------------------------------------------------------

def test_table2_writes_one_record_per_cell(tmp_path, capsys) -> None:
    import io

    from factory_planning.bench import table2 as bench_table2

    out = tmp_path / "table2.json"
    records = bench_table2.run_table2(str(out), progress=io.StringIO(), teams=(2,),
                                      max_robots=(2,), families=("generated",),
                                      large_teams=(64,), large_instances=2)
    table = capsys.readouterr().out
    assert "| 2 | 2 |" in table and "< 1e-6" in table
    assert "| 64 | 2 |" in table and "load" in table         # large cell; self-describing
    data = json.loads(out.read_text())
    assert data["cells"] == json.loads(json.dumps(records))
    assert data["machine"]["cores"] >= 1 and "load_before" in data
    assert [(r["n"], r["instances"]) for r in records] == [("1", 8), ("2", 16), ("4", 32),
                                                           (">1", 48), ("4", 2)]
    large = records[-1]
    assert large["teams"] == 64 and large["verified"] and large["peak_rss_mb"] > 0
    for r in records[:-1]:
        assert r["instances"] >= 2 * int(r["n"] if r["n"] != ">1" else 2)   # >= m̄·n
        assert 0 <= r["mean_s"] <= r["max_s"]
    assert (tmp_path / "table2.png").stat().st_size > 0
