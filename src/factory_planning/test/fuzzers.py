"""Seeded fuzz harnesses, one per parser and service handler (issue 10).

Each harness generates inputs from real documents (the scenarios of the repository, valid
plans, generated collaboration instances, well-formed requests) by structural mutations of
the decoded document (a value replaced by a hostile one, a key removed or added, an item
repeated, a list grown) and textual mutations of its bytes (hostile fragments inserted, spans
deleted or repeated, bytes flipped, non-UTF-8 bytes, control characters), and judges each
outcome:

- accepted: the input was taken, and its oracle holds (invariants of what was accepted, an
  independent check of an answer, or a verdict known in advance: a plan missing a team must
  be invalid, a renamed collaboration instance must keep its answer, a team's answer must
  match a reference planner's, a refused request must leave the planner untouched);
- refused: the library's input error, with a message of one line;
- crashed: any other exception, or a refusal on more than one line;
- wrong: accepted, but the oracle failed (a silently wrong answer);
- hung: one input took longer than `HANG_S`.

`run(harness, count, seed)` returns a `Tally`; `test_fuzz.py` runs every harness with 10^4
inputs in `make test`, `fuzz_main.py` (`make fuzz`) with 10^6. Everything is seeded: a failing
input is reproduced by its harness, seed and index, and kept as a regression fixture under
tests/fuzz_regressions/.
"""
from __future__ import annotations

import contextlib
import copy
import functools
import io
import json
import math
import random
import signal
import struct
import tempfile
import time
import traceback
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Dict, Iterator, List, Optional, Sequence, Tuple

import yaml

from factory_planning import limits
from factory_planning.scenario import NAME_RE, ScenarioError, Scenario
from scenario_builder import tiny_plan

REPO = Path(__file__).resolve().parents[3]
SCENARIO_FILES = [REPO / "config" / "scenarios" / name for name in
                  ("toy_factory.yaml", "four_teams.yaml", "balanced_no_help.yaml")] + [
    REPO / "tests" / "scenarios" / "tiny_two_teams.yaml"]
TINY = REPO / "tests" / "scenarios" / "tiny_two_teams.yaml"
HANG_S = 10.0           # [s] one input; every accepted input here takes milliseconds

ACCEPTED, REFUSED, CRASHED, WRONG, HUNG = "accepted", "refused", "crashed", "wrong", "hung"


class _Hang(BaseException):
    pass


@dataclass
class Tally:
    harness: str
    tried: int = 0
    accepted: int = 0
    refused: int = 0
    crashed: int = 0
    wrong: int = 0
    hung: int = 0
    seconds: float = 0.0
    failures: List[Dict[str, Any]] = field(default_factory=list)   # the first few, for fixing

    def count(self, outcome: str) -> None:
        self.tried += 1
        setattr(self, outcome, getattr(self, outcome) + 1)

    @property
    def bad(self) -> int:
        return self.crashed + self.wrong + self.hung

    def line(self) -> str:
        return (f"{self.harness:<14} tried {self.tried:>8}  accepted {self.accepted:>8}  "
                f"refused {self.refused:>8}  crashed {self.crashed}  wrong {self.wrong}  "
                f"hung {self.hung}  ({self.seconds:.1f} s)")


class Harness:
    """One parser or handler: `generate(rng)` makes an input, `judge(item)` returns
    (outcome, detail). `setup`/`teardown` bracket a run."""
    name = "?"

    def setup(self) -> None:
        pass

    def teardown(self) -> None:
        pass

    def generate(self, rng: random.Random) -> Any:
        raise NotImplementedError

    def judge(self, item: Any) -> Tuple[str, str]:
        raise NotImplementedError


def run(harness: Harness, count: int, seed: int = 1, keep: int = 5,
        progress: Optional[Callable[[Tally], None]] = None) -> Tally:
    """`count` inputs of `harness` from a generator seeded with (seed, harness name)."""
    rng = random.Random(f"{seed}:{harness.name}")
    tally = Tally(harness.name)
    started = time.perf_counter()

    def expired(_signum: int, _frame: Any) -> None:
        raise _Hang()

    previous = signal.signal(signal.SIGALRM, expired)
    harness.setup()
    try:
        for index in range(count):
            item = harness.generate(rng)
            began = time.perf_counter()
            signal.setitimer(signal.ITIMER_REAL, 3 * HANG_S)
            try:
                with contextlib.redirect_stderr(io.StringIO()):      # library warnings
                    outcome, detail = harness.judge(item)
            except _Hang:
                outcome, detail = HUNG, f"interrupted after {3 * HANG_S:g} s"
            except Exception as err:  # noqa: BLE001 - exactly what a fuzzer is looking for
                outcome = CRASHED
                detail = f"{type(err).__name__}: {err}"[:300] + " | " + \
                    traceback.format_exc().strip().splitlines()[-3][:200]
            finally:
                signal.setitimer(signal.ITIMER_REAL, 0)
            if outcome != HUNG and time.perf_counter() - began > HANG_S:
                outcome, detail = HUNG, f"took {time.perf_counter() - began:.1f} s"
            tally.count(outcome)
            if outcome in (CRASHED, WRONG, HUNG) and len(tally.failures) < keep:
                tally.failures.append({"index": index, "outcome": outcome, "detail": detail,
                                       "input": _show(item)})
            if progress and (index + 1) % 10_000 == 0:
                tally.seconds = time.perf_counter() - started
                progress(tally)
    finally:
        harness.teardown()
        signal.signal(signal.SIGALRM, previous)
    tally.seconds = time.perf_counter() - started
    return tally


def _show(item: Any) -> str:
    if isinstance(item, (bytes, bytearray)):
        return repr(bytes(item[:2000]))
    return repr(item)[:2000]


def one_line_refusal(err: BaseException, prefix: str = "") -> Tuple[str, str]:
    text = str(err)
    if "\n" in text or "\r" in text or not text or len(text) > 700:
        return CRASHED, f"refusal not on one line: {text[:300]!r}"
    if prefix and not text.startswith(prefix):
        return CRASHED, f"refusal does not name the source {prefix!r}: {text[:200]!r}"
    return REFUSED, text


# -- mutations ----------------------------------------------------------------------------------

def _deep(depth: int) -> Any:
    value: Any = 1
    for _ in range(depth):
        value = [value]
    return value


HOSTILE_VALUES: Tuple[Any, ...] = (
    None, True, False, 0, -1, 1, 2, 3, 7, 2 ** 31 - 1, 2 ** 31, 2 ** 32 + 12, 2 ** 63,
    10 ** 17, -10 ** 17, 10 ** 40, 0.5, -0.0, 1e308, 1e-300, float("nan"), float("inf"),
    float("-inf"), "", " ", "x" * 70, "a\nb", "\x00", "\u00b2", "team1\n:- #true.",
    "borrowed:wet_worker:1", "borrowed:wet_worker:\u00b2", "none", "charge", "makespan", "move",
    "wet_worker", "team1", "t1", "w1", "cut", "\u2028", "\udcff", [], {}, [1], [1, 2], [[1, 2]],
    [1, 2, 3], [0, 0], [-1, 1], {"a": 1}, ["x", "y"], [None], _deep(25), list(range(300)),
    [[1, 1]] * 300, {"name": "x"},
)

