"""The boundary readers (factory_planning.inputs) and the limits the loaders apply: one
bad-input test per rule, each checking the one-line message."""
from __future__ import annotations

import copy

import pytest

from factory_planning import inputs, limits
from factory_planning.inputs import (InputError, check_writable, decode_utf8, describe,
                                     json_depth, load_json, load_yaml, one_line, read_bytes)
from factory_planning.scenario import ScenarioError, parse_scenario
from scenario_builder import tiny_document


def refused(call, *args, match):
    with pytest.raises(InputError) as info:
        call(*args)
    message = str(info.value)
    assert "\n" not in message, message
    assert match in message, message
    return message


# -- files and bytes ----------------------------------------------------------------------------

def test_a_file_beyond_its_size_limit_is_refused_without_reading_it_all(tmp_path):
    path = tmp_path / "big.yaml"
    path.write_bytes(b"#" * 2048)
    refused(read_bytes, str(path), 1024, "scenario file", match="limit 1024 bytes")
    assert read_bytes(str(path), 4096, "scenario file") == b"#" * 2048


def test_a_missing_file_and_a_folder_name_the_path(tmp_path):
    refused(read_bytes, str(tmp_path / "absent.yaml"), 10, "scenario file",
            match="cannot read the scenario file (No such file or directory)")
    refused(read_bytes, str(tmp_path), 10, "plan file", match="Is a directory")


def test_non_utf8_bytes_are_named_by_line_and_column():
    refused(decode_utf8, b"a: 1\nb: \xc3\x28\n", "s.yaml",
            match="s.yaml: line 2, column 4: byte 0xc3 is not UTF-8")


def test_a_byte_order_mark_is_accepted():
    assert decode_utf8(b"\xef\xbb\xbfa: 1", "s.yaml") == "a: 1"


# -- YAML ---------------------------------------------------------------------------------------

def test_yaml_nesting_is_bounded():
    deep = "a: " + "[" * (limits.MAX_NESTING_DEPTH + 1) + "]" * (limits.MAX_NESTING_DEPTH + 1)
    refused(load_yaml, deep, "s.yaml", match="nested more than 20 deep (limit 20)")
    ok = "[" * (limits.MAX_NESTING_DEPTH - 1) + "]" * (limits.MAX_NESTING_DEPTH - 1)
    assert load_yaml(ok, "s.yaml") is not None


def test_yaml_node_count_is_bounded(monkeypatch):
    monkeypatch.setattr(limits, "MAX_YAML_NODES", 10)
    refused(load_yaml, "[" + ", ".join(["1"] * 20) + "]", "s.yaml", match="limit 10")


def test_yaml_aliases_are_refused():
    refused(load_yaml, "a: &x [1, 2]\nb: *x\n", "s.yaml", match="line 2, column 4: YAML alias *x")


def test_yaml_duplicate_keys_are_refused_quoted_or_not():
    refused(load_yaml, "a: 1\nb: 2\n'a': 3\n", "s.yaml",
            match="line 3, column 1: key 'a' appears twice in one mapping")
    assert load_yaml("1: x\n'1': y\n", "s.yaml") == {1: "x", "1": "y"}


def test_long_yaml_integers_are_refused_before_conversion():
    refused(load_yaml, "k: " + "9" * 5000, "s.yaml", match="an integer of 5000 digits (limit 18)")
    refused(load_yaml, "k: 1:2:3:4:5:6:7:8:9:10", "s.yaml", match="digits (limit 18)")
    assert load_yaml("k: " + "9" * 18, "s.yaml") == {"k": int("9" * 18)}


def test_yaml_control_characters_are_one_line_with_their_line():
    refused(load_yaml, "a: 1\nb: \x00\n", "s.yaml", match="s.yaml: line 2: character U+0000")


def test_malformed_yaml_gives_its_position():
    refused(load_yaml, "a: [1, 2\n", "s.yaml", match="line 2, column 1: malformed YAML")


def test_an_impossible_timestamp_is_refused():
    refused(load_yaml, "a: 2001-13-45\n", "s.yaml", match="a value cannot be read")


# -- JSON ---------------------------------------------------------------------------------------

def test_json_depth_ignores_brackets_inside_strings():
    assert json_depth('{"a": ["[[[["]}') == 2
    refused(load_json, "[" * 30 + "]" * 30, "p.json", match="nested 30 deep (limit 20)")


@pytest.mark.parametrize("text, match", [
    ('{"a": NaN}', "NaN is not a finite number"),
    ('{"a": -Infinity}', "-Infinity is not a finite number"),
    ('{"a": 1e999}', "1e999 is not a finite number"),
    ('{"a": ' + "9" * 19 + "}", "an integer of 19 digits (limit 18)"),
    ('{"a": 1, "a": 2}', "key 'a' appears twice in one object"),
    ('{"a": 1', "line 1, column 8: malformed JSON"),
])
def test_json_refusals(text, match):
    refused(load_json, text, "p.json", match=match)


# -- messages -----------------------------------------------------------------------------------

