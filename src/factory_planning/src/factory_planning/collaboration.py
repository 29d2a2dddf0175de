"""FINDCOLLABORATION_n, the mediator's coordination problem (Definition 1 of the seeds).

ROS-free. An instance lists, per robot type x, the bound max_robots[x] (m̄_x) on the robots of
type x moved between two teams, the horizon l̄, the transfer delays and the teams' answers
condensed into ``lend_earliest`` (Lend_earliest_{m,x}(i)) and ``borrow_latest``
(Borrow_latest_{m,x}(j)). A team with borrow_latest rows is a borrower and must be served; a
team with lend_earliest rows may lend; no team may be both. :func:`solve` runs
``encodings/mediator/collaboration.lp`` through the clingo Python API; :func:`check_collaboration`
checks Definition 1 in plain Python without the encoding. docs/coordination.md explains the
semantics and the reductions the encoding uses.
"""
from __future__ import annotations

import json
import os
import random
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, Iterable, List, Optional, Sequence, Set, Tuple, Union

import clingo

TeamId = Union[str, int]
TypeId = Union[str, int]
Transfer = Tuple[TeamId, TeamId, int, int, TypeId]   # (lender, borrower, step l, count u, type)

ENCODING_ENV = "FACTORY_ENCODINGS"
ENCODING_NAME = os.path.join("mediator", "collaboration.lp")
REQUIRED_KEYS = ("types", "max_robots", "horizon", "delay", "lend_earliest", "borrow_latest")
OPTIONAL_KEYS = ("teams",)
# frumpy was 2-20x faster than the default on tight (supply = demand) instances and never slower
# on generated ones (docs/coordination.md, "Solver configuration").
SOLVER_OPTIONS = ("--configuration=frumpy",)


class CollaborationInputError(Exception):
    """A collaboration instance is malformed; the message is one line meant for an operator."""


@dataclass
class CollaborationInstance:
    """Input of FINDCOLLABORATION_n; rows are validated (and made tuples) on construction.

    delay:          (i, j, x, t)  moving robots of type x from team i to team j takes t steps
    lend_earliest:  (i, m, x, l)  team i can lend m robots of type x leaving at step l or later
    borrow_latest:  (j, m, x, l)  team j finishes if m robots of type x arrive by step l
    teams:          optional list of all team names; if given, rows may only use these
    """
    types: List[TypeId]
    max_robots: Dict[TypeId, int]
    horizon: int
    delay: List[Tuple[TeamId, TeamId, TypeId, int]] = field(default_factory=list)
    lend_earliest: List[Tuple[TeamId, int, TypeId, int]] = field(default_factory=list)
    borrow_latest: List[Tuple[TeamId, int, TypeId, int]] = field(default_factory=list)
    teams: Optional[List[TeamId]] = None
    source: str = "<instance>"

    def __post_init__(self) -> None:
        _validate(self)

    # Sets of Definition 1, derived from which rows exist.
    def lenders(self, robot_type: Optional[TypeId] = None) -> List[TeamId]:
        return _unique(r[0] for r in self.lend_earliest if robot_type in (None, r[2]))

    def borrowers(self, robot_type: Optional[TypeId] = None) -> List[TeamId]:
        return _unique(r[0] for r in self.borrow_latest if robot_type in (None, r[2]))

    def all_teams(self) -> List[TeamId]:
        if self.teams is not None:
            return list(self.teams)
        rows: List[TeamId] = [r[0] for r in self.lend_earliest] + [r[0] for r in self.borrow_latest]
        for i, j, _, _ in self.delay:
            rows += [i, j]
        return _unique(rows)

    def delay_of(self, lender: TeamId, borrower: TeamId, robot_type: TypeId) -> Optional[int]:
        return self._delays.get((lender, borrower, robot_type))

    def to_dict(self) -> Dict[str, Any]:
        data: Dict[str, Any] = {
            "types": list(self.types),
            "max_robots": {str(x): self.max_robots[x] for x in self.types},
            "horizon": self.horizon,
            "delay": [list(r) for r in self.delay],
            "lend_earliest": [list(r) for r in self.lend_earliest],
            "borrow_latest": [list(r) for r in self.borrow_latest],
        }
        if self.teams is not None:
            data["teams"] = list(self.teams)
        return data