HOSTILE_TEXT: Tuple[bytes, ...] = (
    b"\xff", b"\xfe\xff", b"\xc3", b"\xed\xa0\x80", b"\x00", b"\x07", b"\x1b[31m", b"9" * 5000,
    b"-" + b"9" * 30, b"[" * 300, b"{" * 300, b"]", b"}", b"*alias", b"&a [1]", b"<<: *a",
    b"!!python/object/apply:os.system ['true']", b"!!binary AAAA", b"!!set {a, b}", b"{", b":",
    b": :", b"- ", b"\t", b"\r", b"\r\n", "\u2028".encode(), "\ufeff".encode(), b"1e999",
    b"NaN", b"-Infinity", b".nan", b".inf", b"0x1F", b"0o17", b"1_000", b"1:20:30",
    b"2001-13-45", b"~", b"'", b'"', b"\\", b"\\u0000", b'"\\ud800"', b"#", b"---", b"...",
    b"%YAML 1.1", b"? [1]", b"null", b"true", b"[]", b"{}", b"18446744073709551617",
)


def _paths(document: Any, prefix: Tuple[Any, ...] = (), limit: int = 4000
           ) -> List[Tuple[Any, ...]]:
    """Paths to every node (depth first, at most `limit`)."""
    found: List[Tuple[Any, ...]] = [prefix]
    stack = [(document, prefix)]
    while stack and len(found) < limit:
        node, path = stack.pop()
        children = (list(node.items()) if isinstance(node, dict)
                    else list(enumerate(node)) if isinstance(node, list) else [])
        for key, child in children:
            found.append(path + (key,))
            stack.append((child, path + (key,)))
    return found


def _get(document: Any, path: Sequence[Any]) -> Any:
    for key in path:
        document = document[key]
    return document


def _set(document: Any, path: Sequence[Any], value: Any) -> Any:
    if not path:
        return value
    _get(document, path[:-1])[path[-1]] = value
    return document


def hostile_value(rng: random.Random, document: Any) -> Any:
    roll = rng.random()
    if roll < 0.6:
        return copy.deepcopy(rng.choice(HOSTILE_VALUES))
    if roll < 0.85:          # another node of the same document: plausible but misplaced
        return copy.deepcopy(_get(document, rng.choice(_paths(document))))
    return rng.randint(-3, 40)


def mutate_document(rng: random.Random, document: Any, rounds: int = 0) -> Any:
    """1-3 structural changes of a decoded document (a deep copy is changed)."""
    document = copy.deepcopy(document)
    for _ in range(rounds or rng.randint(1, 3)):
        paths = _paths(document)
        path = rng.choice(paths)
        node = _get(document, path)
        action = rng.random()
        if action < 0.45:
            document = _set(document, path, hostile_value(rng, document))
        elif action < 0.6 and path:
            parent = _get(document, path[:-1])
            del parent[path[-1]]
        elif action < 0.7 and isinstance(node, dict):
            node[rng.choice(["extra", "name", "x\ny", "", "1"])] = hostile_value(rng, document)
        elif action < 0.8 and isinstance(node, list) and node:
            node.extend(copy.deepcopy(rng.choice(node)) for _ in range(rng.choice((1, 2, 500))))
        elif action < 0.88 and isinstance(node, list) and len(node) > 1:
            rng.shuffle(node)
        elif action < 0.94:
            document = _set(document, path, [node])
        else:
            document = _set(document, path, {"wrapped": node})
    return document


def mutate_bytes(rng: random.Random, data: bytes) -> bytes:
    """1-3 textual changes of a document's bytes."""
    data = bytearray(data)
    for _ in range(rng.randint(1, 3)):
        if not data:
            data.extend(rng.choice(HOSTILE_TEXT))
            continue
        at = rng.randrange(len(data))
        action = rng.random()
        if action < 0.45:
            data[at:at] = rng.choice(HOSTILE_TEXT)
        elif action < 0.6:
            del data[at:at + rng.randint(1, 40)]
        elif action < 0.7:
            span = bytes(data[at:at + rng.randint(1, 60)])
            data[at:at] = span * rng.choice((1, 2, 50))
        elif action < 0.85:
            data[at] = rng.randrange(256)
        elif action < 0.93:
            del data[at:]
        else:
            data[at:at] = bytes(rng.randrange(256) for _ in range(rng.randint(1, 8)))
    return bytes(data)


def plausible_change(rng: random.Random, document: Any) -> Any:
    """One small change that often keeps a document valid: a number nudged, a value swapped
    for another of the document, an item dropped or repeated once."""
    document = copy.deepcopy(document)
    paths = [p for p in _paths(document) if p]
    if not paths:
        return document
    path = rng.choice(paths)
    node = _get(document, path)
    parent = _get(document, path[:-1])
    roll = rng.random()
    if isinstance(node, bool):
        parent[path[-1]] = not node
    elif isinstance(node, int) and roll < 0.7:
        parent[path[-1]] = max(0, node + rng.choice((-2, -1, 1, 2, 5)))
    elif isinstance(node, float) and roll < 0.7:
        parent[path[-1]] = node * rng.choice((0.5, 2.0))
    elif isinstance(parent, list) and roll < 0.85 and len(parent) > 1:
        del parent[path[-1]]
    elif isinstance(parent, list):
        parent.append(copy.deepcopy(node))
    else:
        same = [p for p in paths if type(_get(document, p)) is type(node)]
        parent[path[-1]] = copy.deepcopy(_get(document, rng.choice(same)))
    return document


_Dumper = getattr(yaml, "CSafeDumper", yaml.SafeDumper)
_Loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def dump_yaml(document: Any, flow: bool = False) -> bytes:
    """YAML bytes of a document; a lone surrogate becomes an undecodable byte (as in a file
    with broken UTF-8), through the Python emitter, since libyaml's refuses surrogates."""
    try:
        text = yaml.dump(document, Dumper=_Dumper, sort_keys=False, default_flow_style=flow,
                         allow_unicode=True)
    except UnicodeEncodeError:
        text = yaml.dump(document, Dumper=yaml.SafeDumper, sort_keys=False,
                         default_flow_style=flow, allow_unicode=True)
    return text.encode("utf-8", "surrogateescape")


def mutate_yaml(rng: random.Random, document: Any, text: Optional[bytes] = None) -> bytes:
    """A mutant of a YAML document (`text`: its dump, for textual mutations)."""
    roll = rng.random()
    if roll < 0.3:
        return dump_yaml(plausible_change(rng, document))
    if roll < 0.6:
        return dump_yaml(mutate_document(rng, document), flow=rng.random() < 0.5)
    if roll < 0.85:
        return mutate_bytes(rng, text if text is not None else dump_yaml(document))
    return mutate_bytes(rng, dump_yaml(mutate_document(rng, document)))


