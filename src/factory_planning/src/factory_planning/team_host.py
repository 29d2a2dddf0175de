"""The ROS-free core of the `team_planner` node: it owns the team's `TeamPlanner` for the
node's lifetime, serialises requests (one clingo Control answers one request at a time), keeps
the commitments the mediator assigned, and rebuilds the planner when perception reports new
obstacles. The node only converts messages and calls this class (STYLE §1).

Messages go to the `factory_planning.team_host` logger; the node routes the library's loggers
to rosout (`factory_planning.ros.logs`).
"""
from __future__ import annotations

import dataclasses
import logging
import threading
from typing import Callable, FrozenSet, Iterable, List, Mapping, Optional, Sequence

from factory_planning.instance import TeamState
from factory_planning.plan_io import TeamPlan
from factory_planning.protocol import Commitment, Query
from factory_planning.scenario import Cell, Scenario, Team
from factory_planning.team_planner import TeamPlanner

_log = logging.getLogger(__name__)

PlannerFactory = Callable[[Scenario, str, int], TeamPlanner]


def _new_planner(scenario: Scenario, team_name: str, jobs: int) -> TeamPlanner:
    return TeamPlanner(scenario, team_name, jobs=jobs)


class TeamPlannerHost:
    """One team's planner as a service: questions, assignments, replans, perceived obstacles.

    `close()` closes the planner in use (and its worker processes); a planner replaced by
    `set_obstacles` is closed when it is replaced, once."""

    def __init__(self, scenario: Scenario, jobs: int = 1,
                 optimize_timeout_s: Optional[float] = 60.0,
                 make_planner: PlannerFactory = _new_planner):
        self.scenario = scenario
        self.team: Team = scenario.teams[0]       # a team node is given only its own share
        self.jobs = jobs
        self.optimize_timeout_s = optimize_timeout_s
        self._make_planner = make_planner
        self._lock = threading.Lock()
        self.perceived: FrozenSet[Cell] = frozenset()
        self._usable: FrozenSet[Cell] = frozenset()   # perceived obstacles the planner has
        self.commitments: List[Commitment] = []
        self.planner = make_planner(scenario, self.team.name, jobs)

    # -- questions and plans ------------------------------------------------------------------

    def answer(self, queries: Sequence[Query]) -> List[bool]:
        with self._lock:
            return self.planner.answer_batch(queries)

    def assign(self, commitments: Sequence[Commitment], horizon: Optional[int] = None,
               optimize: Optional[str] = None) -> TeamPlan:
        """The optimal plan under the mediator's commitments; they are kept for replans."""
        with self._lock:
            plan = self.planner.plan(commitments, horizon=horizon, optimize=optimize,
                                     timeout_s=self.optimize_timeout_s)
            self.commitments = list(commitments)
        return plan

    def replan(self, from_step: int, state: TeamState,
               extra_obstacles: Iterable[Cell] = ()) -> TeamPlan:
        """A plan from the executor's tracked state; `extra_obstacles` (cells found blocked at
        run time) join the perceived ones first. The robots' current cells stay free, not their
        start cells."""
        extra = frozenset(extra_obstacles)
        with self._lock:
            if extra:
                self._rebuild(self.perceived | extra, {rs.cell for rs in state.robots.values()})
            return self.planner.replan(from_step, state, self.commitments,
                                       timeout_s=self.optimize_timeout_s)

    def done_counts(self, done: Iterable[str]) -> Mapping[str, int]:
        """Stages done per toy from `toy:stage` items (the highest stage of each toy counts)."""
        counts: dict = {}
        for item in done:
            toy, _, stage = item.partition(":")
            if stage in self.team.stages:
                counts[toy] = max(counts.get(toy, 0), self.team.stages.index(stage) + 1)
        return counts

    # -- perception -----------------------------------------------------------------------------

    def set_obstacles(self, cells: Iterable[Cell]) -> bool:
        """Perceived obstacles (the whole current set); rebuilds the planner if they changed.
        Returns whether they did."""
        cells = frozenset(cells)
        if cells == self.perceived:
            return False
        with self._lock:
            self._rebuild(cells)
        return True

    def _rebuild(self, cells: FrozenSet[Cell],
                 robot_cells: Optional[Iterable[Cell]] = None) -> None:
        """A new planner with the perceived obstacles (grid and motion checker); cells a robot
        or a toy needs are kept free (a warning says so), since no plan could exist otherwise.
        `robot_cells`: where the robots stand (a replan), else their start cells. No rebuild if
        the planner already has exactly these obstacles. The replaced planner and its worker
        processes are closed."""
        ws = self.team.workspace
        robots = ({r.start for r in self.team.robots} if robot_cells is None
                  else set(robot_cells))
        needed = {ws.pit_stop} | robots | {ws.line_cell(t.slot) for t in self.team.toys}
        ignored = sorted(c for c in cells if c in needed or not ws.inside(c))
        if ignored:
            _log.warning("%s: perceived obstacles at %s ignored: the pit stop, %s and line "
                         "cells must stay free", self.team.name, ignored,
                         "robot start cells" if robot_cells is None else "the robots' cells")
        usable = frozenset(c for c in cells if c not in ignored)
        self.perceived = cells
        if usable == self._usable:
            return
        team = dataclasses.replace(self.team, workspace=dataclasses.replace(
            ws, obstacles=ws.obstacles | usable))
        scenario = dataclasses.replace(self.scenario, teams=(team,))
        replacement = self._make_planner(scenario, team.name, self.jobs)
        old, self.planner = self.planner, replacement
        old.close()
        self._usable = usable
        _log.info("%s: %d perceived obstacle(s) now in the planning facts", self.team.name,
                  len(usable))

    # -- lifetime -------------------------------------------------------------------------------

    def close(self) -> None:
        """Close the planner in use (the node's shutdown hook)."""
        self.planner.close()