@dataclass
class CollaborationResult:
    exists: bool
    f: List[Transfer]
    seconds: float        # [s] wall time of translation, grounding and solving

    def to_dict(self) -> Dict[str, Any]:
        return {"exists": self.exists, "f": [list(row) for row in self.f],
                "seconds": round(self.seconds, 6)}


# --- loading and validation -------------------------------------------------------------------

def load_instance(path: str) -> CollaborationInstance:
    """Read a JSON instance file; every problem raises CollaborationInputError (one line)."""
    try:
        with open(path, encoding="utf-8") as stream:
            data = json.load(stream)
    except OSError as err:
        raise CollaborationInputError(f"{path}: cannot read: {err.strerror}") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as err:
        raise CollaborationInputError(f"{path}: not valid JSON: {err}") from None
    return instance_from_dict(data, source=path)


def instance_from_dict(data: Any, source: str = "<instance>") -> CollaborationInstance:
    """Build an instance from decoded JSON, checking the structure before the values."""
    def fail(where: str, message: str) -> None:
        raise CollaborationInputError(f"{source}: {where}: {message}")

    if not isinstance(data, dict):
        fail("top level", f"found {_kind(data)}; an instance is a JSON object with keys "
                          f"{', '.join(REQUIRED_KEYS)}")
    missing = [k for k in REQUIRED_KEYS if k not in data]
    if missing:
        fail("top level", f"missing key(s) {', '.join(missing)}; an instance needs "
                          f"{', '.join(REQUIRED_KEYS)}")
    unknown = sorted(str(k) for k in data if k not in REQUIRED_KEYS + OPTIONAL_KEYS)
    if unknown:
        fail("top level", f"unknown key(s) {', '.join(unknown)}; allowed keys are "
                          f"{', '.join(REQUIRED_KEYS + OPTIONAL_KEYS)}")
    types = data["types"]
    if not isinstance(types, list):
        fail("types", f"found {_kind(types)}; expected a list of type names")
    for k, x in enumerate(types):
        if not _is_id(x):
            fail(f"types[{k}]", f"found {_kind(x)}; a type is a string or an integer")
    bounds = data["max_robots"]
    if not isinstance(bounds, dict):
        fail("max_robots", f"found {_kind(bounds)}; expected an object {{type: count}}")
    by_name = {str(x): x for x in types}
    max_robots: Dict[TypeId, int] = {}
    for key, value in bounds.items():
        if key not in by_name:
            fail(f"max_robots.{key}", f"unknown type {key!r}; types are {_show(types)}")
        max_robots[by_name[key]] = value
    for x in types:
        if x not in max_robots:
            fail("max_robots", f"no bound for type {x!r}; every type needs max_robots")
    rows: Dict[str, List[Tuple[Any, ...]]] = {}
    for key in ("delay", "lend_earliest", "borrow_latest"):
        value = data[key]
        if not isinstance(value, list):
            fail(key, f"found {_kind(value)}; expected a list of 4-element lists")
        for k, row in enumerate(value):
            if not isinstance(row, list) or len(row) != 4:
                fail(f"{key}[{k}]", f"found {json.dumps(row)}; expected [{_ROW_FORMS[key]}]")
        rows[key] = [tuple(row) for row in value]
    # JSON rows are [i, m, type, l]; the dataclass keeps the same order.
    teams = data.get("teams")
    if teams is not None and not isinstance(teams, list):
        fail("teams", f"found {_kind(teams)}; expected a list of team names")
    return CollaborationInstance(types=list(types), max_robots=max_robots,
                                 horizon=data["horizon"], delay=rows["delay"],
                                 lend_earliest=rows["lend_earliest"],
                                 borrow_latest=rows["borrow_latest"],
                                 teams=list(teams) if teams is not None else None, source=source)


_ROW_FORMS = {"delay": "lender, borrower, type, steps",
              "lend_earliest": "lender, count, type, step",
              "borrow_latest": "borrower, count, type, step"}


