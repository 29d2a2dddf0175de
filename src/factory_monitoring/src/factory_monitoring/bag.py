"""Reading a factory bag (recorded by factory_bringup's record.launch) into plain records: the
global plan (the mediator's GlobalPlan with the teams' own plans assembled into DESIGN section
5, or the JSON plan of older bags), every plan each team published, execution statuses,
transfer events, obstacle grids and the perceived obstacles as they changed (with the replans
that followed), workspace and pit stop frames (tf_static), robot trajectories (tf map ->
<robot>/base_link), the mediator's progress while it coordinated (/mediator/progress) and the
warnings and errors of /rosout_agg. Times are seconds since the
start of the bag.

Needs no roscore: messages are decoded from the definitions stored in the bag, and fields are
read by name, so bags of older and newer message versions read alike.
A bag of an aborted run reads like any other; what is missing is simply absent.
"""
from __future__ import annotations

import json
import math
import os
import time
from dataclasses import dataclass, field
from typing import Any, Callable, Dict, List, Optional, Tuple

import rosbag

from factory_monitoring import topics
from factory_monitoring.watchdog import RunEnd, verdict_fields
from factory_planning.coordination_progress import Snapshot, progress_text
from factory_planning.coordination_status import ERROR, Status, status_fields
from factory_planning.assembly import (AssemblyError, assemble, summary_from_fields,
                                       team_entry_from_fields)

GLOBAL_PLAN_TYPE = "factory_msgs/GlobalPlan"
PLAN_TYPE = "factory_msgs/Plan"
EXECUTION_TYPE = "factory_msgs/ExecutionStatus"
OBSTACLES_TYPE = "factory_msgs/ObstacleGrid"
TRANSFER_TYPE = "factory_msgs/TransferEvent"
PROGRESS_TYPE = "factory_msgs/CoordinationProgress"
COORDINATION_STATUS_TYPE = "factory_msgs/CoordinationStatus"
STRING_TYPE = "std_msgs/String"
RUN_VERDICT_TYPE = "factory_msgs/RunVerdict"
OPERATOR_TYPE = "factory_msgs/OperatorState"
TF_TYPE = "tf2_msgs/TFMessage"
LOG_TYPE = "rosgraph_msgs/Log"
COMPRESSED_IMAGE_TYPE = "sensor_msgs/CompressedImage"
LOG_WARN, LOG_ERROR, LOG_FATAL = 4, 8, 16
LEVEL_NAMES = {LOG_WARN: "WARN", LOG_ERROR: "ERROR", LOG_FATAL: "FATAL"}

TRAJECTORY_STEP_M = 0.01       # [m] a trajectory keeps a pose that moved this far ...
TRAJECTORY_STEP_S = 1.0        # [s] ... or came this long after the last kept one

Progress = Callable[[int, int], None]      # (messages read, messages to read)


class ReportError(Exception):
    """A bag that cannot be reported on (one line for the operator)."""


@dataclass
class Event:
    """One line of the status timeline."""
    time_s: float          # [s] since the start of the bag
    source: str            # mediator, a team name
    text: str


@dataclass
class PlanVersion:
    """One plan a team published on /<team>/plan (the first is the assigned one; replans
    publish more)."""
    time_s: float
    team: str
    makespan: int
    actions: List[Dict[str, Any]]        # DESIGN section 5 actions, in the team's names
    cost: Dict[str, float]
    stamp_s: float = 0.0                 # [s] its header stamp (when it was computed)
    entry: Dict[str, Any] = field(default_factory=dict)   # its `teams.<name>` entry


@dataclass
class TeamPlanRecord:
    """A team's plan as it was published on /<team>/plan (the latest of `updates`)."""
    team: str
    makespan: int
    actions: int
    cost: Dict[str, float]
    updates: int           # how many plans the team published (replans add more)


@dataclass
class StatusRecord:
    time_s: float
    state: str
    step: int
    makespan: int
    busy: List[str]
    detail: str
    cause: str = ""        # ExecutionStatus.cause ("" in a bag of an older release)
    robots: List[str] = field(default_factory=list)   # the robots it concerns


