"""Re-coordination from step s (issue 9, docs/coordination.md): the pieces both sides share.

A team that cannot keep its commitments after a failure reports it; the mediator then asks its
yes/no questions again about the *remaining* problem from a step s, and every team answers from
its own state at s:

- a team on plan: the state its own plan reaches at s (:func:`state_at`, from the state the plan
  started from and its actions before s);
- the reporting team: the state its failed replan was asked from (its robots are held there, so
  nothing changes until s).

Transfers already under way at s (lend step < s) stay facts on both sides: the lender's robot is
gone in its state, the borrower keeps the arrival as a commitment (:func:`kept_commitments`);
transfers not started yet (lend step >= s) are free to change. The reported commitments are
dropped from what is kept. No state leaves the team: the mediator sends only s and each team's
own kept commitments, and receives yes/no answers.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import (Any, Collection, Dict, Iterable, List, Mapping, Optional, Sequence, Set,
                    Tuple, Union)

from factory_planning import limits
from factory_planning.inputs import one_line
from factory_planning.instance import RobotState, TeamState
from factory_planning.plan_schema import borrowed_arrivals, parse_borrowed
from factory_planning.protocol import BORROW, LEND, Commitment
from factory_planning.scenario import NO_TOOL, RobotType, Team


def initial_state(team: Team) -> TeamState:
    """The team's state at step 0: its own robots where the scenario puts them."""
    return TeamState(robots={r.name: RobotState(cell=r.start, tool=r.tool, battery=r.battery)
                             for r in team.robots})


def state_at(team: Team, robot_types: Mapping[str, RobotType], base_step: int,
             base: TeamState, actions: Sequence[Mapping[str, Any]],
             commitments: Sequence[Commitment], step: int) -> TeamState:
    """The state a plan reaches at `step`: `base` (the state at `base_step`, where the plan
    starts) with every action at base_step <= t < step applied (DESIGN §4): moves, tools,
    stages done, batteries (1 per move, process and change_tool; full after a charge), lent
    robots gone from l + 1, borrowed robots arriving by `step` at the pit stop with no tool and a
    full battery."""
    if step < base_step:
        raise ValueError(f"{team.name}: state at step {step} is before its plan's start "
                         f"{base_step}")
    robots: Dict[str, RobotState] = dict(base.robots)
    done: Dict[str, int] = dict(base.done)
    capacity: Dict[str, Optional[int]] = {r.name: r.battery for r in team.robots}
    by_type: Dict[str, int] = {}
    for r in team.robots:
        if r.battery is not None:
            by_type[r.type] = max(by_type.get(r.type, 0), r.battery)
    taken: Dict[str, int] = {}
    for name in robots:
        parsed = parse_borrowed(name)
        if parsed:
            taken[parsed[0]] = max(taken.get(parsed[0], 0), parsed[1])
    arrivals = [a for a in borrowed_arrivals(
        [c for c in commitments if c.kind == BORROW and c.step > base_step], numbered=taken)
        if a.step <= step]
    ordered = sorted((a for a in actions if base_step <= int(a["t"]) < step),
                     key=lambda a: int(a["t"]))
    pending = sorted(arrivals, key=lambda a: a.step)

    def arrive_until(t: int) -> None:
        while pending and pending[0].step <= t:
            a = pending.pop(0)
            robots[a.robot] = RobotState(cell=team.workspace.pit_stop, tool=NO_TOOL,
                                         battery=by_type.get(a.robot_type))
            capacity[a.robot] = by_type.get(a.robot_type)

    def spend(name: str) -> None:
        rs = robots[name]
        if rs.battery is not None:
            robots[name] = RobotState(rs.cell, rs.tool, max(0, rs.battery - 1))

    for action in ordered:
        t = int(action["t"])
        arrive_until(t)
        name, kind = action["robot"], action["action"]
        if name not in robots:
            continue            # a robot the state does not hold (left the plan): no effect
        rs = robots[name]
        if kind == "move":
            robots[name] = RobotState(tuple(action["to"]), rs.tool, rs.battery)
            spend(name)
        elif kind == "change_tool":
            robots[name] = RobotState(rs.cell, action["tool"], rs.battery)
            spend(name)
        elif kind == "process":
            stage = action["stage"]
            if stage in team.stages:
                done[action["toy"]] = max(done.get(action["toy"], 0),
                                          team.stages.index(stage) + 1)
            spend(name)
        elif kind == "charge":
            target = action.get("target")
            if target in robots and capacity.get(target) is not None:
                ts = robots[target]
                robots[target] = RobotState(ts.cell, ts.tool, capacity[target])
        elif kind == "lend":
            robots.pop(name)    # at the pit stop at t, gone from t + 1 <= step
    arrive_until(step)
    return TeamState(robots=robots, done=done)


def kept_commitments(transfers: Sequence[Mapping[str, Any]], from_step: int,
                     broken: Iterable[Tuple[str, Commitment]] = ()) -> Dict[str, List[Commitment]]:
    """Per team, the commitments that stay in a re-coordination from `from_step`: the borrower's
    arrival of every transfer under way (lend step < s) that arrives at s or later, except the
    ones a team reported broken (`broken`: (team, commitment) pairs; a reported borrow matches a
    transfer to that team of that type arriving at that step). A lend before s is history: the
    lender's state at s no longer holds the robot. Transfers from s on are free to change."""
    broken_keys: Set[Tuple[str, str, str, int]] = {(team, c.kind, c.robot_type, c.step)
                                                   for team, c in broken}
    kept: Dict[str, List[Commitment]] = {}
    for t in transfers:
        if t["lend_step"] >= from_step:
            continue
        if (t["to"], BORROW, t["type"], t["arrive_step"]) in broken_keys or \
                (t["from"], LEND, t["type"], t["lend_step"]) in broken_keys:
            continue
        if t["arrive_step"] > from_step:
            kept.setdefault(t["to"], []).append(
                Commitment(BORROW, t["type"], t["count"], t["arrive_step"]))
    return {team: sorted(c) for team, c in kept.items()}