def _validate(inst: CollaborationInstance) -> None:
    """Check the values of an instance (Definition 1's domains) and normalise rows to tuples."""
    def fail(where: str, message: str) -> None:
        raise CollaborationInputError(f"{inst.source}: {where}: {message}")

    if not inst.types:
        fail("types", "empty; at least one robot type is needed")
    seen_names: Set[str] = set()
    for k, x in enumerate(inst.types):
        if not _is_id(x):
            fail(f"types[{k}]", f"found {_kind(x)}; a type is a string or an integer")
        if str(x) in seen_names:
            fail(f"types[{k}]", f"duplicate type {x!r}; type names are unique")
        seen_names.add(str(x))
    for x in inst.types:
        bound = inst.max_robots.get(x)
        if not _is_int(bound) or bound < 0:
            fail(f"max_robots.{x}", f"found {json.dumps(bound)}; expected an integer >= 0")
    if set(inst.max_robots) - set(inst.types):
        extra = sorted(map(str, set(inst.max_robots) - set(inst.types)))
        fail("max_robots", f"unknown type(s) {', '.join(extra)}; types are {_show(inst.types)}")
    if not _is_int(inst.horizon) or inst.horizon < 0:
        fail("horizon", f"found {json.dumps(inst.horizon)}; expected an integer >= 0")
    known_teams: Optional[Set[TeamId]] = None
    if inst.teams is not None:
        known_teams = set()
        for k, team in enumerate(inst.teams):
            if not _is_id(team):
                fail(f"teams[{k}]", f"found {_kind(team)}; a team is a string or an integer")
            if team in known_teams:
                fail(f"teams[{k}]", f"duplicate team {team!r}; team names are unique")
            known_teams.add(team)

    def check_team(where: str, team: Any) -> None:
        if not _is_id(team):
            fail(where, f"found {_kind(team)}; a team is a string or an integer")
        if known_teams is not None and team not in known_teams:
            fail(where, f"unknown team {team!r}; teams are {_show(inst.teams or [])}")

    def check_type(where: str, x: Any) -> None:
        if not _is_id(x) or x not in inst.max_robots:
            fail(where, f"unknown type {json.dumps(x)}; types are {_show(inst.types)}")

    delays: Dict[Tuple[TeamId, TeamId, TypeId], int] = {}
    for k, row in enumerate(inst.delay):
        where = f"delay[{k}]"
        if len(row) != 4:
            fail(where, f"found {list(row)}; expected [{_ROW_FORMS['delay']}]")
        i, j, x, t = row
        check_team(where, i)
        check_team(where, j)
        check_type(where, x)
        if i == j:
            fail(where, f"lender and borrower are both {i!r}; a delay joins two teams")
        if not _is_int(t) or t < 0:
            fail(where, f"steps {json.dumps(t)}; a delay is an integer >= 0")
        if (i, j, x) in delays:
            fail(where, f"second delay for {i!r} -> {j!r} type {x!r}; give one per pair and type")
        delays[(i, j, x)] = t
    inst.delay = [tuple(r) for r in inst.delay]  # type: ignore[misc]
    inst._delays = delays  # type: ignore[attr-defined]

    roles: Dict[str, Set[TeamId]] = {}
    for key in ("lend_earliest", "borrow_latest"):
        seen: Set[Tuple[TeamId, int, TypeId]] = set()
        roles[key] = set()
        for k, row in enumerate(getattr(inst, key)):
            where = f"{key}[{k}]"
            if len(row) != 4:
                fail(where, f"found {list(row)}; expected [{_ROW_FORMS[key]}]")
            team, m, x, step = row
            check_team(where, team)
            check_type(where, x)
            bound = inst.max_robots[x]
            if not _is_int(m) or not 1 <= m <= bound:
                fail(where, f"count {json.dumps(m)}; a count is an integer in 1..max_robots"
                            f"[{x}] = {bound}")
            if not _is_int(step) or not 0 <= step <= inst.horizon:
                fail(where, f"step {json.dumps(step)}; a step is an integer in 0..horizon = "
                            f"{inst.horizon}")
            if (team, m, x) in seen:
                fail(where, f"second row for team {team!r} count {m} type {x!r}; "
                            f"give one step per team, count and type")
            seen.add((team, m, x))
            roles[key].add(team)
        setattr(inst, key, [tuple(r) for r in getattr(inst, key)])
    both = roles["lend_earliest"] & roles["borrow_latest"]
    if both:
        team = sorted(both, key=str)[0]
        fail("borrow_latest", f"team {team!r} also has lend_earliest rows; a team is either a "
                              f"borrower (no to Q1) or a lender (yes to Q1), not both")


