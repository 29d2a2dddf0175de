"""FINDCOLLABORATION_n, the mediator's coordination problem (Definition 1 of the seeds).

ROS-free. An instance lists, per robot type x, the bound max_robots[x] (m̄_x) on the robots of
type x moved between two teams, the horizon l̄, the transfer delays and the teams' answers
condensed into ``lend_earliest`` (Lend_earliest_{m,x}(i)) and ``borrow_latest``
(Borrow_latest_{m,x}(j)). A team with borrow_latest rows is a borrower and must be served; a
team with lend_earliest rows may lend; no team may be both. :func:`solve` runs
``encodings/mediator/collaboration.lp`` through the clingo Python API. The independent check of
Definition 1 in plain Python is `collaboration_check.check_collaboration`; the benchmark's
instance generators are in `bench.generators`. docs/coordination.md explains the semantics and
the reductions the encoding uses.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any, Dict, Iterable, List, Optional, Set, Tuple, Union

import clingo

from factory_planning import limits
from factory_planning.inputs import InputError, decode_utf8, describe, load_json, read_bytes
from factory_planning.paths import mediator_encoding

TeamId = Union[str, int]
TypeId = Union[str, int]
Transfer = Tuple[TeamId, TeamId, int, int, TypeId]   # (lender, borrower, step l, count u, type)

REQUIRED_KEYS = ("types", "max_robots", "horizon", "delay", "lend_earliest", "borrow_latest")
OPTIONAL_KEYS = ("teams",)
# frumpy was 2-20x faster than the default on tight (supply = demand) instances and never slower
# on generated ones (docs/coordination.md, "Solver configuration").
SOLVER_OPTIONS = ("--configuration=frumpy",)


class CollaborationInputError(InputError):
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
    data = read_bytes(path, limits.MAX_INSTANCE_BYTES, "instance file", CollaborationInputError)
    return instance_from_bytes(data, path)


def instance_from_bytes(data: bytes, source: str) -> CollaborationInstance:
    """An instance from a file's bytes: strict UTF-8, bounded JSON (`factory_planning.inputs`),
    then `instance_from_dict`."""
    text = decode_utf8(data, source, CollaborationInputError)
    return instance_from_dict(load_json(text, source, CollaborationInputError), source=source)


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
    if len(types) > limits.MAX_ROBOT_TYPES:
        fail("types", f"{len(types)} types (limit {limits.MAX_ROBOT_TYPES})")
    for k, x in enumerate(types):
        if not _is_id(x):
            fail(f"types[{k}]", f"found {_kind(x)}; {_TYPE_RULE}")
    bounds = data["max_robots"]
    if not isinstance(bounds, dict):
        fail("max_robots", f"found {_kind(bounds)}; expected an object {{type: count}}")
    by_name = {str(x): x for x in types}
    max_robots: Dict[TypeId, int] = {}
    for key, value in bounds.items():
        if key not in by_name:
            fail(f"max_robots.{describe(key, 40)}", f"unknown type {describe(key)}; types are "
                                                  f"{show_list(types)}")
        max_robots[by_name[key]] = value
    for x in types:
        if x not in max_robots:
            fail("max_robots", f"no bound for type {x!r}; every type needs max_robots")
    rows: Dict[str, List[Tuple[Any, ...]]] = {}
    for key in ("delay", "lend_earliest", "borrow_latest"):
        value = data[key]
        if not isinstance(value, list):
            fail(key, f"found {_kind(value)}; expected a list of 4-element lists")
        if len(value) > _MAX_ROWS[key]:
            fail(key, f"{len(value)} rows (limit {_MAX_ROWS[key]}: one per team, count and "
                      "type; one delay per pair of teams and type)")
        for k, row in enumerate(value):
            if not isinstance(row, list) or len(row) != 4:
                fail(f"{key}[{k}]", f"found {describe(row)}; expected [{_ROW_FORMS[key]}]")
        rows[key] = [tuple(row) for row in value]
    # JSON rows are [i, m, type, l]; the dataclass keeps the same order.
    teams = data.get("teams")
    if teams is not None and not isinstance(teams, list):
        fail("teams", f"found {_kind(teams)}; expected a list of team names")
    if teams is not None and len(teams) > limits.MAX_TEAMS:
        fail("teams", f"{len(teams)} teams (limit {limits.MAX_TEAMS})")
    return CollaborationInstance(types=list(types), max_robots=max_robots,
                                 horizon=data["horizon"], delay=rows["delay"],
                                 lend_earliest=rows["lend_earliest"],
                                 borrow_latest=rows["borrow_latest"],
                                 teams=list(teams) if teams is not None else None, source=source)


_TYPE_RULE = f"a type is a string (at most {limits.MAX_NAME_LENGTH} characters) or an integer"
_TEAM_RULE = f"a team is a string (at most {limits.MAX_NAME_LENGTH} characters) or an integer"
_MAX_ROWS = {
    "delay": limits.MAX_TEAMS * (limits.MAX_TEAMS - 1) * limits.MAX_ROBOT_TYPES,
    "lend_earliest": limits.MAX_TEAMS * limits.MAX_ROBOT_TYPES * limits.MAX_TRANSFER_ROBOTS,
    "borrow_latest": limits.MAX_TEAMS * limits.MAX_ROBOT_TYPES * limits.MAX_TRANSFER_ROBOTS}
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
            fail(f"types[{k}]", f"found {_kind(x)}; {_TYPE_RULE}")
        if str(x) in seen_names:
            fail(f"types[{k}]", f"duplicate type {x!r}; type names are unique")
        seen_names.add(str(x))
    for x in inst.types:
        bound = inst.max_robots.get(x)
        if not is_int(bound) or bound < 0:
            fail(f"max_robots.{describe(x, 40)}", f"found {describe(bound)}; expected an "
                                                 "integer >= 0")
        if bound > limits.MAX_TRANSFER_ROBOTS:
            fail(f"max_robots.{describe(x, 40)}", f"{bound} robots (limit "
                 f"{limits.MAX_TRANSFER_ROBOTS}); the coordination grounds every count")
    if set(inst.max_robots) - set(inst.types):
        extra = sorted(map(str, set(inst.max_robots) - set(inst.types)))
        fail("max_robots", f"unknown type(s) {', '.join(extra)}; types are {show_list(inst.types)}")
    if not is_int(inst.horizon) or not 0 <= inst.horizon <= limits.MAX_MAKESPAN:
        fail("horizon", f"found {describe(inst.horizon)}; expected an integer in "
                        f"0..{limits.MAX_MAKESPAN} (limit)")
    known_teams: Optional[Set[TeamId]] = None
    if inst.teams is not None:
        known_teams = set()
        for k, team in enumerate(inst.teams):
            if not _is_id(team):
                fail(f"teams[{k}]", f"found {_kind(team)}; {_TEAM_RULE}")
            if team in known_teams:
                fail(f"teams[{k}]", f"duplicate team {team!r}; team names are unique")
            known_teams.add(team)

    def check_team(where: str, team: Any) -> None:
        if not _is_id(team):
            fail(where, f"found {_kind(team)}; {_TEAM_RULE}")
        if known_teams is not None and team not in known_teams:
            fail(where, f"unknown team {team!r}; teams are {show_list(inst.teams or [])}")

    def check_type(where: str, x: Any) -> None:
        if not _is_id(x) or x not in inst.max_robots:
            fail(where, f"unknown type {describe(x)}; types are {show_list(inst.types)}")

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
        if not is_int(t) or not 0 <= t <= limits.MAX_DELAY:
            fail(where, f"steps {describe(t)}; a delay is an integer in 0..{limits.MAX_DELAY} "
                        "(limit)")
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
            if not is_int(m) or not 1 <= m <= bound:
                fail(where, f"count {describe(m)}; a count is an integer in 1..max_robots"
                            f"[{describe(x, 40)}] = {bound}")
            if not is_int(step) or not 0 <= step <= inst.horizon:
                fail(where, f"step {describe(step)}; a step is an integer in 0..horizon = "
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
        fail("borrow_latest", f"team {describe(team)} also has lend_earliest rows; a team is "
                              "either a borrower (no to Q1) or a lender (yes to Q1), not both")
    teams = inst.all_teams()
    if len(teams) > limits.MAX_TEAMS:
        fail("teams", f"{len(teams)} teams in the rows (limit {limits.MAX_TEAMS})")
    # give(i, j, x, n) is grounded per lender, borrower, type and count (collaboration.lp)
    atoms = (len(roles["lend_earliest"]) * len(roles["borrow_latest"]) * len(inst.types)
             * max([1] + [inst.max_robots[x] for x in inst.types]))
    if atoms > limits.MAX_COLLABORATION_ATOMS:
        fail("top level", f"lenders x borrowers x types x max_robots = {atoms} (limit "
                          f"{limits.MAX_COLLABORATION_ATOMS}); split the instance")


# --- solving ----------------------------------------------------------------------------------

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
        lines.append(f"type({type_index[x]}). max_robots({type_index[x]},{inst.max_robots[x]}).")
    lines.append("% teams")
    for team in teams:
        lines.append(f"team({team_index[team]}).")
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
    with open(encoding or mediator_encoding(), encoding="utf-8") as stream:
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


# --- helpers ----------------------------------------------------------------------------------

def is_int(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _is_id(value: Any) -> bool:
    """A team or type name: a string of 1..MAX_NAME_LENGTH characters or an integer. Names
    never enter the ASP program (they become indices), so any characters are allowed."""
    return (isinstance(value, str) and 0 < len(value) <= limits.MAX_NAME_LENGTH) or is_int(value)


def _kind(value: Any) -> str:
    return f"{type(value).__name__} {describe(value)}"


def show_list(values: Iterable[Any]) -> str:
    values = list(values)
    shown = ", ".join(describe(v, 40) for v in values[:10])
    return "[" + shown + (f", ... ({len(values)} in all)" if len(values) > 10 else "") + "]"


def _unique(values: Iterable[Any]) -> List[Any]:
    seen: Set[Any] = set()
    out = []
    for v in values:
        if v not in seen:
            seen.add(v)
            out.append(v)
    return out
