"""The team planner: ROS-free library API used by the team node and the mediator.

    planner = TeamPlanner(scenario, "team1", jobs=2)
    planner.answer(Query("Q2", 20, "wet_worker", 1, 5))      # -> bool
    planner.min_makespan()                                     # -> int or None
    planner.plan([Commitment("lend", "wet_worker", 1, 5)])     # -> TeamPlan (DESIGN §5 actions)

Queries are answered by one long-lived clingo Control (`solver.TeamSolver`, driven by
`query_engine.QueryEngine`); with jobs > 1 batches run on that many engines in worker processes
(`engine_pool`). Facts come from the one translator, `instance.team_facts`, for whatever horizon
a Control is grounded for.
"""
from __future__ import annotations

import dataclasses
import itertools
import time
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

from factory_planning import hybrid, limits
from factory_planning.costs import (FUEL_SCALE, NON_MOVE_TIME_S, TIME_SCALE, MoveTimeEstimate,
                                    plan_costs, structural_bound, trapezoid_time_s)
from factory_planning.engine_pool import EnginePool
from factory_planning.instance import (Instance, RobotState, TeamState, allowed_moves,
                                       borrowed_term, shortest_paths, team_facts)
from factory_planning.model import plan_actions
from factory_planning.paths import team_encoding
from factory_planning.plan_io import TeamPlan
from factory_planning.plan_schema import borrowed_arrivals, parse_borrowed
from factory_planning.protocol import Commitment, Query
from factory_planning.query_engine import EngineStats, QueryEngine, QueryError
from factory_planning.scenario import SECONDARY_COSTS, Cell, Scenario, Team
from factory_planning.solver import DEFAULT_OPTIONS, TeamSolver

__all__ = ["TeamPlanner", "Query", "QueryError", "Commitment", "PlanningError", "NoPlanError",
           "TeamPlan",
           "TeamState", "RobotState"]

DEFAULT_OPTIMIZE_TIMEOUT_S = 60.0
# the share of a cost search's cap kept for the collision-free relaxation, whose lower bound
# is reported (far tighter than the structural one) if the search is stopped (docs/planner.md);
# the search gets the rest, so a capped plan stays within its cap
RELAXATION_CAP_SHARE = 0.2
# costs written over the action counts of optimize-bounds.lp (early weighs each action by its
# step, which the counts cannot bound; time measured mixed: docs/planner.md)
BOUNDED_COSTS = ("actions", "fuel")


class PlanningError(Exception):
    """No plan exists under the given commitments and horizon, or bad commitments (one line)."""


class NoPlanError(PlanningError):
    """The request was fine, but no plan exists (or none was found in time): cogfactory exit 3."""


