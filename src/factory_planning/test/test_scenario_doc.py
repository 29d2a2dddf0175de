"""docs/scenario.md agrees with the parser: every YAML block validates (complete files as they
are, `# fragment of PATH` blocks merged into the page's first complete example, `# expect
error:` blocks refused with that message), every key the parser accepts is documented, every
limit quoted with its constant's name has the constant's value, and every default in the
tables is the parser's default."""
from __future__ import annotations

import ast
import copy
import re
from pathlib import Path
from typing import Any, Dict, List, Optional, Tuple

import pytest
import yaml

from factory_planning import limits, scenario as scenario_module
from factory_planning.scenario import ScenarioError, parse_scenario

REPO = Path(__file__).resolve().parents[3]
DOC = REPO / "docs" / "scenario.md"
PARSER = Path(scenario_module.__file__)

BLOCK_RE = re.compile(r"^```yaml\n(.*?)^```", re.S | re.M)
FRAGMENT_RE = re.compile(r"^# fragment of (\S+)")
EXPECT_RE = re.compile(r"^# expect error: (.+)$", re.M)
PATH_PART_RE = re.compile(r"([a-z_]+)|\[(\d+)\]")
# `<number>[ word] (`NAME`)`: a limit quoted with the constant it comes from
CONSTANT_RE = re.compile(r"\(`([A-Z][A-Z_]+)`\)")
LIMIT_RE = re.compile(r"([\d.]+)\s*([A-Za-z]*)\s*\(`([A-Z][A-Z_]+)`\)")
SCALE = {"MiB": 1024 * 1024}


def doc_text() -> str:
    return DOC.read_text(encoding="utf-8")


def yaml_blocks() -> List[Tuple[int, str]]:
    """(line number, text) of every ```yaml block of the page."""
    text = doc_text()
    return [(text.count("\n", 0, m.start()) + 2, m.group(1)) for m in BLOCK_RE.finditer(text)]


def is_complete(document: Any) -> bool:
    return isinstance(document, dict) and {"factory", "robot_types", "teams"} <= set(document)


def base_document() -> Dict[str, Any]:
    """The page's first complete example, which fragments are merged into."""
    for _, text in yaml_blocks():
        document = yaml.safe_load(text)
        if is_complete(document) and not EXPECT_RE.search(text):
            return document
    raise AssertionError(f"{DOC}: no complete example to merge fragments into")


def merged(fragment: Dict[str, Any], path: str) -> Dict[str, Any]:
    """A copy of the base example with the fragment's keys replacing those at `path`."""
    document = copy.deepcopy(base_document())
    target: Any = document
    for key, index in PATH_PART_RE.findall(path):
        target = target[key] if key else target[int(index)]
    assert isinstance(target, dict) and isinstance(fragment, dict), path
    target.update(copy.deepcopy(fragment))
    return document


def block_document(text: str) -> Tuple[Any, Optional[str]]:
    """The document a block stands for, and the path it is a fragment of (None: complete)."""
    loaded = yaml.safe_load(text)
    match = FRAGMENT_RE.match(text)
    if match is None:
        return loaded, None
    return merged(loaded, match.group(1)), match.group(1)


def test_the_page_has_examples_of_every_kind():
    blocks = [text for _, text in yaml_blocks()]
    fragments = [t for t in blocks if FRAGMENT_RE.match(t)]
    assert len(blocks) - len(fragments) >= 2            # the complete and the smallest example
    assert len(fragments) >= 10
    assert any(EXPECT_RE.search(t) for t in blocks)


@pytest.mark.parametrize("line, text", yaml_blocks(), ids=lambda v: str(v) if isinstance(v, int)
                         else "")
def test_every_yaml_block_of_the_page_validates(line, text):
    document, fragment_of = block_document(text)
    where = f"{DOC.name} line {line}" + (f" (fragment of {fragment_of})" if fragment_of else "")
    assert fragment_of or is_complete(document), \
        f"{where}: neither a complete scenario nor marked `# fragment of PATH`"
    expected = EXPECT_RE.search(text)
    if expected:
        with pytest.raises(ScenarioError) as refusal:
            parse_scenario(document, "doc.yaml")
        assert f"doc.yaml: {expected.group(1)}" == str(refusal.value), where
    else:
        try:
            parse_scenario(document, "doc.yaml")
        except ScenarioError as err:
            pytest.fail(f"{where}: the parser refuses it: {err}")


