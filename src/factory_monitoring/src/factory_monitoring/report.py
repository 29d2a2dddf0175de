"""Report of a factory bag (recorded by factory_bringup's record.launch): the global plan, each
team's latest Plan, the status timeline, the perceived obstacles as they changed
(/<team>/obstacles) with the replans that followed, a summary text and the Gantt chart (drawn
by factory_planning.gantt, the same chart `cogfactory plan --gantt` draws).

The mediator publishes only makespans and transfers (/mediator/plan, factory_msgs/GlobalPlan);
the full plan of DESIGN §5 is assembled from it and the plan each team published for it (the
last one stamped no later than the GlobalPlan: later ones are replans), as the operator's
`assemble_plan` does (`factory_planning.assembly`). Bags of older versions, whose
/mediator/plan is the whole plan as JSON (std_msgs/String), are read as before.

Needs no roscore: the bag is read with the rosbag Python API, and messages are decoded from
the definitions stored in the bag, so a report can be made on a machine without factory_msgs.
"""
from __future__ import annotations

import json
import os
import time
from dataclasses import dataclass, field
from typing import Any, Callable, Dict, List, Optional, Tuple

import rosbag

from factory_planning.assembly import (AssemblyError, assemble, summary_from_fields,
                                       team_entry_from_fields)

MEDIATOR_PLAN = "/mediator/plan"
MEDIATOR_STATUS = "/mediator/status"
GLOBAL_PLAN_TYPE = "factory_msgs/GlobalPlan"
PLAN_TYPE = "factory_msgs/Plan"
EXECUTION_TYPE = "factory_msgs/ExecutionStatus"
OBSTACLES_TYPE = "factory_msgs/ObstacleGrid"
STRING_TYPE = "std_msgs/String"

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
class TeamPlanRecord:
    """A team's plan as it was published on /<team>/plan (the latest of `updates`)."""
    team: str
    makespan: int
    actions: int
    cost: Dict[str, float]
    updates: int           # how many plans the team published (replans add more)


@dataclass
class ExecutionRecord:
    """A team's execution as /<team>/execution/status told it."""
    team: str
    state: str             # the last state
    step: int              # the last step reported
    makespan: int
    detail: str            # the last detail
    started_s: Optional[float] = None   # [s] since the bag start: first `running`
    ended_s: Optional[float] = None     # [s] since the bag start: `done` or `failed`


@dataclass
class ObstacleChange:
    """The perceived cells of a team changed (/<team>/obstacles)."""
    time_s: float          # [s] since the start of the bag
    team: str
    added: List[Tuple[int, int]]
    removed: List[Tuple[int, int]]
    replans: List[str] = field(default_factory=list)   # details of the replans that followed


@dataclass
class BagReport:
    path: str
    duration_s: float
    messages: int
    global_plan: Optional[Dict[str, Any]] = None     # the full plan (assembled, or old JSON)
    global_summary: Optional[Dict[str, Any]] = None  # the mediator's GlobalPlan
    global_stamp_s: float = 0.0                      # [s] its header stamp
    team_plans: Dict[str, TeamPlanRecord] = field(default_factory=dict)
    # every Plan a team published: (header stamp [s], `teams.<name>` entry)
    plan_entries: Dict[str, List[Tuple[float, Dict[str, Any]]]] = field(default_factory=dict)
    events: List[Event] = field(default_factory=list)
    executions: Dict[str, ExecutionRecord] = field(default_factory=dict)
    obstacle_changes: List[ObstacleChange] = field(default_factory=list)
    perceived: Dict[str, frozenset] = field(default_factory=dict)   # team -> its last cells

    @property
    def last_mediator_status(self) -> str:
        statuses = [e.text for e in self.events if e.source == "mediator"]
        return statuses[-1] if statuses else ""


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
    return msg_team or topic.strip("/").split("/")[0]


def read_bag(path: str, progress: Optional[Progress] = None) -> BagReport:
    """Everything the report needs from a bag; raises ReportError for a missing or corrupt bag.
    A bag without a global plan is read fine (see `require_plan`)."""
    bag = _open(path)
    try:
        info = bag.get_type_and_topic_info()
        wanted = [topic for topic, t in info.topics.items()
                  if t.msg_type in (PLAN_TYPE, EXECUTION_TYPE, OBSTACLES_TYPE)
                  or (t.msg_type == GLOBAL_PLAN_TYPE and topic == MEDIATOR_PLAN)
                  or (t.msg_type == STRING_TYPE and topic in (MEDIATOR_PLAN, MEDIATOR_STATUS))]
        total = sum(info.topics[t].message_count for t in wanted)
        start = bag.get_start_time() if bag.get_message_count() else 0.0
        end = bag.get_end_time() if bag.get_message_count() else 0.0
        report = BagReport(path=path, duration_s=end - start, messages=bag.get_message_count())
        read = 0
        for topic, msg, stamp in bag.read_messages(topics=wanted):
            _take(report, topic, msg, round(stamp.to_sec() - start, 3))   # [s], ms is plenty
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
    return report


