"""FINDCOLLABORATION_n, the mediator's coordination problem (Definition 1 of the seeds).

ROS-free. An instance lists, per robot type x, the bound max_robots[x] (m̄_x) on the robots of
type x moved between two teams, the horizon l̄, the transfer delays and the teams' answers
condensed into ``lend_earliest`` (Lend_earliest_{m,x}(i)) and ``borrow_latest``
(Borrow_latest_{m,x}(j)). A team with borrow_latest rows is a borrower and must be served; a
team with lend_earliest rows may lend; no team may be both. :func:`solve` chooses types and
levels with ``encodings/mediator/collaboration.lp`` through the clingo Python API, computes the
transfers of each type as a max flow and adds Hall cuts to the ASP program until the flows
meet every borrower's need or the program has no answer. The independent check of
Definition 1 in plain Python is `collaboration_check.check_collaboration`; the benchmark's
instance generators are in `bench.generators`. docs/coordination.md explains the semantics and
the reductions the encoding uses.
"""
from __future__ import annotations

import bisect
import time
from dataclasses import dataclass, field
from typing import Any, Dict, Iterable, List, Optional, Set, Tuple, Union

import clingo
import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import maximum_flow

from factory_planning import limits
from factory_planning.inputs import InputError, decode_utf8, describe, load_json, read_bytes
from factory_planning.paths import mediator_encoding

TeamId = Union[str, int]
TypeId = Union[str, int]
Transfer = Tuple[TeamId, TeamId, int, int, TypeId]   # (lender, borrower, step l, count u, type)

REQUIRED_KEYS = ("types", "max_robots", "horizon", "delay", "lend_earliest", "borrow_latest")
OPTIONAL_KEYS = ("teams",)
# frumpy, with the master's #heuristic hints (Domain): docs/coordination.md, "Solver
# configuration".
SOLVER_OPTIONS = ("--configuration=frumpy", "--heuristic=Domain")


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
    seconds: float        # [s] wall time of translation, grounding, solving and max flows
    rounds: int = 1       # master solves (one more after each round of Hall cuts)
    cuts: int = 0         # Hall cuts added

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
    if teams is not None and len(teams) > limits.MAX_COLLABORATION_TEAMS:
        fail("teams", f"{len(teams)} teams (limit {limits.MAX_COLLABORATION_TEAMS})")
    return CollaborationInstance(types=list(types), max_robots=max_robots,
                                 horizon=data["horizon"], delay=rows["delay"],
                                 lend_earliest=rows["lend_earliest"],
                                 borrow_latest=rows["borrow_latest"],
                                 teams=list(teams) if teams is not None else None, source=source)


_TYPE_RULE = f"a type is a string (at most {limits.MAX_NAME_LENGTH} characters) or an integer"
_TEAM_RULE = f"a team is a string (at most {limits.MAX_NAME_LENGTH} characters) or an integer"
_MAX_ROWS = {
    "delay": limits.MAX_TRANSPORT_PAIRS,
    "lend_earliest": (limits.MAX_COLLABORATION_TEAMS * limits.MAX_ROBOT_TYPES
                      * limits.MAX_TRANSFER_ROBOTS),
    "borrow_latest": (limits.MAX_COLLABORATION_TEAMS * limits.MAX_ROBOT_TYPES
                      * limits.MAX_TRANSFER_ROBOTS)}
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
    if len(teams) > limits.MAX_COLLABORATION_TEAMS:
        fail("teams", f"{len(teams)} teams in the rows (limit {limits.MAX_COLLABORATION_TEAMS})")
    # the transportation step looks at every lender-borrower pair of a type (max flow)
    pairs = len(roles["lend_earliest"]) * len(roles["borrow_latest"]) * len(inst.types)
    if pairs > limits.MAX_TRANSPORT_PAIRS:
        fail("top level", f"lenders x borrowers x types = {pairs} (limit "
                          f"{limits.MAX_TRANSPORT_PAIRS}); split the instance")


# --- solving ----------------------------------------------------------------------------------
#
# The discrete choices (which single type each lender lends and each borrower takes, and at
# which level) are made by the ASP master `encodings/mediator/collaboration.lp`. Given them,
# the counts f(i, j, x) form a transportation problem per type, solved by max flow (scipy); if
# a type's flow falls short, the min cut names borrowers whose demand exceeds what the lenders
# can bring them, and their Hall condition is added to the master as the program part
# `hall_cut` (valid for every choice, so nothing is lost). docs/coordination.md proves it.