def mutate_json(rng: random.Random, document: Any) -> bytes:
    roll = rng.random()
    if roll < 0.3:
        return json.dumps(plausible_change(rng, document)).encode()
    if roll < 0.6:
        return json.dumps(mutate_document(rng, document)).encode("utf-8", "surrogateescape")
    if roll < 0.85:
        return mutate_bytes(rng, json.dumps(document).encode())
    return mutate_bytes(rng, json.dumps(mutate_document(rng, document)).encode(
        "utf-8", "surrogateescape"))


# -- scenario loader ----------------------------------------------------------------------------

def scenario_invariants(scenario: Scenario) -> Optional[str]:
    """What an accepted scenario must satisfy; the first broken one, or None."""
    def name_ok(value: Any) -> bool:
        return isinstance(value, str) and len(value) <= limits.MAX_NAME_LENGTH and \
            NAME_RE.match(value) is not None

    def finite(*values: float) -> bool:
        return all(isinstance(v, float) and math.isfinite(v) for v in values)

    if not name_ok(scenario.name) or not 1 <= scenario.max_makespan <= limits.MAX_MAKESPAN:
        return "factory name or max_makespan"
    if not finite(scenario.step_duration) or scenario.step_duration <= 0:
        return "step_duration"
    if not 1 <= len(scenario.teams) <= limits.MAX_TEAMS:
        return "team count"
    robots = [r.name for t in scenario.teams for r in t.robots]
    if len(robots) != len(set(robots)) or len({t.name for t in scenario.teams}) != \
            len(scenario.teams):
        return "duplicate robot or team names"
    for name, rt in scenario.robot_types.items():
        if not name_ok(name) or not finite(rt.radius_m, rt.max_speed, rt.max_accel):
            return f"robot type {name!r}"
    for x, m in scenario.transfer.max_robots.items():
        if x not in scenario.robot_types or not 0 <= m <= limits.MAX_TRANSFER_ROBOTS:
            return "transfer bounds"
    for team in scenario.teams:
        ws = team.workspace
        if not name_ok(team.name) or not all(name_ok(s) for s in team.stages):
            return f"team {team.name!r} names"
        if not (1 <= ws.width <= limits.MAX_GRID_SIDE and 1 <= ws.height <= limits.MAX_GRID_SIDE):
            return "grid size"
        if not finite(ws.cell_size, *ws.origin) or ws.cell_size <= 0:
            return "cell size or origin"
        if not all(ws.inside(c) for c in ws.obstacles) or ws.pit_stop in ws.obstacles:
            return "obstacles or pit stop"
        for robot in team.robots:
            if not name_ok(robot.name) or not ws.free(robot.start):
                return f"robot {robot.name!r}"
            if robot.type not in scenario.robot_types:
                return f"robot {robot.name!r} type"
        for toy in team.toys:
            if not name_ok(toy.id) or not 1 <= toy.slot <= ws.width or \
                    ws.line_cell(toy.slot) in ws.obstacles:
                return f"toy {toy.id!r}"
    return None


class ScenarioHarness(Harness):
    """`parse_scenario_bytes`: the scenario loader from the bytes of a file."""
    name = "scenario"

    def setup(self) -> None:
        self.bases = [(yaml.safe_load(path.read_text()), path.read_bytes())
                      for path in SCENARIO_FILES]
        self.accepted_seen = 0

    def generate(self, rng: random.Random) -> bytes:
        document, text = rng.choice(self.bases)
        return mutate_yaml(rng, document, text)

    def judge(self, data: bytes) -> Tuple[str, str]:
        from factory_planning.mediator import PublicFactory
        from factory_planning.scenario import parse_scenario_bytes, public_view, team_view
        try:
            scenario = parse_scenario_bytes(data, "fuzz.yaml")
        except ScenarioError as err:
            return one_line_refusal(err, "fuzz.yaml")
        broken = scenario_invariants(scenario)
        if broken:
            return WRONG, f"accepted a scenario with a bad {broken}"
        self.accepted_seen += 1
        if self.accepted_seen % 5 == 0:          # the views are valid documents too
            from factory_planning.scenario import parse_scenario
            for team in scenario.team_names:
                parse_scenario(yaml.load(dump_yaml(team_view(scenario, team)),
                                         Loader=_Loader), f"{team} share")
            PublicFactory.from_view(yaml.load(dump_yaml(public_view(scenario)), Loader=_Loader))
        return ACCEPTED, scenario.name


# -- plan validator -----------------------------------------------------------------------------

def tiny_plans() -> List[Dict[str, Any]]:
    """Valid global plans of tiny_two_teams: hand-made without a transfer, and the mediator's
    with one (real planners, assembled)."""
    from factory_planning.assembly import assemble
    from factory_planning.mediator import Assignment, Mediator, PublicFactory
    from factory_planning.plan_io import team_plan_to_json
    from factory_planning.scenario import load_scenario, public_view
    from factory_planning.team_planner import TeamPlanner
    scenario = load_scenario(str(TINY))

    class Client:
        def __init__(self, team: str):
            self.name = team
            self.planner = TeamPlanner(scenario, team)
            self.plan: Optional[Dict[str, Any]] = None

        def answer_batch(self, queries: Sequence[Any]) -> List[bool]:
            return self.planner.answer_batch(queries)

        def assign(self, commitments: Sequence[Any], horizon: int) -> Assignment:
            plan = self.planner.plan(commitments, horizon=horizon)
            self.plan = team_plan_to_json(plan)
            return Assignment(plan.makespan, plan.optimal)

    clients = [Client(t) for t in scenario.team_names]
    mediator = Mediator(PublicFactory.from_view(public_view(scenario)), clients)
    try:
        summary = mediator.assign_all(mediator.coordinate())
    finally:
        mediator.close()
    with_transfer = assemble(summary, {c.name: c.plan for c in clients})
    return [tiny_plan(), with_transfer]


def known_verdict(rng: random.Random, plan: Dict[str, Any], max_makespan: int
                  ) -> Tuple[Dict[str, Any], str]:
    """A mutation of a valid plan whose verdict is known: ('valid' | 'invalid' | rule)."""
    plan = copy.deepcopy(plan)
    teams = list(plan["teams"])
    team = rng.choice(teams)
    actions = plan["teams"][team]["actions"]
    roll = rng.randrange(9)
    if roll == 0:
        del plan["teams"][team]
        return plan, "team-missing"
    if roll == 1:
        late = max_makespan + rng.choice((1, 2, 50, 10 ** 6))
        plan["teams"][team]["makespan"] = late
        plan["makespan"] = late
        return plan, "makespan-limit"
    if roll == 2:
        plan["makespan"] += rng.choice((-1, 1, 2, 10 ** 9)) if plan["makespan"] else 1
        return plan, "makespan-global"
    if roll == 3:
        plan["scenario"] = rng.choice(("toy_factory", "tiny", "other_factory"))
        return plan, "scenario-name"
    if roll == 4:
        processes = [i for i, a in enumerate(actions) if a["action"] == "process"]
        del actions[rng.choice(processes)]
        return plan, "invalid"
    if roll == 5 and actions:
        actions.append(dict(rng.choice(actions)))          # a robot acts twice in one step
        return plan, "invalid"
    if roll == 6:
        rng.shuffle(actions)
        return plan, "valid"
    if roll == 7:
        plan["notes"] = "anything"
        plan.setdefault("stats", {})["fuzz"] = rng.random()
        return plan, "valid"
    moves = [a for a in actions if a["action"] == "move"]
    if moves:
        move = rng.choice(moves)
        move["to"] = [move["to"][0] + 2, move["to"][1]]        # two cells away
        return plan, "invalid"
    return plan, "valid"


