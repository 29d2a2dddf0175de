"""Hybrid reasoning: the team planner consults the motion feasibility library (OMPL,
`factory_feasibility`) for the footprint of every robot type.

Two checks, each integrated by a method chosen in the team's `feasibility:` scenario entry
(docs/hybrid.md):

- moves (DESIGN §4: a move needs a collision-free straight path for the robot's footprint):
  `grid` (the grid rule of instance.allowed_moves, no checker), `pre` (every move checked before
  grounding; the allowed-move facts come from the checker), `int` (a clingo propagator checks a
  move when the search first makes it true and adds a nogood if it is infeasible), `grepl` (a
  finished plan's moves are checked; each infeasible one becomes a constraint part) or `repl`
  (an infeasible plan is excluded and the solver asked again).
- collisions of concurrent motions: `none`, `grepl` (each colliding pair of motions becomes the
  part collision_any(R1,A1,B1,R2,A2,B2), or collision(R1,A1,B1,R2,A2,B2,T) for its step only
  with `collision_scope: step`) or `repl`.

`Feasibility` holds one `factory_feasibility.Workspace` per team planner. The solver calls two
hooks: `attach(solver)` right after grounding the base part, and `repair(solver, model)` after
each model; `repair` returns True when it added constraints, and the solver solves again.
"""
from __future__ import annotations

import logging
from dataclasses import dataclass
from typing import Any, Dict, FrozenSet, Iterable, List, Optional, Sequence, Set, Tuple

import clingo

from factory_planning.costs import MoveTimeEstimate, trapezoid_time_s
from factory_planning.instance import Instance, neighbour_moves
from factory_planning.paths import team_encoding
from factory_planning.plan_schema import parse_borrowed
from factory_planning.scenario import (DEFAULT_RADIUS_M, FEASIBILITY_COLLISIONS,
                                       FEASIBILITY_MOVES, Cell, FeasibilitySpec, RobotType,
                                       Scenario, Team)

Move = Tuple[Cell, Cell]

_log = logging.getLogger(__name__)

MODULE_HINT = ("build factory_feasibility (catkin_make) and `source <ws>/devel/setup.bash` "
               "before planning")


class HybridError(RuntimeError):
    """The feasibility checker is missing, or replanning did not converge (one line)."""


def load_module() -> Any:
    """The compiled feasibility module, or HybridError saying how to get it."""
    try:
        import factory_feasibility as ff  # optional compiled dependency
        if not hasattr(ff, "Workspace"):   # a source tree without the built _core
            raise ImportError("factory_feasibility has no Workspace (the compiled _core is "
                              "missing)")
    except ImportError as err:
        raise HybridError(f"the feasibility module factory_feasibility is not importable "
                          f"({err}); {MODULE_HINT}") from None
    return ff


@dataclass
class HybridStats:
    move_checks: int = 0          # distinct (type, move) questions asked of the checker
    collision_checks: int = 0     # concurrent-motion checks of one plan step
    cache_hits: int = 0           # questions answered from the planner's memo
    replans: int = 0              # solves repeated because a plan failed a check
    move_constraints: int = 0     # GREPL: infeasible moves forbidden
    collision_constraints: int = 0   # GREPL: colliding motions forbidden
    excluded_plans: int = 0       # REPL: plans excluded

    def as_dict(self) -> Dict[str, int]:
        return dict(self.__dict__)


def _cell_sym(cell: Cell) -> clingo.Symbol:
    return clingo.Tuple_([clingo.Number(cell[0]), clingo.Number(cell[1])])


def _cell_text(cell: Cell) -> str:
    return f"({cell[0]},{cell[1]})"


