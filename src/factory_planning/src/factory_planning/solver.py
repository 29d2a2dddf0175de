"""Multi-shot clingo loop of the team planner (clingo Python API, no #script, no binary).

- `TeamSolver`: one long-lived `clingo.Control` grounded once for a horizon H <= k (the
  QueryEngine picks H, see `QueryEngine.solver_for`). The mediator's questions are answered by
  setting externals (query.lp) and solving again; nothing is re-grounded, and clauses learned
  by one query help the next.
- `AnswerCache`: known yes/no answers closed under the monotonicity of DESIGN §4 (larger L helps;
  for Q2 larger l and smaller m help; for Q3 smaller l and larger m help; Q2 yes => Q1 yes;
  Q1 yes => Q3 yes). Every model found is analysed for further yes answers (robots idle at the
  pit stop could have been lent; borrowed robots idle at first arrived later or were not needed).
- `QueryEngine`: answers, minimum makespan and earliest-lend / latest-borrow by binary search.
- `EnginePool`: several engines in worker processes (--jobs) for batches of searches.
- Cost model of the secondary optimisations (actions, early, fuel, time) and the pluggable move
  time estimate.
"""
from __future__ import annotations

import math
import multiprocessing
import os
import sys
import time
import dataclasses
from dataclasses import dataclass
from typing import Any, Callable, Dict, Iterable, List, Optional, Sequence, Tuple

import clingo

from factory_planning.instance import (FUEL_SCALE, TIME_SCALE, Instance, MoveTimeEstimate,
                                       move_length_cells)
from factory_planning.paths import team_encoding
from factory_planning.protocol import Query, no_implies, yes_implies
from factory_planning.scenario import RobotType

DEFAULT_OPTIONS = ("--config=handy",)
QUERY_KINDS = ("Q1", "Q2", "Q3")
DEBUG = bool(os.environ.get("FACTORY_PLANNER_DEBUG"))
GROUND_AHEAD = 7             # first query grounding: lower bound + this (QueryEngine)
NON_MOVE_TIME_S = 1.0        # [s] time cost of an action other than a move (optimize: time)


# ---------------------------------------------------------------------------------------------
# Cost model
# ---------------------------------------------------------------------------------------------

def trapezoid_time_s(robot_type: RobotType, length_m: float) -> float:
    """Straight move of `length_m` from rest to rest with a trapezoidal (or triangular) speed
    profile limited by the type's max_speed [m/s] and max_accel [m/s^2]."""
    v, a = robot_type.max_speed, robot_type.max_accel
    if length_m >= v * v / a:
        return length_m / v + v / a
    return 2.0 * math.sqrt(length_m / a)


_time_estimate: MoveTimeEstimate = trapezoid_time_s


def set_time_estimate(estimate: MoveTimeEstimate) -> None:
    """Replace the move time estimate (e.g. by the OMPL feasibility library's)."""
    global _time_estimate
    _time_estimate = estimate


def time_estimate() -> MoveTimeEstimate:
    return _time_estimate


def plan_costs(actions: Sequence[Dict[str, Any]], start: Dict[str, Tuple[int, int]],
               types: Dict[str, RobotType], cell_size_m: float,
               pit_stop: Tuple[int, int]) -> Dict[str, float]:
    """All four secondary costs of a plan (lends are committed and cost nothing).

    fuel counts a move by its length in cells (sqrt 2 as 1.41, the encoding's integer weight
    141/100) and any other action as 1; time adds the move time estimates and NON_MOVE_TIME_S
    per other action, in seconds.
    """
    pos = dict(start)
    costs = {"actions": 0, "early": 0, "fuel": 0, "time": 0}
    for action in sorted(actions, key=lambda a: a["t"]):
        if action["action"] == "lend":
            continue
        robot = action["robot"]
        costs["actions"] += 1
        costs["early"] += action["t"] + 1
        if action["action"] == "move":
            here = pos.get(robot, pit_stop)
            to = (action["to"][0], action["to"][1])
            length = move_length_cells(here, to)
            costs["fuel"] += round(FUEL_SCALE * length)
            costs["time"] += round(TIME_SCALE * _time_estimate(types[robot],
                                                               cell_size_m * length))
            pos[robot] = to
        else:
            costs["fuel"] += FUEL_SCALE
            costs["time"] += round(TIME_SCALE * NON_MOVE_TIME_S)
    return {"actions": costs["actions"], "early": costs["early"],
            "fuel": round(costs["fuel"] / FUEL_SCALE, 2),
            "time": round(costs["time"] / TIME_SCALE, 3)}


