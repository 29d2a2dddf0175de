"""The ROS-free core of the `team_planner` node: it owns the team's `TeamPlanner` for the
node's lifetime, serialises requests (one clingo Control answers one request at a time), keeps
the commitments the mediator assigned, and rebuilds the planner when perception reports new
obstacles. The node only converts messages and calls this class (STYLE §1).

The `handle_*` methods are the service handlers: every request is validated first (sizes and
ranges against `factory_planning.limits`, names against the team), refused with a one-line
reason (`Reply.ok = False`), and the host's state (planner, commitments, perceived obstacles,
the plan last published) changes only when the call succeeds. A plan equal to the one
published last is not published again (`Reply.publish`), so a no-op leaves the latched topic
and the bag alone.

Messages go to the `factory_planning.team_host` logger; the node routes the library's loggers
to rosout (`factory_planning.ros.logs`).
"""
from __future__ import annotations

import dataclasses
import logging
import threading
import traceback
from dataclasses import dataclass
from typing import (Any, Callable, Dict, FrozenSet, Iterable, List, Mapping, Optional,
                    Sequence, Tuple)

from factory_planning import limits
from factory_planning.hybrid import HybridError
from factory_planning.inputs import describe, one_line
from factory_planning.instance import RobotState, TeamState
from factory_planning.plan_io import TeamPlan, team_plan_to_json
from factory_planning.plan_schema import parse_borrowed
from factory_planning.protocol import BORROW, LEND, Commitment, Query
from factory_planning.query_engine import QueryError
from factory_planning.recoordination import initial_state, state_at
from factory_planning.scenario import NO_TOOL, SECONDARY_COSTS, Cell, Scenario, Team
from factory_planning.team_planner import PlanningError, TeamPlanner

_log = logging.getLogger(__name__)

PlannerFactory = Callable[[Scenario, str, int], TeamPlanner]


def _new_planner(scenario: Scenario, team_name: str, jobs: int) -> TeamPlanner:
    return TeamPlanner(scenario, team_name, jobs=jobs)


class RequestError(ValueError):
    """A service request refused before any work (one line)."""


@dataclass(frozen=True)
class ReplanRobot:
    """One robot of a replan request (factory_msgs/RobotState): battery None = no model."""
    robot: str
    cell: Cell
    tool: str = NO_TOOL
    battery: Optional[int] = None