def _take(report: BagReport, topic: str, msg: Any, time_s: float) -> None:
    msg_type = msg._type
    if topic == MEDIATOR_PLAN and msg_type == GLOBAL_PLAN_TYPE:
        report.global_summary = summary_from_fields(msg)
        report.global_stamp_s = msg.header.stamp.to_sec()
        report.global_plan = None             # assembled from the team plans when asked for
        report.events.append(Event(time_s, "mediator", "global plan published"))
    elif topic == MEDIATOR_PLAN and msg_type == STRING_TYPE:
        try:
            plan = json.loads(msg.data)
        except ValueError as err:
            raise ReportError(f"{report.path}: {MEDIATOR_PLAN} at {time_s:.1f} s is not a JSON "
                              f"plan ({_one_line(err)})") from None
        if not isinstance(plan, dict) or not isinstance(plan.get("teams"), dict) \
                or not isinstance(plan.get("makespan"), int):
            raise ReportError(f"{report.path}: {MEDIATOR_PLAN} at {time_s:.1f} s is not a plan "
                              "document (DESIGN section 5: makespan, transfers, teams)")
        report.global_plan = plan
        report.events.append(Event(time_s, "mediator", "global plan published"))
    elif topic == MEDIATOR_STATUS and msg_type == STRING_TYPE:
        report.events.append(Event(time_s, "mediator", msg.data))
    elif msg_type == PLAN_TYPE:
        team = _team_of(topic, msg.team)
        previous = report.team_plans.get(team)
        report.team_plans[team] = TeamPlanRecord(
            team=team, makespan=msg.makespan, actions=len(msg.actions),
            cost=dict(zip(msg.cost_names, msg.cost_values)),
            updates=(previous.updates if previous else 0) + 1)
        report.plan_entries.setdefault(team, []).append(
            (msg.header.stamp.to_sec(), team_entry_from_fields(msg)))
        report.events.append(Event(time_s, team, f"plan published, makespan {msg.makespan}"))
    elif msg_type == OBSTACLES_TYPE:
        team = _team_of(topic, msg.team)
        cells = frozenset((c.x, c.y) for c in msg.perceived_cells)
        before = report.perceived.get(team, frozenset())
        report.perceived[team] = cells
        if cells != before:
            change = ObstacleChange(time_s, team, sorted(cells - before), sorted(before - cells))
            report.obstacle_changes.append(change)
            report.events.append(Event(time_s, team, f"perceived obstacles {_change_text(change)}"))
    elif msg_type == EXECUTION_TYPE:
        team = _team_of(topic, msg.team)
        if msg.state == "replanning":       # goes with the team's latest obstacle change
            last = next((c for c in reversed(report.obstacle_changes) if c.team == team), None)
            if last is not None:
                last.replans.append(msg.detail or "replanning")
        detail = f" ({msg.detail})" if msg.detail else ""
        report.events.append(Event(time_s, team, f"execution {msg.state}, step {msg.step}/"
                                                 f"{msg.makespan}{detail}"))
        record = report.executions.setdefault(team, ExecutionRecord(team, "", 0, 0, ""))
        record.state, record.step, record.makespan, record.detail = \
            msg.state, msg.step, msg.makespan, msg.detail
        if msg.state == "running" and record.started_s is None:
            record.started_s = time_s
        if msg.state in ("done", "failed"):
            record.ended_s = time_s


def _change_text(change: ObstacleChange) -> str:
    parts = [f"+({x},{y})" for x, y in change.added] + [f"-({x},{y})" for x, y in change.removed]
    return " ".join(parts)


def require_plan(report: BagReport) -> Dict[str, Any]:
    """The global plan, or a ReportError saying why there is none."""
    if report.global_plan is not None:
        return report.global_plan
    if report.global_summary is not None:
        report.global_plan = _assembled(report)
        return report.global_plan
    status = report.last_mediator_status
    hint = f"last mediator status: {status}" if status else \
        f"nothing on {MEDIATOR_STATUS} either; was the mediator running and recorded?"
    raise ReportError(f"{report.path}: no global plan on {MEDIATOR_PLAN} ({hint})")