# ---------------------------------------------------------------------------------------------
# Queries
# ---------------------------------------------------------------------------------------------

class QueryError(ValueError):
    """A query the team cannot even consider (one line, meant for the mediator's log)."""


def _q1(horizon: int) -> Query:
    return Query("Q1", horizon)


@dataclass
class Model:
    """A plan found by a solve: the shown atoms as plain tuples and its completion step."""
    mv: List[Tuple[str, Tuple[int, int], Tuple[int, int], int]]
    chg: List[Tuple[str, str, int]]
    proc: List[Tuple[str, str, int, int]]
    charge: List[Tuple[str, str, int]]
    leave: List[Tuple[str, int]]
    completion: int
    cost: Optional[List[int]] = None
    optimal: bool = False


def _cell_of(sym: clingo.Symbol) -> Tuple[int, int]:
    return (sym.arguments[0].number, sym.arguments[1].number)


def read_model(symbols: Iterable[clingo.Symbol]) -> Model:
    model = Model([], [], [], [], [], 0)
    last = -1
    for sym in symbols:
        args = sym.arguments
        if sym.name == "mv":
            t = args[3].number
            model.mv.append((str(args[0]), _cell_of(args[1]), _cell_of(args[2]), t))
        elif sym.name == "chg":
            t = args[2].number
            model.chg.append((str(args[0]), args[1].name, t))
        elif sym.name == "proc":
            t = args[3].number
            model.proc.append((str(args[0]), args[1].name, args[2].number, t))
        elif sym.name == "charge":
            t = args[2].number
            model.charge.append((str(args[0]), str(args[1]), t))
        elif sym.name == "leave":
            t = args[1].number
            model.leave.append((str(args[0]), t))
        else:
            continue
        last = max(last, t)
    model.completion = last + 1
    return model


# ---------------------------------------------------------------------------------------------
# One Control per team
# ---------------------------------------------------------------------------------------------

@dataclass
class SolverStats:
    solves: int = 0
    solve_s: float = 0.0
    ground_s: float = 0.0