class Feasibility:
    """One team's feasibility checker and the integration methods (see module docstring)."""

    def __init__(self, team: Team, robot_types: Dict[str, RobotType], spec: FeasibilitySpec,
                 where: str = ""):
        if spec.moves not in FEASIBILITY_MOVES or spec.collisions not in FEASIBILITY_COLLISIONS:
            raise HybridError(f"{where}feasibility: moves {spec.moves!r} / collisions "
                              f"{spec.collisions!r}; use moves {'|'.join(FEASIBILITY_MOVES)}, "
                              f"collisions {'|'.join(FEASIBILITY_COLLISIONS)}")
        self.spec = spec
        self.team = team
        self.robot_types = dict(robot_types)
        self.ff = load_module()
        ws = team.workspace
        self.workspace = self.ff.Workspace(ws.width, ws.height, ws.cell_size,
                                           obstacles=sorted(ws.obstacles))
        for box in spec.boxes:
            self.workspace.add_perceived_box(*box)
        self.pit_stop = ws.pit_stop
        self.stats = HybridStats()
        self._moves: Dict[Tuple[str, Cell, Cell], bool] = {}
        self._steps: Dict[FrozenSet[Tuple[str, Cell, Cell]], List[Tuple[int, int]]] = {}
        self._infeasible: Set[Tuple[str, Cell, Cell]] = set()     # GREPL move parts
        self._collisions: Set[Tuple[Any, ...]] = set()            # GREPL collision parts
        self._streak = 0
        self._question: Tuple[Any, ...] = ()
        self._pre: Optional[Tuple[List[Move], Dict[str, Set[Move]]]] = None

    # -- the checker, memoised -------------------------------------------------------------

    def radius(self, robot_type: str) -> float:
        rt = self.robot_types.get(robot_type)
        return rt.radius_m if rt is not None else DEFAULT_RADIUS_M

    def move_ok(self, robot_type: str, a: Cell, b: Cell) -> bool:
        """DESIGN §4 move rule for the type's footprint (straight swept disc)."""
        key = (robot_type, a, b)
        known = self._moves.get(key)
        if known is not None:
            self.stats.cache_hits += 1
            return known
        self.stats.move_checks += 1
        ok = bool(self.workspace.move_feasible(self.radius(robot_type), a, b))
        self._moves[key] = ok
        return ok

    def step_collisions(self, segments: Sequence[Tuple[str, str, Cell, Cell]]
                        ) -> List[Tuple[int, int]]:
        """Index pairs of (robot, type, from, to) segments of one step whose footprints meet."""
        key = frozenset((term, a, b) for term, _x, a, b in segments)
        known = self._steps.get(key)
        if known is not None:
            self.stats.cache_hits += 1
            order = {s[0]: i for i, s in enumerate(segments)}
            return [(order[p], order[q]) for p, q in known]
        self.stats.collision_checks += 1
        pairs = [(i, j) for i, j in self.workspace.concurrent_collision(
            [(self.radius(x), a, b) for _term, x, a, b in segments])]
        self._steps[key] = [(segments[i][0], segments[j][0]) for i, j in pairs]
        return pairs

    # -- PRE: the allowed-move facts ---------------------------------------------------------

    def types_of(self, instance: Optional[Instance] = None) -> List[str]:
        types = {r.type for r in self.team.robots}
        types |= {x for x, rt in self.robot_types.items() if rt.exchangeable}
        if instance is not None:
            types |= set(instance.robot_type.values())
        return sorted(types)

    def pre_moves(self) -> Tuple[List[Move], Dict[str, Set[Move]]]:
        """Every candidate move checked for every type: (union, per-type feasible sets)."""
        if self._pre is None:
            ws = self.team.workspace
            candidates = neighbour_moves(ws)
            per_type = {x: {m for m in candidates if self.move_ok(x, *m)}
                        for x in self.types_of()}
            union = [m for m in candidates if any(m in s for s in per_type.values())]
            self._pre = (union, per_type)
        return self._pre

    def moves(self) -> Optional[List[Move]]:
        """The edge/2 facts for instance.team_facts: PRE's union, else None (the grid rule)."""
        return self.pre_moves()[0] if self.spec.moves == "pre" else None

    # -- solver hooks --------------------------------------------------------------------------

    def attach(self, solver: Any) -> None:
        """Called by TeamSolver right after grounding `base`."""
        ctl: clingo.Control = solver.ctl
        ctl.load(str(team_encoding("feasibility.lp")))
        facts = []
        if self.spec.moves == "pre":
            union, per_type = self.pre_moves()
            for x in sorted(set(solver.instance.robot_type.values())):
                facts += [f"denied({x},{_cell_text(a)},{_cell_text(b)})."
                          for a, b in union if (a, b) not in per_type.get(x, set())]
        ctl.add("feasibility", [], "\n".join(facts))
        parts: List[Tuple[str, Sequence[clingo.Symbol]]] = [("feasibility", [])]
        # what earlier plans taught holds on every Control of this team (geometry is static)
        parts += [self._move_part(*key) for key in sorted(self._infeasible)]
        parts += [self._collision_part(*c) for c in sorted(self._collisions)]
        ctl.ground(parts)
        if self.spec.moves == "int":
            ctl.register_propagator(MoveCheck(self, solver.instance))

    def repair(self, solver: Any, model: Any) -> bool:
        """Check a model; add constraints and return True if it must be solved again."""
        instance: Instance = solver.instance
        bad_moves, collisions = self.check_model(model, instance)
        grepl_moves = bad_moves if self.spec.moves == "grepl" else []
        grepl_collisions = collisions if self.spec.collisions == "grepl" else []
        repl = ((bad_moves and self.spec.moves == "repl")
                or (collisions and self.spec.collisions == "repl"))
        if not (grepl_moves or grepl_collisions or repl):
            self._streak = 0
            return False
        question = (id(solver), solver.assumed)
        if question != self._question:            # max_replans counts per question
            self._question, self._streak = question, 0
        self._streak += 1
        self.stats.replans += 1
        if self._streak > self.spec.max_replans:
            self._streak = 0
            raise HybridError(f"{self.team.name}: no geometrically feasible plan after "
                              f"{self.spec.max_replans} replans (feasibility.max_replans); "
                              "use moves: pre|int or collisions: grepl")
        parts: List[Tuple[str, Sequence[clingo.Symbol]]] = []
        for key in grepl_moves:
            if key not in self._infeasible:
                self._infeasible.add(key)
                self.stats.move_constraints += 1
            parts.append(self._move_part(*key))
        for c in grepl_collisions:
            if c not in self._collisions:
                self._collisions.add(c)
                self.stats.collision_constraints += 1
            parts.append(self._collision_part(*c))
        if repl:
            name = f"repl_{self.stats.excluded_plans}"
            self.stats.excluded_plans += 1
            solver.ctl.add(name, [], self._exclusion(model, instance))
            parts.append((name, []))
        solver.ctl.ground(parts)
        return True

    # -- checking a plan ------------------------------------------------------------------------

    def check_model(self, model: Any, instance: Instance
                    ) -> Tuple[List[Tuple[str, Cell, Cell]], List[Tuple[Any, ...]]]:
        """(infeasible (type, from, to) moves, collisions (r1, a1, b1, r2, a2, b2, t)) of a
        model, checked as far as the methods need (robots at the pit stop are not checked:
        it is an area, DESIGN §4)."""
        type_of = {instance.term_of[n]: x for n, x in instance.robot_type.items()}
        bad: List[Tuple[str, Cell, Cell]] = []
        if self.spec.moves in ("grepl", "repl"):
            for key in sorted({(type_of[r], a, b) for r, a, b, _t in model.mv}):
                if not self.move_ok(*key):
                    bad.append(key)
        collisions: List[Tuple[Any, ...]] = []
        if self.spec.collisions != "none":
            for t, segments in self.segments(model, instance):
                if len(segments) < 2:
                    continue
                for i, j in self.step_collisions([(r, type_of[r], a, b)
                                                  for r, a, b in segments]):
                    (r1, a1, b1), (r2, a2, b2) = sorted((segments[i], segments[j]))
                    collisions.append((r1, a1, b1, r2, a2, b2, t))
        return bad, collisions

    def segments(self, model: Any, instance: Instance
                 ) -> Iterable[Tuple[int, List[Tuple[str, Cell, Cell]]]]:
        """Per step t: the (robot term, cell at t, cell at t+1) of every robot off the pit."""
        pos: Dict[str, Cell] = {instance.term_of[n]: c for n, c in instance.start.items()}
        by_step: Dict[int, Dict[str, Tuple[Cell, Cell]]] = {}
        for robot, a, b, t in model.mv:
            by_step.setdefault(t, {})[robot] = (a, b)
        gone = {robot: l for robot, l in model.leave}
        for t in range(model.completion):
            moving = by_step.get(t, {})
            for robot, (a, _b) in moving.items():
                pos.setdefault(robot, a)          # a borrowed robot leaves the pit stop
            segments = []
            for robot in sorted(pos):
                if robot in gone and gone[robot] < t:
                    continue
                a = pos[robot]
                b = moving[robot][1] if robot in moving else a
                if self.pit_stop not in (a, b):
                    segments.append((robot, a, b))
                pos[robot] = b
            yield t, segments

    def _exclusion(self, model: Any, instance: Instance) -> str:
        """REPL: a nogood of the plan's positions (every robot, steps 0..completion)."""
        body = []
        for t, segments in self._all_positions(model, instance):
            body += [f"at({robot},{_cell_text(cell)},{t})" for robot, cell in segments]
        return ":- " + ", ".join(body) + "." if body else ""

    def _all_positions(self, model: Any, instance: Instance
                       ) -> Iterable[Tuple[int, List[Tuple[str, Cell]]]]:
        pos: Dict[str, Cell] = {instance.term_of[n]: c for n, c in instance.start.items()}
        moves = {(robot, t): b for robot, _a, b, t in model.mv}
        firsts = sorted((t, robot, a) for robot, a, _b, t in model.mv)
        gone = {robot: l for robot, l in model.leave}
        for t in range(model.completion + 1):
            for step, robot, a in firsts:
                if step == t:
                    pos.setdefault(robot, a)
            yield t, [(r, c) for r, c in sorted(pos.items())
                      if not (r in gone and gone[r] < t)]
            for robot in list(pos):
                if (robot, t) in moves:
                    pos[robot] = moves[(robot, t)]

    # -- parts ------------------------------------------------------------------------------------

    @staticmethod
    def _move_part(x: str, a: Cell, b: Cell) -> Tuple[str, List[clingo.Symbol]]:
        return ("infeasible", [clingo.Function(x), _cell_sym(a), _cell_sym(b)])

    def _collision_part(self, r1: str, a1: Cell, b1: Cell, r2: str, a2: Cell, b2: Cell,
                        t: int) -> Tuple[str, List[clingo.Symbol]]:
        args = [clingo.parse_term(r1), _cell_sym(a1), _cell_sym(b1),
                clingo.parse_term(r2), _cell_sym(a2), _cell_sym(b2)]
        if self.spec.collision_scope == "step":
            return ("collision", args + [clingo.Number(t)])
        return ("collision_any", args)

    def report(self) -> Dict[str, Any]:
        """The plan JSON's stats.feasibility entry."""
        ff_stats = dict(self.workspace.stats)
        return {"method": {"moves": self.spec.moves, "collisions": self.spec.collisions,
                           "collision_scope": self.spec.collision_scope},
                "checks": self.stats.move_checks + self.stats.collision_checks,
                **self.stats.as_dict(),
                "ff_checks": ff_stats.get("checks", 0),
                "ff_cache_hits": ff_stats.get("cache_hits", 0)}


