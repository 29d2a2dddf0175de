"""Planned against executed, from a bag's records (factory_monitoring.bag): per team the plan it
started with and each step as its executor ran it (statuses give when a step started and how
it ended, the plan in force gives its actions, robot poses give when a move arrived), the
replans and failures; per transfer the planned and the actual steps. Times are seconds since
the bag start; planned times put step t at t × step duration after the team's start.
ROS-free.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence, Tuple

from factory_monitoring.bag import BagReport, PlanVersion, StatusRecord, TransferRecord
from factory_planning.assembly import transfer_bindings

RUNNING_STATES = ("running", "waiting")
ARRIVED_TOLERANCE_M = 0.1      # [m] a move arrived once the robot is this near its cell's centre


@dataclass
class Bar:
    """One action on a robot's row of the Gantt chart."""
    robot: str              # the real robot (borrowed robots bound)
    team: str               # the team whose plan the action belongs to
    action: str
    label: str
    step: int
    start_s: float
    end_s: float
    outcome: str = "ok"     # ok | failed | cancelled | interrupted


@dataclass
class StepRun:
    """One run of a plan step by the executor (a replanned step runs again)."""
    step: int
    start_s: float
    end_s: float
    outcome: str            # ok | failed | replanned | interrupted (the bag ended)
    detail: str = ""
    plan: Optional[PlanVersion] = None
    robots: List[str] = field(default_factory=list)   # failed / replanned: the robots concerned


@dataclass
class Fault:
    """A replan or a failure as the team's status told it: `cause` and `robots` are the
    ExecutionStatus fields ("" and [] in a bag of an older release), `detail` its line."""
    time_s: float
    step: int
    detail: str
    cause: str = ""
    robots: List[str] = field(default_factory=list)


@dataclass
class TeamExecution:
    team: str
    planned_makespan: Optional[int]
    started_s: Optional[float]
    ended_s: Optional[float]
    final_state: str                       # last execution state; "" if none was recorded
    final_step: int
    final_makespan: Optional[int]          # of the plan executed last
    runs: List[StepRun] = field(default_factory=list)
    planned: List[Bar] = field(default_factory=list)
    executed: List[Bar] = field(default_factory=list)
    replans: List[Fault] = field(default_factory=list)
    failures: List[Fault] = field(default_factory=list)

    @property
    def steps_done(self) -> int:
        """Steps executed to the end (a replanned or failed step is not)."""
        return len({r.step for r in self.runs if r.outcome == "ok"})


@dataclass
class TransferOutcome:
    """A robot transfer: what the plan said, and when it happened."""
    robot: str
    from_team: str
    to_team: str
    robot_type: str
    planned_lend: Optional[int]
    planned_arrival: Optional[int]
    lent_step: Optional[int] = None         # the lender's step of its transfer_out
    lent_s: Optional[float] = None
    arrived_s: Optional[float] = None
    arrival_step: Optional[int] = None      # the borrower's step when the robot arrived
    borrowed_as: str = ""


def plan_in_force(versions: Sequence[PlanVersion], time_s: float) -> Optional[PlanVersion]:
    """The latest plan published at or before `time_s` (else the first one)."""
    chosen = None
    for version in versions:
        if version.time_s <= time_s + 1e-6:
            chosen = version
    return chosen or (versions[0] if versions else None)


def step_runs(statuses: Sequence[StatusRecord], versions: Sequence[PlanVersion],
              bag_end_s: float) -> List[StepRun]:
    """Each step as the executor ran it: a run starts when a running status names a new step
    (or the same step again after a replan) and ends at the next run, at `done`, `failed`,
    `replanning`, or at the end of the bag (interrupted)."""
    runs: List[StepRun] = []
    current: Optional[StepRun] = None
    restart = False
    for status in statuses:
        if status.state in RUNNING_STATES:
            if current is None or status.step != current.step or restart:
                if current is not None and current.outcome == "":
                    current.end_s, current.outcome = status.time_s, "ok"
                current = StepRun(status.step, status.time_s, status.time_s, "",
                                  plan=plan_in_force(versions, status.time_s))
                runs.append(current)
                restart = False
        elif current is not None and current.outcome == "":
            if status.state == "done":
                current.end_s, current.outcome = status.time_s, "ok"
            elif status.state == "failed":
                current.end_s, current.outcome, current.detail = \
                    status.time_s, "failed", status.detail
                current.robots = list(status.robots)
            elif status.state == "replanning" and status.step > current.step:
                # replanning from the next step: the step in flight finished first
                current.end_s, current.outcome = status.time_s, "ok"
                restart = True
            elif status.state == "replanning":
                current.end_s, current.outcome, current.detail = \
                    status.time_s, "replanned", status.detail
                current.robots = list(status.robots)
                restart = True
        elif status.state == "replanning":
            restart = True
    if current is not None and current.outcome == "":
        current.end_s, current.outcome = max(current.start_s, bag_end_s), "interrupted"
    return runs