@dataclass
class ExecutionRecord:
    """A team's execution as /<team>/execution/status told it."""
    team: str
    state: str             # the last state
    step: int              # the last step reported
    makespan: int
    detail: str            # the last detail
    cause: str = ""        # the last cause ("" in a bag of an older release)
    robots: List[str] = field(default_factory=list)
    started_s: Optional[float] = None   # [s] since the bag start: first `running`
    ended_s: Optional[float] = None     # [s] since the bag start: `done` or `failed`


@dataclass
class TransferRecord:
    """One event on /transfer_events."""
    time_s: float
    event: str             # transfer_out | in_transit | robot_arrived
    robot: str
    robot_type: str
    from_team: str
    to_team: str           # empty on a lender's own transfer_out
    borrowed_as: str
    step: int


@dataclass
class ObstacleRecord:
    time_s: float
    width: int
    height: int
    cell_size: float                     # [m]
    static: frozenset
    perceived: frozenset


@dataclass
class ObstacleChange:
    """The perceived cells of a team changed (/<team>/obstacles)."""
    time_s: float          # [s] since the start of the bag
    team: str
    added: List[Tuple[int, int]]
    removed: List[Tuple[int, int]]
    replans: List[str] = field(default_factory=list)   # details of the replans that followed


def change_text(change: ObstacleChange) -> str:
    parts = [f"+({x},{y})" for x, y in change.added] + [f"-({x},{y})" for x, y in change.removed]
    return " ".join(parts)


@dataclass
class LogRecord:
    time_s: float
    level: int
    node: str
    text: str

    @property
    def level_name(self) -> str:
        return LEVEL_NAMES.get(self.level, str(self.level))


Pose2D = Tuple[float, float, float]       # [m, m, rad]


@dataclass
class BagReport:
    path: str
    duration_s: float
    messages: int
    start_time: float = 0.0                               # [s] bag time of its first message
    global_plan: Optional[Dict[str, Any]] = None     # the full plan (assembled, or old JSON)
    global_summary: Optional[Dict[str, Any]] = None  # the mediator's GlobalPlan
    global_stamp_s: float = 0.0                      # [s] its header stamp
    team_plans: Dict[str, TeamPlanRecord] = field(default_factory=dict)
    plans: Dict[str, List[PlanVersion]] = field(default_factory=dict)
    events: List[Event] = field(default_factory=list)
    executions: Dict[str, ExecutionRecord] = field(default_factory=dict)
    statuses: Dict[str, List[StatusRecord]] = field(default_factory=dict)
    transfers: List[TransferRecord] = field(default_factory=list)
    obstacles: Dict[str, List[ObstacleRecord]] = field(default_factory=dict)
    obstacle_changes: List[ObstacleChange] = field(default_factory=list)
    perceived: Dict[str, frozenset] = field(default_factory=dict)   # team -> its last cells
    workspaces: Dict[str, Pose2D] = field(default_factory=dict)     # map -> <team>/workspace
    trajectories: Dict[str, List[Tuple[float, float, float]]] = field(default_factory=dict)
    # each team's pit stop centre [m] in its workspace frame (tf <team>/pit_stop)
    pit_stops: Dict[str, Tuple[float, float]] = field(default_factory=dict)
    problems: List[LogRecord] = field(default_factory=list)         # WARN and worse
    # /factory/run: the watchdog's verdicts (an old bag's String verdicts too)
    run_states: List[Tuple[float, RunEnd]] = field(default_factory=list)
    step_duration_s: Optional[float] = None              # the scenario's, when given
    # /mediator/progress: (time [s] since the bag start, the mediator's snapshot)
    progress: List[Tuple[float, Snapshot]] = field(default_factory=list)
    # each team's last recorded AR view (its overhead camera): (time [s], format, JPEG bytes)
    ar_frames: Dict[str, Tuple[float, str, bytes]] = field(default_factory=dict)

    # /factory/operator: (time [s] since the bag start, state, reason) of every command
    operator: List[Tuple[float, str, str]] = field(default_factory=list)
    # /mediator/status: (time [s] since the bag start, its fields; an old bag's String too)
    mediator_statuses: List[Tuple[float, Status]] = field(default_factory=list)

    @property
    def last_mediator_status(self) -> str:
        """The detail of the mediator's last status, for people."""
        return self.mediator_statuses[-1][1].detail if self.mediator_statuses else ""

    @property
    def mediator_failed(self) -> bool:
        return bool(self.mediator_statuses) and self.mediator_statuses[-1][1].state == ERROR

    @property
    def teams(self) -> List[str]:
        """Every team the bag knows of: the global plan's first, then the others seen."""
        names = list(self.global_plan["teams"]) if self.global_plan else \
            list(self.global_summary["teams"]) if self.global_summary else []
        for source in (self.plans, self.statuses, self.obstacles, self.workspaces):
            names += [t for t in source if t not in names]
        return names