class PlanHarness(Harness):
    """`load_plan_bytes` + `validate_plan` against tiny_two_teams (what `cogfactory validate`
    does)."""
    name = "plan"

    def setup(self) -> None:
        from factory_planning.scenario import load_scenario
        self.scenario = load_scenario(str(TINY))
        self.plans = tiny_plans()

    def generate(self, rng: random.Random) -> Tuple[bytes, Optional[str]]:
        base = rng.choice(self.plans)
        if rng.random() < 0.3:
            plan, verdict = known_verdict(rng, base, self.scenario.max_makespan)
            return json.dumps(plan).encode(), verdict
        return mutate_json(rng, base), None

    def judge(self, item: Tuple[bytes, Optional[str]]) -> Tuple[str, str]:
        from factory_planning.plan_io import load_plan_bytes
        from factory_planning.plan_schema import PlanFormatError
        from factory_planning.validator import validate_plan
        data, verdict = item
        try:
            violations = validate_plan(self.scenario, load_plan_bytes(data, "fuzz.json"))
        except PlanFormatError as err:
            if verdict is not None:
                return WRONG, f"a plan with verdict {verdict} was refused as malformed: {err}"
            return one_line_refusal(err)
        for v in violations[:1]:
            if "\n" in str(v):
                return CRASHED, f"violation not on one line: {str(v)[:200]!r}"
        if verdict == "valid" and violations:
            return WRONG, f"a valid plan was judged invalid: {violations[0]}"
        if verdict not in (None, "valid") and not violations:
            return WRONG, f"a plan that must fail ({verdict}) was judged valid"
        if verdict not in (None, "valid", "invalid") and violations[0].rule != verdict:
            return WRONG, f"expected {verdict} first, found {violations[0]}"
        return ACCEPTED, str(violations[0]) if violations else "valid"


# -- collaboration instances ------------------------------------------------------------------

class CollaborationHarness(Harness):
    """`instance_from_bytes` + `solve` (what `cogfactory collaborate` does); accepted answers
    are checked by the independent `check_collaboration`, and every 8th accepted instance is
    renamed with hostile names, which must not change the answer."""
    name = "collaboration"

    def setup(self) -> None:
        from factory_planning.bench.generators import generate_instance
        self.bases = [generate_instance(teams, types, bound, seed, horizon=12).to_dict()
                      for seed, (teams, types, bound) in enumerate(
                          [(2, 1, 1), (3, 1, 2), (3, 2, 2), (4, 2, 1), (2, 2, 2)])]
        self.bases.append({"types": ["wet_worker"], "max_robots": {"wet_worker": 1},
                           "horizon": 12, "delay": [["team1", "team2", "wet_worker", 2]],
                           "lend_earliest": [["team1", 1, "wet_worker", 3]],
                           "borrow_latest": [["team2", 1, "wet_worker", 6]],
                           "teams": ["team1", "team2"]})
        self.accepted_seen = 0

    def generate(self, rng: random.Random) -> bytes:
        return mutate_json(rng, rng.choice(self.bases))

    def judge(self, data: bytes) -> Tuple[str, str]:
        from factory_planning.collaboration import (CollaborationInputError, instance_from_dict,
                                                    instance_from_bytes, solve)
        from factory_planning.collaboration_check import check_collaboration
        try:
            instance = instance_from_bytes(data, "fuzz.json")
        except CollaborationInputError as err:
            return one_line_refusal(err, "fuzz.json")
        result = solve(instance)
        if result.exists:
            errors = check_collaboration(instance, result.f)
            if errors:
                return WRONG, f"the solver's collaboration fails Definition 1: {errors[0]}"
        self.accepted_seen += 1
        if self.accepted_seen % 8 == 0:
            renamed = _renamed(instance.to_dict())
            again = solve(instance_from_dict(renamed))
            if again.exists != result.exists:
                return WRONG, "renaming teams and types changed the answer"
        return ACCEPTED, f"exists={result.exists}"


def _renamed(data: Dict[str, Any]) -> Dict[str, Any]:
    """Every team and type replaced by a hostile but distinct name (program text, newlines)."""
    teams: Dict[Any, str] = {}
    types: Dict[Any, str] = {}

    def team(name: Any) -> str:
        return teams.setdefault(name, f"t{len(teams)}\n:- #true. %")

    def kind(name: Any) -> str:
        return types.setdefault(name, f"x{len(types)}\").\n#false")

    out = {"types": [kind(x) for x in data["types"]],
           "max_robots": {kind(x): data["max_robots"][str(x)] for x in data["types"]},
           "horizon": data["horizon"],
           "delay": [[team(i), team(j), kind(x), t] for i, j, x, t in data["delay"]],
           "lend_earliest": [[team(i), m, kind(x), s] for i, m, x, s in data["lend_earliest"]],
           "borrow_latest": [[team(j), m, kind(x), s] for j, m, x, s in data["borrow_latest"]]}
    if "teams" in data:
        out["teams"] = [team(t) for t in data["teams"]]
    return out


# -- the mediator's public parameters ---------------------------------------------------------

class PublicViewHarness(Harness):
    """The mediator's `~public_yaml` parameter: `load_yaml` + `PublicFactory.from_view`."""
    name = "public_view"

    def setup(self) -> None:
        from factory_planning.scenario import load_scenario, public_view
        self.bases = [public_view(load_scenario(str(p))) for p in SCENARIO_FILES]

    def generate(self, rng: random.Random) -> bytes:
        return mutate_yaml(rng, rng.choice(self.bases))

    def judge(self, data: bytes) -> Tuple[str, str]:
        from factory_planning.inputs import InputError, decode_utf8, load_yaml
        from factory_planning.mediator import MediatorError, PublicFactory
        try:
            factory = PublicFactory.from_view(load_yaml(decode_utf8(data, "~public_yaml"),
                                                        "~public_yaml"))
        except (InputError, MediatorError) as err:
            return one_line_refusal(err)
        if not all(NAME_RE.match(t) for t in factory.teams) or not (
                1 <= factory.max_makespan <= limits.MAX_MAKESPAN):
            return WRONG, "accepted public parameters with a bad team name or horizon"
        return ACCEPTED, factory.name


# -- cogfactory's arguments -----------------------------------------------------------------

class _Accepted(BaseException):
    """Raised by stand-ins for the expensive part of a command once its input was checked
    (a BaseException, so that the CLI's handler of unexpected errors lets it through)."""