# --- solving ----------------------------------------------------------------------------------

def encoding_path() -> str:
    """encodings/mediator/collaboration.lp: under $FACTORY_ENCODINGS if set, else as
    factory_planning.paths finds the encodings, else next to this source tree."""
    root = os.environ.get(ENCODING_ENV)
    if root:
        return os.path.join(root, ENCODING_NAME)
    try:
        from factory_planning.paths import EncodingsNotFound, encodings_dir
        candidate = os.path.join(str(encodings_dir()), ENCODING_NAME)
        if os.path.isfile(candidate):
            return candidate
    except (ImportError, EncodingsNotFound):
        pass    # paths needs encodings/team/team.lp; the mediator's program does not
    # repository root = 4 levels above src/factory_planning/src/factory_planning/<module>.py
    return str(Path(__file__).resolve().parents[4] / "encodings" / ENCODING_NAME)


def instance_facts(inst: CollaborationInstance) -> Tuple[str, List[TeamId]]:
    """ASP facts of an instance; teams and types become their indices (0, 1, ...).

    Returns the program text and the team list whose positions are the team indices.
    """
    teams = inst.all_teams()
    team_index = {team: k for k, team in enumerate(teams)}
    type_index = {x: k for k, x in enumerate(inst.types)}
    lines = ["% horizon", f"horizon({inst.horizon})."]
    lines.append("% robot types")
    for x in inst.types:
        lines.append(f"type({type_index[x]}). max_robots({type_index[x]},{inst.max_robots[x]}). "
                     f"% {x}")
    lines.append("% teams")
    for team in teams:
        lines.append(f"team({team_index[team]}). % {team}")
    lines.append("% delays")
    for i, j, x, t in inst.delay:
        lines.append(f"delay({team_index[i]},{team_index[j]},{type_index[x]},{t}).")
    lines.append("% lenders")
    for i, m, x, step in inst.lend_earliest:
        lines.append(f"lend_earliest({team_index[i]},{m},{step},{type_index[x]}).")
    lines.append("% borrowers")
    for j, m, x, step in inst.borrow_latest:
        lines.append(f"borrow_latest({team_index[j]},{m},{step},{type_index[x]}).")
    return "\n".join(lines) + "\n", teams


def solve(inst: CollaborationInstance, encoding: Optional[str] = None) -> CollaborationResult:
    """Find an n·m̄·l̄-collaboration, or report that none exists (exists=False, f=[])."""
    start = time.perf_counter()
    facts, teams = instance_facts(inst)
    # Info messages (e.g. delay/4 absent) are expected for small instances.
    ctl = clingo.Control(["--models=1", *SOLVER_OPTIONS], logger=lambda code, message: None)
    # Control.load took ~11 ms per call here, Control.add of the same text ~0.5 ms.
    with open(encoding or encoding_path(), encoding="utf-8") as stream:
        ctl.add("base", [], stream.read())
    ctl.add("base", [], facts)
    ctl.ground([("base", [])])
    rows: List[Transfer] = []
    found = False
    with ctl.solve(yield_=True) as handle:
        for model in handle:
            found = True
            for sym in model.symbols(shown=True):
                i, j, step, count, x = (a.number for a in sym.arguments)
                rows.append((teams[i], teams[j], step, count, inst.types[x]))
            break
    rows.sort(key=lambda r: (teams.index(r[0]), teams.index(r[1]), inst.types.index(r[4])))
    return CollaborationResult(exists=found, f=rows, seconds=time.perf_counter() - start)


# --- independent check of Definition 1 --------------------------------------------------------