def operator_text(state: str, reason: str) -> str:
    """One operator command for people: `paused (inspect the pit stop)`."""
    words = {"paused": "paused", "running": "resumed", "aborted": "aborted"}
    return f"{words.get(state, state)} ({reason or 'no reason given'})"


def _open(path: str) -> rosbag.Bag:
    if not os.path.exists(path):
        if os.path.exists(path + ".active"):
            raise ReportError(f"{path}: not found, but {path}.active is: the recording was not "
                              f"stopped cleanly; run `rosbag reindex {path}.active` and rename it")
        raise ReportError(f"{path}: no such bag file; check the path")
    try:
        return rosbag.Bag(path, "r")
    except rosbag.ROSBagUnindexedException:
        raise ReportError(f"{path}: the bag is not indexed (recording interrupted?); run "
                          f"`rosbag reindex {path}` first") from None
    except (rosbag.ROSBagException, rosbag.ROSBagFormatException, OSError, ValueError) as err:
        raise ReportError(f"{path}: not a readable bag ({_one_line(err)}); was it written by "
                          "rosbag record?") from None
    except Exception as err:      # a corrupt file can fail anywhere in rosbag's parser
        raise ReportError(f"{path}: corrupt bag ({type(err).__name__}: {_one_line(err)})") \
            from None


def _one_line(err: BaseException) -> str:
    text = str(err).strip()
    return text.splitlines()[0] if text else type(err).__name__


def _team_of(topic: str, msg_team: str) -> str:
    """The team a per-team topic belongs to: the message's own field, else the namespace."""
    return msg_team or topics.team_of(topic)


def _wanted(topic: str, msg_type: str) -> bool:
    if topic == topics.MEDIATOR_PLAN and msg_type in (GLOBAL_PLAN_TYPE, STRING_TYPE):
        return True
    if topic in (topics.MEDIATOR_STATUS, topics.FACTORY_RUN) and msg_type == STRING_TYPE:
        return True         # an old bag's (before the typed messages)
    if topic == topics.MEDIATOR_STATUS and msg_type == COORDINATION_STATUS_TYPE:
        return True
    if topic == topics.FACTORY_RUN and msg_type == RUN_VERDICT_TYPE:
        return True
    if topic == topics.FACTORY_OPERATOR and msg_type == OPERATOR_TYPE:
        return True
    if topic == topics.MEDIATOR_PROGRESS and msg_type == PROGRESS_TYPE:
        return True
    if topic.endswith("/" + topics.AR_VIEW_JPEG) and msg_type == COMPRESSED_IMAGE_TYPE:
        return True
    if msg_type in (PLAN_TYPE, EXECUTION_TYPE, OBSTACLES_TYPE, TRANSFER_TYPE):
        return True
    return (topic in (topics.TF, topics.TF_STATIC) and msg_type == TF_TYPE) or \
        (topic == topics.ROSOUT and msg_type == LOG_TYPE)