class CliHarness(Harness):
    """`cogfactory` argument parsing and every check a command makes before its work; the work
    itself (planning, benchmarks) is replaced by a stand-in that records acceptance."""
    name = "cli"

    def setup(self) -> None:
        from factory_planning.commands import bench, plan, plan_team
        self.folder = tempfile.TemporaryDirectory(prefix="fuzz_cli_")
        root = Path(self.folder.name)
        (root / "bad.yaml").write_bytes(b"factory: {name: \xff}\n")
        (root / "plan.json").write_text(json.dumps(tiny_plans()[0]))
        (root / "bad.json").write_text('{"teams": {"busy": {"makespan": NaN}}}')
        (root / "instance.json").write_text(json.dumps(
            {"types": ["w"], "max_robots": {"w": 1}, "horizon": 6, "delay": [["a", "b", "w", 1]],
             "lend_earliest": [["a", 1, "w", 1]], "borrow_latest": [["b", 1, "w", 4]]}))
        (root / "dir").mkdir()
        self.files = [str(TINY), str(SCENARIO_FILES[0]), str(root / "bad.yaml"),
                      str(root / "missing.yaml"), str(root / "dir"), "/dev/null",
                      str(root / "plan.json"), str(root / "bad.json"),
                      str(root / "instance.json"), "", "-", "\udcff.yaml"]
        self.outs = [str(root / "out.json"), str(root / "no" / "such" / "out.json"),
                     str(root / "dir"), "/proc/forbidden.json", "out\n.json"]
        self.saved = (plan_team.TeamPlanner, plan.global_plan, dict(bench.RUNNERS))

        def accept(*_args: Any, **_kwargs: Any) -> Any:
            raise _Accepted()
        plan_team.TeamPlanner = accept
        plan.global_plan = accept
        for kind in bench.RUNNERS:
            bench.RUNNERS[kind] = accept

    def teardown(self) -> None:
        from factory_planning.commands import bench, plan, plan_team
        plan_team.TeamPlanner, plan.global_plan = self.saved[0], self.saved[1]
        bench.RUNNERS.clear()
        bench.RUNNERS.update(self.saved[2])
        self.folder.cleanup()

    def word(self, rng: random.Random) -> str:
        roll = rng.random()
        if roll < 0.3:
            return rng.choice(["wet_worker:1:3", "wet_worker:2:30", "dry_worker:1:0",
                               "wet_worker:99:3", "wet_worker:\u00b2:3", "wet_worker:99999999999:3",
                               "[wet]:1:3", "wet_worker:1", "charger:1:2", "::", "a:b:c",
                               "wet_worker:1:3:4", "WET:1:3", "wet_worker:0:3"])
        if roll < 0.55:
            return rng.choice(["1", "2", "0", "-1", "64", "65", "1e3", "nan", "inf", "2.5",
                               "60", "0.0", "86401", "\u00b2", "0x10", "99999999999999", " 1"])
        if roll < 0.7:
            return rng.choice(["team1", "team2", "busy", "idle", "nobody", "", "a\nb",
                               "x" * 200, "\udcff"])
        if roll < 0.85:
            return rng.choice(self.files + self.outs)
        return rng.choice(["actions", "fuel", "makespan", "beauty", "table1", "scale", "all",
                           "8x3:9", "--", "-h", "--nope", "--jobs", "--out"])

    def generate(self, rng: random.Random) -> List[str]:
        command = rng.choice(["plan-team", "plan-team", "plan", "validate", "check-scenario",
                              "view", "collaborate", "bench", "nonsense"])
        argv = [command]
        if command == "plan-team":
            argv += [rng.choice(self.files[:4]), rng.choice(["busy", "idle", "team1", "x"])]
            for _ in range(rng.randint(0, 4)):
                option = rng.choice(["--lend", "--borrow", "--jobs", "--timeout", "--optimize",
                                     "--out"])
                argv += [option, self.word(rng)]
        elif command == "plan":
            argv += [rng.choice(self.files[:4])]
            for _ in range(rng.randint(0, 3)):
                argv += [rng.choice(["--jobs", "--out", "--gantt", "--optimize"]),
                         self.word(rng)]
        elif command == "validate":
            argv += [rng.choice(self.files), rng.choice(self.files)]
        elif command in ("check-scenario", "collaborate"):
            argv += [rng.choice(self.files)]
        elif command == "view":
            argv += [rng.choice(self.files)] + rng.choice(
                [["--public"], ["--team", self.word(rng)], [], ["--public", "--team", "busy"]])
        elif command == "bench":
            argv += [self.word(rng)] + rng.choice([[], ["--jobs", self.word(rng)],
                                                   ["--family", self.word(rng)]])
        if rng.random() < 0.2:
            argv.insert(rng.randrange(len(argv) + 1), self.word(rng))
        return argv

    def judge(self, argv: List[str]) -> Tuple[str, str]:
        from factory_planning import cli
        out, err = io.StringIO(), io.StringIO()
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                code = cli.main(argv)
            except _Accepted:
                return ACCEPTED, "checked, then handed to the work"
        text = err.getvalue().strip()
        if code in (0, 1, 3):
            return ACCEPTED, f"exit {code}"
        if code == 2:
            lines = text.splitlines()
            if len(lines) != 1 or not lines[0].startswith("cogfactory"):
                return CRASHED, f"exit 2 without one line: {text[:300]!r}"
            return REFUSED, lines[0]
        return CRASHED, f"exit {code}: {text[:300]!r}"


# -- team planner service handlers ----------------------------------------------------------

