"""The multi-shot clingo loop of the team planner (clingo Python API, no #script, no binary;
STYLE §12).

`TeamSolver` is one long-lived `clingo.Control` grounded once for an instance (its horizon is
chosen by `query_engine.QueryEngine.solver_for`). The mediator's questions are answered by
setting the externals of `query.lp` and solving again; nothing is re-grounded, and clauses
learned by one query help the next. With hybrid reasoning (`instance.hybrid`), every model is
checked and, while the check adds constraints, the same question is solved again on the same
Control (a loop; `feasibility.max_replans` bounds it).
"""
from __future__ import annotations

import logging
import os
import time
from dataclasses import dataclass
from typing import Callable, List, Optional, Sequence, Tuple

import clingo

from factory_planning.instance import Instance
from factory_planning.model import Model, read_model
from factory_planning.paths import team_encoding

DEFAULT_OPTIONS = ("--config=handy",)
# FACTORY_PLANNER_DEBUG=1: per-solve timings at DEBUG on this module's logger
DEBUG = bool(os.environ.get("FACTORY_PLANNER_DEBUG"))

_log = logging.getLogger(__name__)


@dataclass
class SolverStats:
    solves: int = 0
    solve_s: float = 0.0
    ground_s: float = 0.0


class TeamSolver:
    """A clingo Control with the team encoding, the instance and the query externals."""

    def __init__(self, instance: Instance, extra_facts: str = "",
                 options: Sequence[str] = DEFAULT_OPTIONS, threads: int = 1,
                 program: str = "team.lp"):
        self.instance = instance
        self.program = program
        self.stats = SolverStats()
        started = time.perf_counter()
        self.ctl = clingo.Control([*options, f"--parallel-mode={threads}"],
                                  logger=lambda code, msg: None)
        self.ctl.load(str(team_encoding(program)))    # team.lp, or relaxation.lp for bounds
        self.ctl.load(str(team_encoding("query.lp")))
        self.ctl.add("base", [], instance.text + extra_facts)
        self.ctl.ground([("base", [])])
        self.hybrid = instance.hybrid          # factory_planning.hybrid.Feasibility or None
        if self.hybrid is not None:
            self.hybrid.attach(self)
        self.stats.ground_s = time.perf_counter() - started
        if DEBUG:
            _log.debug("      ground %.2f s", self.stats.ground_s)
        self._true: List[clingo.Symbol] = []
        self._optimizing = False

    @property
    def assumed(self) -> Tuple[clingo.Symbol, ...]:
        """The query externals set true for the current question."""
        return tuple(self._true)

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

    def _repaired(self, model: Optional[Model]) -> bool:
        """Hybrid: whether the model failed a check (constraints were added: solve again)."""
        return model is not None and self.hybrid is not None and self.hybrid.repair(self, model)

    def solve(self, limit: int, lend: Optional[Tuple[str, int, int]] = None,
              borrow: Optional[Tuple[str, int, int]] = None,
              needed: bool = False) -> Optional[Model]:
        """A plan done by `limit` under at most one lend and one borrow, or None. `needed`:
        every borrowed robot must process (q_needed in query.lp; only when one robot fewer is
        known not to suffice)."""
        atoms = self.externals(limit, lend, borrow)
        if needed and borrow is not None:
            atoms.append(clingo.Function("q_needed", []))
        while True:
            self._set(atoms)
            model = self._solve_once(lambda: f"limit={limit} lend={lend} borrow={borrow}")
            if not self._repaired(model):
                return model

    def _solve_once(self, describe: Callable[[], str]) -> Optional[Model]:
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
            _log.debug("      solve %s: %s %.2f s", describe(),
                       f"sat c={found[0].completion}" if found else "unsat", elapsed)
        return found[0] if found else None

    def optimize(self, limit: int, program: str, timeout_s: Optional[float] = None
                 ) -> Optional[Model]:
        """Best plan by `limit` for the minimize statement in `program` (ground once); stops
        after timeout_s with the best plan so far (Model.optimal tells whether proven)."""
        if not self._optimizing:
            self.ctl.add("optimize", [], program)
            self.ctl.ground([("optimize", [])])
            self._optimizing = True
        while True:
            self._set(self.externals(limit))
            best, proven = self._optimize_once(timeout_s)
            if not self._repaired(best):
                break
        if best is None:
            return None
        best.optimal = proven
        return best

    def _optimize_once(self, timeout_s: Optional[float]) -> Tuple[Optional[Model], bool]:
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
        return (best[0] if best else None), bool(result.exhausted) and finished