def bindings(report: BagReport) -> Dict[str, Dict[str, str]]:
    """Per borrower, `borrowed:<type>:<k>` -> the real robot: from the transfer events when
    they were recorded, else from the global plan's transfers."""
    result: Dict[str, Dict[str, str]] = {}
    plan = report.global_plan or {}
    planned = [t for t in plan.get("transfers", []) if t.get("robots")]
    for borrower, names in transfer_bindings(planned).items():
        result.setdefault(borrower, {}).update({b: r for r, b in names.items()})
    for event in report.transfers:
        if event.to_team and event.borrowed_as:
            result.setdefault(event.to_team, {})[event.borrowed_as] = event.robot
    return result


def _label(action: Dict) -> str:
    kind = action["action"]
    if kind == "move":
        return f"({action['to'][0]},{action['to'][1]})"
    if kind == "change_tool":
        return action.get("tool", "")
    if kind == "process":
        return action.get("toy", "")
    if kind == "charge":
        return action.get("target", "")
    return action.get("to") or ""


def _real(robot: str, binding: Dict[str, str]) -> str:
    return binding.get(robot, robot)


def planned_actions(report: BagReport, team: str,
                    started_s: Optional[float]) -> Tuple[Optional[int], List[Dict]]:
    """The plan the team started with: the global plan's part when it holds the actions
    (already bound), else the team's plan in force when it started (or its first)."""
    plan = report.global_plan or {}
    entry = plan.get("teams", {}).get(team)
    if entry and entry.get("actions"):
        return entry.get("makespan"), list(entry["actions"])
    versions = report.plans.get(team, [])
    version = plan_in_force(versions, started_s) if started_s is not None else \
        (versions[0] if versions else None)
    if version is None:
        return (entry or {}).get("makespan"), []
    return version.makespan, version.actions


def _cell_target(report: BagReport, team: str,
                 cell: Sequence[int]) -> Optional[Tuple[float, float]]:
    """A cell's centre in map, from the recorded workspace frame and obstacle grid."""
    frame = report.workspaces.get(team)
    grids = report.obstacles.get(team)
    if frame is None or not grids:
        return None
    size = grids[0].cell_size
    lx, ly = (cell[0] - 0.5) * size, (cell[1] - 0.5) * size
    ox, oy, yaw = frame
    return (ox + math.cos(yaw) * lx - math.sin(yaw) * ly,
            oy + math.sin(yaw) * lx + math.cos(yaw) * ly)


def _arrival(trajectory: Sequence[Tuple[float, float, float]], target: Tuple[float, float],
             start_s: float, end_s: float) -> Optional[float]:
    """First time in [start_s, end_s] the robot is near `target`, after having been away."""
    left = False
    for t, x, y in trajectory:
        if t < start_s:
            continue
        if t > end_s:
            break
        near = math.hypot(x - target[0], y - target[1]) <= ARRIVED_TOLERANCE_M
        if not near:
            left = True
        elif left:
            return t
    return None


def step_duration(report: BagReport, runs_by_team: Dict[str, List[StepRun]]) -> float:
    """The nominal step [s]: the scenario's when given, else the shortest step executed (a
    step takes at least the step duration); 1 s without any."""
    if report.step_duration_s:
        return report.step_duration_s
    durations = [r.end_s - r.start_s for runs in runs_by_team.values() for r in runs
                 if r.outcome == "ok" and r.end_s > r.start_s]
    return round(min(durations), 2) if durations else 1.0


def team_executions(report: BagReport) -> Tuple[Dict[str, TeamExecution], float]:
    """Planned and executed timelines of every team, and the nominal step duration used."""
    bag_end = report.duration_s
    runs_by_team = {team: step_runs(report.statuses.get(team, []), report.plans.get(team, []),
                                    bag_end) for team in report.teams}
    nominal = step_duration(report, runs_by_team)
    bound = bindings(report)
    result = {}
    for team in report.teams:
        statuses = report.statuses.get(team, [])
        runs = runs_by_team[team]
        started = runs[0].start_s if runs else None
        makespan, actions = planned_actions(report, team, started)
        last = statuses[-1] if statuses else None
        execution = TeamExecution(
            team=team, planned_makespan=makespan, started_s=started,
            ended_s=last.time_s if last and last.state in ("done", "failed") else None,
            final_state=last.state if last else "", final_step=last.step if last else 0,
            final_makespan=runs[-1].plan.makespan if runs and runs[-1].plan else makespan,
            runs=runs)
        binding = bound.get(team, {})
        origin = started if started is not None else 0.0
        for action in actions:
            execution.planned.append(Bar(
                _real(action["robot"], binding), team, action["action"], _label(action),
                action["t"], origin + action["t"] * nominal,
                origin + (action["t"] + 1) * nominal))
        _executed_bars(report, execution, binding)
        for status in statuses:
            fault = Fault(status.time_s, status.step, status.detail, status.cause,
                          list(status.robots))
            if status.state == "replanning":
                execution.replans.append(fault)
            elif status.state == "failed":
                execution.failures.append(fault)
        result[team] = execution
    return result, nominal