class ServiceHarness(Harness):
    """The team_planner node's requests (factory_msgs messages with hostile fields) through
    `ros.convert` and `TeamPlannerHost.handle_*`. Answers must match a reference planner's,
    plans must validate under their commitments, and a refused request must leave the host's
    state (planner, commitments, perceived obstacles, published plan) untouched."""
    name = "services"

    def __init__(self, team: str = "idle"):
        self.team = team

    def setup(self) -> None:
        from factory_planning.scenario import load_scenario, parse_scenario_text, team_view
        from factory_planning.team_host import TeamPlannerHost
        from factory_planning.team_planner import TeamPlanner
        full = load_scenario(str(TINY))
        self.share = parse_scenario_text(yaml.safe_dump(team_view(full, self.team)), "share")
        self.host = TeamPlannerHost(self.share, optimize_timeout_s=20.0)
        self.reference = TeamPlanner(self.share, self.team)
        self.k = self.share.max_makespan
        self.answers: Dict[Any, bool] = {}

    def teardown(self) -> None:
        self.host.close()
        self.reference.close()

    def number(self, rng: random.Random, low: int, high: int) -> int:
        if rng.random() < 0.75:
            return rng.randint(low, high)
        return rng.choice((-1, 0, high + 1, 2 ** 31 - 1, -2 ** 31, 10 ** 9, 99))

    def text(self, rng: random.Random, plausible: Sequence[str]) -> str:
        if rng.random() < 0.8:
            return rng.choice(plausible)
        return rng.choice(["", "x" * 300, "a\nb", "\x00", "\u00b2", "borrowed:wet_worker:1",
                           "charger", "none", "team1\n:- #true."])

    def generate(self, rng: random.Random) -> Tuple[str, Any]:
        from factory_msgs.msg import Cell, Commitment, Query, RobotState
        from factory_msgs.srv import ReplanRequest
        kind = rng.choice(["query"] * 6 + ["assign"] * 2 + ["replan"] * 2 + ["obstacles"])
        if kind == "query":
            # one batch in five is a re-coordination's: from a step s, with kept commitments
            since = self.number(rng, 1, self.k) if rng.random() < 0.2 else 0
            queries = [Query(kind=rng.choice((1, 1, 2, 3, 0, 4, 255)),
                             horizon=self.number(rng, 0, self.k),
                             robot_type=self.text(rng, ["wet_worker"]),
                             count=self.number(rng, 1, 2), step=self.number(rng, 0, self.k),
                             from_step=since if rng.random() < 0.9 else self.number(rng, 0,
                                                                                    self.k))
                       for _ in range(rng.randint(0, 4))]
            kept = [Commitment(kind=self.text(rng, ["borrow", "lend"]),
                               robot_type=self.text(rng, ["wet_worker"]),
                               count=self.number(rng, 1, 1), step=self.number(rng, 0, self.k))
                    for _ in range(rng.choice((0, 0, 0, 1)) if since else 0)]
            return kind, (queries, kept)
        if kind == "assign":
            commitments = [Commitment(kind=self.text(rng, ["lend", "borrow"]),
                                      robot_type=self.text(rng, ["wet_worker"]),
                                      count=self.number(rng, 1, 1),
                                      step=self.number(rng, 0, self.k))
                           for _ in range(rng.choice((0, 0, 1, 1, 2)))]
            return kind, (commitments, self.number(rng, 0, self.k),
                          self.text(rng, ["", "", "actions", "early", "makespan", "beauty"]))
        if kind == "replan":
            robots = [RobotState(robot=self.text(rng, [r.name for r in
                                                       self.share.teams[0].robots]),
                                 cell=Cell(x=self.number(rng, 1, 3), y=self.number(rng, 1, 2)),
                                 tool=self.text(rng, ["none", "", "paint", "cut"]),
                                 battery=rng.choice((-1, -1, -1, 0, 5, 2 ** 31 - 1, -7)))
                      for _ in range(rng.randint(0, 3))]
            return kind, ReplanRequest(
                from_step=self.number(rng, 0, self.k), robots=robots,
                done=[self.text(rng, ["i1:paint", "i1:cut", "x:paint", "i1"])
                      for _ in range(rng.randint(0, 2))],
                extra_obstacles=[Cell(x=self.number(rng, 1, 3), y=self.number(rng, 1, 2))
                                 for _ in range(rng.choice((0, 0, 1, 6)))])
        cells = [(self.number(rng, 1, 3), self.number(rng, 1, 2))
                 for _ in range(rng.choice((0, 1, 2, 7)))]
        return kind, cells

    def state(self) -> Tuple[Any, ...]:
        return (id(self.host.planner), tuple(self.host.commitments), self.host.perceived,
                self.host.published)

    def judge(self, item: Tuple[str, Any]) -> Tuple[str, str]:
        from factory_planning.ros.convert import (MessageError, commitments_from_msgs,
                                                  optional_text, queries_from_msgs,
                                                  replan_request)
        from factory_planning.team_host import RequestError
        from factory_planning.validator import validate_team_plan
        kind, request = item
        before = self.state()
        try:
            if kind == "query":
                queries = queries_from_msgs(request[0])
                answers, error = self.host.handle_query(queries,
                                                        commitments_from_msgs(request[1]))
                if error:
                    return self._refused(error, before)
                if self.host.perceived:
                    return ACCEPTED, "answered (obstacles perceived: not compared)"
                if any(q.from_step for q in queries):
                    # from the team's state at s: the reference planner has no such state
                    return ACCEPTED, f"{len(answers)} answers from step {queries[0].from_step}"
                for query, answer in zip(queries, answers):
                    if query not in self.answers:
                        self.answers[query] = self.reference.answer(query)
                    if answer != self.answers[query]:
                        return WRONG, f"{query}: answered {answer}, the reference says " \
                                      f"{self.answers[query]}"
                return ACCEPTED, f"{len(answers)} answers"
            if kind == "assign":
                commitments_msg, horizon, optimize = request
                commitments = commitments_from_msgs(commitments_msg)
                reply = self.host.handle_assign(commitments, horizon=horizon or None,
                                                optimize=optional_text(optimize, "optimize"))
            elif kind == "replan":
                reply = self.host.handle_replan(*replan_request(request))
            else:
                try:
                    self.host.handle_obstacles(request)
                except RequestError as err:
                    return self._refused(str(err), before)
                self.host.handle_obstacles([])       # back to the scenario's obstacles
                return ACCEPTED, "obstacles"
        except MessageError as err:
            return self._refused(str(err), before)
        if not reply.ok:
            return self._refused(reply.error, before)
        from factory_planning.plan_io import team_plan_to_json
        entry = team_plan_to_json(reply.plan)
        if kind == "assign":
            found = validate_team_plan(self.share, self.team, entry, self.host.commitments)
            if found:
                return WRONG, f"an assigned plan fails validation: {found[0]}"
        if reply.plan.makespan > self.k:
            return WRONG, f"a plan of makespan {reply.plan.makespan} beyond {self.k}"
        return ACCEPTED, f"{kind} ok, makespan {reply.plan.makespan}"

    def _refused(self, error: str, before: Tuple[Any, ...]) -> Tuple[str, str]:
        if self.state() != before:
            return WRONG, f"a refused request changed the planner's state ({error[:120]})"
        if "internal error" in error:
            return CRASHED, error
        return one_line_refusal(Exception(error))


# -- the mediator's run-time relay --------------------------------------------------------------

class RelayHarness(Harness):
    """`TransferRelay.route` with hostile transfer_out events: never more robots routed to a
    transfer than it carries, a repeated event always routed the same way."""
    name = "relay"

    def setup(self) -> None:
        self.transfers = [
            {"from": "t2", "to": "t1", "type": "wet", "count": 2, "lend_step": 1,
             "arrive_step": 3},
            {"from": "t2", "to": "t4", "type": "wet", "count": 1, "lend_step": 1,
             "arrive_step": 2},
            {"from": "t3", "to": "t1", "type": "dry", "count": 1, "lend_step": 4,
             "arrive_step": 6}]

    def generate(self, rng: random.Random) -> List[Tuple[Any, Any, Any]]:
        names = ["t2", "t3", "t1", "", "t2\n", "x" * 200, "\udcff"]
        robots = ["r1", "r2", "r3", "r4", "", "r\x00", "borrowed:wet:1"]
        return [(rng.choice(names), rng.choice((1, 4, 0, -1, 2 ** 31 - 1, True)),
                 rng.choice(robots)) for _ in range(rng.randint(1, 8))]

    def judge(self, events: List[Tuple[Any, Any, Any]]) -> Tuple[str, str]:
        from factory_planning.mediator import TransferRelay
        relay = TransferRelay(self.transfers)
        seen: Dict[Tuple[Any, ...], Any] = {}
        routed = 0
        for event in events:
            route = relay.route(*event)
            key = tuple((type(v), v) for v in event)       # True and 1 are different steps
            if key in seen and seen[key] != route:
                return WRONG, f"{event} routed twice differently"
            seen[key] = route
            routed += route is not None
        for index, transfer in enumerate(self.transfers):
            if len(relay.filled[index]) > transfer["count"]:
                return WRONG, f"transfer {index} carries more robots than {transfer['count']}"
        return (ACCEPTED, f"{routed} routed") if routed else (REFUSED, "nothing routed")