class MoveCheck:
    """INT: a clingo propagator watching the mv/4 atoms; a move becoming true is checked once
    per (type, from, to) and, if infeasible, refuted by a locked nogood; later solves of the Control
    start with nogoods for every known infeasible move (init)."""

    def __init__(self, feasibility: Feasibility, instance: Instance):
        self.feasibility = feasibility
        self.type_of = {instance.term_of[n]: x for n, x in instance.robot_type.items()}
        self.keys: Dict[int, List[Tuple[str, Cell, Cell]]] = {}
        self.watched: Set[int] = set()

    def init(self, init: clingo.PropagateInit) -> None:
        known = self.feasibility._moves
        for atom in init.symbolic_atoms.by_signature("mv", 4):
            args = atom.symbol.arguments
            key = (self.type_of[str(args[0])],
                   (args[1].arguments[0].number, args[1].arguments[1].number),
                   (args[2].arguments[0].number, args[2].arguments[1].number))
            lit = init.solver_literal(atom.literal)
            if known.get(key) is True:
                continue
            if known.get(key) is False:
                init.add_clause([-lit])
                continue
            keys = self.keys.setdefault(lit, [])
            if key not in keys:
                keys.append(key)
            if lit not in self.watched:
                init.add_watch(lit)
                self.watched.add(lit)

    def propagate(self, control: clingo.PropagateControl, changes: Sequence[int]) -> None:
        for lit in changes:
            keys = self.keys.get(lit, ())
            if all(self.feasibility.move_ok(*key) for key in keys):
                control.remove_watch(lit)            # feasible: never asked again
                continue
            if not control.add_clause([-lit], lock=True) or not control.propagate():
                return