def test_a_fragment_that_breaks_a_rule_is_caught():
    """The merge really reaches the parser: a fragment with a robot on an obstacle fails."""
    document = merged({"robots": [{"name": "w1", "type": "wet_worker", "start": [3, 2]}]},
                      "teams[0]")
    with pytest.raises(ScenarioError, match=r"teams\[0\]\.robots\[0\]\.start: \[3, 2\] is an "
                                            "obstacle cell"):
        parse_scenario(document, "doc.yaml")


def parser_keys() -> set:
    """Every key a scenario may hold: the string arguments of the parser's mapping() calls."""
    tree = ast.parse(PARSER.read_text(encoding="utf-8"))
    keys = set()
    for node in ast.walk(tree):
        if (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)
                and node.func.attr == "mapping"):
            for argument in node.args[2:] + [k.value for k in node.keywords]:
                keys |= {c.value for c in ast.walk(argument)
                         if isinstance(c, ast.Constant) and isinstance(c.value, str)}
    return keys


def test_every_key_the_parser_accepts_is_documented():
    keys = parser_keys()
    assert {"factory", "max_makespan", "delays", "origin", "tag", "collision_scope"} <= keys
    text = doc_text()
    missing = sorted(k for k in keys if f"`{k}`" not in text)
    assert not missing, f"{DOC.name} does not describe the keys {missing}"


def test_every_quoted_limit_has_its_constants_value():
    text = doc_text()
    quoted = LIMIT_RE.findall(text)
    assert len(quoted) == len(CONSTANT_RE.findall(text)), "a constant quoted without its number"
    assert len(quoted) >= 15
    for number, unit, name in quoted:
        owner = limits if hasattr(limits, name) else scenario_module
        assert hasattr(owner, name), f"{DOC.name}: no constant {name}"
        assert float(number) * SCALE.get(unit, 1) == float(getattr(owner, name)), \
            f"{DOC.name}: {number} {unit} ({name}) but {name} = {getattr(owner, name)}"


def documented_defaults() -> Dict[str, Any]:
    """key -> default of every table row whose default column holds a backticked or numeric
    value (rows: | `key` | required | unit | default | ...)."""
    defaults = {}
    for row in re.findall(r"^\| `(\w+)` \| (?:yes|no) \|[^|]*\| ([^|]*) \|", doc_text(), re.M):
        key, default = row[0], row[1].strip()
        value = re.fullmatch(r"`([^`]+)`(?: .*)?|([\d.]+)", default)
        if value:
            defaults[key] = yaml.safe_load(value.group(1) or value.group(2))
    return defaults


def parsed_defaults() -> Dict[str, Any]:
    """The parser's value of each optional key when the smallest document leaves it out."""
    document = {"factory": {"name": "f", "max_makespan": 5},
                "robot_types": {"worker": {"exchangeable": False, "can": ["cut"]}},
                "teams": [{"name": "t", "stages": ["cut"], "feasibility": {},
                           "workspace": {"size": [2, 1], "pit_stop": [1, 1]},
                           "robots": [{"name": "r", "type": "worker", "start": [1, 1]}]}]}
    s = parse_scenario(document)
    worker, team = s.robot_types["worker"], s.teams[0]
    ws, robot, feasibility = team.workspace, team.robots[0], team.feasibility
    return {"step_duration": s.step_duration, "max_robots": s.transfer.max_robots,
            "delay": s.transfer.delay, "delays": list(s.transfer.delays),
            "radius": worker.radius_m, "max_speed": worker.max_speed,
            "max_accel": worker.max_accel, "optimize": list(team.optimize),
            "toys": list(team.toys), "obstacles": list(ws.obstacles),
            "cell_size": ws.cell_size, "origin": list(ws.origin), "tool": robot.tool,
            "hardware": robot.hardware, "moves": feasibility.moves,
            "collisions": feasibility.collisions, "collision_scope": feasibility.collision_scope,
            "boxes": list(feasibility.boxes), "max_replans": feasibility.max_replans}


def test_every_documented_default_is_the_parsers():
    documented, parsed = documented_defaults(), parsed_defaults()
    assert set(parsed) <= set(documented), f"defaults missing in {DOC.name}: " \
                                           f"{sorted(set(parsed) - set(documented))}"
    for key, value in parsed.items():
        assert documented[key] == value, f"{DOC.name}: `{key}` default {documented[key]!r}, " \
                                         f"the parser's {value!r}"