@dataclass
class Profiles:
    """The effective functions of docs/coordination.md per (team, type): `lend_by[(i, x)][K-1]`
    = LE*(i, x, K), the earliest step lending K robots (None: not within the horizon), and
    `need_by[(j, x)][S-1]` = BL*(j, x, S), the deadline when receiving S (None: no row)."""
    lend_by: Dict[Tuple[TeamId, TypeId], List[Optional[int]]]
    need_by: Dict[Tuple[TeamId, TypeId], List[Optional[int]]]


def profiles(inst: CollaborationInstance) -> Profiles:
    rows: Dict[Tuple[TeamId, TypeId], Dict[int, int]] = {}
    for i, m, x, step in inst.lend_earliest:
        rows.setdefault((i, x), {})[m] = step
    lend_by: Dict[Tuple[TeamId, TypeId], List[Optional[int]]] = {}
    for (i, x), by_count in rows.items():
        steps: List[Optional[int]] = []
        best: Optional[int] = None
        for k in range(inst.max_robots[x], 0, -1):       # LE*(K) = min over m >= K
            if k in by_count and (best is None or by_count[k] < best):
                best = by_count[k]
            steps.append(best)
        lend_by[(i, x)] = [s if s is not None and s <= inst.horizon else None
                           for s in reversed(steps)]
    rows = {}
    for j, m, x, step in inst.borrow_latest:
        rows.setdefault((j, x), {})[m] = step
    need_by: Dict[Tuple[TeamId, TypeId], List[Optional[int]]] = {}
    for (j, x), by_count in rows.items():
        deadlines: List[Optional[int]] = []
        best = None
        for s in range(1, inst.max_robots[x] + 1):       # BL*(S) = max over m <= S
            if s in by_count and (best is None or by_count[s] > best):
                best = by_count[s]
            deadlines.append(best)
        need_by[(j, x)] = deadlines
    return Profiles(lend_by, need_by)


def unreachable_needs(inst: CollaborationInstance, prof: Profiles
                      ) -> List[Tuple[TeamId, TypeId, int]]:
    """(j, x, S): fewer than S robots of type x could reach j by BL*(j, x, S) even if every
    lender of x sent min(m̄_x, the most it can lend by that deadline minus the delay). Such a
    level is never part of a collaboration (an input-level necessary condition)."""
    steps_of: Dict[TypeId, List[Tuple[TeamId, List[int]]]] = {}
    for (i, x), steps in prof.lend_by.items():
        defined = [s for s in steps if s is not None]         # non-decreasing in K
        if defined:
            steps_of.setdefault(x, []).append((i, defined))
    unreachable = []
    for (j, x), deadlines in prof.need_by.items():
        for s, deadline in enumerate(deadlines, start=1):
            if deadline is None:
                continue
            reach = 0
            for i, defined in steps_of.get(x, ()):
                dt = inst.delay_of(i, j, x)
                if dt is not None:
                    reach += min(inst.max_robots[x], bisect.bisect_right(defined, deadline - dt))
                    if reach >= s:
                        break
            if reach < s:
                unreachable.append((j, x, s))
    return unreachable


def search_hints(inst: CollaborationInstance, prof: Profiles
                 ) -> Tuple[List[Tuple[TeamId, TypeId, int]], List[Tuple[TeamId, TypeId, int]]]:
    """A greedy split of supply and demand among the types, only to steer the search (the
    master's #heuristic): each lender its largest offer; the borrowers, fewest options first,
    the type with the most supply left over. Returns (lenders' (i, x, K), borrowers' (j, x, S))."""
    offer: Dict[TeamId, Tuple[TypeId, int]] = {}
    for (i, x), steps in prof.lend_by.items():
        k = max((n for n, s in enumerate(steps, start=1) if s is not None), default=0)
        if k and (i not in offer or k > offer[i][1]):
            offer[i] = (x, k)
    left = {x: 0 for x in inst.types}
    for x, k in offer.values():
        left[x] += k
    options: Dict[TeamId, List[Tuple[TypeId, int]]] = {}
    for (j, x), deadlines in prof.need_by.items():
        s = next((n for n, d in enumerate(deadlines, start=1) if d is not None), None)
        if s is not None:
            options.setdefault(j, []).append((x, s))
    order = {x: k for k, x in enumerate(inst.types)}
    needs = []
    for j, choices in sorted(options.items(), key=lambda item: len(item[1])):
        x, s = max(choices, key=lambda c: (left[c[0]] - c[1], -order[c[0]]))
        left[x] -= s
        needs.append((j, x, s))
    return [(i, x, k) for i, (x, k) in offer.items()], needs