def _assembled(report: BagReport) -> Dict[str, Any]:
    """The full plan from the GlobalPlan and, per team, the plan published for it."""
    chosen: Dict[str, Dict[str, Any]] = {}
    for team in report.global_summary["teams"]:
        entries = report.plan_entries.get(team)
        if not entries:
            raise ReportError(f"{report.path}: no plan of team {team} on /{team}/plan; the "
                              "global plan cannot be assembled (was it recorded?)")
        before = [entry for stamp, entry in entries if stamp <= report.global_stamp_s]
        chosen[team] = before[-1] if before else entries[0][1]
    try:
        return assemble(report.global_summary, chosen)
    except AssemblyError as err:
        raise ReportError(f"{report.path}: the recorded plans do not fit together ({err})") \
            from None


def summary(report: BagReport, plan: Dict[str, Any]) -> str:
    """The human summary: global makespan, transfers, per-team makespans, status timeline."""
    lines = [f"factory report: {report.path} ({report.duration_s:.1f} s, "
             f"{report.messages} messages)",
             f"{plan.get('scenario', '?')}: global makespan {plan['makespan']}, "
             f"{len(plan.get('transfers', []))} transfer(s)"]
    for t in plan.get("transfers", []):
        robots = f" ({', '.join(t['robots'])})" if t.get("robots") else ""
        lines.append(f"  transfer: {t['from']} lends {t['count']} {t['type']}{robots} at step "
                     f"{t['lend_step']}, arriving at {t['to']} at step {t['arrive_step']}")
    for team, entry in plan["teams"].items():
        costs = ", ".join(f"{k} {v:g}" for k, v in entry.get("cost", {}).items())
        line = f"  {team}: makespan {entry['makespan']}, {len(entry['actions'])} actions" + \
            (f", {costs}" if costs else "")
        published = report.team_plans.get(team)
        if published is None:
            line += f"; no plan recorded on /{team}/plan"
        elif published.makespan != entry["makespan"] or published.updates > 1:
            line += (f"; /{team}/plan: makespan {published.makespan}, "
                     f"{published.updates} plan(s) published")
        lines.append(line)
    if report.executions:
        lines.append("execution:")
        for team in plan["teams"]:
            record = report.executions.get(team)
            if record is None:
                lines.append(f"  {team}: no execution status recorded")
                continue
            wall = (f", {record.ended_s - record.started_s:.1f} s wall time"
                    if record.started_s is not None and record.ended_s is not None else "")
            steps = record.step if record.state == "done" else max(0, record.step)
            line = f"  {team}: {record.state}, {steps}/{record.makespan} steps executed{wall}"
            if record.state not in ("done",) and record.detail:
                line += f": {record.detail}"
            lines.append(line)
    if report.obstacle_changes:
        lines.append("perceived obstacles (changes, and the replans until the team's next change):")
        for c in report.obstacle_changes:
            replans = (f"; {len(c.replans)} replan(s) after it: {'; '.join(c.replans)}"
                       if c.replans else "; no replan after it")
            lines.append(f"  {c.time_s:7.1f}  {c.team}: {_change_text(c)}{replans}")
    lines.append("status timeline [s since the bag start]:")
    lines.extend(f"  {e.time_s:7.1f}  {e.source}: {e.text}" for e in report.events)
    return "\n".join(lines)


def write_report(report: BagReport, out_dir: str,
                 validate: Optional[Callable[[Dict[str, Any]], List[str]]] = None
                 ) -> Tuple[str, Dict[str, str]]:
    """Writes <bag>_report.txt, <bag>_plan.json and <bag>_gantt.png into out_dir; returns the
    summary and the files by kind. `validate` (plan -> violations) adds a validation line."""
    from factory_planning.gantt import draw_gantt     # matplotlib only when a chart is drawn
    plan = require_plan(report)
    try:
        os.makedirs(out_dir, exist_ok=True)
    except OSError as err:
        raise ReportError(f"{out_dir}: cannot create the output directory "
                          f"({err.strerror})") from None
    stem = os.path.join(out_dir, os.path.splitext(os.path.basename(report.path))[0])
    files = {"summary": f"{stem}_report.txt", "plan": f"{stem}_plan.json",
             "gantt": f"{stem}_gantt.png"}
    text = summary(report, plan)
    if validate is not None:
        violations = validate(plan)
        text += "\nvalidation: " + (f"FAILED: {violations[0]}" if violations else
                                    "the global plan satisfies every rule of DESIGN section 4")
    try:
        with open(files["summary"], "w", encoding="utf-8") as stream:
            stream.write(text + "\n")
        with open(files["plan"], "w", encoding="utf-8") as stream:
            json.dump(plan, stream, indent=2)
            stream.write("\n")
        draw_gantt(plan, files["gantt"])
    except OSError as err:
        raise ReportError(f"{out_dir}: cannot write the report ({err.strerror})") from None
    return text, files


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