def check_collaboration(inst: CollaborationInstance, f: Sequence[Sequence[Any]]) -> List[str]:
    """Violations of Definition 1 by transfers f = [(i, j, l, u, x), ...]; empty if f is valid.

    Plain Python, never the encoding. Each violation is one line ``rule: detail``.
    """
    errors: List[str] = []
    lend = {(r[0], r[1], r[2]): r[3] for r in inst.lend_earliest}
    need = {(r[0], r[1], r[2]): r[3] for r in inst.borrow_latest}
    lenders = set(inst.lenders())
    borrowers = set(inst.borrowers())
    given: Dict[TeamId, List[Tuple[int, int, TypeId]]] = {}     # lender -> (l, u, x)
    received: Dict[TeamId, List[Tuple[int, int, TypeId]]] = {}  # borrower -> (l + t, u, x)
    batches: Set[Tuple[TeamId, TeamId]] = set()
    for k, row in enumerate(f):
        if len(row) != 5:
            errors.append(f"shape: f[{k}] = {list(row)}; expected [lender, borrower, l, u, type]")
            continue
        i, j, step, count, x = row
        if x not in inst.max_robots:
            errors.append(f"domain: f[{k}]: unknown type {x!r}")
            continue
        if i not in lenders or (i, x) not in {(r[0], r[2]) for r in inst.lend_earliest}:
            errors.append(f"domain: f[{k}]: {i!r} is not a lender of type {x!r}")
            continue
        if j not in borrowers or (j, x) not in {(r[0], r[2]) for r in inst.borrow_latest}:
            errors.append(f"domain: f[{k}]: {j!r} is not a borrower of type {x!r}")
            continue
        if not _is_int(step) or not 0 <= step <= inst.horizon:
            errors.append(f"domain: f[{k}]: step {step!r} outside 0..{inst.horizon}")
            continue
        if not _is_int(count) or not 1 <= count <= inst.max_robots[x]:
            errors.append(f"max-robots: f[{k}]: {i!r} -> {j!r} moves {count!r} robots of type "
                          f"{x!r}; allowed 1..{inst.max_robots[x]}")
            continue
        if (i, j) in batches:
            errors.append(f"single-batch: {i!r} -> {j!r} has more than one transfer")
            continue
        batches.add((i, j))
        t = inst.delay_of(i, j, x)
        if t is None:
            errors.append(f"delay: f[{k}]: no delay for {i!r} -> {j!r} type {x!r}")
            continue
        given.setdefault(i, []).append((step, count, x))
        received.setdefault(j, []).append((step + t, count, x))
    for i, rows in given.items():
        kinds = {x for _, _, x in rows}
        if len(kinds) > 1:
            errors.append(f"lender-one-type: {i!r} lends types {_show(sorted(kinds, key=str))}")
            continue
        x = kinds.pop()
        total, first = sum(u for _, u, _ in rows), min(s for s, _, _ in rows)
        if not any(lend.get((i, m, x), first + 1) <= first
                   for m in range(total, inst.max_robots[x] + 1)):
            errors.append(f"condition-b: {i!r} lends {total} robots of type {x!r} from step "
                          f"{first}; no m >= {total} with Lend_earliest <= {first}")
    for j in sorted(borrowers, key=str):
        rows = received.get(j, [])
        kinds = {x for _, _, x in rows}
        if not kinds:
            errors.append(f"borrower-served: {j!r} borrows nothing")
            continue
        if len(kinds) > 1:
            errors.append(f"borrower-one-type: {j!r} borrows types "
                          f"{_show(sorted(kinds, key=str))}")
            continue
        x = kinds.pop()
        total, last = sum(u for _, u, _ in rows), max(a for a, _, _ in rows)
        if not any(need.get((j, m, x), last - 1) >= last
                   for m in range(1, min(total, inst.max_robots[x]) + 1)):
            errors.append(f"condition-a: {j!r} receives {total} robots of type {x!r} by step "
                          f"{last}; no m <= {total} with Borrow_latest >= {last}")
    return errors


# --- benchmark instances ----------------------------------------------------------------------