class TeamSolver:
    """A clingo Control with the team encoding, the instance and the query externals."""

    def __init__(self, instance: Instance, extra_facts: str = "",
                 options: Sequence[str] = DEFAULT_OPTIONS, threads: int = 1):
        self.instance = instance
        self.stats = SolverStats()
        started = time.perf_counter()
        self.ctl = clingo.Control([*options, f"--parallel-mode={threads}"],
                                  logger=lambda code, msg: None)
        self.ctl.load(str(team_encoding("team.lp")))
        self.ctl.load(str(team_encoding("query.lp")))
        self.ctl.add("base", [], instance.text + extra_facts)
        self.ctl.ground([("base", [])])
        self.hybrid = getattr(instance, "hybrid", None)    # factory_planning.hybrid (or None)
        if self.hybrid is not None:
            self.hybrid.attach(self)
        self.stats.ground_s = time.perf_counter() - started
        if DEBUG:
            log(f"      ground {self.stats.ground_s:.2f} s")
        self._true: List[clingo.Symbol] = []
        self._optimizing = False

    def _set(self, atoms: Sequence[clingo.Symbol]) -> None:
        for atom in self._true:
            self.ctl.assign_external(atom, False)
        for atom in atoms:
            self.ctl.assign_external(atom, True)
        self._true = list(atoms)

    @staticmethod
    def externals(limit: int, lend: Optional[Tuple[str, int, int]] = None,
                  borrow: Optional[Tuple[str, int, int]] = None) -> List[clingo.Symbol]:
        atoms = [clingo.Function("q_limit", [clingo.Number(limit)])]
        if lend is not None:
            x, m, l = lend
            atoms.append(clingo.Function("q_lend", [clingo.Function(x), clingo.Number(m),
                                                    clingo.Number(l)]))
        if borrow is not None:
            x, m, l = borrow
            atoms.append(clingo.Function("q_borrow", [clingo.Function(x), clingo.Number(m),
                                                      clingo.Number(l)]))
        return atoms

    def solve(self, limit: int, lend: Optional[Tuple[str, int, int]] = None,
              borrow: Optional[Tuple[str, int, int]] = None,
              needed: bool = False) -> Optional[Model]:
        """A plan done by `limit` under at most one lend and one borrow, or None. `needed`:
        every borrowed robot must process (q_needed in query.lp; only when one robot fewer is
        known not to suffice)."""
        atoms = self.externals(limit, lend, borrow)
        if needed and borrow is not None:
            atoms.append(clingo.Function("q_needed", []))
        self._set(atoms)
        found: List[Model] = []
        started = time.perf_counter()

        def on_model(m: clingo.Model) -> bool:
            found.append(read_model(m.symbols(shown=True)))
            return False

        self.ctl.solve(on_model=on_model)
        self.stats.solves += 1
        elapsed = time.perf_counter() - started
        self.stats.solve_s += elapsed
        if DEBUG:
            log(f"      solve limit={limit} lend={lend} borrow={borrow}: "
                f"{'sat c=' + str(found[0].completion) if found else 'unsat'} {elapsed:.2f} s")
        if found and self.hybrid is not None and self.hybrid.repair(self, found[0]):
            return self.solve(limit, lend, borrow, needed)   # hybrid: the plan failed a check
        return found[0] if found else None

    def optimize(self, limit: int, program: str, timeout_s: Optional[float] = None
                 ) -> Optional[Model]:
        """Best plan by `limit` for the minimize statement in `program` (ground once); stops
        after timeout_s with the best plan so far (Model.optimal tells whether proven)."""
        if not self._optimizing:
            self.ctl.add("optimize", [], program)
            self.ctl.ground([("optimize", [])])
            self._optimizing = True
        self._set(self.externals(limit))
        best: List[Model] = []

        def on_model(m: clingo.Model) -> None:
            model = read_model(m.symbols(shown=True))
            model.cost = list(m.cost)
            best[:] = [model]

        started = time.perf_counter()
        with self.ctl.solve(on_model=on_model, async_=True) as handle:
            finished = handle.wait(timeout_s) if timeout_s is not None else handle.wait()
            if not finished:
                handle.cancel()
            result = handle.get()
        self.stats.solves += 1
        self.stats.solve_s += time.perf_counter() - started
        if best and self.hybrid is not None and self.hybrid.repair(self, best[0]):
            return self.optimize(limit, program, timeout_s)  # hybrid: the plan failed a check
        if not best:
            return None
        best[0].optimal = bool(result.exhausted) and finished
        return best[0]


# ---------------------------------------------------------------------------------------------
# Answer cache
# ---------------------------------------------------------------------------------------------

class AnswerCache:
    """Known answers; `lookup` derives others by monotonicity (see module docstring)."""

    def __init__(self) -> None:
        self.yes: List[Query] = []
        self.no: List[Query] = []

    def facts(self) -> Tuple[List[Query], List[Query]]:
        return list(self.yes), list(self.no)

    def merge(self, yes: Iterable[Query], no: Iterable[Query]) -> None:
        for q in yes:
            self.add(q, True)
        for q in no:
            self.add(q, False)

    def lookup(self, q: Query) -> Optional[bool]:
        if any(yes_implies(k, q) for k in self.yes):
            return True
        if any(no_implies(k, q) for k in self.no):
            return False
        return None

    def add(self, q: Query, answer: bool) -> None:
        if answer:
            if any(yes_implies(k, q) for k in self.yes):
                return
            self.yes = [k for k in self.yes if not yes_implies(q, k)] + [q]
        else:
            if any(no_implies(k, q) for k in self.no):
                return
            self.no = [k for k in self.no if not no_implies(q, k)] + [q]