def instance_facts(inst: CollaborationInstance, prof: Optional[Profiles] = None
                   ) -> Tuple[str, List[TeamId]]:
    """ASP facts of the master; teams and types become their indices (0, 1, ...). Delays are
    not facts: only the transportation step and the Hall cuts use them.

    Returns the program text and the team list whose positions are the team indices.
    """
    prof = prof or profiles(inst)
    teams = inst.all_teams()
    team_index = {team: k for k, team in enumerate(teams)}
    type_index = {x: k for k, x in enumerate(inst.types)}
    lines = ["% horizon", f"horizon({inst.horizon})."]
    lines.append("% robot types")
    for x in inst.types:
        lines.append(f"type({type_index[x]}). max_robots({type_index[x]},{inst.max_robots[x]}).")
    lines.append("% lenders")
    for i, m, x, step in inst.lend_earliest:
        lines.append(f"lend_earliest({team_index[i]},{m},{step},{type_index[x]}).")
    lines.append("% borrowers")
    for j, m, x, step in inst.borrow_latest:
        lines.append(f"borrow_latest({team_index[j]},{m},{step},{type_index[x]}).")
    lines.append("% need levels no lenders can meet, even all together")
    for j, x, s in unreachable_needs(inst, prof):
        lines.append(f"bad_need({team_index[j]},{type_index[x]},{s}).")
    lines.append("% search hints")
    lends, needs = search_hints(inst, prof)
    for i, x, k in lends:
        lines.append(f"hint_lend({team_index[i]},{type_index[x]},{k}).")
    for j, x, s in needs:
        lines.append(f"hint_need({team_index[j]},{type_index[x]},{s}).")
    return "\n".join(lines) + "\n", teams


Choice = Tuple[TypeId, int, int]      # (type, level, lend step / deadline)


def transport(inst: CollaborationInstance, x: TypeId, lend: Dict[TeamId, Choice],
              need: Dict[TeamId, Choice]
              ) -> Tuple[Optional[List[Tuple[TeamId, TeamId, int]]], List[TeamId]]:
    """The transportation problem of type x for the master's choices, by max flow: lenders send
    at most their level, at most m̄_x to one borrower, only where lend step + delay meets the
    borrower's deadline; every borrower must receive its level. Returns ([(i, j, u)], []) or,
    when the flow falls short, (None, A): the borrowers outside the residual graph's source
    side, whose demand exceeds what the lenders can bring them (Hall's condition fails)."""
    lenders = [i for i, choice in lend.items() if choice[0] == x]
    borrowers = [j for j, choice in need.items() if choice[0] == x]
    if not borrowers:
        return [], []
    mb = inst.max_robots[x]
    first = 2 + len(lenders)                       # node 0 source, 1 sink, lenders, borrowers
    tails, heads, caps = [], [], []
    for a, i in enumerate(lenders):
        tails.append(0)
        heads.append(2 + a)
        caps.append(lend[i][1])
    for b, j in enumerate(borrowers):
        tails.append(first + b)
        heads.append(1)
        caps.append(need[j][1])
    for a, i in enumerate(lenders):
        for b, j in enumerate(borrowers):
            dt = inst.delay_of(i, j, x)
            if dt is not None and lend[i][2] + dt <= need[j][2]:
                tails.append(2 + a)
                heads.append(first + b)
                caps.append(mb)
    size = first + len(borrowers)
    graph = csr_matrix((np.array(caps, dtype=np.int32), (tails, heads)), shape=(size, size))
    flow = maximum_flow(graph, 0, 1).flow.tocoo()
    used = {(int(r), int(c)): int(v) for r, c, v in zip(flow.row, flow.col, flow.data) if v > 0}
    received = sum(used.get((first + b, 1), 0) for b in range(len(borrowers)))
    if received == sum(need[j][1] for j in borrowers):
        return [(lenders[r - 2], borrowers[c - first], v) for (r, c), v in sorted(used.items())
                if 2 <= r < first and c >= first], []
    residual: Dict[int, List[int]] = {}
    for u, v, c in zip(tails, heads, caps):
        f = used.get((u, v), 0)
        if c > f:
            residual.setdefault(u, []).append(v)
        if f > 0:
            residual.setdefault(v, []).append(u)
    reached, stack = {0}, [0]
    while stack:
        for v in residual.get(stack.pop(), ()):
            if v not in reached:
                reached.add(v)
                stack.append(v)
    return None, [j for b, j in enumerate(borrowers) if first + b not in reached]