def read_bag(path: str, progress: Optional[Progress] = None,
             only: Optional[Callable[[str, str], bool]] = None) -> BagReport:
    """Everything the report needs from a bag (only the topics `only(topic, type)` accepts, if
    given); raises ReportError for a missing or corrupt bag. A bag without a global plan is
    read fine (see `require_plan`)."""
    bag = _open(path)
    try:
        info = bag.get_type_and_topic_info()
        wanted = [topic for topic, t in info.topics.items() if _wanted(topic, t.msg_type)
                  and (only is None or only(topic, t.msg_type))]
        total = sum(info.topics[t].message_count for t in wanted)
        start = bag.get_start_time() if bag.get_message_count() else 0.0
        end = bag.get_end_time() if bag.get_message_count() else 0.0
        report = BagReport(path=path, duration_s=end - start, messages=bag.get_message_count(),
                           start_time=start)
        reader = _Reader(report)
        read = 0
        for topic, msg, stamp in bag.read_messages(topics=wanted):
            received_s = stamp.to_sec() - start
            reader.take(topic, msg, round(_message_time(msg, received_s, start), 3))  # ms: plenty
            read += 1
            if progress:
                progress(read, total)
    except ReportError:
        raise
    except Exception as err:      # decoding errors of a damaged bag come in many types
        raise ReportError(f"{path}: cannot read the bag ({type(err).__name__}: "
                          f"{_one_line(err)})") from None
    finally:
        bag.close()
    # by when each thing happened: a burst delivered late keeps its own order
    report.events.sort(key=lambda e: e.time_s)
    return report


# The timeline's messages carry the time they were made in their header: a status sent during
# a network cut reaches the recorder with the others when the link is back, and the receive
# time would put them all at that second.
STAMPED_TYPES = frozenset((EXECUTION_TYPE, TRANSFER_TYPE, OBSTACLES_TYPE, PROGRESS_TYPE,
                           COORDINATION_STATUS_TYPE, RUN_VERDICT_TYPE, OPERATOR_TYPE,
                           LOG_TYPE))


def _message_time(msg: Any, received_s: float, start: float) -> float:
    """[s] since the bag's start: the header stamp of a timeline message, never after its
    receive time (a clock ahead) nor before the bag (latched before the recorder started); the
    receive time for other messages and for unset stamps."""
    if msg._type not in STAMPED_TYPES:
        return received_s
    made = msg.header.stamp.to_sec()
    if made <= 0.0:
        return received_s
    return max(0.0, min(made - start, received_s))


def _yaw(q: Any) -> float:
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