# ---------------------------------------------------------------------------------------------
# Entry points for the team planner
# ---------------------------------------------------------------------------------------------

def for_team(scenario: Scenario, team: Team) -> Optional[Feasibility]:
    """The team's Feasibility, or None without a `feasibility:` entry (grid rule, no checks)."""
    spec = getattr(team, "feasibility", None)
    if spec is None:
        return None
    return Feasibility(team, scenario.robot_types, spec, where=f"{team.name}: ")


class _OmplTimeEstimate:
    """costs.MoveTimeEstimate from ff.time_estimate: the straight move of that length in a
    free reference workspace one cell wide (same length -> same path as in the team's grid)."""

    def __init__(self, ff: Any):
        self.ff = ff
        self._spaces: Dict[float, Any] = {}
        self._memo: Dict[Tuple[float, float, float], float] = {}

    def __call__(self, robot_type: RobotType, length_m: float) -> float:
        key = (round(length_m, 9), robot_type.max_speed, robot_type.max_accel)
        if key not in self._memo:
            space = self._spaces.get(key[0])
            if space is None:
                space = self._spaces[key[0]] = self.ff.Workspace(2, 1, length_m)
            radius = min(robot_type.radius_m, 0.5 * length_m)
            self._memo[key] = float(space.time_estimate(radius, robot_type.max_speed,
                                                        robot_type.max_accel, (1, 1), (2, 1)))
        return self._memo[key]