def solve(inst: CollaborationInstance, encoding: Optional[str] = None) -> CollaborationResult:
    """Find an n·m̄·l̄-collaboration, or report that none exists (exists=False, f=[])."""
    start = time.perf_counter()
    prof = profiles(inst)
    facts, teams = instance_facts(inst, prof)
    team_index = {team: k for k, team in enumerate(teams)}
    type_index = {x: k for k, x in enumerate(inst.types)}
    # Info messages (e.g. bad_need/3 absent) are expected.
    ctl = clingo.Control(["--models=1", *SOLVER_OPTIONS], logger=lambda code, message: None)
    # Control.load took ~11 ms per call here, Control.add of the same text ~0.5 ms.
    with open(encoding or mediator_encoding(), encoding="utf-8") as stream:
        ctl.add("base", [], stream.read())
    ctl.add("base", [], facts)
    ctl.ground([("base", [])])
    lenders_of: Dict[TypeId, List[TeamId]] = {}
    for i, x in prof.lend_by:
        lenders_of.setdefault(x, []).append(i)
    rounds = cuts = 0
    rows: List[Tuple[TeamId, TeamId, int, TypeId]] = []
    found = False
    while not found:
        rounds += 1
        symbols = None
        with ctl.solve(yield_=True) as handle:
            for model in handle:
                symbols = model.symbols(shown=True)
                break
        if symbols is None:
            break                                  # no choice meets every Hall condition
        lend: Dict[TeamId, Choice] = {}
        need: Dict[TeamId, Choice] = {}
        for sym in symbols:
            team, x, level, step = (a.number for a in sym.arguments)
            (lend if sym.name == "lend" else need)[teams[team]] = (inst.types[x], level, step)
        rows, parts = [], []
        for x in inst.types:
            flows, short = transport(inst, x, lend, need)
            if flows is not None:
                rows += [(i, j, u, x) for i, j, u in flows]
                continue
            cuts += 1
            facts = [f"hall_borrower({cuts},{team_index[j]})." for j in short]
            for i in lenders_of.get(x, ()):
                delays = [(j, inst.delay_of(i, j, x)) for j in short]
                delays = [(j, dt) for j, dt in delays if dt is not None]
                if delays:
                    facts.append(f"hall_lender({cuts},{team_index[i]}).")
                    facts += [f"hall_delay({cuts},{team_index[i]},{team_index[j]},{dt})."
                              for j, dt in delays]
            ctl.add(f"hall_facts_{cuts}", [], "\n".join(facts))
            parts += [(f"hall_facts_{cuts}", []),
                      ("hall_cut", [clingo.Number(cuts), clingo.Number(type_index[x])])]
        if parts:
            ctl.ground(parts)
        else:
            found = True
    f: List[Transfer] = []
    if found:
        total: Dict[TeamId, int] = {}
        for i, _j, u, _x in rows:
            total[i] = total.get(i, 0) + u
        for i, j, u, x in rows:        # W1: all of i's transfers at the step for its total
            step = prof.lend_by[(i, x)][total[i] - 1]
            f.append((i, j, step, u, x))
        f.sort(key=lambda r: (team_index[r[0]], team_index[r[1]], type_index[r[4]]))
    return CollaborationResult(exists=found, f=f, seconds=time.perf_counter() - start,
                               rounds=rounds, cuts=cuts)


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