# -- perception inputs (C++): PCD files, image files, PointCloud2 and Image messages ------------

PERCEPTION_TARGET = REPO / "catkin_ws" / "devel" / "lib" / "factory_perception" / \
    "perception_fuzz_target"
MAX_RSS_KB = 200 * 1024          # peak resident memory of the target, bad inputs included
HUGE_NUMBERS = (b"0", b"1", b"3", b"-1", b"2000000000", b"4294967295", b"4294967296",
                b"18446744073709551615", b"99999999999999999999", b"1e9", b"0x10", b"",
                b"65536", b"1000000", b"16385", b"20000")


class NativeHarness(Harness):
    """One long-lived `perception_fuzz_target` (a crash restarts it): each input is a kind
    byte and a payload; the answer is accepted or refused with one line, the peak memory so
    far, and nothing on stderr (the decoder libraries are silenced). Address space is capped
    at 2 GB so an allocation of a declared size fails there, and is counted, instead of taking
    the machine."""
    kind = b"?"

    def setup(self) -> None:
        import resource
        import subprocess

        def cap() -> None:
            resource.setrlimit(resource.RLIMIT_AS, (2 << 30, 2 << 30))
        self._cap = cap
        self._popen = subprocess.Popen
        self.stderr = tempfile.TemporaryFile()
        self.process: Any = None
        self.start()
        self.seeds = self.make_seeds()

    def start(self) -> None:
        import subprocess
        if not PERCEPTION_TARGET.exists():
            raise RuntimeError(f"{PERCEPTION_TARGET} is missing: run make build")
        self.process = self._popen([str(PERCEPTION_TARGET)], stdin=subprocess.PIPE,
                                   stdout=subprocess.PIPE, stderr=self.stderr,
                                   preexec_fn=self._cap)

    def teardown(self) -> None:
        if self.process:
            self.process.stdin.close()
            self.process.wait(timeout=10)
        self.stderr.close()

    def ask(self, kind: bytes, payload: bytes) -> Tuple[str, int, bytes]:
        """('A' accepted | 'R' refused | 'X' exception | 'crash', peak rss kB, text)."""
        try:
            self.process.stdin.write(kind + len(payload).to_bytes(4, "little") + payload)
            self.process.stdin.flush()
            head = self.process.stdout.readline().split()
            verdict, rss, size = head[0].decode(), int(head[1]), int(head[2])
            return verdict, rss, self.process.stdout.read(size)
        except (BrokenPipeError, IndexError, ValueError):
            code = self.process.wait(timeout=10)
            self.start()
            return "crash", 0, f"the target died (exit {code})".encode()

    def make_seeds(self) -> List[bytes]:
        raise NotImplementedError

    def oracle(self, item: bytes, text: str) -> Optional[str]:
        """What is wrong with an accepted input's answer, or None."""
        return None

    def judge(self, item: bytes) -> Tuple[str, str]:
        before = self.stderr.tell()
        verdict, rss, raw = self.ask(self.kind, item)
        text = raw.decode("utf-8", "replace")
        self.stderr.seek(0, io.SEEK_END)
        if self.stderr.tell() != before:
            self.stderr.seek(before)
            said = self.stderr.read(300).decode("utf-8", "replace")
            self.stderr.seek(0, io.SEEK_END)
            return CRASHED, f"printed on stderr: {said!r}"
        if verdict in ("crash", "X"):
            return CRASHED, text
        if rss > MAX_RSS_KB:
            return WRONG, f"peak memory {rss // 1024} MB > {MAX_RSS_KB // 1024} MB after: {text}"
        if verdict == "R":
            return one_line_refusal(Exception(text))
        wrong = self.oracle(item, text)
        return (WRONG, wrong) if wrong else (ACCEPTED, text)


def _header_number(rng: random.Random, data: bytes, keys: Sequence[bytes]) -> bytes:
    """A number on one of the header lines `keys` replaced by a hostile one."""
    lines = data.split(b"\n")
    for _ in range(8):
        at = rng.randrange(min(len(lines), 14))
        words = lines[at].split(b" ")
        if words[0] in keys and len(words) > 1:
            words[rng.randrange(1, len(words))] = rng.choice(HUGE_NUMBERS)
            lines[at] = b" ".join(words)
            break
    return b"\n".join(lines)