def under_way(transfers: Sequence[Mapping[str, Any]], from_step: int,
              broken: Iterable[Tuple[str, Commitment]] = ()) -> List[Dict[str, Any]]:
    """The transfers a re-coordination from `from_step` keeps (lend step < s, not reported
    broken), as given."""
    broken_keys = {(team, c.kind, c.robot_type, c.step) for team, c in broken}
    return [dict(t) for t in transfers if t["lend_step"] < from_step
            and (t["to"], BORROW, t["type"], t["arrive_step"]) not in broken_keys
            and (t["from"], LEND, t["type"], t["lend_step"]) not in broken_keys]


DEFAULT_LEAD = 2       # [steps] between the latest step a team has reached and s


class ReportError(ValueError):
    """A report_broken request refused before any work (one line)."""


def check_report(teams: Sequence[str], max_makespan: int, team: Any, step: Any,
                 commitments: Sequence[Commitment], reason: Any) -> Tuple[str, int, str]:
    """A team's report of broken commitments, checked at the boundary: a known team, a step in
    0..max_makespan, commitments of kinds lend/borrow within the horizon (at most
    MAX_COMMITMENTS), a reason of bounded length (made one line). Returns (team, step,
    reason)."""
    if team not in teams:
        raise ReportError(f"team {one_line(team, 60)} is not one of {', '.join(teams)}")
    if isinstance(step, bool) or not isinstance(step, int) or not 0 <= step <= max_makespan:
        raise ReportError(f"step {one_line(step, 20)} is outside 0..{max_makespan}")
    if len(commitments) > limits.MAX_COMMITMENTS:
        raise ReportError(f"{len(commitments)} commitments (limit {limits.MAX_COMMITMENTS})")
    for c in commitments:
        if c.kind not in (LEND, BORROW) or not 0 <= c.step <= max_makespan or c.count < 1:
            raise ReportError(f"commitment {c}: not a lend or borrow of at least one robot at "
                              f"a step in 0..{max_makespan}")
    if not isinstance(reason, str) or len(reason) > 8 * limits.MAX_NAME_LENGTH:
        raise ReportError(f"the reason is not text of at most {8 * limits.MAX_NAME_LENGTH} "
                          "characters")
    return team, step, one_line(reason, 300)


def pick_step(reported: int, reporter: Union[str, Collection[str]], steps: Mapping[str, int],
              makespans: Mapping[str, int], lead: int = DEFAULT_LEAD) -> int:
    """The step s a re-coordination starts from (docs/coordination.md): the reported step, or
    `lead` steps after the latest step another team still running has reached (a team whose
    plan ends by its step is done), whichever is later. Every running executor holds at the
    boundary of s; the lead covers the report's travel. Several reports at once: `reported`
    is the latest of their steps and `reporter` the set of their teams."""
    reporters = {reporter} if isinstance(reporter, str) else set(reporter)
    reached = [s for team, s in steps.items()
               if team not in reporters and s < makespans.get(team, 0)]
    return max([reported] + [s + lead for s in reached])


DEFAULT_MAX_RECOORDINATIONS = 3    # per run (~max_recoordinations)


@dataclass(frozen=True)
class BrokenReport:
    """A checked report_broken: the team, the step it is held at, what it cannot keep, why."""
    team: str
    step: int
    broken: Tuple[Commitment, ...]
    reason: str

    def why(self) -> str:
        return (f"team {self.team} cannot keep "
                f"{'; '.join(map(str, self.broken)) or 'its commitments'}: {self.reason}")


class ReportQueue:
    """Which report a re-coordination serves (docs/coordination.md, "More than one report"):
    one re-coordination at a time; a report that arrives while one is under way is queued (a
    later report of the same team replaces its queued one) and its team holds; when the current
    one has assigned, every queued report is served by one re-coordination from a new s. At
    most `limit` re-coordinations per run: a report beyond is refused with `over_limit`, and
    the run stops with a report naming the team. Not thread-safe (the node holds a lock)."""

    START, QUEUED, OVER_LIMIT = "start", "queued", "over_limit"

    def __init__(self, limit: int = DEFAULT_MAX_RECOORDINATIONS, used: int = 0):
        if isinstance(limit, bool) or not isinstance(limit, int) or limit < 0:
            raise ValueError(f"max re-coordinations {limit!r}: use a whole number >= 0")
        self.limit = limit
        self.used = used           # re-coordinations started in this run
        self.busy = False
        self.queued: List[BrokenReport] = []

    def offer(self, report: BrokenReport) -> str:
        """START: re-coordinate now (counted); QUEUED: after the current one; OVER_LIMIT: the
        run has used its `limit` re-coordinations."""
        if self.busy:
            self.queued = [r for r in self.queued if r.team != report.team] + [report]
            return self.QUEUED
        if self.used >= self.limit:
            return self.OVER_LIMIT
        self.busy = True
        self.used += 1
        return self.START

    def finished(self, ok: bool) -> Tuple[str, List[BrokenReport]]:
        """The current re-coordination ended. Returns (START, reports) for the next one (counted),
        (OVER_LIMIT, reports) when the queued reports would pass the limit, or (\"\", []) when
        nothing waits. A failed re-coordination stops the run: the queue is dropped."""
        self.busy = False
        waiting, self.queued = self.queued, []
        if not ok or not waiting:
            return "", []
        if self.used >= self.limit:
            return self.OVER_LIMIT, waiting
        self.busy = True
        self.used += 1
        return self.START, waiting