class TeamPlanner:
    """Planner of one team: answers queries and computes optimal plans."""

    def __init__(self, scenario: Scenario, team_name: str, jobs: int = 1,
                 options: Sequence[str] = DEFAULT_OPTIONS,
                 progress: Optional[Callable[[str], None]] = None):
        try:
            self.team: Team = scenario.team(team_name)
        except KeyError:
            raise PlanningError(f"{scenario.source}: no team {team_name!r}; teams: "
                                f"{', '.join(scenario.team_names)}") from None
        team_encoding("team.lp")          # fail early if the encodings are missing
        self.scenario = scenario
        self.jobs = max(1, jobs)
        self.options = tuple(options)
        self.progress = progress or (lambda message: None)
        self.k = scenario.max_makespan
        self.max_borrow = {x: n for x, n in scenario.transfer.max_robots.items()
                           if scenario.robot_types[x].exchangeable}
        self.lendable = {x: sum(1 for r in self.team.robots if r.type == x)
                         for x, rt in scenario.robot_types.items() if rt.exchangeable}
        self.lendable = {x: n for x, n in self.lendable.items() if n}
        try:                              # hybrid reasoning: None without `feasibility:`
            self.hybrid = hybrid.for_team(scenario, self.team)
        except hybrid.HybridError as err:
            raise PlanningError(f"{scenario.source}: {err}") from None
        self.lower_bound = lower_bound(self.team, scenario)
        self._time_estimate: Optional[MoveTimeEstimate] = None    # chosen on the first `time`
        self._engine_args = (self._query_facts, self.k, self.max_borrow, self.lendable,
                             self.options, 1, self.lower_bound)
        self.engine = QueryEngine(*self._engine_args)
        self._pool: Optional[EnginePool] = None

    def _query_facts(self, horizon: int) -> Instance:
        """The facts the query engine grounds for `horizon`: every borrowable robot."""
        return team_facts(self.team, self.scenario.robot_types, horizon,
                          borrowable={x: n for x, n in self.max_borrow.items() if n},
                          moves=self.hybrid.moves() if self.hybrid else None, hybrid=self.hybrid)

    def time_estimate(self, criterion: Optional[str] = None) -> MoveTimeEstimate:
        """The move time estimate of costs and time facts: the trapezoid until a plan optimises
        `time`, then the OMPL library's when it is built (hybrid.move_time_estimate)."""
        if criterion == "time" and self._time_estimate is None:
            self._time_estimate = hybrid.move_time_estimate()
        return self._time_estimate or trapezoid_time_s

    # -- queries --------------------------------------------------------------------------------

    @property
    def stats(self) -> EngineStats:
        return self.engine.stats

    def answer(self, query: Query) -> bool:
        return self.engine.answer(query)

    def answer_batch(self, queries: Sequence[Query]) -> List[bool]:
        for query in queries:
            self.engine.check(query)
        return self.run([("answer", q) for q in queries])

    def min_makespan(self) -> Optional[int]:
        return self.run([("min_makespan",)])[0]

    def earliest_lend(self, horizon: int, count: int, robot_type: str) -> Optional[int]:
        self.engine.check(Query("Q2", horizon, robot_type, count, 0))
        return self.run([("earliest_lend", horizon, count, robot_type)])[0]

    def latest_borrow(self, horizon: int, count: int, robot_type: str) -> Optional[int]:
        self.engine.check(Query("Q3", horizon, robot_type, count, 0))
        return self.run([("latest_borrow", horizon, count, robot_type)])[0]

    def run(self, tasks: Sequence[Tuple[Any, ...]],
            on_result: Optional[Callable[[Tuple[Any, ...], Any], None]] = None) -> List[Any]:
        """Run search tasks ('answer', q) / ('min_makespan',) / ('earliest_lend', L, m, x) /
        ('latest_borrow', L, m, x): in this process if jobs == 1, else on the worker pool."""
        if self.jobs == 1 or len(tasks) == 1 and self._pool is None:
            results = []
            for task in tasks:
                results.append(self.engine.run_task(task))
                if on_result:
                    on_result(task, results[-1])
            return results
        if self._pool is None:
            self._pool = EnginePool(self._engine_args, self.jobs, self.engine.cache,
                                    self.engine.stats)
        return self._pool.run(tasks, on_result)

    def close(self) -> None:
        if self._pool is not None:
            self._pool.close()
            self._pool = None

    def __enter__(self) -> "TeamPlanner":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    def answer_from(self, query: Query, state: TeamState,
                    kept: Sequence[Commitment] = ()) -> bool:
        """A re-coordination's question about the remaining problem (docs/coordination.md):
        can the team, from `state` at step s = `query.from_step`, keeping the commitments `kept`
        (transfers under way) and taking on the question's lend (Q2: m robots of x leaving at
        step l; leaving later is never harder, a robot can wait at the pit stop) or borrow (Q3:
        arriving at step l), finish by step L = `query.horizon`? A fresh Control per question,
        as a replan does: the state is not the one the long-lived engine was grounded for."""
        s = query.from_step
        self.engine.check(dataclasses.replace(query, from_step=0))
        if not 0 < s <= self.k:
            raise QueryError(f"{query}: from_step {s} is outside 1..{self.k}")
        if query.horizon < s:
            return False
        commitments = list(kept)
        if query.kind == "Q2":
            present = sum(1 for name in state.robots if parse_borrowed(name) is None
                          and self.team.robot(name).type == query.robot_type)
            # leaving at some step <= l: at the latest at L - 1, the last step with an action
            step = min(query.step, query.horizon - 1)
            if step < s or query.count > present:
                return False       # no lend in the past, nor of robots the team no longer has
            commitments.append(Commitment("lend", query.robot_type, query.count, step))
        elif query.kind == "Q3":
            if query.step <= s:
                return False       # a robot cannot arrive before the step asked from
            commitments.append(Commitment("borrow", query.robot_type, query.count, query.step))
        future = [c for c in commitments if c.step > s or (c.step == s and c.kind == "lend")]
        self.check_commitments(future, query.horizon, s)
        relative = query.horizon - s
        shifted = [Commitment(c.kind, c.robot_type, c.count, c.step - s) for c in future]
        instance, extra = self._plan_instance(shifted, relative, state, self.time_estimate())
        return TeamSolver(instance, extra, self.options).solve(relative) is not None

    # -- plans ----------------------------------------------------------------------------------

    def check_commitments(self, commitments: Sequence[Commitment], horizon: int,
                          from_step: int = 0) -> None:
        lent: Dict[str, int] = {}
        for c in commitments:
            where = f"{self.team.name}: commitment {c.kind} {c.count} {c.robot_type} at {c.step}"
            if c.kind not in ("lend", "borrow"):
                raise PlanningError(f"{where}: kind must be lend or borrow")
            rt = self.scenario.robot_types.get(c.robot_type)
            if rt is None or not rt.exchangeable:
                raise PlanningError(f"{where}: {c.robot_type!r} is not an exchangeable type")
            if c.count <= 0:
                raise PlanningError(f"{where}: count must be at least 1")
            if c.kind == "borrow" and c.count > self.max_borrow.get(c.robot_type, 0):
                raise PlanningError(f"{where}: count {c.count} is above the transfer bound "
                                    f"{self.max_borrow.get(c.robot_type, 0)} for {c.robot_type}")
            if not from_step <= c.step <= horizon:
                raise PlanningError(f"{where}: step outside {from_step}..{horizon}")
            if c.kind == "lend":
                lent[c.robot_type] = lent.get(c.robot_type, 0) + c.count
        for x, n in lent.items():
            if n > self.lendable.get(x, 0):
                raise PlanningError(f"{self.team.name}: commitments lend {n} {x}, the team has "
                                    f"{self.lendable.get(x, 0)}")
        borrowed = sum(c.count for c in commitments if c.kind == "borrow")
        ws = self.team.workspace
        atoms = ((len(self.team.robots) + borrowed) * (ws.width * ws.height - len(ws.obstacles))
                 * (horizon + 1))
        if atoms > limits.MAX_GROUND_ATOMS:        # same bound as the scenario's (limits.py)
            raise PlanningError(f"{self.team.name}: commitments borrow {borrowed} robots; the "
                                f"plan would ground ~{atoms} atoms (limit "
                                f"{limits.MAX_GROUND_ATOMS})")

    def plan(self, commitments: Sequence[Commitment] = (), horizon: Optional[int] = None,
             optimize: Optional[str] = None,
             timeout_s: Optional[float] = DEFAULT_OPTIMIZE_TIMEOUT_S) -> TeamPlan:
        """Minimum-makespan plan (makespan <= horizon, default k) under the commitments, then
        re-optimised for `optimize` (default: the team's secondary criterion; 'makespan' for
        none)."""
        horizon = self.k if horizon is None else horizon
        if not 0 <= horizon <= self.k:
            raise PlanningError(f"{self.team.name}: horizon {horizon} outside 0..{self.k}")
        self.check_commitments(commitments, horizon)
        return self._plan(commitments, horizon, optimize, timeout_s, state=None, offset=0)

    def replan(self, from_step: int, state: TeamState, commitments: Sequence[Commitment] = (),
               optimize: Optional[str] = None,
               timeout_s: Optional[float] = DEFAULT_OPTIMIZE_TIMEOUT_S) -> TeamPlan:
        """Plan from `state` at step `from_step` (absolute steps in and out); commitments before
        from_step are history and ignored."""
        if not 0 <= from_step <= self.k:
            raise PlanningError(f"{self.team.name}: replan step {from_step} outside 0..{self.k}")
        for name in state.robots:
            if parse_borrowed(name) is None and name not in {r.name for r in self.team.robots}:
                raise PlanningError(f"{self.team.name}: state names unknown robot {name!r}")
        future = [c for c in commitments
                  if c.step > from_step or (c.step == from_step and c.kind == "lend")]
        future = _early_arrivals_fulfil(future, commitments, from_step, state)
        self.check_commitments(future, self.k, from_step)
        shifted = [Commitment(c.kind, c.robot_type, c.count, c.step - from_step) for c in future]
        return self._plan(shifted, self.k - from_step, optimize, timeout_s, state=state,
                          offset=from_step)

    def _plan(self, commitments: Sequence[Commitment], horizon: int, optimize: Optional[str],
              timeout_s: Optional[float], state: Optional[TeamState], offset: int) -> TeamPlan:
        started = time.perf_counter()
        criterion = optimize if optimize is not None else (self.team.secondary_cost or
                                                           "makespan")
        if criterion not in ("makespan",) + SECONDARY_COSTS:
            raise PlanningError(f"unknown optimisation {criterion!r}; use makespan, "
                                f"{', '.join(SECONDARY_COSTS[:-1])} or {SECONDARY_COSTS[-1]}")
        estimate = self.time_estimate(criterion)      # OMPL time estimates when available
        instance, extra = self._plan_instance(commitments, horizon, state, estimate)
        lo = max([0] + [c.step + 1 for c in commitments if c.kind == "lend"])
        if state is None and not any(c.kind == "borrow" for c in commitments):
            lo = max(lo, self.lower_bound)
        makespan: Optional[int] = None
        # The long-lived query engine (grounded for k) settles these without a new grounding.
        if state is None and not commitments:
            makespan = self.min_makespan()
            if makespan is not None and makespan > horizon:
                makespan = None
        elif state is None and len(commitments) == 1:
            c = commitments[0]
            kind = "Q2" if c.kind == "lend" else "Q3"
            makespan = self._min_with(lambda L: self.answer(Query(kind, L, c.robot_type,
                                                                 c.count, c.step)),
                                      max(lo, c.step), horizon)
        else:
            solver = TeamSolver(instance, extra, self.options)
            makespan = self._min_with(lambda L: solver.solve(L) is not None, lo, horizon)
        if makespan is None:
            raise NoPlanError(f"{self.team.name}: no plan within {horizon + offset} steps "
                                "under the commitments")
        self.progress(f"{self.team.name}: minimum makespan {makespan + offset}")
        # a fresh Control grounded for exactly the makespan for the final (optimised) plan
        instance, extra = self._plan_instance(commitments, makespan, state, estimate)
        solver = TeamSolver(instance, extra, self.options)
        optimise_started = time.perf_counter()
        capped = False
        if criterion == "makespan":
            model = solver.solve(makespan)
        elif timeout_s is not None and timeout_s <= 0:
            model, capped = solver.solve(makespan), True      # a cap of 0: the first plan
        else:
            program = self._cost_program(criterion)
            search_s = timeout_s
            if timeout_s is not None and self.hybrid is None:
                search_s = (1.0 - RELAXATION_CAP_SHARE) * timeout_s
            model = solver.optimize(makespan, program, search_s)
            if model is None:           # the cap came before the first plan: take any plan
                model, capped = solver.solve(makespan), True
            else:
                capped = not model.optimal
        if model is None:
            raise NoPlanError(f"{self.team.name}: no plan found in time for makespan "
                                f"{makespan + offset}")
        actions = plan_actions(model, instance)
        for action in actions:
            action["t"] += offset
        types = {name: self.scenario.robot_types[x] for name, x in instance.robot_type.items()}
        start = {name: cell for name, cell in instance.start.items()}
        costs = plan_costs(actions, start, types, self.team.workspace.cell_size,
                           self.team.workspace.pit_stop, estimate)
        shown = criterion if criterion != "makespan" else "actions"
        optimal, bound = criterion == "makespan" or not capped, {}
        if not optimal:
            bound = {shown: self._cost_bound(shown, commitments, state, estimate)}
            # the rest of the cap (not with hybrid reasoning: its checks belong to one Control)
            left_s = (timeout_s - (time.perf_counter() - optimise_started)
                      if timeout_s is not None else 0.0)
            if criterion != "makespan" and left_s > 0.05 and self.hybrid is None:
                relaxed = self._relaxed_bound(criterion, instance, extra, makespan, left_s)
                if relaxed is not None:
                    bound[shown] = max(bound[shown], relaxed)
            optimal = costs[shown] <= bound[shown]       # the bound itself proves the plan
            self.progress(f"{self.team.name}: {shown} {costs[shown]:g} "
                          + ("meets its lower bound" if optimal else
                             f"not proven optimal (cap {timeout_s:g} s): lower bound "
                             f"{bound[shown]:g}"))
        return TeamPlan(team=self.team.name, makespan=makespan + offset,
                        cost={shown: costs[shown]}, actions=actions, optimal=optimal,
                        cost_bound={} if optimal else bound,
                        cost_cap_s=timeout_s if criterion != "makespan" else None,
                        all_costs=costs,
                        stats={"criterion": criterion,
                               "seconds": round(time.perf_counter() - started, 3),
                               "optimize_s": round(time.perf_counter() - optimise_started, 3),
                               **({"feasibility": self.hybrid.report()} if self.hybrid else {})})

    @staticmethod
    def _cost_program(criterion: str) -> str:
        """The optimisation part for `criterion`: optimize-<criterion>.lp, after
        optimize-bounds.lp for the costs written over the action counts."""
        bounds = (team_encoding("optimize-bounds.lp").read_text()
                  if criterion in BOUNDED_COSTS else "")
        return (bounds + team_encoding(f"optimize-{criterion}.lp").read_text()
                + f"\naction_time({round(TIME_SCALE * NON_MOVE_TIME_S)}).\n")

    def _relaxed_bound(self, criterion: str, instance: Instance, extra: str, makespan: int,
                       cap_s: float) -> Optional[float]:
        """A lower bound of `criterion` from the team problem without collisions
        (relaxation.lp), in the plan's units: every plan is a plan of the relaxation, so none
        costs less than the relaxation's optimum, nor than a lower bound of it. Core-guided
        (usc) so that a search stopped by cap_s still leaves a proven lower bound; None if it
        proved none."""
        solver = TeamSolver(instance, extra, (*self.options, "--opt-strategy=usc"),
                            program="relaxation.lp")
        model = solver.optimize(makespan, self._cost_program(criterion), cap_s)
        if model is not None and model.optimal and model.cost:
            value = model.cost[0]
        else:
            lower = solver.ctl.statistics.get("summary", {}).get("lower") or [0]
            value = lower[0]
        if value <= 0:
            return None
        # integer hundredths (fuel) or milliseconds (time), as plan_costs rounds the plan's
        if criterion == "fuel":
            return round(int(value) / FUEL_SCALE, 2)
        if criterion == "time":
            return round(int(value) / TIME_SCALE, 3)
        return int(value)

    def _cost_bound(self, criterion: str, commitments: Sequence[Commitment],
                    state: Optional[TeamState], estimate: MoveTimeEstimate) -> float:
        """The structural lower bound of `costs.structural_bound` for this plan's start: the
        toys' remaining stages, the robots present (own, or the replan state's) and the
        borrowed ones arriving at the pit stop with no tool."""
        ws = self.team.workspace
        done = state.done if state is not None else {}
        tasks = [(toy.id, ws.line_cell(toy.slot), stage) for toy in self.team.toys
                 for stage in self.team.stages[done.get(toy.id, 0):]]
        if state is not None:
            present = [(name, rs.cell, rs.tool) for name, rs in state.robots.items()]
        else:
            present = [(r.name, r.start, r.tool) for r in self.team.robots]
        robots = []
        for name, cell, tool in present:
            parsed = parse_borrowed(name)
            robot_type = parsed[0] if parsed else self.team.robot(name).type
            usable = tool in self.scenario.robot_types[robot_type].stages
            robots.append((cell, tool if usable else "none"))
        robots += [(ws.pit_stop, "none") for c in commitments if c.kind == "borrow"]
        shortest = min([estimate(self.scenario.robot_types[r.type], ws.cell_size)
                        for r in self.team.robots] or [0.0])
        return structural_bound(criterion, tasks, robots, ws.pit_stop, shortest)

    @staticmethod
    def _min_with(feasible: Callable[[int], bool], lo: int, hi: int) -> Optional[int]:
        """Smallest L in lo..hi with feasible(L) (monotone), None if not feasible(hi)."""
        if lo > hi or not feasible(hi):
            return None
        while lo < hi:
            mid = (lo + hi) // 2
            if feasible(mid):
                hi = mid
            else:
                lo = mid + 1
        return hi

    def _plan_instance(self, commitments: Sequence[Commitment], horizon: int,
                       state: Optional[TeamState], estimate: MoveTimeEstimate
                       ) -> Tuple[Instance, str]:
        """Instance facts for a plan: commitments become lend/3 and arrive/2 facts."""
        borrow_total: Dict[str, int] = {}
        for c in commitments:
            if c.kind == "borrow":
                borrow_total[c.robot_type] = borrow_total.get(c.robot_type, 0) + c.count
        instance = team_facts(self.team, self.scenario.robot_types, horizon,
                              borrowable=borrow_total, state=state, time_estimate=estimate,
                              moves=self.hybrid.moves() if self.hybrid else None,
                              hybrid=self.hybrid)
        taken: Dict[str, int] = {}
        for name in (state.robots if state is not None else {}):
            parsed = parse_borrowed(name)
            if parsed:
                taken[parsed[0]] = max(taken.get(parsed[0], 0), parsed[1])
        facts = ["% commitments"]
        lends: Dict[Tuple[str, int], int] = {}
        for c in commitments:
            if c.kind == "lend":
                lends[(c.robot_type, c.step)] = lends.get((c.robot_type, c.step), 0) + c.count
        for (x, step), count in sorted(lends.items()):
            facts.append(f"lend({x},{count},{step}).")
        for arrival in borrowed_arrivals(commitments, numbered=taken):
            robot_type, index = parse_borrowed(arrival.robot)
            facts.append(f"arrive({borrowed_term(robot_type, index)},{arrival.step}).")
        facts.append(f"limit({horizon}).")
        return instance, "\n".join(facts) + "\n"