@dataclass
class Reply:
    """A service handler's answer: `ok`, a one-line `error` otherwise, the plan, and whether
    it is new (to be published on the latched `plan`)."""
    ok: bool
    error: str = ""
    plan: Optional[TeamPlan] = None
    publish: bool = False

    @property
    def makespan(self) -> int:
        return self.plan.makespan if self.plan is not None else 0

    @property
    def optimal(self) -> bool:
        return bool(self.plan is not None and self.plan.optimal)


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
        self.published: Optional[Tuple[Any, ...]] = None      # the plan last published
        self.planner = make_planner(scenario, self.team.name, jobs)
        # The plan in use and the state it starts from (step, state, actions): a
        # re-coordination's questions are answered from the state it reaches at s. After a
        # replan that found no plan, the team's robots are held at that replan's state.
        self.base: Tuple[int, TeamState, List[Dict[str, Any]]] = (0, initial_state(self.team),
                                                                 [])
        self.held: Optional[Tuple[int, TeamState]] = None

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
            self.base, self.held = (0, initial_state(self.team), plan.actions), None
        return plan

    def state_for(self, step: int) -> TeamState:
        """The team's own state at `step` (a re-coordination's s): where its held robots stand
        after a replan with no plan, else where the plan in use takes it. Stays in the team."""
        if self.held is not None and self.held[0] <= step:
            return self.held[1]
        base_step, base_state, actions = self.base
        if step < (self.held[0] if self.held is not None else base_step):
            raise RequestError(f"from_step {step} is before step "
                               f"{self.held[0] if self.held is not None else base_step}, where "
                               "the team is held or its plan in use starts: the team's state "
                               "there is history")
        return state_at(self.team, self.scenario.robot_types, base_step, base_state, actions,
                        self.commitments, step)

    def answer_from(self, queries: Sequence[Query], kept: Sequence[Commitment]) -> List[bool]:
        """Answers to a re-coordination's questions (all from one step s) from the team's own
        state at s, keeping `kept`."""
        with self._lock:
            state = self.state_for(queries[0].from_step)
            return [self.planner.answer_from(q, state, kept) for q in queries]

    def assign_from(self, from_step: int, commitments: Sequence[Commitment],
                    horizon: Optional[int] = None) -> TeamPlan:
        """A re-coordination's new commitments (every commitment from s on): a plan from the
        team's state at s, which keeps what was executed before s; it becomes the plan in use."""
        with self._lock:
            state = self.state_for(from_step)
            plan = self.planner.replan(from_step, state, commitments,
                                       timeout_s=self.optimize_timeout_s)
            if horizon is not None and plan.makespan > horizon:
                raise PlanningError(f"{self.team.name}: no plan from step {from_step} within "
                                    f"{horizon} steps under the commitments (best "
                                    f"{plan.makespan})")
            self.commitments = list(commitments)
            self.base, self.held = (from_step, state, plan.actions), None
        return plan

    def replan(self, from_step: int, state: TeamState,
               extra_obstacles: Iterable[Cell] = ()) -> TeamPlan:
        """A plan from the executor's tracked state; `extra_obstacles` (cells found blocked at
        run time) join the perceived ones; the robots' current cells stay free, not their start
        cells. If that changes the obstacles the planner has, the replan runs on a new planner,
        which replaces the current one only if the replan succeeds: a failed replan leaves the
        planner (and so the team's answers to the mediator) exactly as it was."""
        try:
            plan = self._replan(from_step, state, extra_obstacles)
        except PlanningError:
            with self._lock:
                self.held = (from_step, state)     # the executor holds its robots there
            raise
        with self._lock:
            self.base, self.held = (from_step, state, plan.actions), None
        return plan

    def _replan(self, from_step: int, state: TeamState,
                extra_obstacles: Iterable[Cell] = ()) -> TeamPlan:
        extra = frozenset(extra_obstacles)
        with self._lock:
            if not extra:
                return self.planner.replan(from_step, state, self.commitments,
                                           timeout_s=self.optimize_timeout_s)
            cells = self.perceived | extra
            share, usable = self._with_obstacles(cells, {rs.cell for rs in state.robots.values()})
            if usable == self._usable:
                plan = self.planner.replan(from_step, state, self.commitments,
                                           timeout_s=self.optimize_timeout_s)
                self.perceived = cells
                return plan
            replacement = self._make_planner(share, self.team.name, self.jobs)
            try:
                plan = replacement.replan(from_step, state, self.commitments,
                                          timeout_s=self.optimize_timeout_s)
            except BaseException:
                replacement.close()
                raise
            self._install(replacement, cells, usable)
            return plan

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
        """Perceived obstacles (the whole current set); rebuilds the planner if the obstacles
        it has change. Returns whether the perceived set did."""
        cells = frozenset(cells)
        if cells == self.perceived:
            return False
        with self._lock:
            share, usable = self._with_obstacles(cells)
            if usable == self._usable:
                self.perceived = cells
            else:
                self._install(self._make_planner(share, self.team.name, self.jobs), cells,
                              usable)
        return True

    def _with_obstacles(self, cells: FrozenSet[Cell],
                        robot_cells: Optional[Iterable[Cell]] = None
                        ) -> Tuple[Scenario, FrozenSet[Cell]]:
        """The team's share with the perceived obstacles, and those it uses: cells a robot or
        a toy needs are kept free (a warning says so), since no plan could exist otherwise.
        `robot_cells`: where the robots stand (a replan), else their start cells."""
        ws = self.team.workspace
        robots = ({r.start for r in self.team.robots} if robot_cells is None
                  else set(robot_cells))
        needed = {ws.pit_stop} | robots | {ws.line_cell(t.slot) for t in self.team.toys}
        ignored = sorted(c for c in cells if c in needed or not ws.inside(c))
        if ignored:
            _log.warning("%s: perceived obstacles at %s%s ignored: the pit stop, %s and line "
                         "cells must stay free", self.team.name, ignored[:20],
                         f" (and {len(ignored) - 20} more)" if len(ignored) > 20 else "",
                         "robot start cells" if robot_cells is None else "the robots' cells")
        usable = frozenset(c for c in cells if c not in set(ignored))
        team = dataclasses.replace(self.team, workspace=dataclasses.replace(
            ws, obstacles=ws.obstacles | usable))
        return dataclasses.replace(self.scenario, teams=(team,)), usable

    def _install(self, replacement: TeamPlanner, cells: FrozenSet[Cell],
                 usable: FrozenSet[Cell]) -> None:
        """Make `replacement` the planner in use; the replaced one and its worker processes
        are closed."""
        old, self.planner = self.planner, replacement
        old.close()
        self.perceived = cells
        self._usable = usable
        _log.info("%s: %d perceived obstacle(s) now in the planning facts", self.team.name,
                  len(usable))

    # -- service handlers -----------------------------------------------------------------------

    def handle_query(self, queries: Sequence[Query],
                     kept: Sequence[Commitment] = ()) -> Tuple[List[bool], str]:
        """Answers, or ([], reason) for a refused batch (then no question is answered). A batch
        of a re-coordination (from_step s > 0) is all from one s, with the team's `kept`
        commitments; otherwise `kept` must be empty."""
        try:
            if len(queries) > limits.MAX_QUERIES_PER_BATCH:
                raise RequestError(f"{len(queries)} questions in one batch (limit "
                                   f"{limits.MAX_QUERIES_PER_BATCH})")
            steps = {q.from_step for q in queries}
            if len(steps) > 1:
                raise RequestError(f"questions from steps {sorted(steps)} in one batch; a "
                                   "batch asks from one step")
            since = steps.pop() if steps else 0
            if since:
                self._check_kept(kept, since)
                return self.answer_from(queries, kept), ""
            if kept:
                raise RequestError(f"{len(kept)} kept commitment(s) with questions from the "
                                   "start; kept commitments belong to a re-coordination")
            return self.answer(queries), ""
        except (RequestError, QueryError, PlanningError, HybridError) as err:
            return [], one_line(err)
        except Exception as err:  # noqa: BLE001 - a bug must not take the node down
            return [], self._internal("query", err)

    def handle_assign(self, commitments: Sequence[Commitment], horizon: Optional[int] = None,
                      optimize: Optional[str] = None, from_step: int = 0) -> Reply:
        """The optimal plan under the mediator's commitments; checked in full before planning
        (commitments against the team and the transfer bounds, horizon, criterion). With
        `from_step` s > 0 (a re-coordination) the plan starts from the team's state at s and
        the commitments are every commitment from s on."""
        try:
            self._check_assign(commitments, horizon, optimize)
            if from_step:
                self._check_kept(commitments, from_step)
                plan = self.assign_from(from_step, commitments, horizon)
                return Reply(ok=True, plan=plan, publish=self._note_published(plan))
            plan = self.assign(commitments, horizon=horizon, optimize=optimize)
            return Reply(ok=True, plan=plan, publish=self._note_published(plan))
        except (RequestError, QueryError, PlanningError, HybridError) as err:
            return Reply(ok=False, error=one_line(err))
        except Exception as err:  # noqa: BLE001 - a bug must not take the node down
            return Reply(ok=False, error=self._internal("assign", err))

    def handle_replan(self, from_step: int, robots: Sequence[ReplanRobot],
                      done: Sequence[str], extra_obstacles: Sequence[Cell]) -> Reply:
        """A plan from the executor's tracked state, every field checked against the team
        first; on any failure the planner, commitments and obstacles stay as they were."""
        try:
            state = self._check_replan(from_step, robots, done, extra_obstacles)
            plan = self.replan(from_step, state, extra_obstacles)
            return Reply(ok=True, plan=plan, publish=self._note_published(plan))
        except (RequestError, QueryError, PlanningError, HybridError) as err:
            return Reply(ok=False, error=one_line(err))
        except Exception as err:  # noqa: BLE001 - a bug must not take the node down
            return Reply(ok=False, error=self._internal("replan", err))

    def handle_obstacles(self, cells: Sequence[Cell]) -> bool:
        """Perceived obstacles from the team's `obstacles` topic; an oversized grid message is
        refused (RequestError), cells outside the grid are ignored by `_with_obstacles`."""
        ws = self.team.workspace
        if len(cells) > ws.width * ws.height:
            raise RequestError(f"{len(cells)} perceived cells on a {ws.width}x{ws.height} grid")
        return self.set_obstacles(cells)

    def _internal(self, what: str, err: Exception) -> str:
        _log.error("%s: %s failed unexpectedly (%s: %s); the planner is unchanged",
                   self.team.name, what, type(err).__name__, one_line(err, 200))
        _log.debug("%s", traceback.format_exc())
        return f"internal error in {what} ({type(err).__name__}); the planner is unchanged"

    def _note_published(self, plan: TeamPlan) -> bool:
        """Whether `plan` (with the commitments) differs from the plan published last; if so
        it becomes the published one."""
        key = (repr(team_plan_to_json(plan)), tuple(self.commitments))
        if key == self.published:
            return False
        self.published = key
        return True

    # -- request checks ---------------------------------------------------------------------------

    def _check_assign(self, commitments: Sequence[Commitment], horizon: Optional[int],
                      optimize: Optional[str]) -> None:
        k = self.scenario.max_makespan
        if len(commitments) > limits.MAX_COMMITMENTS:
            raise RequestError(f"{len(commitments)} commitments (limit {limits.MAX_COMMITMENTS})")
        if horizon is not None and not 0 <= horizon <= k:
            raise RequestError(f"horizon {horizon} is outside 0..{k} (max_makespan)")
        if optimize is not None and optimize not in ("makespan",) + SECONDARY_COSTS:
            raise RequestError(f"optimize {describe(optimize)} is not makespan, "
                               f"{', '.join(SECONDARY_COSTS)}")
        for c in commitments:
            if c.kind not in (LEND, BORROW):
                raise RequestError(f"commitment kind {describe(c.kind)} is not lend or borrow")
            if not 0 <= c.step <= k:
                raise RequestError(f"commitment {c.kind} at step {c.step}: outside 0..{k}")
        self.planner.check_commitments(commitments, k if horizon is None else horizon)

    def _check_kept(self, commitments: Sequence[Commitment], from_step: int) -> None:
        k = self.scenario.max_makespan
        if not 0 < from_step <= k:
            raise RequestError(f"from_step {from_step} is outside 1..{k} (max_makespan)")
        if len(commitments) > limits.MAX_COMMITMENTS:
            raise RequestError(f"{len(commitments)} commitments (limit {limits.MAX_COMMITMENTS})")
        for c in commitments:
            if c.kind not in (LEND, BORROW) or not from_step <= c.step <= k:
                raise RequestError(f"commitment {c}: not a lend or borrow at a step in "
                                   f"{from_step}..{k} (from_step..max_makespan)")

    def _check_replan(self, from_step: int, robots: Sequence[ReplanRobot], done: Sequence[str],
                      extra_obstacles: Sequence[Cell]) -> TeamState:
        team, ws, k = self.team, self.team.workspace, self.scenario.max_makespan
        if not 0 <= from_step <= k:
            raise RequestError(f"from_step {from_step} is outside 0..{k} (max_makespan)")
        borrowed: Dict[str, int] = {}
        for c in self.commitments:
            if c.kind == BORROW:
                borrowed[c.robot_type] = borrowed.get(c.robot_type, 0) + c.count
        own = {r.name: r for r in team.robots}
        if len(robots) > len(own) + sum(borrowed.values()):
            raise RequestError(f"{len(robots)} robots; the team has {len(own)} and borrows "
                               f"{sum(borrowed.values())}")
        capacity = team.type_capacities()
        states: Dict[str, RobotState] = {}
        for item in robots:
            name = item.robot
            if name in states:
                raise RequestError(f"robot {describe(name)} is listed twice")
            if name in own:
                robot_type, full = own[name].type, own[name].battery
            else:
                parsed = parse_borrowed(name) if isinstance(name, str) else None
                if parsed is None or not 1 <= parsed[1] <= borrowed.get(parsed[0], 0):
                    raise RequestError(f"robot {describe(name)} is neither a robot of "
                                       f"{team.name} nor one it borrows")
                robot_type, full = parsed[0], capacity.get(parsed[0])
            if not ws.inside(item.cell) or item.cell in ws.obstacles:
                raise RequestError(f"robot {name}: cell {describe(list(item.cell))} is not a "
                                   f"free cell of the {ws.width}x{ws.height} grid")
            charger = self.scenario.robot_types[robot_type].is_charger
            if item.tool != NO_TOOL and (charger or item.tool not in team.stages):
                raise RequestError(f"robot {name}: tool {describe(item.tool)} is not none or a "
                                   f"stage of {team.name}")
            if full is None and item.battery is not None:
                raise RequestError(f"robot {name}: battery {item.battery} given, but the robot "
                                   "has no battery model (send -1)")
            battery = item.battery
            if full is not None and battery is None:
                # the executor tracks a battery only when given its capacity (~batteries); an
                # unknown level is planned as full, as docs/execution.md says
                _log.warning("%s: replan: battery of %s unknown (-1); planned as full (%d)",
                             team.name, name, full)
                battery = full
            if full is not None and not 0 <= battery <= full:
                raise RequestError(f"robot {name}: battery {describe(battery)} is outside "
                                   f"0..{full} (its capacity)")
            states[name] = RobotState(cell=item.cell, tool=item.tool, battery=battery)
        toys = {t.id for t in team.toys}
        if len(done) > len(toys) * len(team.stages):
            raise RequestError(f"{len(done)} done stages; the team has {len(toys)} toys of "
                               f"{len(team.stages)} stages")
        for item in done:
            toy, _, stage = item.partition(":") if isinstance(item, str) else ("", "", "")
            if toy not in toys or stage not in team.stages:
                raise RequestError(f"done {describe(item)} is not <toy>:<stage> of "
                                   f"{team.name}")
        # Cells outside the grid are allowed (a move the driver could not finish may name one)
        # and ignored with a warning, as perceived ones are (_with_obstacles).
        if len(set(extra_obstacles)) > ws.width * ws.height:
            raise RequestError(f"{len(set(extra_obstacles))} extra obstacles on a "
                               f"{ws.width}x{ws.height} grid")
        return TeamState(robots=states, done=self.done_counts(done))

    # -- lifetime -------------------------------------------------------------------------------

    def close(self) -> None:
        """Close the planner in use (the node's shutdown hook)."""
        self.planner.close()