class _Reader:
    def __init__(self, report: BagReport) -> None:
        self.report = report

    def take(self, topic: str, msg: Any, time_s: float) -> None:
        msg_type = msg._type
        if topic == topics.MEDIATOR_PLAN:
            self.global_plan(msg, time_s)
        elif topic == topics.MEDIATOR_STATUS:
            status = status_fields(msg)
            self.report.mediator_statuses.append((time_s, status))
            self.report.events.append(Event(time_s, "mediator", status.detail))
        elif topic == topics.FACTORY_RUN and msg_type in (RUN_VERDICT_TYPE, STRING_TYPE):
            self.report.run_states.append((time_s, verdict_fields(msg)))
        elif msg_type == OPERATOR_TYPE:
            if msg.commands > 0:      # the watchdog's first, latched "running" is no command
                self.report.operator.append((time_s, msg.state, msg.reason))
                self.report.events.append(Event(time_s, "operator", operator_text(
                    msg.state, msg.reason)))
        elif msg_type == PROGRESS_TYPE:
            self.progress(msg, time_s)
        elif msg_type == PLAN_TYPE:
            self.plan(topic, msg, time_s)
        elif msg_type == EXECUTION_TYPE:
            self.status(topic, msg, time_s)
        elif msg_type == TRANSFER_TYPE:
            self.report.transfers.append(TransferRecord(
                time_s, msg.event, msg.robot, msg.robot_type, msg.from_team, msg.to_team,
                msg.borrowed_as, msg.step))
        elif msg_type == OBSTACLES_TYPE:
            self.obstacles(topic, msg, time_s)
        elif msg_type == TF_TYPE:
            self.transforms(msg, time_s)
        elif msg_type == COMPRESSED_IMAGE_TYPE:
            self.report.ar_frames[topics.team_of(topic)] = (time_s, msg.format, bytes(msg.data))
        elif msg_type == LOG_TYPE and msg.level >= LOG_WARN:
            self.report.problems.append(LogRecord(time_s, msg.level, msg.name,
                                                  msg.msg.strip()))

    def global_plan(self, msg: Any, time_s: float) -> None:
        path = self.report.path
        if msg._type == GLOBAL_PLAN_TYPE:
            self.report.global_summary = summary_from_fields(msg)
            self.report.global_stamp_s = msg.header.stamp.to_sec()
            self.report.global_plan = None       # assembled from the team plans when asked for
            since = self.report.global_summary.get("from_step", 0)
            self.report.events.append(Event(time_s, "mediator", (
                f"global plan re-coordinated from step {since}" if since
                else "global plan published")))
            return
        try:                                     # bags of older versions: the plan as JSON
            plan = json.loads(msg.data)
        except ValueError as err:
            raise ReportError(f"{path}: {topics.MEDIATOR_PLAN} at {time_s:.1f} s is not a "
                              f"JSON plan ({_one_line(err)})") from None
        if not isinstance(plan, dict) or not isinstance(plan.get("teams"), dict) \
                or not isinstance(plan.get("makespan"), int):
            raise ReportError(f"{path}: {topics.MEDIATOR_PLAN} at {time_s:.1f} s is not a plan "
                              "document (DESIGN section 5: makespan, transfers, teams)")
        self.report.global_plan = plan
        self.report.events.append(Event(time_s, "mediator", "global plan published"))

    def progress(self, msg: Any, time_s: float) -> None:
        """A timeline line when the phase, the bound tried or the plans ready change (not
        for every round of questions)."""
        snapshot = Snapshot(**{f: getattr(msg, f) for f in Snapshot.__dataclass_fields__
                               if hasattr(msg, f)})      # fields by name: any message version
        last = self.report.progress[-1][1] if self.report.progress else None
        self.report.progress.append((time_s, snapshot))

        def key(p: Snapshot) -> Tuple[Any, ...]:
            return p.phase, p.horizon, p.from_step, tuple(p.teams_planned)
        if last is None or key(last) != key(snapshot):
            self.report.events.append(Event(time_s, "mediator",
                                            f"coordination: {progress_text(snapshot)}"))

    def plan(self, topic: str, msg: Any, time_s: float) -> None:
        team = _team_of(topic, msg.team)
        cost = dict(zip(msg.cost_names, msg.cost_values))
        entry = team_entry_from_fields(msg)
        self.report.plans.setdefault(team, []).append(
            PlanVersion(time_s, team, msg.makespan, entry["actions"], cost,
                        msg.header.stamp.to_sec(), entry))
        previous = self.report.team_plans.get(team)
        self.report.team_plans[team] = TeamPlanRecord(
            team=team, makespan=msg.makespan, actions=len(msg.actions), cost=cost,
            updates=(previous.updates if previous else 0) + 1)
        self.report.events.append(Event(time_s, team, f"plan published, makespan {msg.makespan}"))

    def obstacles(self, topic: str, msg: Any, time_s: float) -> None:
        team = _team_of(topic, msg.team)
        cells = frozenset((c.x, c.y) for c in msg.perceived_cells)
        self.report.obstacles.setdefault(team, []).append(ObstacleRecord(
            time_s, msg.width, msg.height, msg.cell_size,
            frozenset((c.x, c.y) for c in msg.static_cells), cells))
        before = self.report.perceived.get(team, frozenset())
        self.report.perceived[team] = cells
        if cells != before:
            change = ObstacleChange(time_s, team, sorted(cells - before), sorted(before - cells))
            self.report.obstacle_changes.append(change)
            self.report.events.append(Event(time_s, team,
                                            f"perceived obstacles {change_text(change)}"))

    def status(self, topic: str, msg: Any, time_s: float) -> None:
        team = _team_of(topic, msg.team)
        if msg.state == "replanning":       # goes with the team's latest obstacle change
            last = next((c for c in reversed(self.report.obstacle_changes) if c.team == team),
                        None)
            if last is not None:
                last.replans.append(msg.detail or "replanning")
        detail = f" ({msg.detail})" if msg.detail else ""
        self.report.events.append(Event(time_s, team, f"execution {msg.state}, step {msg.step}/"
                                                      f"{msg.makespan}{detail}"))
        # cause and robots by presence: a bag of an older release has neither
        cause, robots = getattr(msg, "cause", ""), list(getattr(msg, "robots", []))
        self.report.statuses.setdefault(team, []).append(StatusRecord(
            time_s, msg.state, msg.step, msg.makespan, list(msg.busy_robots), msg.detail,
            cause, robots))
        record = self.report.executions.setdefault(team, ExecutionRecord(team, "", 0, 0, ""))
        record.state, record.step, record.makespan, record.detail = \
            msg.state, msg.step, msg.makespan, msg.detail
        record.cause, record.robots = cause, robots
        if msg.state == "running" and record.started_s is None:
            record.started_s = time_s
        if msg.state in ("done", "failed"):
            record.ended_s = time_s

    def transforms(self, msg: Any, time_s: float) -> None:
        for transform in msg.transforms:
            parent = transform.header.frame_id.lstrip("/")
            child = transform.child_frame_id.lstrip("/")
            t = transform.transform.translation
            if parent.endswith("/workspace") and child == parent[:-len("workspace")] + "pit_stop":
                self.report.pit_stops[child[:-len("/pit_stop")]] = (t.x, t.y)
            elif parent != "map":
                continue
            elif child.endswith("/workspace"):
                self.report.workspaces[child[:-len("/workspace")]] = \
                    (t.x, t.y, _yaw(transform.transform.rotation))
            elif child.endswith("/base_link"):
                self._pose(child[:-len("/base_link")], time_s, t.x, t.y)

    def _pose(self, robot: str, time_s: float, x: float, y: float) -> None:
        trajectory = self.report.trajectories.setdefault(robot, [])
        if trajectory:
            last_t, last_x, last_y = trajectory[-1]
            if math.hypot(x - last_x, y - last_y) < TRAJECTORY_STEP_M \
                    and time_s - last_t < TRAJECTORY_STEP_S:
                return
        trajectory.append((time_s, x, y))