def lower_bound(team: Team, scenario: Scenario) -> int:
    """A cheap lower bound on the makespan: per toy, the earliest step each stage can start
    (a capable robot reaching the toy's cell with the tool, via the pit stop if needed) plus
    one step per stage; per slot, the first start plus one step per stage of its toys."""
    ws = team.workspace
    cells = [c for c in ws.cells() if ws.free(c)]
    dist = shortest_paths(cells, allowed_moves(ws))
    if any(r.start not in dist for r in team.robots):
        return 0        # a start cell perceived blocked at run time (replans): no useful bound
    inf = 10 ** 6
    pit = ws.pit_stop

    def ready(stage: str, cell: Tuple[int, int]) -> int:
        best = inf
        for robot in team.robots:
            if stage not in scenario.robot_types[robot.type].stages:
                continue
            if robot.tool == stage:
                best = min(best, dist[robot.start].get(cell, inf))
            else:
                best = min(best, dist[robot.start].get(pit, inf) + 1 + dist[pit].get(cell, inf))
        return best

    bound = 0
    per_slot: Dict[int, int] = {}
    for toy in team.toys:
        cell = ws.line_cell(toy.slot)
        t = -1
        for stage in team.stages:
            t = max(t + 1, ready(stage, cell))
        if t >= inf:
            return 0            # some stage needs a borrowed robot: no useful bound
        bound = max(bound, t + 1)
        per_slot[toy.slot] = per_slot.get(toy.slot, 0) + len(team.stages)
    for slot, work in per_slot.items():
        cell = ws.line_cell(slot)
        if cell == pit:
            continue
        first = min(ready(s, cell) for s in team.stages)
        bound = max(bound, first + work)
    return max(bound, work_bound(team, scenario, dist))