def _executed_bars(report: BagReport, execution: TeamExecution,
                   binding: Dict[str, str]) -> None:
    lends: Dict[str, float] = {}          # the lender's own transfer_out comes first
    for event in report.transfers:
        if event.event == "transfer_out" and event.from_team == execution.team:
            lends.setdefault(event.robot, event.time_s)
    for run in execution.runs:
        if run.plan is None:
            continue
        actions = [a for a in run.plan.actions if a["t"] == run.step]
        # the robots the status names (ExecutionStatus.robots); none named (a cause without
        # robots, a bag of an older release): every action of the step counts as failed
        failed = set(run.robots)
        for action in actions:
            robot = _real(action["robot"], binding)
            start, end = run.start_s, run.end_s
            outcome = "ok"
            if run.outcome == "interrupted":
                outcome = "interrupted"
            elif run.outcome in ("failed", "replanned"):
                outcome = "failed" if not failed or robot in failed or \
                    action["robot"] in failed else "cancelled"
            if action["action"] == "lend" and robot in lends:
                start = min(max(lends[robot], run.start_s), run.end_s)
                end = min(run.end_s, start + 0.1 * max(run.end_s - run.start_s, 0.1))
            elif action["action"] == "move" and outcome == "ok":
                # a move is in the cells of the team whose plan holds it
                target = _cell_target(report, execution.team, action["to"])
                arrived = _arrival(report.trajectories.get(robot, ()), target, start, end) \
                    if target else None
                if arrived is not None:
                    end = arrived
            execution.executed.append(Bar(robot, execution.team, action["action"],
                                          _label(action), run.step, start, end, outcome))


def transfer_outcomes(report: BagReport, executions: Dict[str, TeamExecution]
                      ) -> List[TransferOutcome]:
    """Every planned transfer robot by robot, with what the events say happened; events of
    transfers no plan announced are listed too."""
    outcomes: Dict[str, TransferOutcome] = {}
    plan = report.global_plan or {}
    unnamed = 0
    for t in plan.get("transfers", []):
        robots = t.get("robots") or [None] * int(t.get("count", 1))
        for robot in robots:
            key = robot or f"?{unnamed}"
            unnamed += robot is None
            outcomes[key] = TransferOutcome(robot or "", t["from"], t["to"], t["type"],
                                            t["lend_step"], t["arrive_step"])
    for event in report.transfers:
        outcome = outcomes.get(event.robot) or _claim(outcomes, event)
        if outcome is None:
            outcome = outcomes[event.robot] = TransferOutcome(
                event.robot, event.from_team, event.to_team, event.robot_type, None, None)
        outcome.robot = event.robot
        outcome.to_team = outcome.to_team or event.to_team
        if event.event == "transfer_out" and outcome.lent_s is None:
            outcome.lent_s, outcome.lent_step = event.time_s, event.step
        elif event.event == "robot_arrived" and outcome.arrived_s is None:
            outcome.arrived_s = event.time_s
            outcome.borrowed_as = event.borrowed_as
            borrower = executions.get(outcome.to_team)
            outcome.arrival_step = _step_at(borrower, event.time_s) if borrower else None
    return list(outcomes.values())


def _claim(outcomes: Dict[str, TransferOutcome], event: TransferRecord
           ) -> Optional[TransferOutcome]:
    """A planned transfer whose robot the plan did not name, taken by this event's robot."""
    for key, outcome in list(outcomes.items()):
        if not outcome.robot and outcome.from_team == event.from_team and \
                outcome.robot_type in (event.robot_type, ""):
            del outcomes[key]
            outcomes[event.robot] = outcome
            return outcome
    return None


def _step_at(execution: TeamExecution, time_s: float) -> Optional[int]:
    """The step a team was at (running or waiting for) at a time; None before it started."""
    step = None
    for run in execution.runs:
        if run.start_s <= time_s:
            step = run.step
    return step