def test_one_line_escapes_control_characters_and_bounds_the_length():
    assert one_line("a\nb\x00\u2028\udcff") == "a\\nb\\x00\\u2028\\udcff"
    assert len(one_line("x" * 5000)) == inputs.MAX_MESSAGE_CHARS


def test_describe_is_short_for_large_values():
    assert describe(list(range(10 ** 5))) == "a list of 100000 items"
    assert describe({"k": 1, "j": 2}) == "a map with key(s) 'k', 'j'"
    assert describe("a\nb") == "'a\\nb'"
    assert describe(10 ** 50) == "an integer of more than 40 digits"
    assert describe([None, True, "cut"]) == "[nothing, true, cut]"


def test_output_paths_are_checked_before_work(tmp_path):
    refused(check_writable, str(tmp_path / "no" / "p.json"), "--out",
            match="folder " + str(tmp_path / "no") + " does not exist")
    refused(check_writable, str(tmp_path), "--out", match="is a folder")
    check_writable(str(tmp_path / "p.json"), "--out")


# -- scenario limits ----------------------------------------------------------------------------

def scenario_refused(mutate, match):
    document = copy.deepcopy(tiny_document())
    mutate(document)
    with pytest.raises(ScenarioError) as info:
        parse_scenario(document, "tiny.yaml")
    assert match in str(info.value)
    assert "\n" not in str(info.value)


def team(document):
    return document["teams"][0]


@pytest.mark.parametrize("mutate, match", [
    (lambda d: team(d)["workspace"].update(size=[101, 1]),
     "teams[0].workspace.size: [101, 1] is too large (limit 100 cells a side, 2500 cells)"),
    (lambda d: team(d)["workspace"].update(size=[60, 60]), "is too large"),
    (lambda d: team(d)["workspace"].update(obstacles=[[3, 2]] * 9),
     "teams[0].workspace.obstacles: 9 cells (limit 8)"),
    (lambda d: team(d)["workspace"].update(cell_size=float("inf")),
     "teams[0].workspace.cell_size: inf is not a finite number"),
    (lambda d: team(d)["workspace"].update(cell_size=1000.0),
     "teams[0].workspace.cell_size: 1000 is above 100 (limit)"),
    (lambda d: team(d)["workspace"].update(origin=[0.0, 10 ** 400, 0.0]),
     "teams[0].workspace.origin[1]: "),
    (lambda d: d["factory"].update(max_makespan=501), "factory.max_makespan: 501 is above 500"),
    (lambda d: d["factory"].update(step_duration=float("nan")),
     "factory.step_duration: nan is not a finite number"),
    (lambda d: d["factory"]["transfer"]["max_robots"].update(wet_worker=17),
     "factory.transfer.max_robots.wet_worker: 17 is above 16"),
    (lambda d: d["factory"]["transfer"].update(delay=501), "factory.transfer.delay: 501 is above"),
    (lambda d: team(d)["robots"][0].update(battery=1001),
     "teams[0].robots[0].battery: 1001 is above 1000"),
    (lambda d: team(d)["robots"][0].update(type=["wet_worker"]),
     "teams[0].robots[0].type: unknown robot type [wet_worker]"),
    (lambda d: team(d)["robots"][0].update(name="w" * 65), "is not a valid robot name"),
    (lambda d: team(d).update(toys=[{"id": f"t{i}", "slot": 2} for i in range(257)]),
     "teams[0].toys: 257 toys (limit 256)"),
    (lambda d: d.update(teams=[copy.deepcopy(team(d))] * 65), "teams: 65 teams (limit 64)"),
    (lambda d: d["robot_types"]["wet_worker"].update(radius=float("-inf")),
     "robot_types.wet_worker.radius: -inf is not a finite number"),
])
def test_scenario_limits(mutate, match):
    scenario_refused(mutate, match)


def test_the_grounding_estimate_refuses_a_team_too_large_to_plan():
    robots = [{"name": f"w{i}", "type": "wet_worker", "start": [1 + i % 50, 1 + i // 50]}
              for i in range(64)]
    scenario_refused(lambda d: (team(d)["workspace"].update(size=[50, 50]),
                                team(d).update(robots=robots),
                                d["factory"].update(max_makespan=500)),
                     "the planning problem is too large")


def test_a_second_delay_for_one_pair_and_type_is_refused():
    document = {
        "factory": {"name": "f", "max_makespan": 9, "transfer": {
            "max_robots": {"wet_worker": 1}, "delay": 1,
            "delays": [{"from": "a", "to": "b", "type": "wet_worker", "steps": 2},
                       {"from": "a", "to": "b", "type": "wet_worker", "steps": 5}]}},
        "robot_types": {"wet_worker": {"exchangeable": True, "can": ["cut"]}},
        "teams": [{"name": n, "stages": ["cut"], "workspace": {"size": [2, 1],
                                                              "pit_stop": [1, 1]},
                   "robots": [{"name": f"{n}1", "type": "wet_worker", "start": [1, 1]}]}
                  for n in ("a", "b")]}
    with pytest.raises(ScenarioError, match=r"factory.transfer.delays\[1\]: a second delay for "
                                            r"a -> b wet_worker"):
        parse_scenario(document, "f.yaml")