def work_bound(team: Team, scenario: Scenario, dist: Dict[Cell, Dict[Cell, int]]) -> int:
    """A lower bound on the makespan from the work of the robots that can do a set of stages
    (a relaxation without collisions, stage order or batteries; docs/planner.md).

    For every set S of the team's stages, let the robots able to do some stage of S be the
    only ones that process S. A robot r cannot process before e_r (the earliest step it stands
    at a cell with S-work holding a tool of S, `ready`), and does one action per step, so u
    robots do at most sum (L - e_r) actions at steps e_r..L-1. Those actions include: every
    process of S (P); a move between two processes at different cells of one tool session (a
    session = a stretch holding one tool), so at least D - sigma moves, D the distinct (cell,
    stage) pairs with work, sigma >= max(|S|, u) the sessions; and for every session after a
    robot's first, a way back to the pit stop, a change and a way out (>= 2 d + 1 actions, d
    the pit stop's distance to the nearest cell with S-work). L is below the bound if no u
    robots (those with the smallest e_r) have enough steps for that work."""
    ws = team.workspace
    pit = ws.pit_stop
    inf = 10 ** 6
    cells = {toy.id: ws.line_cell(toy.slot) for toy in team.toys}
    best = 0
    for size in range(1, len(team.stages) + 1):
        for subset in itertools.combinations(team.stages, size):
            pairs = {(cells[toy.id], stage) for toy in team.toys for stage in subset}
            if not pairs:
                continue
            work_cells = {cell for cell, _stage in pairs}
            processes = len(team.toys) * len(subset)
            reach = min(dist[pit].get(cell, inf) for cell in work_cells)
            ready = []
            for robot in team.robots:
                usable = [s for s in subset if s in scenario.robot_types[robot.type].stages]
                if not usable or robot.start not in dist:
                    continue
                ready.append(min(dist[robot.start].get(cell, inf) if robot.tool == s else
                                 dist[robot.start].get(pit, inf) + 1 + dist[pit].get(cell, inf)
                                 for s in usable for cell in work_cells))
            ready.sort()
            if not ready or ready[0] >= inf or reach >= inf:
                continue        # a stage only borrowed robots can do: no bound from this set
            horizon = best        # k + 1 when even k does not fit: no plan within k
            while horizon <= scenario.max_makespan and not _work_fits(
                    horizon, ready, processes, len(pairs), len(subset), reach):
                horizon += 1
            best = horizon
    return best