def generate_instance(num_teams: int, num_types: int, max_robots: int, seed: int,
                      horizon: int = 24, borrower_share: float = 0.4) -> CollaborationInstance:
    """A random but reproducible instance shaped like real query answers.

    Lend_earliest_{m,x} is non-decreasing in m (lending more is harder) and defined up to the
    robots a lender can spare; Borrow_latest_{m,x} is non-decreasing in m (more help may arrive
    later) and defined from the fewest robots that help. Delays are given for every ordered pair
    of teams and type, as a scenario's transfer section does.
    """
    rng = random.Random(seed)
    types = [f"type{k + 1}" for k in range(num_types)]
    teams = [f"team{k + 1}" for k in range(num_teams)]
    n_borrowers = max(1, min(num_teams - 1, round(num_teams * borrower_share)))
    borrowers = set(rng.sample(teams, n_borrowers))
    lend_rows: List[Tuple[TeamId, int, TypeId, int]] = []
    need_rows: List[Tuple[TeamId, int, TypeId, int]] = []
    for team in teams:
        # every team has robots of at least one type to lend or to ask for
        offered = [x for x in types if rng.random() < 0.6] or [rng.choice(types)]
        for x in offered:
            if team in borrowers:
                fewest = rng.randint(1, max_robots)
                step = rng.randint(horizon // 3, horizon)
                for m in range(fewest, max_robots + 1):
                    need_rows.append((team, m, x, step))
                    step = min(horizon, step + rng.randint(0, 2))
            else:
                spare = rng.randint(1, max_robots)
                step = rng.randint(0, horizon // 2)
                for m in range(1, spare + 1):
                    if step > horizon:
                        break
                    lend_rows.append((team, m, x, step))
                    step += rng.randint(0, 3)
    delays = [(i, j, x, rng.randint(1, 4)) for i in teams for j in teams if i != j for x in types]
    return CollaborationInstance(types=types, max_robots={x: max_robots for x in types},
                                 horizon=horizon, delay=delays, lend_earliest=lend_rows,
                                 borrow_latest=need_rows, teams=teams,
                                 source=f"generated(teams={num_teams}, n={num_types}, "
                                        f"m={max_robots}, seed={seed})")


def generate_tight_instance(num_teams: int, num_types: int, max_robots: int,
                            seed: int) -> CollaborationInstance:
    """A hard, reproducible instance: time never binds, supply equals demand in total.

    Half the teams lend, half borrow; each team offers or accepts a random non-empty subset of
    the types, a lender can spare 1..m̄ robots from step 0, a borrower needs 1..m̄ by the horizon.
    Whether a collaboration exists then depends only on splitting lenders and borrowers among
    the types so that every type's supply covers its demand (a partition problem).
    """
    rng = random.Random(seed)
    types = [f"type{k + 1}" for k in range(num_types)]
    teams = [f"team{k + 1}" for k in range(num_teams)]
    lenders, borrowers = teams[:num_teams // 2], teams[num_teams // 2:]
    spare = {i: rng.randint(1, max_robots) for i in lenders}
    need = {j: rng.randint(1, max_robots) for j in borrowers}
    # move demand towards the total supply one robot at a time, within 1..m̄ per borrower
    gap = sum(spare.values()) - sum(need.values())
    while gap != 0:
        j = rng.choice(borrowers)
        if gap > 0 and need[j] < max_robots:
            need[j], gap = need[j] + 1, gap - 1
        elif gap < 0 and need[j] > 1:
            need[j], gap = need[j] - 1, gap + 1
        elif all(need[b] == (max_robots if gap > 0 else 1) for b in borrowers):
            break      # demand saturated: more supply than borrowers can take
    horizon = 10

    def subset() -> List[str]:
        return [x for x in types if rng.random() < 0.5] or [rng.choice(types)]

    lend_rows = [(i, m, x, 0) for i in lenders for x in subset() for m in range(1, spare[i] + 1)]
    need_rows = [(j, m, x, horizon) for j in borrowers for x in subset()
                 for m in range(need[j], max_robots + 1)]
    delays = [(i, j, x, 1) for i in teams for j in teams if i != j for x in types]
    return CollaborationInstance(types=types, max_robots={x: max_robots for x in types},
                                 horizon=horizon, delay=delays, lend_earliest=lend_rows,
                                 borrow_latest=need_rows, teams=teams,
                                 source=f"tight(teams={num_teams}, n={num_types}, "
                                        f"m={max_robots}, seed={seed})")


# --- helpers ----------------------------------------------------------------------------------

def _is_int(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _is_id(value: Any) -> bool:
    return (isinstance(value, str) and value != "") or _is_int(value)


def _kind(value: Any) -> str:
    name = type(value).__name__
    return f"{name} {json.dumps(value)}" if _jsonable(value) else name


def _jsonable(value: Any) -> bool:
    try:
        json.dumps(value)
        return True
    except (TypeError, ValueError):
        return False


def _show(values: Iterable[Any]) -> str:
    return "[" + ", ".join(repr(v) for v in values) + "]"


def _unique(values: Iterable[Any]) -> List[Any]:
    seen: Set[Any] = set()
    out = []
    for v in values:
        if v not in seen:
            seen.add(v)
            out.append(v)
    return out