# ---------------------------------------------------------------------------------------------
# Query engine
# ---------------------------------------------------------------------------------------------

@dataclass
class EngineStats:
    asked: int = 0          # questions answered (mediator-level yes/no queries)
    solved: int = 0         # of these, the ones that needed the solver


class QueryEngine:
    """Answers the mediator's questions for one team with one TeamSolver and a cache."""

    def __init__(self, instance: Instance, max_borrow: Dict[str, int],
                 lendable: Dict[str, int], options: Sequence[str] = DEFAULT_OPTIONS,
                 threads: int = 1, lower_bound: int = 0):
        self.instance = instance
        self.max_borrow = dict(max_borrow)
        self.lendable = dict(lendable)
        self.options = tuple(options)
        self.threads = threads
        self.lower_bound = lower_bound
        self.cache = AnswerCache()
        self.stats = EngineStats()
        self._solver: Optional[TeamSolver] = None
        self.last_model: Optional[Model] = None

    @property
    def solver(self) -> TeamSolver:
        return self.solver_for(self.instance.horizon)

    def solver_for(self, limit: int) -> TeamSolver:
        """A Control grounded for a horizon H >= limit. A grounding for H answers every
        question with L <= H exactly (nothing happens after L), and a short horizon makes every
        solve cheaper: the first Control is grounded for the lower bound + GROUND_AHEAD (the
        galloping probes lb, lb+1, lb+3, lb+7 fit), a question above it rebuilds once for the
        smallest known yes + 2 (a batch asks at most opt + 2), or for k if none is known."""
        k = self.instance.horizon
        if self._solver is not None and limit <= self._solver.instance.horizon:
            return self._solver
        if self._solver is None:
            h = max(limit, self.lower_bound + GROUND_AHEAD)
        else:
            known = [q.horizon for q in self.cache.yes if q.kind in ("Q1", "Q2")]
            h = max(limit, min(known) + 2) if known else k
        h = min(k, h)
        self._solver = TeamSolver(self._grounding(h), options=self.options,
                                  threads=self.threads)
        return self._solver

    def _grounding(self, h: int) -> Instance:
        """The instance with horizon h instead of k (k itself if the fact is not found)."""
        k = self.instance.horizon
        fact = f"horizon({k})."
        if h >= k or self.instance.text.count(fact) != 1:
            return self.instance
        return dataclasses.replace(self.instance, text=self.instance.text.replace(
            fact, f"horizon({h})."), horizon=h)

    def check(self, q: Query) -> None:
        """Raise QueryError for a question outside the team's grounding."""
        k = self.instance.horizon
        if q.kind not in QUERY_KINDS:
            raise QueryError(f"unknown query kind {q.kind!r}; use Q1, Q2 or Q3")
        if not isinstance(q.horizon, int) or q.horizon < 0 or q.horizon > k:
            raise QueryError(f"{q}: horizon {q.horizon} is outside 0..{k} (max makespan)")
        if q.kind == "Q1":
            return
        if q.robot_type not in self.max_borrow and q.robot_type not in self.lendable:
            known = ", ".join(sorted(set(self.max_borrow) | set(self.lendable))) or "none"
            raise QueryError(f"{q}: unknown or non-exchangeable robot type "
                             f"{q.robot_type!r}; exchangeable types: {known}")
        if not isinstance(q.count, int) or q.count <= 0:
            raise QueryError(f"{q}: count {q.count} must be at least 1")
        if not isinstance(q.step, int) or q.step < 0 or q.step > q.horizon:
            raise QueryError(f"{q}: step {q.step} is outside 0..{q.horizon} (the horizon)")
        if q.kind == "Q3" and q.count > self.max_borrow.get(q.robot_type, 0):
            raise QueryError(f"{q}: count {q.count} exceeds the transfer bound "
                             f"{self.max_borrow.get(q.robot_type, 0)} for {q.robot_type}")

    def answer(self, q: Query) -> bool:
        self.check(q)
        self.stats.asked += 1
        known = self._trivial(q)
        if known is None:
            known = self.cache.lookup(q)
        if known is not None:
            return known
        self.stats.solved += 1
        lend = borrow = None
        if q.kind == "Q2":
            lend = (q.robot_type, q.count, min(q.step, q.horizon - 1))
        elif q.kind == "Q3":
            borrow = (q.robot_type, q.count, q.step)
        model = self.solver_for(q.horizon).solve(q.horizon, lend, borrow,
                                                 needed=self._needed(q))
        if model is None:
            self.cache.add(q, False)
            return False
        self.last_model = model
        self.cache.add(q, True)
        for fact in self.model_facts(model, q):
            self.cache.add(fact, True)
        return True

    def _needed(self, q: Query) -> bool:
        """Q3 with one borrowed robot fewer (Q1 for one) is known to be no: then every
        borrowed robot has to process (an exact redundant constraint, query.lp q_needed)."""
        if q.kind != "Q3":
            return False
        fewer = (_q1(q.horizon) if q.count == 1
                 else Query("Q3", q.horizon, q.robot_type, q.count - 1, q.step))
        return self._trivial(fewer) is False or self.cache.lookup(fewer) is False

    def _trivial(self, q: Query) -> Optional[bool]:
        if q.kind != "Q3" and q.horizon < self.lower_bound:
            return False
        if q.kind == "Q2" and (q.count > self.lendable.get(q.robot_type, 0) or q.horizon == 0):
            return False
        return None

    def model_facts(self, model: Model, q: Query) -> List[Query]:
        """Further yes answers shown by one plan (see module docstring)."""
        c = model.completion
        facts: List[Query] = []
        last_action: Dict[str, int] = {}
        first_action: Dict[str, int] = {}
        for robot, t in ([(a[0], a[-1]) for a in model.mv] + [(a[0], a[-1]) for a in model.chg]
                         + [(a[0], a[-1]) for a in model.proc]
                         + [(a[0], a[-1]) for a in model.charge]):
            last_action[robot] = max(last_action.get(robot, -1), t)
            first_action[robot] = min(first_action.get(robot, 10 ** 9), t)
        if q.kind in ("Q1", "Q2"):
            facts.append(_q1(c))
            leaving = dict(model.leave)
            at_pit = self._pit_times(model)
            for x, count in self.lendable.items():
                robots = [n for n, tx in self.instance.robot_type.items()
                          if tx == x and not n.startswith("borrowed:")]
                for l in range(0, c):
                    free = 0
                    for name in robots:
                        term = self.instance.term_of[name]
                        if term in leaving:
                            free += leaving[term] <= l
                        elif last_action.get(term, -1) < l and at_pit(term, l):
                            free += 1
                    if free:
                        facts.append(Query("Q2", c, x, min(free, count), l))
        if q.kind == "Q3":
            x, m, l = q.robot_type, q.count, q.step
            used = [t for t in (self.instance.term_of[f"borrowed:{x}:{i}"]
                                for i in range(1, m + 1)) if t in first_action]
            if not used:
                facts.append(_q1(c))
            else:
                facts.append(Query("Q3", c, x, len(used), max(l, min(first_action[t]
                                                                      for t in used))))
        return facts

    def _pit_times(self, model: Model) -> Callable[[str, int], bool]:
        """at_pit(robot term, t): whether the robot is at the pit stop at t in the model."""
        pit = self.instance.pit_stop
        starts = {self.instance.term_of[n]: c for n, c in self.instance.start.items()}
        moves: Dict[str, List[Tuple[int, Tuple[int, int]]]] = {}
        for robot, _c1, c2, t in model.mv:
            moves.setdefault(robot, []).append((t, c2))
        for robot in moves:
            moves[robot].sort()

        def at_pit(term: str, t: int) -> bool:
            cell = starts.get(term, pit)
            for step, to in moves.get(term, []):
                if step >= t:
                    break
                cell = to
            return cell == pit
        return at_pit

    # -- searches -------------------------------------------------------------------------------

    def min_makespan(self) -> Optional[int]:
        """Smallest L <= k with Q1(L) yes, None if none.

        Galloping upwards from the lower bound (lb, lb+1, lb+3, lb+7, ...), then a binary search
        between the last no and the first yes: questions far below the optimum are cheap
        (the redundant bounds refute them), loose yes-questions high above it are not."""
        k = self.instance.horizon
        lo, step, hi = self.lower_bound, 1, None
        while hi is None:
            probe = min(lo, k)
            if self.answer(_q1(probe)):
                hi = probe
            elif probe >= k:
                return None
            else:
                lo, step = probe + step, step * 2
                lo = min(lo, k)
        lo = max([self.lower_bound] + [q.horizon + 1 for q in self.cache.no
                                       if q.kind in ("Q1", "Q3")])
        while lo < hi:
            hi = min([hi] + [q.horizon for q in self.cache.yes if q.kind in ("Q1", "Q2")])
            if lo >= hi:
                break
            mid = (lo + hi) // 2
            if self.answer(_q1(mid)):
                hi = mid
            else:
                lo = mid + 1
        return hi

    def earliest_lend(self, horizon: int, count: int, robot_type: str) -> Optional[int]:
        """Smallest l with Q2(horizon, count, robot_type, l) yes, None if none."""
        last = horizon - 1
        if last < 0 or not self.answer(Query("Q2", horizon, robot_type, count, last)):
            return None
        lo, hi = 0, last
        while lo < hi:
            for q in self.cache.yes:
                if (q.kind == "Q2" and q.robot_type == robot_type and q.count >= count
                        and q.horizon <= horizon):
                    hi = min(hi, q.step)
            if lo >= hi:
                break
            mid = (lo + hi) // 2
            if self.answer(Query("Q2", horizon, robot_type, count, mid)):
                hi = mid
            else:
                lo = mid + 1
        return hi

    def latest_borrow(self, horizon: int, count: int, robot_type: str) -> Optional[int]:
        """Largest l with Q3(horizon, count, robot_type, l) yes, None if none."""
        if not self.answer(Query("Q3", horizon, robot_type, count, 0)):
            return None
        lo, hi = 0, horizon           # Q3(lo) yes; answer in lo..hi
        while lo < hi:
            for q in self.cache.yes:
                if q.horizon <= horizon and (q.kind in ("Q1", "Q2") or (
                        q.kind == "Q3" and q.robot_type == robot_type and q.count <= count)):
                    lo = max(lo, horizon if q.kind != "Q3" else min(q.step, horizon))
            if lo >= hi:
                break
            mid = (lo + hi + 1) // 2
            if self.answer(Query("Q3", horizon, robot_type, count, mid)):
                lo = mid
            else:
                hi = mid - 1
        return lo

    def run_task(self, task: Tuple[Any, ...]) -> Any:
        name, args = task[0], task[1:]
        if name == "answer":
            return self.answer(args[0])
        if name == "min_makespan":
            return self.min_makespan()
        if name == "earliest_lend":
            return self.earliest_lend(*args)
        if name == "latest_borrow":
            return self.latest_borrow(*args)
        raise ValueError(f"unknown task {name}")


