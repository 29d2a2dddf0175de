"""The factory's run watchdog, ROS-free: it follows the mediator's status, every team's
execution status, the transfer events and the nodes on the master, and decides how the run
ends. A run ends exactly one way (RunEnd): `completed` (every team done), `stopped` by the
watchdog (no progress of any team for `stall_timeout_s`, or coordination not done within
`coordination_timeout_s`), `fatal` (the mediator reported an error, or a team failed and
stayed failed for `failed_grace_s`) or `aborted` (the operator stopped the launch, SIGINT, or
sent ABORT). It also takes the operator's commands (`command`: pause, resume, abort); a pause
is not a stall.
Each verdict carries its cause, the team, step and robots concerned as fields
(factory_msgs/RunVerdict) and one line for people naming what failed, where and when.

The node (`factory_watchdog`) feeds it and publishes its verdict latched on /factory/run;
the report reads it back from the bag (factory_monitoring.bag; `verdict_fields` also reads an
old bag's std_msgs/String verdict)."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Sequence, Set, Tuple

from factory_planning.coordination_status import DONE, ERROR, RECOORDINATED, RECOORDINATING

# states: the constants of factory_msgs/RunVerdict
RUNNING = "running"
COMPLETED = "completed"
STOPPED = "stopped"
FATAL = "fatal"
ABORTED = "aborted"
END_KINDS = (COMPLETED, STOPPED, FATAL, ABORTED)
# causes (RunVerdict)
NONE = "none"
STALL = "stall"
COORDINATION_TIMEOUT = "coordination_timeout"
MEDIATOR_ERROR = "mediator_error"
TEAM_FAILED = "team_failed"
SIGINT = "sigint"
OPERATOR = "operator"
# the operator's commands (factory_msgs/OperatorCommand) and states (OperatorState)
PAUSE, RESUME, ABORT = 1, 2, 3
COMMAND_NAMES = {PAUSE: "pause", RESUME: "resume", ABORT: "abort"}
OPERATOR_RUNNING = "running"
OPERATOR_PAUSED = "paused"
OPERATOR_ABORTED = "aborted"
# how a verdict's line starts, for people (and how an old bag's String verdict started)
WORDS = {RUNNING: "running", COMPLETED: "completed", STOPPED: "stopped by watchdog",
         FATAL: "fatal fault", ABORTED: "aborted by SIGINT"}
OPERATOR_WORDS = "aborted by the operator"   # an ABORT command's verdict (cause OPERATOR)


@dataclass(frozen=True)
class WatchdogSettings:
    stall_timeout_s: float = 600.0         # [s] no team progress for this long: stop
    coordination_timeout_s: float = 1800.0  # [s] the mediator not done by then: stop
    failed_grace_s: float = 30.0           # [s] a team failed and still failed after this: stop

    def validate(self) -> None:
        for name in ("stall_timeout_s", "coordination_timeout_s", "failed_grace_s"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not (
                    0.0 < value <= 86400.0):
                raise ValueError(f"{name} = {value!r}: use a number of seconds in (0, 86400]")


@dataclass(frozen=True)
class RunEnd:
    """One /factory/run verdict (factory_msgs/RunVerdict without its header and teams)."""
    kind: str          # RUNNING or one of END_KINDS (RunVerdict.state)
    what: str          # one line: what failed (or what completed), where and when (detail)
    cause: str = NONE  # RunVerdict cause: why an end is not completed
    team: str = ""     # team_failed: the team
    step: int = 0      # team_failed: its step
    execution_cause: str = ""                # team_failed: its ExecutionStatus.cause
    robots: Tuple[str, ...] = ()             # team_failed: the robots concerned
    gone_nodes: Tuple[str, ...] = ()         # stopped: the factory's nodes that had gone

    def text(self) -> str:
        """The line for people (logs, the report): `<state words>: <what>`."""
        words = OPERATOR_WORDS if self.cause == OPERATOR else WORDS.get(self.kind, self.kind)
        return f"{words}: {self.what}"

    @property
    def ended(self) -> bool:
        return self.kind in END_KINDS


def parse_run_status(text: str) -> Tuple[str, str]:
    """An old bag's std_msgs/String verdict `<state words>: <what>` -> (state, what); an
    unknown one is returned as it is. Only for bags recorded before RunVerdict."""
    for kind, words in WORDS.items():
        if text == words or text.startswith(words + ":"):
            return kind, text[len(words):].lstrip(":").strip()
    return text, ""


def verdict_fields(msg: Any) -> RunEnd:
    """A RunVerdict (live or read from a bag) as a RunEnd, or an old bag's std_msgs/String
    verdict (its state from its words, the only place a verdict's sentence is read: an old
    bag holds nothing else)."""
    if hasattr(msg, "state"):
        return RunEnd(msg.state, msg.detail, msg.cause, msg.team, msg.step, msg.execution_cause,
                      tuple(msg.robots), tuple(msg.gone_nodes))
    kind, what = parse_run_status(str(getattr(msg, "data", msg)))
    return RunEnd(kind, what)


@dataclass
class TeamView:
    state: str = ""
    step: int = -1
    makespan: int = -1
    detail: str = ""
    cause: str = ""                    # ExecutionStatus.cause
    robots: List[str] = field(default_factory=list)
    failed_since: Optional[float] = None


@dataclass
class RunWatchdog:
    """Feed it with `on_*` (times are seconds on one monotonic clock) and ask `check(now)`."""
    settings: WatchdogSettings
    started_at: float
    teams: Dict[str, TeamView] = field(default_factory=dict)
    mediator_state: str = ""          # CoordinationStatus.state; "" before the first
    mediator_status: str = ""         # its detail, for the verdict's line
    coordinated_at: Optional[float] = None
    last_progress: float = 0.0
    last_progress_what: str = "launch"
    nodes_at_start: Set[str] = field(default_factory=set)
    nodes_now: Set[str] = field(default_factory=set)
    gone_since: Dict[str, float] = field(default_factory=dict)
    ended: Optional[RunEnd] = None
    operator_state: str = OPERATOR_RUNNING     # OperatorState.state
    operator_reason: str = ""                  # the reason of the last command accepted
    paused_since: Optional[float] = None
    commands: int = 0                          # commands accepted

    def __post_init__(self) -> None:
        self.settings.validate()
        self.last_progress = self.started_at

    def when(self, now: float) -> str:
        return f"{now - self.started_at:.1f} s into the run"

    def progress(self, now: float, what: str) -> None:
        self.last_progress, self.last_progress_what = now, what

    # -- inputs ------------------------------------------------------------------------------

    def on_mediator_status(self, state: str, detail: str, now: float) -> None:
        """The mediator's CoordinationStatus by its fields: `state` decides, `detail` is only
        quoted."""
        if (state, detail) != (self.mediator_state, self.mediator_status):
            self.mediator_state, self.mediator_status = state, detail
            self.progress(now, f"mediator: {detail}")
            # a re-coordination comes only after the first coordination ended (a watchdog
            # started late sees it latched instead of DONE)
            if state in (DONE, RECOORDINATING, RECOORDINATED) and self.coordinated_at is None:
                self.coordinated_at = now

    def on_team_status(self, team: str, state: str, step: int, makespan: int, detail: str,
                       now: float, cause: str = "", robots: Sequence[str] = ()) -> None:
        """A team's ExecutionStatus by its fields; `detail` is only quoted."""
        view = self.teams.setdefault(team, TeamView())
        if (state, step, makespan) != (view.state, view.step, view.makespan):
            self.progress(now, f"{team}: {state} at step {step}")
        view.state, view.step, view.makespan, view.detail = state, step, makespan, detail
        view.cause, view.robots = cause, list(robots)
        if state == "failed":
            if view.failed_since is None:
                view.failed_since = now
        else:
            view.failed_since = None

    def on_transfer_event(self, what: str, now: float) -> None:
        self.progress(now, what)

    def on_nodes(self, names: Sequence[str], now: float) -> None:
        """The nodes on the master now. The set seen when coordination ended is the factory;
        a node of it that is not there is gone (a respawned node comes back)."""
        self.nodes_now = set(names)
        if self.coordinated_at is not None and not self.nodes_at_start:
            self.nodes_at_start = set(names)
        for name in self.nodes_at_start:
            if name in self.nodes_now:
                self.gone_since.pop(name, None)
            else:
                self.gone_since.setdefault(name, now)

    def gone(self, now: float) -> List[str]:
        return [f"{name} (gone for {now - since:.0f} s)"
                for name, since in sorted(self.gone_since.items())]

    def command(self, command: int, reason: str, now: float) -> str:
        """An operator's command (OperatorCommand): "" if accepted, else why not (one line).
        PAUSE: the executors hold at their next step boundary (they read OperatorState) and
        the pause does not count as a stall; RESUME ends it; ABORT ends the run."""
        reason = " ".join(str(reason).split())[:200]
        if command not in COMMAND_NAMES:
            return f"unknown command {command!r}; use PAUSE (1), RESUME (2) or ABORT (3)"
        if self.ended is not None:
            return f"the run has ended ({self.ended.kind}); nothing to {COMMAND_NAMES[command]}"
        if command == PAUSE:
            if self.paused_since is not None:
                return (f"already paused {now - self.paused_since:.0f} s ago "
                        f"({self.operator_reason or 'no reason given'}); RESUME first")
            if self.coordinated_at is None:
                return ("the mediator is still coordinating: no team runs yet; pause once "
                        "/mediator/status is done")
            if self.mediator_state == RECOORDINATING:
                return ("the mediator is re-coordinating (every team holds for it already); "
                        "pause once it has re-coordinated")
            self.paused_since = now
            self.operator_state = OPERATOR_PAUSED
        elif command == RESUME:
            if self.paused_since is None:
                return "the factory is not paused; nothing to resume"
            self.progress(now, f"resumed by the operator after {now - self.paused_since:.0f} s")
            self.paused_since = None
            self.operator_state = OPERATOR_RUNNING
        else:
            self.operator_state = OPERATOR_ABORTED
            self.ended = RunEnd(ABORTED, f"{reason or 'no reason given'} ({self.when(now)}); "
                                         f"{self.team_summary()}", OPERATOR)
        self.operator_reason = reason
        self.commands += 1
        return ""

    # -- verdict -----------------------------------------------------------------------------

    def check(self, now: float, expected_teams: Sequence[str]) -> Optional[RunEnd]:
        """The run's end if it has ended (the first verdict stays)."""
        if self.ended is None:
            self.ended = self.decide(now, expected_teams)
        return self.ended

    def abort(self, now: float, why: str) -> RunEnd:
        if self.ended is None:
            self.ended = RunEnd(ABORTED, f"{why} {self.when(now)}; {self.team_summary()}",
                                SIGINT)
        return self.ended

    def team_summary(self) -> str:
        if not self.teams:
            return "no team had started"
        return ", ".join(f"{team} {v.state} at step {v.step}/{v.makespan}"
                         for team, v in sorted(self.teams.items()))

    def decide(self, now: float, expected_teams: Sequence[str]) -> Optional[RunEnd]:
        s = self.settings
        if self.mediator_state == ERROR:
            return RunEnd(FATAL, f"the mediator: {self.mediator_status} ({self.when(now)})",
                          MEDIATOR_ERROR)
        teams = list(expected_teams) or sorted(self.teams)
        if teams and all(self.teams.get(t, TeamView()).state == "done" for t in teams):
            return RunEnd(COMPLETED, f"every team done ({self.team_summary()}), "
                                     f"{self.when(now)}")
        for team in teams:
            view = self.teams.get(team)
            if view and view.failed_since is not None and now - view.failed_since >= \
                    s.failed_grace_s:
                return RunEnd(FATAL, f"team {team} failed at step {view.step} "
                                     f"{view.failed_since - self.started_at:.1f} s into the "
                                     f"run and did not recover within {s.failed_grace_s:g} s "
                                     f"(failed_grace): {view.detail}",
                              TEAM_FAILED, team, view.step, view.cause, tuple(view.robots))
        if self.coordinated_at is None:
            if now - self.started_at >= s.coordination_timeout_s:
                return RunEnd(STOPPED, f"the mediator did not finish coordinating within "
                                       f"{s.coordination_timeout_s:g} s "
                                       f"(coordination_timeout; last status "
                                       f"'{self.mediator_status or 'none'}'){self.gone_text(now)}",
                              COORDINATION_TIMEOUT, gone_nodes=tuple(sorted(self.gone_since)))
            return None
        if self.paused_since is not None:
            return None                 # the operator's pause: nothing is expected to move
        if now - self.last_progress >= s.stall_timeout_s:
            return RunEnd(STOPPED, f"no progress of any team for {now - self.last_progress:.0f} s "
                                   f"(stall_timeout {s.stall_timeout_s:g} s), {self.when(now)}; "
                                   f"last progress: {self.last_progress_what}; "
                                   f"{self.team_summary()}{self.gone_text(now)}",
                          STALL, gone_nodes=tuple(sorted(self.gone_since)))
        return None

    def gone_text(self, now: float) -> str:
        gone = self.gone(now)
        return f"; nodes gone: {', '.join(gone)}" if gone else ""


# -- ending a completed run ------------------------------------------------------------------

def roslaunch_parent(pid: int, proc: str = "/proc") -> Optional[int]:
    """`pid` if it is a roslaunch process (its command runs a program named roslaunch), else
    None. The watchdog ends a completed launch by SIGINT to its parent, as Ctrl-C does, so
    roslaunch stops every node without the red "REQUIRED process has died"; under any other
    parent (rostest, a shell) it exits instead, as a required node."""
    try:
        with open(f"{proc}/{pid}/cmdline", "rb") as f:
            argv = f.read().decode("utf-8", "replace").split("\0")
    except OSError:
        return None
    # `python3 /usr/bin/roslaunch …` or a roslaunch executable itself; argv[2:] are its args
    programs = [a.rsplit("/", 1)[-1] for a in argv[:2]]
    return pid if "roslaunch" in programs else None