def _work_fits(horizon: int, ready: Sequence[int], processes: int, pairs: int, tools: int,
               reach: int) -> bool:
    """Whether some u of the robots (earliest first) can do the work of `work_bound` by
    `horizon`."""
    steps = 0
    for used, first in enumerate(ready, start=1):
        if horizon - first < 1:
            break
        steps += horizon - first
        sessions = max(tools, used)
        need = processes + max(0, pairs - sessions) + (sessions - used) * (2 * reach + 1)
        if steps >= need:
            return True
    return False


def _early_arrivals_fulfil(future: List[Commitment], commitments: Sequence[Commitment],
                           from_step: int, state: TeamState) -> List[Commitment]:
    """`future` without the borrows that robots already in `state` fulfil: a borrowed robot
    the transport brought before its planned step is here, and the same commitment must not
    bring another one (the plan would name a borrowed:<type>:<k+1> nobody sends). Borrowed
    robots beyond what the past borrows brought take the earliest future borrows of their
    type."""
    arrived: Dict[str, int] = {}
    for name in state.robots:
        parsed = parse_borrowed(name)
        if parsed:
            arrived[parsed[0]] = arrived.get(parsed[0], 0) + 1
    for c in commitments:
        if c.kind == "borrow" and c.step <= from_step and c.robot_type in arrived:
            arrived[c.robot_type] -= c.count
    out: List[Commitment] = []
    for c in sorted(future, key=lambda c: c.step):
        early = arrived.get(c.robot_type, 0) if c.kind == "borrow" else 0
        if early > 0:
            taken = min(early, c.count)
            arrived[c.robot_type] -= taken
            if c.count > taken:
                out.append(Commitment(c.kind, c.robot_type, c.count - taken, c.step))
        else:
            out.append(c)
    return out