# ---------------------------------------------------------------------------------------------
# Worker processes (--jobs)
# ---------------------------------------------------------------------------------------------

def _worker_main(conn: Any, engine_args: Tuple[Any, ...]) -> None:
    engine = QueryEngine(*engine_args)
    while True:
        message = conn.recv()
        if message is None:
            break
        task, yes, no = message
        engine.cache.merge(yes, no)
        before = (engine.stats.asked, engine.stats.solved)
        try:
            result = ("ok", engine.run_task(task))
        except Exception as err:  # noqa: BLE001 - reported to the parent as one line
            result = ("error", f"{type(err).__name__}: {err}")
        yes_facts, no_facts = engine.cache.facts()
        conn.send((result, yes_facts, no_facts,
                   engine.stats.asked - before[0], engine.stats.solved - before[1]))


class EnginePool:
    """`jobs` QueryEngines in forked worker processes; tasks run in parallel, answers merge into
    the parent's cache (and go back to every worker with its next task)."""

    def __init__(self, engine_args: Tuple[Any, ...], jobs: int, cache: AnswerCache,
                 stats: EngineStats):
        context = multiprocessing.get_context("fork")
        self.cache = cache
        self.stats = stats
        self.workers = []
        for _ in range(jobs):
            parent, child = context.Pipe()
            process = context.Process(target=_worker_main, args=(child, engine_args),
                                      daemon=True)
            process.start()
            child.close()
            self.workers.append((process, parent))

    def run(self, tasks: Sequence[Tuple[Any, ...]],
            progress: Optional[Callable[[Tuple[Any, ...], Any], None]] = None) -> List[Any]:
        results: List[Any] = [None] * len(tasks)
        pending = list(enumerate(tasks))
        busy: Dict[int, int] = {}
        from multiprocessing.connection import wait
        while pending or busy:
            for index, (_process, conn) in enumerate(self.workers):
                if index not in busy and pending:
                    task_index, task = pending.pop(0)
                    yes, no = self.cache.facts()
                    conn.send((task, yes, no))
                    busy[index] = task_index
            ready = wait([self.workers[i][1] for i in busy])
            for conn in ready:
                index = next(i for i in busy if self.workers[i][1] is conn)
                (status, value), yes, no, asked, solved = conn.recv()
                task_index = busy.pop(index)
                self.cache.merge(yes, no)
                self.stats.asked += asked
                self.stats.solved += solved
                if status == "error":
                    raise RuntimeError(value)
                results[task_index] = value
                if progress:
                    progress(tasks[task_index], value)
        return results

    def close(self) -> None:
        for process, conn in self.workers:
            try:
                conn.send(None)
            except (BrokenPipeError, OSError):
                pass
        for process, conn in self.workers:
            process.join(timeout=5)
            if process.is_alive():
                process.terminate()
        self.workers = []


def plan_actions(model: Model, instance: Instance) -> List[Dict[str, Any]]:
    """The model's actions as DESIGN §5 action objects, sorted by step and robot."""
    name = instance.name_of
    actions: List[Dict[str, Any]] = []
    for robot, _c1, c2, t in model.mv:
        actions.append({"t": t, "robot": name[robot], "action": "move", "to": [c2[0], c2[1]]})
    for robot, tool, t in model.chg:
        actions.append({"t": t, "robot": name[robot], "action": "change_tool", "tool": tool})
    for robot, toy, j, t in model.proc:
        actions.append({"t": t, "robot": name[robot], "action": "process", "toy": toy,
                        "stage": instance.stages[j - 1]})
    for robot, target, t in model.charge:
        actions.append({"t": t, "robot": name[robot], "action": "charge",
                        "target": name[target]})
    for robot, t in model.leave:
        actions.append({"t": t, "robot": name[robot], "action": "lend", "to": None})
    actions.sort(key=lambda a: (a["t"], a["robot"], a["action"]))
    return actions


def log(message: str) -> None:
    """Progress line on stderr."""
    print(message, file=sys.stderr, flush=True)


def cpu_count() -> int:
    return os.cpu_count() or 1