def require_plan(report: BagReport) -> Dict[str, Any]:
    """The global plan (DESIGN section 5), or a ReportError saying why there is none. A typed
    /mediator/plan holds makespans and transfers only: the plan is assembled from it and the
    plan each team published for it (the last one stamped no later than the GlobalPlan;
    later ones are replans), as the operator's `assemble_plan` does."""
    if report.global_plan is not None:
        return report.global_plan
    if report.global_summary is not None:
        report.global_plan = _assembled(report)
        return report.global_plan
    status = report.last_mediator_status
    hint = f"last mediator status: {status}" if status else \
        f"nothing on {topics.MEDIATOR_STATUS} either; was the mediator running and recorded?"
    raise ReportError(f"{report.path}: no global plan on {topics.MEDIATOR_PLAN} ({hint})")


def read_layout(path: str) -> BagReport:
    """Only what places the workspaces: the static tf and the obstacle grids."""
    return read_bag(path, only=lambda topic, msg_type: topic == topics.TF_STATIC
                    or msg_type == OBSTACLES_TYPE)


def _assembled(report: BagReport) -> Dict[str, Any]:
    chosen: Dict[str, Dict[str, Any]] = {}
    for team in report.global_summary["teams"]:
        versions = report.plans.get(team)
        if not versions:
            raise ReportError(f"{report.path}: no plan of team {team} on /{team}/plan; the "
                              "global plan cannot be assembled (was it recorded?)")
        before = [v.entry for v in versions if v.stamp_s <= report.global_stamp_s]
        chosen[team] = before[-1] if before else versions[0].entry
    try:
        return assemble(report.global_summary, chosen)
    except AssemblyError as err:
        raise ReportError(f"{report.path}: the recorded plans do not fit together ({err})") \
            from None


class ThrottledProgress:
    """Progress on long bags: one line at most every `period_s`, and only past `minimum`
    messages, so short bags stay quiet."""

    def __init__(self, emit: Callable[[str], None], period_s: float = 2.0, minimum: int = 2000):
        self.emit = emit
        self.period_s = period_s
        self.minimum = minimum
        self.last = time.monotonic()

    def __call__(self, done: int, total: int) -> None:
        now = time.monotonic()
        if total >= self.minimum and (now - self.last >= self.period_s or done == total):
            self.emit(f"reading bag: {done}/{total} messages ({100.0 * done / total:.0f} %)")
            self.last = now