class PcdHarness(NativeHarness):
    """readPcd (ascii, binary, binary_compressed), then the detector on what it read: a huge
    declared size is refused before it is allocated; an accepted cloud's bytes are what its
    size says."""
    name = "pcd"
    kind = b"p"

    def make_seeds(self) -> List[bytes]:
        compressed = self.ask(b"s", b"")[2]
        rows = [(0.01 * (i % 8), 0.01 * (i // 8), 2.0 + 0.001 * i) for i in range(48)]
        header = ("# .PCD v0.7\nVERSION 0.7\nFIELDS x y z{extra}\nSIZE 4 4 4{size}\n"
                  "TYPE F F F{type}\nCOUNT 1 1 1{count}\nWIDTH 8\nHEIGHT 6\n"
                  "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 48\nDATA {data}\n")
        ascii = header.format(extra="", size="", type="", count="", data="ascii").encode() + \
            b"".join(b"%g %g %g\n" % row for row in rows)
        binary = header.format(extra=" rgb", size=" 4", type=" U", count=" 1",
                               data="binary").encode() + \
            b"".join(struct.pack("<fffI", *row, 0xFF00FF) for row in rows)
        return [compressed, ascii, binary]

    def generate(self, rng: random.Random) -> bytes:
        data = rng.choice(self.seeds)
        roll = rng.random()
        if roll < 0.45:
            return _header_number(rng, data, (b"WIDTH", b"HEIGHT", b"POINTS", b"SIZE", b"COUNT"))
        if roll < 0.55 and data.startswith(b"# .PCD v0.7 - Point Cloud Data file format"):
            at = data.index(b"DATA binary_compressed\n") + len(b"DATA binary_compressed\n")
            sizes = bytearray(data[at:at + 8])       # the LZF sizes: compressed, uncompressed
            sizes[rng.randrange(8)] = rng.randrange(256)
            return data[:at] + bytes(sizes) + data[at + 8:]
        if roll < 0.65:
            return data[:rng.randrange(len(data) + 1)]
        return mutate_bytes(rng, data)

    def oracle(self, item: bytes, text: str) -> Optional[str]:
        words = text.split()                      # WxH step S bytes N ...
        width, height = (int(v) for v in words[0].split("x"))
        step, size = int(words[2]), int(words[4])
        if size != width * height * step:
            return f"accepted {text}: the data is not width x height x point step"
        if size > 100 * len(item):
            return f"accepted {size} bytes of points from a {len(item)}-byte file"
        return None


class ImageHarness(NativeHarness):
    """Image files to grey (PNG, JPEG, PGM, BMP), then libapriltag: sizes from the headers
    (1 px tall, 20000 px wide), truncations and corruptions are refused before libapriltag or
    a large allocation; nothing the decoders print reaches stderr."""
    name = "image"
    kind = b"i"

    def make_seeds(self) -> List[bytes]:
        import cv2
        import numpy as np
        family = cv2.aruco.getPredefinedDictionary(cv2.aruco.DICT_APRILTAG_36h11)
        image = np.full((40, 48), 255, np.uint8)
        image[6:30, 10:34] = cv2.aruco.drawMarker(family, 7, 24)
        return [cv2.imencode(ext, image)[1].tobytes() for ext in (".png", ".jpg", ".pgm", ".bmp")]

    def generate(self, rng: random.Random) -> bytes:
        data = bytearray(rng.choice(self.seeds))
        roll = rng.random()
        size_at = {b"\x89P": (16, 4, ">"), b"BM": (18, 4, "<")}.get(bytes(data[:2]))
        if data[:2] == b"\xff\xd8":
            sof = data.find(b"\xff\xc0")
            size_at = (sof + 5, 2, ">") if sof > 0 else None
        if roll < 0.35 and size_at:                # width or height from the header
            at, width, order = size_at
            at += rng.choice((0, width))
            value = rng.choice((0, 1, 2, 3, 4, 16384, 16385, 20000, 65535, 2 ** 31 - 1))
            value &= (1 << (8 * width)) - 1
            data[at:at + width] = value.to_bytes(width, "big" if order == ">" else "little")
            return bytes(data)
        if roll < 0.45 and data[:1] == b"P":
            return re_pnm_size(rng, bytes(data))
        if roll < 0.6:
            return bytes(data[:rng.randrange(len(data) + 1)])
        return mutate_bytes(rng, bytes(data))

    def oracle(self, item: bytes, text: str) -> Optional[str]:
        width, height = (int(v) for v in text.split()[0].split("x"))
        if not (3 <= width <= 16384 and 3 <= height <= 16384):
            return f"accepted an image of {width}x{height}"
        return None


def re_pnm_size(rng: random.Random, data: bytes) -> bytes:
    lines = data.split(b"\n", 3)
    if len(lines) > 2:
        lines[1] = b" ".join(rng.choice(HUGE_NUMBERS) or b"1" for _ in range(2))
    return b"\n".join(lines)


def _pack_text(text: bytes) -> bytes:
    return len(text).to_bytes(4, "little") + text


@functools.lru_cache(maxsize=64)
def _cloud_bytes(points: int, point_step: int) -> bytes:
    return b"".join(struct.pack("<fff", 0.01 * (i % 40), 0.01 * (i // 40), 2.0) +
                    b"\0" * (point_step - 12) for i in range(points))


class CloudMessageHarness(NativeHarness):
    """A PointCloud2 as the obstacle detector node receives it (its fields hostile), through
    checkCloudLayout and ObstacleDetector::process: never a read past the data, never a huge
    allocation from width x height."""
    name = "cloud_msg"
    kind = b"c"

    def make_seeds(self) -> List[bytes]:
        return []

    def generate(self, rng: random.Random) -> bytes:
        width, height = rng.choice(((8, 6), (48, 1), (640, 480), (0, 6)))
        point_step, extra = rng.choice(((12, b""), (16, b"rgb"), (32, b"rgb")))
        fields = [(b"x", 0, 7, 1), (b"y", 4, 7, 1), (b"z", 8, 7, 1)]
        if extra:
            fields.append((extra, 12, 6, 1))
        row_step = width * point_step
        data = _cloud_bytes(min(width * height, 4000), point_step)
        values = {"width": width, "height": height, "point_step": point_step,
                  "row_step": row_step}
        for _ in range(rng.randint(1, 3)):
            roll = rng.random()
            if roll < 0.5:
                values[rng.choice(list(values))] = rng.choice(
                    (0, 1, 3, 11, 12, 4095, 65535, 2 ** 31, 2 ** 32 - 1, 2 ** 32 - 4, 640 * 12))
            elif roll < 0.75 and fields:
                index = rng.randrange(len(fields))
                name, offset, datatype, count = fields[index]
                fields[index] = rng.choice((
                    (name, rng.choice((2 ** 32 - 1, 2 ** 32 - 3, 9, 13, 1 << 31)), datatype, count),
                    (name, offset, rng.choice((1, 8, 255)), count),
                    (name, offset, datatype, rng.choice((0, 2, 2 ** 32 - 1))),
                    (b"x" if name != b"x" else b"q", offset, datatype, count)))
            else:
                data = data[:rng.randrange(len(data) + 1)]
        packed = b"".join(values[k].to_bytes(4, "little")
                          for k in ("width", "height", "point_step", "row_step"))
        packed += bytes([rng.random() < 0.05])
        packed += len(fields).to_bytes(4, "little")
        for name, offset, datatype, count in fields:
            packed += _pack_text(name) + offset.to_bytes(4, "little") + bytes([datatype]) + \
                count.to_bytes(4, "little")
        return packed + _pack_text(data)


class ImageMessageHarness(NativeHarness):
    """A sensor_msgs/Image as ar_localization receives it (size, step, encoding, data
    hostile), through TagDetector::checkInput and detection."""
    name = "image_msg"
    kind = b"m"

    def make_seeds(self) -> List[bytes]:
        return []

    def generate(self, rng: random.Random) -> bytes:
        encoding = rng.choice((b"mono8", b"mono16", b"rgb8", b"bgra8", b"yuv422", b"", b"mono8\n"))
        channels = {b"mono16": 2, b"rgb8": 3, b"bgra8": 4}.get(encoding, 1)
        width, height = rng.choice(((40, 30), (1, 40), (40, 1), (2, 2), (3, 3), (5, 4)))
        step = width * channels
        values = [width, height, step]
        if rng.random() < 0.6:
            values[rng.randrange(3)] = rng.choice(
                (0, 1, 2, 3, 16384, 16385, 2 ** 31 - 1, 2 ** 31, 2 ** 32 - 1, step - 1, step + 1))
        size = min(values[1] * values[2], 1 << 16) if values[1] < 1 << 16 else 64
        if rng.random() < 0.3:
            size = rng.randrange(size + 1)
        data = bytes(rng.randrange(256) for _ in range(min(size, 64))) * (size // 64 + 1)
        return b"".join(v.to_bytes(4, "little") for v in values) + _pack_text(encoding) + \
            _pack_text(data[:size])


HARNESSES: Dict[str, Callable[[], Harness]] = {
    "scenario": ScenarioHarness,
    "plan": PlanHarness,
    "collaboration": CollaborationHarness,
    "public_view": PublicViewHarness,
    "cli": CliHarness,
    "services": ServiceHarness,
    "relay": RelayHarness,
    "pcd": PcdHarness,
    "image": ImageHarness,
    "cloud_msg": CloudMessageHarness,
    "image_msg": ImageMessageHarness,
}


def harnesses(names: Optional[Sequence[str]] = None) -> Iterator[Harness]:
    for name in names or HARNESSES:
        yield HARNESSES[name]()