_missing_module_reported = False       # warn once per process, not once per planner


def move_time_estimate() -> MoveTimeEstimate:
    """The OMPL library's move time estimate; without the compiled module the trapezoid
    estimate, with one warning on this module's logger (`cogfactory` prints it on stderr, the
    team_planner node sends it to rosout)."""
    global _missing_module_reported
    try:
        return _OmplTimeEstimate(load_module())
    except HybridError as err:
        if not _missing_module_reported:
            _missing_module_reported = True
            _log.warning("time costs use the trapezoid estimate: %s", err)
        return trapezoid_time_s


def geometric_violations(scenario: Scenario, team_name: str,
                         actions: Sequence[Dict[str, Any]], makespan: int) -> List[str]:
    """Replays a team plan's moves (DESIGN §5 actions, own robots from their starts, borrowed
    ones from their first move) in the team's feasibility workspace: every move infeasible for
    the robot's footprint and every concurrent collision off the pit stop, one line each."""
    team = scenario.team(team_name)
    spec = team.feasibility
    ff = load_module()
    ws_spec = team.workspace
    ws = ff.Workspace(ws_spec.width, ws_spec.height, ws_spec.cell_size,
                      obstacles=sorted(ws_spec.obstacles))
    for box in (spec.boxes if spec is not None else ()):
        ws.add_perceived_box(*box)
    radius = {r.name: scenario.robot_types[r.type].radius_m for r in team.robots}
    pos: Dict[str, Cell] = {r.name: r.start for r in team.robots}
    problems: List[str] = []
    for t in range(makespan):
        to = {a["robot"]: (a["to"][0], a["to"][1]) for a in actions
              if a["t"] == t and a["action"] == "move"}
        for name in list(to):
            if name not in pos:                              # a borrowed robot
                borrowed = parse_borrowed(name)
                if borrowed is None or borrowed[0] not in scenario.robot_types:
                    problems.append(f"step {t} {name}: not a robot of {team_name}")
                    del to[name]
                    continue
                pos[name] = ws_spec.pit_stop
                radius[name] = scenario.robot_types[borrowed[0]].radius_m
        segments = []
        for name in sorted(pos):
            a, b = pos[name], to.get(name, pos[name])
            if a != b and not ws.move_feasible(radius[name], a, b):
                problems.append(f"step {t} {name}: {a}->{b} is infeasible for its footprint")
            if ws_spec.pit_stop not in (a, b):
                segments.append((name, (radius[name], a, b)))
        for i, j in ws.concurrent_collision([s for _n, s in segments]):
            problems.append(f"step {t}: {segments[i][0]} and {segments[j][0]} collide")
        pos.update(to)
    return problems
